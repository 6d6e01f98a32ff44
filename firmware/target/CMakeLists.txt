# The bare-metal images for the emulated board (QEMU mps2-an386, Cortex-M4F):
#   untangle_replay.elf  the fixed-rate loop over a replay file, checked bit for bit
#   untangle_board.elf   the board's loop alone (stub drivers): the image the
#                        text and RAM budgets are about
#   untangle_bench.elf   the instruction-count benchmark (tools/qemu_icount.py)
# Every build prints arm-none-eabi-size, fails on heap / exception / unwinder
# symbols in the linked image (cmake/NoHeapScan.cmake), checks text and static
# RAM against their budgets and the loop's worst-case stack against its bound.
if(NOT CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(UNTANGLE_FW_TEXT_BUDGET 32768 CACHE STRING "board image text + rodata budget, bytes (issue 5 target)")
set(UNTANGLE_FW_RAM_BUDGET 8192 CACHE STRING "board image static RAM (.data + .bss) budget, bytes (issue 5 target)")
# The budgets are targets: every build prints the figures against them and
# says OVER BUDGET; an over-budget board image fails the build unless
# UNTANGLE_FW_ENFORCE_BUDGETS is OFF (the test images only report).
option(UNTANGLE_FW_ENFORCE_BUDGETS "fail the build when the board image is over its text/RAM budget" ON)
set(UNTANGLE_FW_LOOP_STACK_BOUND 2048 CACHE STRING "worst-case stack of the control loop, bytes")
set(UNTANGLE_FW_STACK_RESERVE 8192 CACHE STRING "stack reserved by the linker script, bytes (must match mps2_an386.ld)")

# Stack-usage and call-graph files for every library the loop runs.
set(_su_flags -fstack-usage -fcallgraph-info=su)
foreach(lib board_core hal observer leg_model reaction)
  if(TARGET ${lib})
    get_target_property(_type ${lib} TYPE)
    if(NOT _type STREQUAL "INTERFACE_LIBRARY")
      target_compile_options(${lib} PRIVATE ${_su_flags})
    endif()
  endif()
endforeach()

set(_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)

function(untangle_firmware_image name main_source)
  cmake_parse_arguments(I "BUDGETED" "" "STACK_ARGS" ${ARGN})
  set(_enforce --report-only)
  if(I_BUDGETED AND UNTANGLE_FW_ENFORCE_BUDGETS)
    set(_enforce "")
  elseif(NOT I_BUDGETED)
    set(_enforce --report-only --harness)
  endif()
  add_executable(${name} startup.c syscalls.cpp ${main_source})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE board_core hal_port)
  untangle_core_flags(${name})
  # untangle_core_flags is for C++; startup.c gets the C subset.
  set_source_files_properties(startup.c PROPERTIES COMPILE_OPTIONS "-Wno-error")
  target_compile_options(${name} PRIVATE ${_su_flags})
  # -nostartfiles: startup.c is the whole C runtime start (crt0/crtbegin would
  # add frame_dummy to .init_array and weak unwinder references).
  target_link_options(${name} PRIVATE -nostartfiles -T${_linker_script} -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map
                      -Wl,--print-memory-usage)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${_linker_script})
  set(_ci_dirs
    ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/${name}.dir
    ${CMAKE_BINARY_DIR}/firmware/CMakeFiles/board_core.dir
    ${CMAKE_BINARY_DIR}/hal/CMakeFiles/hal.dir
    ${CMAKE_BINARY_DIR}/hal/ports/CMakeFiles/hal_port_emulated.dir
    ${CMAKE_BINARY_DIR}/observer/CMakeFiles/observer.dir
    ${CMAKE_BINARY_DIR}/leg_model/CMakeFiles/leg_model.dir
    ${CMAKE_BINARY_DIR}/reaction/CMakeFiles/reaction.dir)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}>
    COMMAND ${CMAKE_COMMAND} -D NM=${CMAKE_NM} -D LIBS=$<TARGET_FILE:${name}>
            -P ${PROJECT_SOURCE_DIR}/cmake/NoHeapScan.cmake
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/size_check.py --size ${CMAKE_SIZE}
            --elf $<TARGET_FILE:${name}> --text-budget ${UNTANGLE_FW_TEXT_BUDGET}
            --ram-budget ${UNTANGLE_FW_RAM_BUDGET} ${_enforce}
            --record ${CMAKE_CURRENT_BINARY_DIR}/${name}.size.txt
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/stack_bound.py
            --elf $<TARGET_FILE:${name}> --nm ${CMAKE_NM} ${I_STACK_ARGS}
            --loop-bound ${UNTANGLE_FW_LOOP_STACK_BOUND} --reserve ${UNTANGLE_FW_STACK_RESERVE}
            --ci-dirs ${_ci_dirs}
    COMMENT "${name}: size, no-heap scan, budgets, stack bound"
    VERBATIM)
endfunction()

untangle_firmware_image(untangle_board main_board.cpp BUDGETED STACK_ARGS --loop-root control_tick)
untangle_firmware_image(untangle_replay main_replay.cpp STACK_ARGS --loop-root control_tick)
untangle_firmware_image(untangle_bench main_bench.cpp)

add_custom_target(firmware_images DEPENDS untangle_board untangle_replay untangle_bench)

# Instruction counts per tick under QEMU (not part of ALL: it takes a few seconds).
add_custom_target(firmware_bench
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/qemu_icount.py
          --elf $<TARGET_FILE:untangle_bench> --nm ${CMAKE_NM}
  DEPENDS untangle_bench
  USES_TERMINAL
  VERBATIM)
