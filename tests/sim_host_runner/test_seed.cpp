// The seed rule: trial k uses seed + k; trials differ only by seed (sensor
// noise seed and the initial gait phase), and the same seed gives the same
// configuration.
#include <cmath>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"

#include <CppUTest/TestHarness.h>

using sim_runner::simulation_config;
using untangle::sim::SimulationConfig;

TEST_GROUP(SeedRule){};

TEST(SeedRule, TrialKUsesSeedPlusK) {
  CHECK(sim_runner::trial_seed(1, 0) == 1);
  CHECK(sim_runner::trial_seed(1, 4) == 5);
  CHECK(sim_runner::trial_seed(100, 30) == 130);
  CHECK(sim_runner::trial_seed(UINT64_MAX, 1) == 0);  // wraps, no overflow
}

TEST(SeedRule, SameSeedSameConfigurationOtherSeedOnlyNoiseAndPhase) {
  const sim_runner::Scenario s = sim_runner::parse_scenario("controller: {strategy: default}\n", "s.yaml");
  const SimulationConfig a = simulation_config(s, 7);
  const SimulationConfig b = simulation_config(s, 7);
  CHECK(a.board.sensors.seed == 7);
  CHECK(a.board.sensors.seed == b.board.sensors.seed);
  for (int i = 0; i < 4; ++i) DOUBLES_EQUAL(a.controller.gait.phase_offset[i], b.controller.gait.phase_offset[i], 0.0);

  // Over a few seeds the phase moves (at least one differs), stays within a
  // tenth of the period, keeps the trot pairs, and nothing else changes.
  bool any_phase_differs = false;
  for (uint64_t seed = 8; seed < 16; ++seed) {
    const SimulationConfig c = simulation_config(s, seed);
    CHECK(c.board.sensors.seed == seed);
    const double shift = c.controller.gait.phase_offset[0];  // leg 0's base offset is 0
    CHECK(shift >= 0.0 && shift < 0.1);
    DOUBLES_EQUAL(c.controller.gait.phase_offset[0], c.controller.gait.phase_offset[3], 0.0);  // FL with BR
    DOUBLES_EQUAL(c.controller.gait.phase_offset[1], c.controller.gait.phase_offset[2], 0.0);  // BL with FR
    DOUBLES_EQUAL(0.5, std::fmod(c.controller.gait.phase_offset[1] - shift + 1.0, 1.0), 1e-12);
    any_phase_differs = any_phase_differs || shift != a.controller.gait.phase_offset[0];
    DOUBLES_EQUAL(a.controller.gait.period_s, c.controller.gait.period_s, 0.0);
    DOUBLES_EQUAL(a.controller.gait.speed_mps, c.controller.gait.speed_mps, 0.0);
    DOUBLES_EQUAL(a.board.sensors.current_noise_A, c.board.sensors.current_noise_A, 0.0);
    // The shifted gait is still whole ticks (the simulator accepts it).
    untangle::sim::validate_simulation_config(c);
  }
  CHECK(any_phase_differs);
}

TEST(SeedRule, ScenarioValuesReachTheBoard) {
  const sim_runner::Scenario s = sim_runner::parse_scenario(
      "controller: {strategy: default, observer_gain: 30, reset_window: 0.02, tau_contact_start: 2.5,"
      " tau_contact_end: 1.5, t_up: 0.05}\nsensors: {encoder_bits: 14, current_noise: 0.1}\n",
      "s.yaml");
  const SimulationConfig c = simulation_config(s, 3);
  DOUBLES_EQUAL(30.0, c.board.observer.gain_per_s[0], 1e-6);
  DOUBLES_EQUAL(30.0, c.board.observer.gain_per_s[1], 1e-6);
  DOUBLES_EQUAL(0.02, c.board.observer.reset_window_s, 1e-7);
  DOUBLES_EQUAL(2.5, c.board.detector.tau_contact_start_Nm, 1e-6);
  DOUBLES_EQUAL(1.5, c.board.detector.tau_contact_end_Nm, 1e-6);
  DOUBLES_EQUAL(0.05, c.board.detector.t_up_s, 1e-7);
  LONGS_EQUAL(14, c.board.sensors.encoder_bits);
  DOUBLES_EQUAL(0.1, c.board.sensors.current_noise_A, 0.0);
}
