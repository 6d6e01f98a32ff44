// The published method stays the published method: `ours` runs with the
// paper's (Quad-SDK robot_driver.yaml) parameters, wherever they are set —
// the board's reaction, observer and detector defaults, and the scenario's
// controller defaults the simulator hands the board. The numbers below are
// written from the method's description (docs/METHOD.md), not read from the
// code, so a change of any default fails here; improvements live in their own
// strategy and never change these.
#include "firmware/board_defaults.hpp"
#include "observer/entanglement_detector.hpp"
#include "observer/momentum_observer.hpp"
#include "observer/body_force_estimator.hpp"
#include "reaction/contact_estimate.hpp"
#include "reaction/swing_reaction.hpp"
#include "sim_plant/controller.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"

#include <CppUTest/TestHarness.h>

TEST_GROUP(PublishedMethod){};

TEST(PublishedMethod, ReactionDetectorAndObserverDefaultsArePinned) {
  const untangle::ReactionParams<double> r;
  DOUBLES_EQUAL(15.0, r.retract_vel_radps, 0.0);
  DOUBLES_EQUAL(2.0, r.tau_push_Nm, 0.0);
  DOUBLES_EQUAL(0.1, r.min_switch_s, 0.0);
  DOUBLES_EQUAL(0.135, r.t_down_s, 0.0);
  DOUBLES_EQUAL(1.0, r.retract_kd_Nms, 0.0);
  DOUBLES_EQUAL(10.0, r.extend_kp_Nm, 0.0);
  DOUBLES_EQUAL(1.0, r.extend_kd_Nms, 0.0);
  DOUBLES_EQUAL(10.0, r.soft_stop_kp_Nm, 0.0);
  DOUBLES_EQUAL(-0.5, r.hip_soft_stop_rad, 0.0);
  DOUBLES_EQUAL(0.3, r.knee_soft_stop_rad, 0.0);
  const untangle::DetectorConfig<double> d;
  DOUBLES_EQUAL(2.0, d.tau_contact_start_Nm, 0.0);
  DOUBLES_EQUAL(2.0, d.tau_contact_end_Nm, 0.0);
  DOUBLES_EQUAL(0.04, d.t_up_s, 0.0);
  CHECK_FALSE(d.free_on_knee_only);
  const untangle::ObserverConfig<double, 2> o;
  DOUBLES_EQUAL(25.0, o.gain_per_s[0], 0.0);
  DOUBLES_EQUAL(25.0, o.gain_per_s[1], 0.0);
  DOUBLES_EQUAL(0.03, o.reset_window_s, 0.0);
}

// What a scenario with no controller keys gives the board in the loop.
TEST(PublishedMethod, TheSimulatorsBoardRunsThePublishedParameters) {
  const sim_runner::Scenario s = sim_runner::parse_scenario("controller: {strategy: ours}\n", "published.yaml");
  const untangle::sim::BoardSettings b = sim_runner::simulation_config(s, 1).board;
  CHECK(b.strategy == untangle::SwingStrategy::kOurs);
  DOUBLES_EQUAL(15.0, b.reaction.retract_vel_radps, 0.0);
  DOUBLES_EQUAL(2.0, b.reaction.tau_push_Nm, 0.0);
  DOUBLES_EQUAL(0.1f, b.reaction.min_switch_s, 0.0);
  DOUBLES_EQUAL(0.135f, b.reaction.t_down_s, 0.0);
  DOUBLES_EQUAL(-0.5f, b.reaction.hip_soft_stop_rad, 0.0);
  DOUBLES_EQUAL(0.3f, b.reaction.knee_soft_stop_rad, 0.0);
  DOUBLES_EQUAL(2.0, b.detector.tau_contact_start_Nm, 0.0);
  DOUBLES_EQUAL(2.0, b.detector.tau_contact_end_Nm, 0.0);
  DOUBLES_EQUAL(0.04f, b.detector.t_up_s, 0.0);
  DOUBLES_EQUAL(25.0, b.observer.gain_per_s[0], 0.0);
  DOUBLES_EQUAL(25.0, b.observer.gain_per_s[1], 0.0);
  DOUBLES_EQUAL(0.03f, b.observer.reset_window_s, 0.0);
}

// ours_plus frozen before its validation set was generated (README, "Beyond
// the paper"): every part on by default, and each part's constants as
// docs/METHOD.md sections 9 and 10 state them. A change to any of these after
// the freeze fails here: the validation figures were measured with them.
TEST_GROUP(OursPlusFrozen){};

TEST(OursPlusFrozen, PartsAndConstantsArePinned) {
  LONGS_EQUAL(0x1f, untangle::kPlusPartsAll);  // free_by_load, retract_again, localise, body_hold, held_load
  LONGS_EQUAL(5, sizeof untangle::kPlusPartNames / sizeof untangle::kPlusPartNames[0]);
  LONGS_EQUAL(untangle::kPlusPartsAll, untangle::ReactionParams<double>{}.plus_parts);
  const sim_runner::Scenario s = sim_runner::parse_scenario("controller: {strategy: ours_plus}\n", "frozen.yaml");
  LONGS_EQUAL(untangle::kPlusPartsAll, s.controller.plus_parts);
  DOUBLES_EQUAL(1.0, untangle::kHeldLoadNm<double>, 0.0);
  DOUBLES_EQUAL(2.0, untangle::kContactMinForceN<double>, 0.0);
  DOUBLES_EQUAL(0.02, untangle::kContactHeightResolutionM<double>, 0.0);
  const untangle::BodyForceConfig<double> f;
  DOUBLES_EQUAL(0.04, f.input_time_constant_s, 0.0);
  DOUBLES_EQUAL(0.15, f.output_time_constant_s, 0.0);
  DOUBLES_EQUAL(15.0, f.held_threshold_N, 0.0);
  DOUBLES_EQUAL(7.5, f.release_threshold_N, 0.0);
  DOUBLES_EQUAL(0.3, f.held_dwell_s, 0.0);
  const untangle::sim::NominalControllerConfig c;
  DOUBLES_EQUAL(0.08, c.body_raise_m, 0.0);
  DOUBLES_EQUAL(0.1, c.body_raise_rate_mps, 0.0);
  DOUBLES_EQUAL(0.25, c.body_hold_leg_quiet_periods, 0.0);
  CHECK_TRUE(c.level4_enabled);
  DOUBLES_EQUAL(2.0, c.level4_after_periods, 0.0);
  DOUBLES_EQUAL(0.15, c.level4_backup_m, 0.0);
  DOUBLES_EQUAL(0.3, c.level4_backup_speed_mps, 0.0);
  LONGS_EQUAL(2, c.level4_max_backups);
}
