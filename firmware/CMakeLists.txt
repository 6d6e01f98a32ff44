# firmware: the board's per-tick computation (board_core, portable core code,
# also used by sim_host through the host port) and, under target/, the
# bare-metal image for the emulated Cortex-M4F board.
add_library(board_core STATIC src/board_core.cpp)
target_include_directories(board_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(board_core PUBLIC reaction observer leg_model hal)
untangle_core_flags(board_core)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/target/CMakeLists.txt)
  add_subdirectory(target)
endif()
