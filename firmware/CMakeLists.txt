# firmware: the board's per-tick computation (board_core, portable core code,
# also used by sim_host through the host port) and, under target/, the
# bare-metal image for the emulated Cortex-M4F board.
add_library(untangle_firmware STATIC src/board_core.cpp)
add_library(untangle::firmware ALIAS untangle_firmware)
target_include_directories(untangle_firmware PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(untangle_firmware PUBLIC untangle::reaction untangle::observer untangle::leg_model untangle::hal)
untangle_core_flags(untangle_firmware)

# Replay file codec (core) and its host-only file writer; the HAL ports
# (hal/ports: host, emulated, null; chosen by UNTANGLE_HAL_PORT).
target_sources(untangle_firmware PRIVATE src/replay_header.cpp src/replay_tick.cpp src/replay_compare.cpp src/replay_config.cpp)
# The comparison of two builds by the decision rule: harness code (the host
# check, the FPU-less replay image), not part of what a board ships.
add_library(untangle_decision_compare STATIC src/decision_compare.cpp)
add_library(untangle::decision_compare ALIAS untangle_decision_compare)
target_link_libraries(untangle_decision_compare PUBLIC untangle::firmware)
untangle_core_flags(untangle_decision_compare)
add_subdirectory(${PROJECT_SOURCE_DIR}/hal/ports ${CMAKE_BINARY_DIR}/hal/ports)
if(NOT CMAKE_CROSSCOMPILING)
  add_library(untangle_replay_writer STATIC host/replay_writer.cpp)
  add_library(untangle::replay_writer ALIAS untangle_replay_writer)
  target_include_directories(untangle_replay_writer PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/host>)
  target_link_libraries(untangle_replay_writer PUBLIC untangle::firmware)
  untangle_host_flags(untangle_replay_writer)
  # The fixed-point build against the double one on recorded runs (issue 6).
  add_library(untangle_fixed_replay_check STATIC host/fixed_replay_check.cpp)
  add_library(untangle::fixed_replay_check ALIAS untangle_fixed_replay_check)
  target_include_directories(untangle_fixed_replay_check PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/host>)
  target_link_libraries(untangle_fixed_replay_check PUBLIC untangle::decision_compare untangle::firmware)
  untangle_host_flags(untangle_fixed_replay_check)
  add_executable(untangle_fixed_check host/fixed_check_main.cpp)
  target_link_libraries(untangle_fixed_check PRIVATE untangle::fixed_replay_check)
  untangle_host_flags(untangle_fixed_check)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/target/CMakeLists.txt)
  add_subdirectory(target)
endif()
