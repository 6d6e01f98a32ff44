# firmware: the board's per-tick computation (board_core, portable core code,
# also used by sim_host through the host port) and, under target/, the
# bare-metal image for the emulated Cortex-M4F board.
add_library(board_core STATIC src/board_core.cpp)
target_include_directories(board_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(board_core PUBLIC reaction observer leg_model hal)
untangle_core_flags(board_core)

# Replay file codec (core) and its host-only file writer; the HAL ports
# (hal/ports: host, emulated, null; chosen by UNTANGLE_HAL_PORT).
target_sources(board_core PRIVATE src/replay_header.cpp src/replay_tick.cpp src/replay_compare.cpp src/replay_config.cpp)
# The comparison of two builds by the decision rule: harness code (the host
# check, the FPU-less replay image), not part of what a board ships.
add_library(decision_compare STATIC src/decision_compare.cpp)
target_link_libraries(decision_compare PUBLIC board_core)
untangle_core_flags(decision_compare)
add_subdirectory(${PROJECT_SOURCE_DIR}/hal/ports ${CMAKE_BINARY_DIR}/hal/ports)
if(NOT CMAKE_CROSSCOMPILING)
  add_library(replay_writer STATIC host/replay_writer.cpp)
  target_include_directories(replay_writer PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/host>)
  target_link_libraries(replay_writer PUBLIC board_core)
  untangle_host_flags(replay_writer)
  # The fixed-point build against the double one on recorded runs (issue 6).
  add_library(fixed_replay_check STATIC host/fixed_replay_check.cpp)
  target_include_directories(fixed_replay_check PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/host>)
  target_link_libraries(fixed_replay_check PUBLIC decision_compare board_core)
  untangle_host_flags(fixed_replay_check)
  add_executable(untangle_fixed_check host/fixed_check_main.cpp)
  target_link_libraries(untangle_fixed_check PRIVATE fixed_replay_check)
  untangle_host_flags(untangle_fixed_check)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/target/CMakeLists.txt)
  add_subdirectory(target)
endif()
