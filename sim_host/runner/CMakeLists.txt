# sim_host/runner: scenario files (YAML) -> simulator configuration, the trial
# loop with its success / stall / timeout rules, the metrics of summary.json and
# the per-trial CSV log. Host-only (exceptions, std containers). The `run`
# subcommand in sim_host/cli drives it.
find_package(yaml-cpp REQUIRED)

add_library(sim_runner STATIC
  src/scenario.cpp
  src/scenario_reader.cpp
  src/simulation_setup.cpp
  src/board_limits.cpp
  src/metrics.cpp
  src/trial.cpp
  src/trial_log.cpp
  src/atomic_file.cpp
  src/random_scenario.cpp
  src/sweep.cpp)
target_include_directories(sim_runner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# observer: header-only use of travel_opposing_sign (the detector's s_j), so
# missed detections are scored with the same sign convention the board uses.
target_link_libraries(sim_runner PUBLIC sim_plant untangle::observer untangle::robot_files PRIVATE yaml-cpp untangle::replay_writer)
# The obstacle models (sim_host/obstacles): linked and wired in
# (simulation_setup.cpp) when the library is there; without it the runner
# still builds and refuses scenarios that have obstacles.
option(SIM_RUNNER_WITH_OBSTACLES "link and wire sim_host/obstacles into the runner" ON)
if(TARGET sim_obstacles AND SIM_RUNNER_WITH_OBSTACLES)
  target_link_libraries(sim_runner PUBLIC sim_obstacles)
  target_compile_definitions(sim_runner PRIVATE SIM_RUNNER_HAVE_OBSTACLE_FIELD=1)
else()
  target_include_directories(sim_runner PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sim_host/obstacles/include>)
endif()
untangle_host_flags(sim_runner)
