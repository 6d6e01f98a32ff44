// Walking backward: the legs take the mirrored posture (knees away from the
// travel direction) and the detector and reaction mirror their signs. The
// mirror image of a forward trial must then come out the same: same outcome,
// same retractions, the same distance (to rounding).
#include <cmath>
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
    LONGS_EQUAL(fwd.retractions, back.retractions);
    LONGS_EQUAL(fwd.obstacles_cleared, back.obstacles_cleared);
    // Rounding (float board, quantised link fields) is not mirror-exact: to 1 %.
    DOUBLES_EQUAL(fwd.distance_m, back.distance_m, 0.01 * fwd.distance_m);
  }
  // And the reaction is what makes the difference in both directions.
  CHECK_TRUE(run_walk(bungee_walk(-1.0, "ours")).success);
  CHECK_FALSE(run_walk(bungee_walk(-1.0, "default")).success);
}
