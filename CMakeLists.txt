cmake_minimum_required(VERSION 3.25)
project(untangle VERSION 0.2.0 LANGUAGES C CXX)

# Entanglement-aware swing legs: a motor-board core (leg_model, observer,
# reaction, hal, firmware) and a host simulator (sim_host). See README.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(CoreFlags)

# On the host everything is built; a cross build (CMAKE_CROSSCOMPILING) builds
# only the core libraries and the firmware image.
option(UNTANGLE_BUILD_HOST "Build sim_host, tests and benchmarks" ${PROJECT_IS_TOP_LEVEL})
if(CMAKE_CROSSCOMPILING)
  set(UNTANGLE_BUILD_HOST OFF)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Determinism (docs/METHOD.md section 8): these hold for every translation unit,
# host or target, so that Eigen fixed-size types have one layout and one
# evaluation order everywhere: no fused multiply-add, no SIMD reordering.
add_compile_options(-ffp-contract=off)
add_compile_definitions(EIGEN_DONT_VECTORIZE EIGEN_MPL2_ONLY)

add_subdirectory(leg_model)
add_subdirectory(observer)
add_subdirectory(reaction)
add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(capi)
# The planner's end of the link (POSIX serial): host builds only.
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(planner_link)
endif()

if(CMAKE_CROSSCOMPILING)
  include(CheckNoHeap)
  untangle_check_no_heap(untangle_leg_model untangle_observer untangle_reaction untangle_hal untangle_firmware untangle_capi)
endif()

if(UNTANGLE_BUILD_HOST)
  enable_testing()
  # Robots as data (robot files: YAML, URDF + sidecar); host only, not installed.
  add_subdirectory(robots)
  add_subdirectory(sim_host)
  add_subdirectory(examples/planner_serial)
  add_subdirectory(tests)
  if(EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()

# cmake --install: headers, static libraries, find_package(untangle) and
# untangle.pc (cmake/UntangleInstall.cmake, docs/INSTALL.md).
include(UntangleInstall)
