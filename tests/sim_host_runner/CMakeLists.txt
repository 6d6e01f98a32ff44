# Scenario runner (sim_host/runner and the `run` subcommand): scenario
# rejections and defaults, the seed rule, metric definitions on hand-built
# tick sequences, byte-identical outputs, and the real binary on a bad file.
untangle_add_suite(sim_runner_tests
  SOURCES
    test_scenario.cpp
    test_seed.cpp
    test_direction.cpp
    test_metrics.cpp
    test_outputs.cpp
    test_warmup.cpp
    test_fixed_point_board.cpp
    test_property.cpp
    test_regressions.cpp
    test_physical_limits.cpp
    test_robot_file.cpp
    test_published_method.cpp
    test_mismatch_energy.cpp
  LIBS sim_runner sim_cli)
target_compile_definitions(sim_runner_tests PRIVATE
  SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  REGRESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/data/regressions"
  ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")

# The real executable on a bad scenario: exit status 2, one error line, and no
# output directory.
add_test(NAME sim_runner.bad_scenario_cli
  COMMAND ${CMAKE_COMMAND} -D SIM_HOST=$<TARGET_FILE:sim_host>
          -D WORK=${CMAKE_CURRENT_BINARY_DIR}/bad_scenario_cli
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_scenario.cmake)
