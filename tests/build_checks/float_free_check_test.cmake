# Script mode: proves tools/float_free_check.py works.
# Self-test: cross-compiles tiny Cortex-M3 images (soft-float) and one
# Cortex-M4F image, and checks that the script rejects float math (helpers,
# libm, FP instructions), unresolved indirect calls and dead float code under
# --whole-image, and accepts integer-only code with libgcc's integer helpers.
#   cmake -D PYTHON=python3 -D CHECK=<float_free_check.py> -D SRC=<dir> -D WORK=<dir>
#         -P float_free_check_test.cmake
# Image mode: one linked image that must FAIL from ROOT, naming a soft-float
# helper and the root (the soft-float replay image, UNTANGLE_FW_SOFTFLOAT_REPLAY_EXAMPLE).
#   cmake -D PYTHON=... -D CHECK=... -D IMAGE=<elf> -D ROOT=<symbol> [-D LIBM=<libm.a>]
#         -P float_free_check_test.cmake
# A check that cannot run fails: a missing cross compiler is an error.
cmake_minimum_required(VERSION 3.25)
foreach(v PYTHON CHECK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "float_free_check_test: ${v} not given")
  endif()
endforeach()
find_program(CROSS_CC arm-none-eabi-gcc)
if(NOT DEFINED OBJDUMP)
  find_program(OBJDUMP arm-none-eabi-objdump)
endif()
if(NOT DEFINED NM)
  find_program(NM arm-none-eabi-nm)
endif()
if(NOT OBJDUMP OR NOT NM)
  message(FATAL_ERROR "arm-none-eabi-objdump / arm-none-eabi-nm not found: run `make deps`")
endif()

# check(<result var> <output var> args...): runs the checker, echoes its output.
function(check rc_var out_var)
  execute_process(COMMAND ${PYTHON} ${CHECK} --objdump ${OBJDUMP} --nm ${NM} ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REPLACE ";" " " args "${ARGN}")
  message(STATUS "float_free_check.py ${args} -> exit ${rc}\n${out}${err}")
  set(${rc_var} ${rc} PARENT_SCOPE)
  set(${out_var} "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_fail rc out what)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "FAIL: ${what}: the check exited ${rc}, expected 1 (a float-free violation)")
  endif()
  foreach(pattern IN LISTS ARGN)
    if(NOT out MATCHES "${pattern}")
      message(FATAL_ERROR "FAIL: ${what}: the output does not match '${pattern}'")
    endif()
  endforeach()
endfunction()

if(DEFINED IMAGE)
  if(NOT DEFINED ROOT)
    message(FATAL_ERROR "float_free_check_test: IMAGE given without ROOT")
  endif()
  set(libm_arg "")
  if(LIBM AND EXISTS "${LIBM}")
    set(libm_arg --libm ${LIBM})
  endif()
  check(rc out --elf ${IMAGE} --root ${ROOT} ${libm_arg})
  expect_fail(${rc} "${out}" "${IMAGE} from ${ROOT}"
              "FAIL soft-float helper __aeabi_f[a-z0-9]+" "control_tick -> " "helpers found [1-9]")
  message(STATUS "PASS: the float-free check rejects ${IMAGE} (float math reached from ${ROOT})")
  return()
endif()

foreach(v SRC WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "float_free_check_test: ${v} not given")
  endif()
endforeach()
if(NOT CROSS_CC)
  message(FATAL_ERROR "arm-none-eabi-gcc not found: run `make deps`")
endif()
file(MAKE_DIRECTORY ${WORK})

set(m3 -mcpu=cortex-m3 -mthumb -mfloat-abi=soft)
set(m4f -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
# link(<elf> <cpu flags> <sources>...): a tiny image; its entry is control_tick.
function(link elf cpu)
  set(srcs "")
  foreach(s IN LISTS ARGN)
    list(APPEND srcs ${SRC}/${s})
  endforeach()
  execute_process(COMMAND ${CROSS_CC} ${${cpu}} -O2 -ffunction-sections -fno-math-errno -nostartfiles
                          --specs=nano.specs --specs=nosys.specs -Wl,-e,control_tick ${srcs} -lm -o ${WORK}/${elf}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cross build of ${elf} failed: ${err}")
  endif()
endfunction()
link(soft_m3.elf m3 float_free_soft.c)
link(soft_m4f.elf m4f float_free_soft.c)
link(int_m3.elf m3 float_free_int.c)
link(int_dead_m3.elf m3 float_free_int.c float_free_dead.c)
link(indirect_m3.elf m3 float_free_indirect.c)
link(vfp_m3.elf m3 float_free_vfp_m3.s)

# Float math on the M3: the helpers and libm, each with its chain from the root.
check(rc out --elf ${WORK}/soft_m3.elf --root control_tick)
expect_fail(${rc} "${out}" "soft-float on the M3"
            "FAIL soft-float helper __aeabi_fmul[^\n]*: control_tick -> scale -> __aeabi_fmul"
            "FAIL libm function sqrtf[^\n]*: control_tick -> root_of -> sqrtf"
            "__aeabi_i2f" "helpers found [1-9]" "FP instructions found 0 \\(none\\)")
# Float math on the M4F: no helpers, but FP instructions.
check(rc out --elf ${WORK}/soft_m4f.elf --root control_tick)
expect_fail(${rc} "${out}" "hard-float on the M4F"
            "FAIL [0-9]+ FP instruction\\(s\\) in scale \\(v[a-z0-9.]+ at 0x[0-9a-f]+"
            "FP instructions found [1-9]")
# FP instructions in an M3 image (no helper called): named all the same.
check(rc out --elf ${WORK}/vfp_m3.elf --root control_tick)
expect_fail(${rc} "${out}" "FP instructions in an M3 image"
            "FAIL 2 FP instruction\\(s\\) in control_tick \\(vadd.f32 at 0x[0-9a-f]+, vmrs at 0x[0-9a-f]+")
# Integer code passes, from its root and over the whole image.
check(rc out --elf ${WORK}/int_m3.elf --root control_tick)
if(NOT rc EQUAL 0 OR NOT out MATCHES "reachable functions [4-9]; helpers found 0 \\(none\\); FP instructions found 0 \\(none\\)")
  message(FATAL_ERROR "FAIL: the check rejected integer-only code (or missed its functions): exit ${rc}")
endif()
check(rc out --elf ${WORK}/int_m3.elf --whole-image)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "FAIL: --whole-image rejected an integer-only image: exit ${rc}")
endif()
# Dead float code: invisible from the root, rejected by --whole-image.
check(rc out --elf ${WORK}/int_dead_m3.elf --root control_tick)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "FAIL: code unreachable from the root was charged to it: exit ${rc}")
endif()
check(rc out --elf ${WORK}/int_dead_m3.elf --whole-image)
expect_fail(${rc} "${out}" "--whole-image with dead float code" "__aeabi_fdiv")
# Indirect calls: a failure unless allowed; allowed, the referenced targets are still checked.
check(rc out --elf ${WORK}/indirect_m3.elf --root control_tick)
expect_fail(${rc} "${out}" "an indirect call" "FAIL 1 indirect call\\(s\\)/jump\\(s\\) in control_tick \\(b(l)?x r[0-9]")
check(rc out --elf ${WORK}/indirect_m3.elf --root control_tick --allow-indirect control_tick)
if(NOT rc EQUAL 0 OR NOT out MATCHES "allowed 1 indirect")
  message(FATAL_ERROR "FAIL: an allowed indirect call to integer functions was rejected: exit ${rc}")
endif()
check(rc out --elf ${WORK}/indirect_m3.elf --root float_tick --allow-indirect float_tick)
expect_fail(${rc} "${out}" "an allowed indirect call whose target does float math"
            "float_tick -\\(address\\)-> scaled -> __aeabi_")
# A root that is not in the image is an error, not a pass.
check(rc out --elf ${WORK}/int_m3.elf --root no_such_function)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "FAIL: a missing root gave exit ${rc}, expected 2")
endif()
message(STATUS "float-free check: rejects soft-float helpers, libm, FP instructions, unresolved indirect calls "
               "and dead float code (--whole-image); accepts integer code")
