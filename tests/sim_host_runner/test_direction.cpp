// Walking backward: the legs take the mirrored posture (knees away from the
// travel direction) and the detector and reaction mirror their signs. The
// mirror image of a forward trial must then come out the same: same outcome,
// about the same retractions and distance (rounding in the float board and
// the quantised link fields is not mirror-exact).
#include <cmath>
#include <cstdlib>
#include <string>

#include <Eigen/Core>

#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"
#include "sim_runner/trial.hpp"

#include <CppUTest/TestHarness.h>

namespace {

std::string bungee_walk(double direction, const char* strategy) {
  const std::string d = direction > 0 ? "" : "-";
  return std::string("robot: spirit40\ncontroller: {strategy: ") + strategy + "}\n" +
         "gait: {period: 0.54, duty: 0.5, speed: " + d + "0.5, body_height: 0.27, ground_clearance: 0.07}\n" +
         "sim: {duration: 10.0, seed: 3, course_length: " + d + "1.5}\n" + "obstacles:\n  - {type: bungee, x: " + d +
         "0.60, height: 0.203}\n";
}

sim_runner::TrialMetrics run_walk(const std::string& text) {
  const sim_runner::Scenario s = sim_runner::parse_scenario(text, "direction.yaml");
  sim_runner::check_scenario(s);
  return sim_runner::run_trial(s, 0, s.sim.seed, nullptr);
}

}  // namespace

TEST_GROUP(TravelDirection){};

TEST(TravelDirection, BackwardTrialMirrorsForwardTrial) {
  for (const char* strategy : {"ours", "default"}) {
    const sim_runner::TrialMetrics fwd = run_walk(bungee_walk(1.0, strategy));
    const sim_runner::TrialMetrics back = run_walk(bungee_walk(-1.0, strategy));
    CHECK_EQUAL(fwd.success, back.success);
    CHECK_TRUE(std::abs(fwd.retractions - back.retractions) <= 1);
    LONGS_EQUAL(fwd.obstacles_cleared, back.obstacles_cleared);
    // Rounding (float board, quantised link fields) is not mirror-exact: to 1 %.
    DOUBLES_EQUAL(fwd.distance_m, back.distance_m, 0.01 * fwd.distance_m);
  }
  // And the reaction is what makes the difference in both directions.
  CHECK_TRUE(run_walk(bungee_walk(-1.0, "ours")).success);
  CHECK_FALSE(run_walk(bungee_walk(-1.0, "default")).success);
}

// Same scenario and seed, same result, whatever ran before in the process
// (a trial once read a torque the plant had not initialised yet, so its first
// sensor sample depended on what the heap held).
TEST(TravelDirection, SameTrialIsIdenticalWhateverRanBefore) {
  const std::string rope = std::string("robot: spirit40\ncontroller: {strategy: ours}\n") +
                           "gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}\n" +
                           "sim: {duration: 2.5, seed: 2, course_length: 1.5}\n" +
                           "obstacles:\n  - {type: rope, x: 0.60, height: 0.203}\n";
  const sim_runner::TrialMetrics first = run_walk(rope);
  run_walk(bungee_walk(-1.0, "default"));  // something else in between
  const sim_runner::TrialMetrics again = run_walk(rope);
  DOUBLES_EQUAL(first.distance_m, again.distance_m, 0.0);
  DOUBLES_EQUAL(first.duration_s, again.duration_s, 0.0);
  LONGS_EQUAL(first.retractions, again.retractions);
  CHECK(first.P_o_W == again.P_o_W);
}
