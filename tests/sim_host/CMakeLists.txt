# sim_host tests: the JSON writer, the dynamics command line, and the dynamics
# output (in-process through sim_cli, and once through the real binary); the
# paper command's ablation of ours_plus (its scenarios, all off = ours).
untangle_add_suite(sim_host_tests
  SOURCES
    test_json_writer.cpp
    test_dynamics_args.cpp
    test_dynamics_command.cpp
    test_sweep.cpp
    test_paper_ablation.cpp
  LIBS sim_cli)
# The robot files (robots/) --robot is tested with.
target_compile_definitions(sim_host_tests PRIVATE UNTANGLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The real executable, as other tools see it. /usr/bin/python3 on purpose: a
# bare `python3` may be a pyenv shim; the system one has the json module.
add_test(NAME sim_host.dynamics_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_dynamics_cli.py $<TARGET_FILE:sim_host>)

# `sim_host paper` end to end (tables, claims, figures written); not its results.
add_test(NAME sim_host.paper_smoke
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_paper_cli.py $<TARGET_FILE:sim_host>)

# `sim_host sweep` and `merge` end to end: -j independence, shards run through
# GNU parallel merged byte for byte, a row against `sim_host run`, refusals.
add_test(NAME sim_host.sweep_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep_cli.py $<TARGET_FILE:sim_host> ${PROJECT_SOURCE_DIR})
# `sim_host view`: headless Chromium draws the page at two logged times and
# every toe marker must sit within 3 px of the plant's logged toe through the
# page's declared transform; and `sim_host plot`: a real PNG, the summary's
# detections, the refusals.
add_test(NAME sim_host.view_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_trial_views.py view $<TARGET_FILE:sim_host>
          ${PROJECT_SOURCE_DIR}/scenarios/replay_bungee.yaml)
add_test(NAME sim_host.plot_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_trial_views.py plot $<TARGET_FILE:sim_host>
          ${PROJECT_SOURCE_DIR}/scenarios/replay_bungee.yaml)
set_tests_properties(sim_host.view_cli sim_host.plot_cli PROPERTIES TIMEOUT 120)
# scripts/beyond_tables.py on synthetic sweeps of known outcomes: the ablation
# rows picked out of the factorial by kPlusPartNames, the all-off check, the
# free walks, the validation table (and none without validation sweeps).
add_test(NAME sim_host.beyond_tables
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_beyond_tables.py ${PROJECT_SOURCE_DIR})
# scripts/plot_sweep.py's success rates on a synthetic trials.json of known rates.
add_test(NAME sim_host.plot_sweep
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_plot_sweep.py ${PROJECT_SOURCE_DIR})
