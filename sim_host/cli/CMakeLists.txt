# sim_host/cli: the `sim_host` command line. The logic (argument parsing, the
# JSON writer, one function per subcommand) is the library sim_cli, so the tests
# can call it in-process; main.cpp only dispatches.
# The trial viewer's page (`sim_host view`) is compiled into the binary, so a
# written page never depends on the source tree: viewer/trial_viewer.html
# becomes one string literal. Reconfigured when the page changes.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer/trial_viewer.html UNTANGLE_VIEWER_HTML)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/trial_viewer.html)

add_library(sim_cli STATIC
  src/args.cpp
  src/cli.cpp
  src/dynamics_command.cpp
  src/json_writer.cpp
  src/observe_command.cpp
  src/run_command.cpp
  src/soak_command.cpp
  src/sweep_command.cpp
  src/progress.cpp
  src/summary_timeline.cpp
  src/trial_files.cpp
  src/plot_command.cpp
  src/python_script.cpp
  src/view_command.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp
  src/paper_command.cpp)
target_include_directories(sim_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sim_cli PUBLIC untangle::leg_model untangle::robot_files sim_runner sim_offline)
untangle_host_flags(sim_cli)
# `sim_host paper` draws its figures with scripts/plot_paper.py from the source tree.
target_compile_definitions(sim_cli PRIVATE UNTANGLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(sim_host main.cpp)
target_link_libraries(sim_host PRIVATE sim_cli)
untangle_host_flags(sim_host)
set_target_properties(sim_host PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
