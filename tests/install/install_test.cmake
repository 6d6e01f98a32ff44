# cmake -D BUILD=<untangle build> -D SRC=examples/consumer -D WORK=<dir> -D GENERATOR=<g>
#       [-D TOOLCHAIN=<file>]            cross: configure and build only
#       [-D CXX=<c++> -D PKG_CONFIG=<pkg-config>]   host: also run, and check untangle.pc
#       -P install_test.cmake
cmake_minimum_required(VERSION 3.25)
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()
function(expect_flags what text)
  foreach(flag -ffp-contract=off -DEIGEN_DONT_VECTORIZE -DEIGEN_MPL2_ONLY)
    string(FIND "${text}" "${flag}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${what} lacks ${flag}:\n${text}")
    endif()
  endforeach()
  message(STATUS "${what}: -ffp-contract=off -DEIGEN_DONT_VECTORIZE -DEIGEN_MPL2_ONLY present")
endfunction()

if(NOT EXISTS "${BUILD}/CMakeCache.txt")
  message(FATAL_ERROR "no untangle build at ${BUILD} (for the Cortex-M4F: make cross)")
endif()
file(REMOVE_RECURSE "${WORK}")
set(prefix "${WORK}/prefix")
run("cmake --install" ${CMAKE_COMMAND} --install "${BUILD}" --prefix "${prefix}")

foreach(f include/firmware/board_supervisor.hpp include/hal/link/link_codec.hpp include/leg_model/planar_leg.hpp
          include/observer/momentum_observer.hpp include/reaction/swing_reaction.hpp
          lib/libuntangle_firmware.a lib/libuntangle_reaction.a lib/libuntangle_observer.a
          lib/libuntangle_leg_model.a lib/libuntangle_hal.a include/untangle/untangle.h lib/libuntangle_capi.a
          lib/cmake/untangle/untangleConfig.cmake lib/cmake/untangle/untangleConfigVersion.cmake
          lib/cmake/untangle/untangleTargets.cmake lib/pkgconfig/untangle.pc)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
foreach(f lib/libuntangle_decision_compare.a lib/libsim_runner.a include/hal/ports.hpp include/hal_port/port.hpp)
  if(EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "installed, but not part of the package: ${f}")
  endif()
endforeach()

set(cfg_args -S "${SRC}" -B "${WORK}/consumer" -G "${GENERATOR}" -DCMAKE_PREFIX_PATH=${prefix}
             -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
if(TOOLCHAIN)
  list(APPEND cfg_args --toolchain "${TOOLCHAIN}")
else()
  list(APPEND cfg_args "-DCMAKE_CXX_FLAGS=${HOST_CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${HOST_LINKER_FLAGS}")
endif()
run("configure examples/consumer" ${CMAKE_COMMAND} ${cfg_args})
run("build examples/consumer" ${CMAKE_COMMAND} --build "${WORK}/consumer")
file(READ "${WORK}/consumer/compile_commands.json" commands)
expect_flags("the consumer's compile command (compile_commands.json)" "${commands}")

if(TOOLCHAIN)
  if(NOT EXISTS "${WORK}/consumer/untangle_consumer.elf")
    message(FATAL_ERROR "no untangle_consumer.elf")
  endif()
  message(STATUS "Cortex-M4F consumer linked: ${WORK}/consumer/untangle_consumer.elf")
  return()
endif()

run("untangle_consumer" "${WORK}/consumer/untangle_consumer")
message(STATUS "${run_out}")
string(FIND "${run_out}" "link timed out at tick" at)
if(at EQUAL -1)
  message(FATAL_ERROR "unexpected consumer output: ${run_out}")
endif()

# pkg-config: the same flags, and enough to build the consumer by hand.
if(NOT PKG_CONFIG)
  message(FATAL_ERROR "pkg-config not found")
endif()
set(ENV{PKG_CONFIG_PATH} "${prefix}/lib/pkgconfig")
run("pkg-config --cflags untangle" ${PKG_CONFIG} --cflags untangle)
string(STRIP "${run_out}" cflags)
expect_flags("pkg-config --cflags untangle" "${cflags}")
run("pkg-config --libs untangle" ${PKG_CONFIG} --libs untangle)
string(STRIP "${run_out}" libs)
separate_arguments(cflags UNIX_COMMAND "${cflags}")
separate_arguments(libs UNIX_COMMAND "${libs}")
separate_arguments(host_flags UNIX_COMMAND "${HOST_CXX_FLAGS} ${HOST_LINKER_FLAGS}")
run("c++ with pkg-config flags" ${CXX} -std=c++17 -O2 ${host_flags} ${cflags} "${SRC}/main.cpp" -o "${WORK}/consumer_pc" ${libs})
run("consumer built from pkg-config" "${WORK}/consumer_pc")
message(STATUS "pkg-config build: ${run_out}")
