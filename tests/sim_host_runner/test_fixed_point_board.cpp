// The fixed-point (Q20) board core in the simulator's closed loop: the same
// trial with the float board and with the Q20 one. The loop amplifies any
// difference (a decision one tick later moves the foot, which changes every
// later sample), so the runs are not tick-identical; what must agree is
// what the method decides: the outcome, the obstacles cleared, and the
// retractions (within one), and the distance walked (within 2 %).
#include <cmath>
#include <cstdlib>
#include <string>

#include "sim_runner/scenario.hpp"
#include "sim_runner/trial.hpp"

#include <CppUTest/TestHarness.h>

namespace {

std::string walk_into(const char* obstacle, const char* board) {
  return std::string("robot: spirit40\ncontroller: {strategy: ours, board: ") + board + "}\n" +
         "gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}\n" +
         "sim: {duration: 10.0, seed: 3, course_length: 1.5}\n" + "obstacles:\n  - " + obstacle + "\n";
}

sim_runner::TrialMetrics run_trial_of(const std::string& text) {
  const sim_runner::Scenario s = sim_runner::parse_scenario(text, "fixed_point_board.yaml");
  sim_runner::check_scenario(s);
  return sim_runner::run_trial(s, 0, s.sim.seed, nullptr);
}

}  // namespace

TEST_GROUP(FixedPointBoard){};

TEST(FixedPointBoard, Q20BoardInTheLoopDecidesAsTheFloatBoard) {
  for (const char* obstacle : {"{type: bungee, x: 0.60, height: 0.203}", "{type: soft_bungee, x: 0.60, height: 0.203}"}) {
    const sim_runner::TrialMetrics f = run_trial_of(walk_into(obstacle, "float"));
    const sim_runner::TrialMetrics q = run_trial_of(walk_into(obstacle, "q20"));
    CHECK_TRUE(f.success);  // the trial exercises a detection and a retraction
    CHECK_TRUE(f.retractions > 0);
    CHECK_EQUAL(f.success, q.success);
    LONGS_EQUAL(f.obstacles_cleared, q.obstacles_cleared);
    CHECK_TRUE(std::abs(f.retractions - q.retractions) <= 1);
    DOUBLES_EQUAL(f.distance_m, q.distance_m, 0.02 * f.distance_m);
  }
}

TEST(FixedPointBoard, AnUnknownBoardBuildIsRefusedByName) {
  try {
    sim_runner::parse_scenario(walk_into("{type: bungee, x: 0.60, height: 0.203}", "int8"), "bad.yaml");
    FAIL("an unknown board build was accepted");
  } catch (const sim_runner::ScenarioError& e) {
    const std::string what = e.what();
    CHECK(what.find("bad.yaml:2") != std::string::npos);
    CHECK(what.find("controller.board") != std::string::npos);
    CHECK(what.find("int8") != std::string::npos);
  }
}
