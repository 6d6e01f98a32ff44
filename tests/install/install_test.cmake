# cmake -D BUILD=<untangle build> -D SRC=examples/consumer -D WORK=<dir> -D GENERATOR=<g>
#       [-D TOOLCHAIN=<file>]            cross: configure and build only
#       [-D CAPI_SRC=examples/c_api]     cross: also build the C example against the install: no heap
#       [-D PORT_SRC=examples/port_stm32g4]  cross: also build the out-of-tree port's board image
#                                        against the install: links for 512 KB / 128 KB, no heap
#       [-D FLOAT_FREE=ON]               cross, no FPU: the consumer (Q20) links no soft-float helper
#       [-D CXX=<c++> -D PKG_CONFIG=<pkg-config>]   host: also run, and check untangle.pc
#       [-D PLANNER_SRC=examples/planner_serial]    host: untangle::planner_link and
#                                        untangle_link_decode installed; the example built against them
#       -P install_test.cmake
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/install_steps.cmake)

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
  # A board program built on the package allocates nothing either.
  find_program(nm_tool arm-none-eabi-nm REQUIRED)
  function(expect_no_heap what elf)
    run("nm ${what}" ${nm_tool} "${elf}")
    foreach(sym malloc _malloc_r free _free_r _sbrk)
      if(run_out MATCHES "[ \n][TtWw] ${sym}\n")
        message(FATAL_ERROR "${what} links ${sym} (heap)")
      endif()
    endforeach()
    set(run_out "${run_out}" PARENT_SCOPE)
  endfunction()
  expect_no_heap("the cross consumer" "${WORK}/consumer/untangle_consumer.elf")
  message(STATUS "cross consumer linked, no heap symbols: ${WORK}/consumer/untangle_consumer.elf")
  if(FLOAT_FREE)
    # libgcc's soft-float helpers (__aeabi_fadd, __aeabi_dmul, __aeabi_i2f, ...):
    # a Q20 board on an FPU-less core calls none of them.
    string(REGEX MATCHALL "[ \n][TtWw] __aeabi_[fd][a-z0-9]*\n" soft_float "${run_out}")
    if(soft_float)
      message(FATAL_ERROR "the FPU-less consumer links soft-float helpers:${soft_float}")
    endif()
    message(STATUS "FPU-less consumer (Q20): no soft-float helper linked")
  endif()

  if(CAPI_SRC)
    # The C API's example, C calling the board through untangle.h, cross-built.
    run("configure ${CAPI_SRC}" ${CMAKE_COMMAND} -S "${CAPI_SRC}" -B "${WORK}/c_api" -G "${GENERATOR}"
        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release --toolchain "${TOOLCHAIN}")
    run("build ${CAPI_SRC}" ${CMAKE_COMMAND} --build "${WORK}/c_api")
    set(elf "${WORK}/c_api/untangle_c_api_example.elf")
    if(NOT EXISTS "${elf}")
      message(FATAL_ERROR "no ${elf}")
    endif()
    expect_no_heap("untangle_c_api_example.elf" "${elf}")
    if(NOT run_out MATCHES "[ \n][Tt] untangle_board_step\n")
      message(FATAL_ERROR "untangle_c_api_example.elf does not link untangle_board_step")
    endif()
    message(STATUS "C API example cross-built, no heap symbols: ${elf}")
  endif()

  if(PORT_SRC)
    # The out-of-tree port (a HAL port and board image the consumer provides).
    run("configure ${PORT_SRC}" ${CMAKE_COMMAND} -S "${PORT_SRC}" -B "${WORK}/port" -G "${GENERATOR}"
        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release --toolchain "${TOOLCHAIN}")
    run("build ${PORT_SRC}" ${CMAKE_COMMAND} --build "${WORK}/port")
    set(elf "${WORK}/port/untangle_board_stm32g4.elf")
    if(NOT EXISTS "${elf}")
      message(FATAL_ERROR "no ${elf}")
    endif()
    expect_no_heap("untangle_board_stm32g4.elf" "${elf}")
    foreach(sym SysTick_Handler Reset_Handler _ZN8untangle4port5Clock5startEm _ZN8untangle4port8Watchdog4kickEv)
      if(NOT run_out MATCHES "[ \n][Tt] ${sym}\n")
        message(FATAL_ERROR "untangle_board_stm32g4.elf lacks ${sym}")
      endif()
    endforeach()
    # Flash holds text and the initial data; RAM the data and bss, plus the
    # stack the linker script reserves (its ASSERT already failed the link otherwise).
    find_program(size_tool arm-none-eabi-size REQUIRED)
    run("size untangle_board_stm32g4.elf" ${size_tool} -B -d "${elf}")
    if(NOT run_out MATCHES "\n *([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)")
      message(FATAL_ERROR "unexpected size output: ${run_out}")
    endif()
    math(EXPR flash "${CMAKE_MATCH_1} + ${CMAKE_MATCH_2}")
    math(EXPR ram "${CMAKE_MATCH_2} + ${CMAKE_MATCH_3}")
    if(flash GREATER 524288 OR ram GREATER 131072)
      message(FATAL_ERROR "untangle_board_stm32g4.elf: flash ${flash} B (of 524288), RAM ${ram} B (of 131072)")
    endif()
    message(STATUS "untangle_board_stm32g4.elf: flash ${flash} B of 524288, static RAM ${ram} B of 131072, no heap")
  endif()
  return()
endif()

if(PLANNER_SRC)
  # The planner's end of the link: a host install only.
  foreach(f include/planner_link/planner_link.hpp include/planner_link/serial_port.hpp
            include/planner_link/capture_decoder.hpp lib/libuntangle_planner_link.a bin/untangle_link_decode)
    if(NOT EXISTS "${prefix}/${f}")
      message(FATAL_ERROR "not installed: ${f}")
    endif()
  endforeach()
  run("configure ${PLANNER_SRC}" ${CMAKE_COMMAND} -S "${PLANNER_SRC}" -B "${WORK}/planner_serial" -G "${GENERATOR}"
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
      "-DCMAKE_CXX_FLAGS=${HOST_CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${HOST_LINKER_FLAGS}")
  run("build ${PLANNER_SRC}" ${CMAKE_COMMAND} --build "${WORK}/planner_serial")
  execute_process(COMMAND "${WORK}/planner_serial/planner_serial" /nonexistent/tty RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "planner_serial: /nonexistent/tty: open: No such file or directory")
    message(FATAL_ERROR "planner_serial built from the install: exit ${rc}, ${err}")
  endif()
  message(STATUS "planner_serial built against untangle::planner_link: ${err}")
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

# The planner's end of the link through its own .pc file: the example built by
# hand from the flags it gives (a host install has it, with the planner library).
if(PLANNER_SRC)
  run("pkg-config --cflags --libs untangle-planner-link" ${PKG_CONFIG} --cflags --libs untangle-planner-link)
  string(STRIP "${run_out}" planner_flags)
  expect_flags("pkg-config untangle-planner-link" "${planner_flags}")
  separate_arguments(planner_flags UNIX_COMMAND "${planner_flags}")
  run("c++ planner_serial with pkg-config flags" ${CXX} -std=c++17 -O2 ${host_flags} "${PLANNER_SRC}/main.cpp"
      -o "${WORK}/planner_serial_pc" ${planner_flags})
  execute_process(COMMAND "${WORK}/planner_serial_pc" /nonexistent/tty RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "/nonexistent/tty")
    message(FATAL_ERROR "planner_serial built from pkg-config: expected exit 2 naming the device, got ${rc}: ${err}")
  endif()
  message(STATUS "pkg-config planner_serial: refuses a missing device with exit 2")
endif()
