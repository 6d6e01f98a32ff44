# Thin wrapper over CMake presets. CMake is the build; see README.md.
#   make deps       install the Debian packages the project needs (idempotent)
#   make            build the host tools, tests and benchmarks (build/host-release)
#   make test       host tests (CTest) + the Cortex-M4F and Cortex-M3 core builds with their no-heap check
#   make sanitize   the whole suite under AddressSanitizer and UBSan (g++)
#   make clang-test the host suite built with clang under AddressSanitizer and UBSan (build/host-clang),
#                   the QEMU tests left out (they run the target images, not host code): what CI runs
#   make bench      observer step vs Orocos KDL (Google Benchmark), simulator speed
#   make soak       10,000 random scenarios on every core (sim_host soak): no sim_fault, every figure
#                   finite and plausible; the ones that broke a rule land in out/soak/
#   make demo       the main job: the paper reproduction (sim_host paper -> out/paper)
#   make beyond     the beyond-the-paper measurements: the sweeps of scenarios/sweeps/beyond/ (grid,
#                   ablation, free walks, model mismatch, every validation_*.yaml there) into
#                   out/beyond/sweeps, then the maps (docs/images/beyond_*.png) and the tables
#                   (out/beyond/*.md); prints its wall time. make beyond-tables: the scripts only
#   make cross      the core libraries for Cortex-M4F (build/cortex-m4f) and for the FPU-less
#                   Cortex-M3 (build/cortex-m3, soft-float)
#   make firmware   the Cortex-M4F images (build/cortex-m4f/firmware/target/*.elf) with their
#                   size, no-heap and stack checks; `make test` replays one under QEMU; and the
#                   Cortex-M3 images (build/cortex-m3/firmware/target/*_q20.elf: the fixed-point
#                   board, replay check and bench, each also checked float-free)
#   make firmware-bench  instruction counts per control tick under QEMU (M4F float, then M3 Q20)
#   make fixed-check     Q20 against double on the paper's scenarios (out/fixed/fixed_check.txt)
#   make board-soak  the Cortex-M4F board image's loop under QEMU for SOAK_TICKS (10^6) ticks of
#                   random valid and corrupt frames and sensor faults; prints its counts
#   make docs       the API reference from the /// comments (docs/Doxyfile: the core's headers, the C API,
#                   planner_link) into build/docs/html; prints doxygen's warning count
#   make lint       the core's static checks: clang-format (tools/check_format.sh), clang-tidy
#                   (tools/run_clang_tidy.sh: build/host-release's and build/cortex-m4f's
#                   compile_commands.json) and cppcheck (tools/run_cppcheck.sh); each prints its
#                   files and warnings; fails on any warning
#   make fuzz       the libFuzzer targets (fuzz/, clang, ASan + UBSan) into build/fuzz: replays
#                   fuzz/regressions/ first, then fuzzes each for FUZZ_SECONDS (60); fails on a crash

JOBS ?= $(shell nproc 2>/dev/null || echo 2)

DEB_PACKAGES := cmake make g++ pkg-config libeigen3-dev libcpputest-dev \
  libyaml-cpp-dev libbenchmark-dev liborocos-kdl-dev liburdfdom-dev python3-matplotlib \
  gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi \
  qemu-system-arm clang libclang-rt-14-dev parallel chromium doxygen

.PHONY: all deps build test sanitize clang-test bench soak demo beyond beyond-tables cross firmware firmware-bench fixed-check board-soak fuzz lint docs clean

all: build

deps:
	@missing=$$(for p in $(DEB_PACKAGES); do \
	    dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'ok installed' || echo $$p; done); \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; exit 0; fi; \
	echo "deps: installing:$$(echo $$missing)"; \
	if [ "$$(id -u)" -ne 0 ]; then \
	  echo "deps: not root. Run as root (or: sudo make deps), or install by hand:"; \
	  echo "  apt-get install --no-install-recommends $$(echo $$missing)"; exit 1; fi; \
	apt-get update -qq && \
	DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing

build:
	cmake --preset host-release
	cmake --build --preset host-release -j $(JOBS)

test: build cross firmware
	ctest --preset host-release -j $(JOBS)

sanitize: cross firmware
	cmake --preset host-asan
	cmake --build --preset host-asan -j $(JOBS)
	ctest --preset host-asan -j $(JOBS)

clang-test: cross firmware
	cmake --preset host-clang
	cmake --build --preset host-clang -j $(JOBS)
	ctest --preset host-clang -j $(JOBS) -E 'Qemu'

bench: build
	./build/host-release/bench/observer_bench
	./build/host-release/bench/sim_speed_bench

soak: build
	./build/host-release/bin/sim_host soak --count 10000

demo: build
	./build/host-release/bin/sim_host paper --out out/paper

# Beyond the paper (README "Beyond the paper"). Every sweep runs (a failed one,
# exit 3 on a sim_fault, does not stop the others; the target fails at the
# end), its stdout table into out/beyond/logs/<sweep>.txt; then the scripts.
BEYOND := scenarios/sweeps/beyond
BEYOND_OUT := out/beyond
BEYOND_SWEEPS := grid_bungee grid_rope grid_rigid ablation_bungee ablation_rope ablation_rigid \
  free_walk_forward free_walk_backward torso_bungee torso_rope torso_rigid torso_soft_bungee \
  $(sort $(notdir $(basename $(wildcard $(BEYOND)/mismatch_*.yaml)))) \
  $(sort $(notdir $(basename $(wildcard $(BEYOND)/validation_*.yaml))))

# The scripts, one shell command (the beyond recipe runs it too: no
# recursive make, so make -n beyond runs nothing).
BEYOND_TABLES = scripts/beyond_maps.py $(BEYOND_OUT)/sweeps --image docs/images/beyond_maps.png \
    --energy-image docs/images/beyond_energy.png --table $(BEYOND_OUT)/grid.md > /dev/null && \
  scripts/mismatch_table.py $(BEYOND_OUT)/sweeps --table $(BEYOND_OUT)/mismatch.md > /dev/null && \
  scripts/body_hold_table.py $(BEYOND_OUT)/sweeps > $(BEYOND_OUT)/body_hold.md && \
  scripts/beyond_tables.py $(BEYOND_OUT)/sweeps --ablation $(BEYOND_OUT)/ablation.md \
    --free-walk $(BEYOND_OUT)/free_walk.md --validation $(BEYOND_OUT)/validation.md && \
  echo "beyond: tables in $(BEYOND_OUT)/{grid,ablation,free_walk,mismatch,body_hold}.md (validation.md with validation sweeps), maps in docs/images/beyond_{maps,energy}.png"

beyond: build
	@mkdir -p $(BEYOND_OUT)/sweeps $(BEYOND_OUT)/logs
	@start=$$(date +%s); status=0; n=0; \
	for s in $(BEYOND_SWEEPS); do \
	  n=$$((n + 1)); t0=$$(date +%s); \
	  ./build/host-release/bin/sim_host sweep $(BEYOND)/$$s.yaml -j $(JOBS) --out $(BEYOND_OUT)/sweeps/$$s \
	    > $(BEYOND_OUT)/logs/$$s.txt 2> $(BEYOND_OUT)/logs/$$s.err || { rc=$$?; status=1; echo "beyond: sweep $$s FAILED (exit $$rc; $(BEYOND_OUT)/logs/$$s.*)"; }; \
	  echo "beyond: $$n/$(words $(BEYOND_SWEEPS)) $$s: $$(( $$(date +%s) - t0 )) s"; \
	done; \
	$(BEYOND_TABLES) || status=1; \
	echo "beyond: $$(( $$(date +%s) - start )) s wall time for $(words $(BEYOND_SWEEPS)) sweeps and the tables, $$([ $$status -eq 0 ] && echo ok || echo FAILED)"; \
	exit $$status

beyond-tables:
	$(BEYOND_TABLES)

cross:
	cmake --preset cortex-m4f
	cmake --build --preset cortex-m4f -j $(JOBS)
	cmake --preset cortex-m3
	cmake --build --preset cortex-m3 -j $(JOBS)

firmware:
	cmake --preset cortex-m4f
	cmake --build --preset cortex-m4f -j $(JOBS) --target firmware_images
	cmake --preset cortex-m3
	cmake --build --preset cortex-m3 -j $(JOBS) --target firmware_images

firmware-bench: firmware
	cmake --build --preset cortex-m4f --target firmware_bench
	cmake --build --preset cortex-m3 --target firmware_bench

fixed-check: build
	scripts/fixed_check.sh out/fixed

SOAK_TICKS ?= 1000000

board-soak: firmware
	cmake -D IMAGE=build/cortex-m4f/firmware/target/untangle_soak.elf -D QEMU=qemu-system-arm \
	  -D TICKS=$(SOAK_TICKS) -P tests/firmware/qemu_soak_test.cmake

FUZZ_SECONDS ?= 60

fuzz:
	FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_JOBS=$(if $(filter 1,$(JOBS)),1,2) fuzz/run_fuzz.sh

UNTANGLE_VERSION := $(shell sed -n 's/^#define UNTANGLE_VERSION_STRING "\(.*\)"/\1/p' hal/include/hal/version.hpp)

docs:
	@command -v doxygen >/dev/null || { echo "docs: doxygen not found (make deps, or apt-get install --no-install-recommends doxygen)"; exit 1; }
	@mkdir -p build/docs
	UNTANGLE_VERSION=$(UNTANGLE_VERSION) doxygen docs/Doxyfile
	@echo "docs: build/docs/html/index.html; $$(grep -c . build/docs/warnings.log) doxygen warnings (build/docs/warnings.log)"

# All three run (a failure in one does not hide the others' figures); the
# target fails when any did. clang-tidy needs the host-release compilation
# database with its generated header TU, and the cortex-m4f one for the
# bare-metal TUs: configuring (not building) them is enough.
lint:
	@cmake --preset host-release > /dev/null
	@cmake --preset cortex-m4f > /dev/null
	@start=$$(date +%s); status=0; \
	echo "== format (clang-format)"; tools/check_format.sh || status=1; \
	echo "== clang-tidy"; JOBS=$(if $(filter 1,$(JOBS)),1,2) tools/run_clang_tidy.sh || status=1; \
	echo "== cppcheck"; JOBS=$(if $(filter 1,$(JOBS)),1,2) tools/run_cppcheck.sh || status=1; \
	echo "lint: $$(( $$(date +%s) - start )) s, $$([ $$status -eq 0 ] && echo clean || echo FAILED)"; \
	exit $$status

clean:
	rm -rf build
