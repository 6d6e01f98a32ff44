// Scenarios the reader used to accept that cannot be a physical trial, or that
// the board refused with a vague message: an obstacle starting inside the
// standing robot, a trot with a flight phase, a quasi-static period, the
// board's own limits, high_step on a body too low for its swing.
#include <cmath>
#include <cstdlib>
#include <string>

#include "sim_runner/board_limits.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using sim_runner::ScenarioError;

/// check_runnable's (or the reader's) message for `text`, or "" if it runs.
std::string refusal(const std::string& text) {
  try {
    sim_runner::check_runnable(sim_runner::parse_scenario(text, "scenarios/x.yaml"));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

/// The number after `marker` in `m` (e.g. "ahead of x = ").
double number_after(const std::string& m, const std::string& marker) {
  const std::size_t at = m.find(marker);
  CHECK_TRUE_TEXT(at != std::string::npos, (marker + " not in: " + m).c_str());
  return std::strtod(m.c_str() + at + marker.size(), nullptr);
}

std::string fixed3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

}  // namespace

TEST_GROUP(StartInsideRobot){};

// A rigid bar through the torso (body height 0.27 m: the box spans 0.218 to
// 0.322 m). The message names the obstacle, its type and place, the surface,
// and the clear x either side at that height, which are accepted as written,
// while 3 mm inside them is not.
TEST(StartInsideRobot, RigidBarThroughTheTorso) {
  const std::string m = refusal("obstacles:\n  - {type: rigid, x: 0.05, height: 0.25}\n");
  STRCMP_CONTAINS("scenarios/x.yaml:2: obstacles[0]: the rigid bar at x 0.05 m, height 0.25 m starts inside the standing "
                  "robot (the torso box); obstacles must start clear of it",
                  m.c_str());
  CHECK(m.find('\n') == std::string::npos);
  const double ahead = number_after(m, "ahead of x = ");
  const double behind = number_after(m, "behind x = ");
  // Beyond the hip pods (x +-0.2263 m, r 0.055 m) plus the 1 cm margin, less what the pod's round top cuts off.
  CHECK_TRUE(ahead > 0.2263 && ahead <= 0.2263 + 0.055 + 0.01 + 0.001);
  CHECK_TRUE(behind < -0.2263 && behind >= -(0.2263 + 0.055 + 0.01 + 0.001) - 0.05);  // the knee-back rear leg may reach further
  STRCMP_EQUAL("", refusal("obstacles:\n  - {type: rigid, x: " + fixed3(ahead) + ", height: 0.25}\n").c_str());
  STRCMP_EQUAL("", refusal("obstacles:\n  - {type: rigid, x: " + fixed3(behind) + ", height: 0.25}\n").c_str());
  CHECK(!refusal("obstacles:\n  - {type: rigid, x: " + fixed3(ahead - 0.003) + ", height: 0.25}\n").empty());
  CHECK(!refusal("obstacles:\n  - {type: rigid, x: " + fixed3(behind + 0.003) + ", height: 0.25}\n").empty());
  // Under the torso, between the legs, the same bar is clear.
  STRCMP_EQUAL("", refusal("obstacles:\n  - {type: rigid, x: -0.05, height: 0.15}\n").c_str());
}

// The index of the obstacle at fault, on its own line.
TEST(StartInsideRobot, NamesTheObstacleAtFault) {
  const std::string m =
      refusal("obstacles:\n  - {type: bungee, x: 0.6}\n  - {type: wire, x: 1.0}\n  - {type: rope, x: -0.2263, height: 0.27}\n");
  STRCMP_CONTAINS("scenarios/x.yaml:4: obstacles[2]: the rope at x -0.2263 m, height 0.27 m starts inside the standing robot "
                  "(the BL hip pod)",
                  m.c_str());
}

// A net with a strand inside a hip pod: the strand is named, and the net's own layout.
TEST(StartInsideRobot, NetStrandInsideAHipPod) {
  const std::string m = refusal("obstacles:\n  - {type: net, x: -0.3, length: 0.1, mesh: 0.1, height: 0.27}\n");
  STRCMP_CONTAINS("obstacles[0]: the net's strand at x -0.2 m, height 0.27 m (strands every 0.1 m from x -0.3 m) starts inside "
                  "the standing robot (the BL hip pod); every strand must start clear of it",
                  m.c_str());
}

// A cord lying on the ground under a toe.
TEST(StartInsideRobot, CordUnderAToe) {
  const std::string m = refusal("obstacles:\n  - {type: wire, x: 0.2263, height: 0.005}\n");
  STRCMP_CONTAINS("obstacles[0]: the wire at x 0.2263 m, height 0.005 m starts inside the standing robot (the FL ", m.c_str());
}

// Vines are refused as a whole: their strands are drawn anew for every
// trial's seed, so the region they are drawn from must be clear. The x the
// message suggests is accepted.
TEST(StartInsideRobot, VinesUnderTheLegsAreRefusedWhole) {
  const std::string m = refusal("obstacles:\n  - {type: vines, x: -0.5, length: 1.0, depth: 0.1}\n");
  STRCMP_CONTAINS("obstacles[0]: the vines over x -0.5 to 0.5 m, 0.025 to 0.1 m high, reach inside the standing robot", m.c_str());
  STRCMP_CONTAINS("the whole tangle is refused", m.c_str());
  const double start = number_after(m, "start it at x >= ");
  STRCMP_EQUAL("", refusal("obstacles:\n  - {type: vines, x: " + fixed3(start) + ", length: 1.0, depth: 0.1}\n").c_str());
  CHECK(!refusal("obstacles:\n  - {type: vines, x: " + fixed3(start - 0.003) + ", length: 1.0, depth: 0.1}\n").empty());
  const double end = number_after(m, "or x <= ");
  STRCMP_EQUAL("", refusal("obstacles:\n  - {type: vines, x: " + fixed3(end) + ", length: 1.0, depth: 0.1}\n").c_str());
  // Whatever the seed: the same file with another sim.seed is refused the same way.
  STRCMP_CONTAINS("the whole tangle is refused",
                  refusal("sim: {seed: 77}\nobstacles:\n  - {type: vines, x: -0.5, length: 1.0, depth: 0.1}\n").c_str());
}

// Walking backward, "ahead" is toward -x.
TEST(StartInsideRobot, BackwardAheadIsNegativeX) {
  const std::string m =
      refusal("gait: {speed: -0.5}\nsim: {course_length: -3}\nobstacles:\n  - {type: bungee, x: -0.2263, height: 0.27}\n");
  const double ahead = number_after(m, "ahead of x = ");
  const double behind = number_after(m, "behind x = ");
  CHECK_TRUE(ahead < -0.2263);
  CHECK_TRUE(behind > 0.2263);
}

// The course files all start clear.
TEST(StartInsideRobot, ThePaperCoursesStartClear) {
  for (const char* f : {"four_bungee.yaml", "rigid_bar.yaml", "wire.yaml", "replay_bungee.yaml", "free_walk.yaml",
                        "go1_bungee.yaml"}) {
    try {
      sim_runner::check_runnable(sim_runner::load_scenario(std::string(SCENARIOS_DIR) + "/" + f));
    } catch (const ScenarioError& e) {
      FAIL(e.what());
    }
  }
}

TEST_GROUP(GaitLimits){};

// Below duty 0.5 the trot has a flight phase.
TEST(GaitLimits, DutyBelowHalfIsAFlightPhase) {
  const std::string m = refusal("gait: {period: 0.6, duty: 0.45}\n");
  STRCMP_CONTAINS("scenarios/x.yaml:1: gait.duty: 0.45 is too small: must be in [0.5, 0.99]: below 0.5 the trot has a flight "
                  "phase",
                  m.c_str());
  STRCMP_CONTAINS("walking trot", m.c_str());
  STRCMP_EQUAL("", refusal("gait: {period: 0.6, duty: 0.5}\n").c_str());
}

// A 2 s period is the longest.
TEST(GaitLimits, PeriodAtMostTwoSeconds) {
  const std::string m = refusal("gait: {period: 2.002}\n");
  STRCMP_CONTAINS("gait.period: 2.002 s is too large: a period must be in [0.001, 2] s", m.c_str());
  STRCMP_CONTAINS("quasi-static", m.c_str());
  STRCMP_CONTAINS("gait.period: 10 s is too large", refusal("gait: {period: 10, speed: 0.01}\n").c_str());
  STRCMP_EQUAL("", refusal("gait: {period: 2}\n").c_str());
}

// high_step's own clearance needs the body height; the file's clearance is not blamed.
TEST(GaitLimits, HighStepNamesTheStrategyNotTheClearance) {
  const std::string m = refusal("controller: {strategy: high_step}\ngait: {body_height: 0.24, ground_clearance: 0.098}\n");
  STRCMP_CONTAINS("scenarios/x.yaml:1: controller.strategy: high_step swings 0.2 m high, which needs gait.body_height > 0.25 m",
                  m.c_str());
  STRCMP_CONTAINS("gait.body_height is 0.24 m", m.c_str());
  CHECK(m.find("ground_clearance") == std::string::npos);
  STRCMP_EQUAL("", refusal("controller: {strategy: high_step}\ngait: {body_height: 0.26, ground_clearance: 0.098}\n").c_str());
  // The same body height with the default strategy runs.
  STRCMP_EQUAL("", refusal("gait: {body_height: 0.24, ground_clearance: 0.098}\n").c_str());
}

TEST_GROUP(BoardLimits){};

// The limits are the board's: at the limit the board (the SimPort a trial
// builds) accepts, one double above it refuses.
TEST(BoardLimits, EachLimitIsTheBoardsExactEdge) {
  int count = 0;
  const sim_runner::BoardKey* keys = sim_runner::board_keys(count);
  for (int k = 0; k < count; ++k) {
    for (bool q20 : {false, true}) {
      const double hi = sim_runner::board_max(keys[k], q20);
      if (!std::isfinite(hi)) continue;
      sim_runner::Scenario s;
      s.controller.fixed_point_board = q20;
      s.controller.*keys[k].member = hi;
      if (s.controller.tau_contact_end_Nm > s.controller.tau_contact_start_Nm) s.controller.tau_contact_start_Nm = hi;
      STRCMP_EQUAL_TEXT("", sim_runner::board_refusal(s).c_str(), keys[k].key);
      s.controller.*keys[k].member = std::nextafter(hi, 1e300);
      if (s.controller.tau_contact_end_Nm > s.controller.tau_contact_start_Nm)
        s.controller.tau_contact_start_Nm = s.controller.tau_contact_end_Nm;
      CHECK_TEXT(!sim_runner::board_refusal(s).empty(), keys[k].key);
    }
  }
  // The values the soak met: the reaction's 2 s, the observer's 1 s window, Q20's K_O just under 999.6 1/s.
  DOUBLES_EQUAL(2.0, sim_runner::board_max(*sim_runner::board_key("min_switch"), false), 1e-6);
  DOUBLES_EQUAL(2.0, sim_runner::board_max(*sim_runner::board_key("t_down"), false), 1e-6);
  DOUBLES_EQUAL(1.0, sim_runner::board_max(*sim_runner::board_key("reset_window"), false), 1e-6);
  const double q20_gain = sim_runner::board_max(*sim_runner::board_key("observer_gain"), true);
  CHECK_TRUE(q20_gain > 999.5 && q20_gain < 999.6);
}

// The reader holds each key to the board's limit, and says so.
TEST(BoardLimits, ReaderRangesAreTheBoards) {
  STRCMP_CONTAINS("scenarios/x.yaml:1: controller.min_switch: 2.5 s is too large: must be 0 or in [0.001, 2] s (at least one "
                  "1 ms control tick; at most 2 s, the longest the board's reaction accepts)",
                  refusal("controller: {min_switch: 2.5}\n").c_str());
  STRCMP_CONTAINS("controller.t_down: 2.5 s is too large: must be 0 or in [0.001, 2] s",
                  refusal("controller: {t_down: 2.5}\n").c_str());
  STRCMP_CONTAINS("controller.reset_window: 1.5 s is too large: must be 0 or in [0.001, 1] s (at least one 1 ms control "
                  "tick; at most 1 s, the longest the board's observer accepts)",
                  refusal("controller: {reset_window: 1.5}\n").c_str());
  STRCMP_CONTAINS("controller.t_up: 1.5 s is too large: must be 0 or in [0.001, 1] s", refusal("controller: {t_up: 1.5}\n").c_str());
  STRCMP_EQUAL("", refusal("controller: {min_switch: 2}\n").c_str());
  // Q20: K_O T < 1 with its 1049 / 2^20 s tick.
  const std::string m = refusal("controller: {board: q20, observer_gain: 999.6}\n");
  STRCMP_CONTAINS("scenarios/x.yaml:1: controller.observer_gain: 999.6 1/s is above 999.59", m.c_str());
  STRCMP_CONTAINS("the most the Q20 board (board: q20) observer accepts", m.c_str());
  STRCMP_EQUAL("", refusal("controller: {board: q20, observer_gain: 999.5}\n").c_str());
  STRCMP_EQUAL("", refusal("controller: {observer_gain: 999.9}\n").c_str());
  STRCMP_EQUAL("", refusal("controller: {observer_gain: 999.6}\n").c_str());
}

// A refusal that still comes from the board (here a value the reader would
// not let through, set in code) names its key, not "obstacles".
TEST(BoardLimits, ABoardRefusalNamesItsKey) {
  sim_runner::Scenario s = sim_runner::parse_scenario("obstacles:\n  - {type: bungee, x: 0.6}\n", "scenarios/x.yaml");
  s.controller.min_switch_s = 3.0;
  try {
    sim_runner::check_runnable(s);
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    STRCMP_CONTAINS("controller.min_switch: 3 s is refused by the board's reaction (board: ", m.c_str());
    STRCMP_CONTAINS("it accepts at most 2 s", m.c_str());
    CHECK(m.find("obstacles") == std::string::npos);
  }
  const sim_runner::BoardKey* k = sim_runner::board_refused_key(s);
  CHECK_TRUE(k != nullptr);
  STRCMP_EQUAL("min_switch", k->key);
}
