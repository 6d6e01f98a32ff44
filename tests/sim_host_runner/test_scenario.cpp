// Scenario files: every rejection is one line naming the file, the line and
// the rule; every key has its default.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Core>

#include "scenario_error.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"

#include <CppUTest/TestHarness.h>

using sim_runner::parse_scenario;
using sim_runner::Scenario;
using sim_runner::ScenarioError;

using sim_runner_test::parse_error;

namespace {

/// The same for check_runnable after a successful parse.
std::string runnable_error(const std::string& text) {
  try {
    sim_runner::check_runnable(parse_scenario(text, "scenarios/x.yaml"));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

void check_one_line(const std::string& message) {
  CHECK(!message.empty());
  CHECK(message.find('\n') == std::string::npos);
}

}  // namespace

TEST_GROUP(ScenarioRejects){};

TEST(ScenarioRejects, MisspeltKeyNamesItsLineAndSuggestsTheKey) {
  const std::string m = parse_error("robot: spirit40\ngait:\n  period: 0.54\n  perod: 0.6\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:4: gait.perod: unknown key (did you mean 'period'?)", m.c_str());
}

TEST(ScenarioRejects, UnknownTopLevelKey) {
  STRCMP_CONTAINS("scenarios/x.yaml:2: sensor: unknown key (did you mean 'sensors'?)",
                  parse_error("robot: spirit40\nsensor: {encoder_bits: 16}\n").c_str());
}

TEST(ScenarioRejects, WrongTypeForANumber) {
  const std::string m = parse_error("sim:\n  duration: long\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:2: sim.duration: expected a number, got \"long\"", m.c_str());
  // A quoted number is a string in YAML.
  STRCMP_CONTAINS("gait.speed: expected a number, got the string \"0.5\"",
                  parse_error("gait: {speed: \"0.5\"}\n").c_str());
  // YAML's own spellings of infinity are not numbers here.
  STRCMP_CONTAINS("sim.duration: expected a number", parse_error("sim: {duration: .inf}\n").c_str());
}

TEST(ScenarioRejects, WrongTypeForASection) {
  STRCMP_CONTAINS("scenarios/x.yaml:1: gait: expected a mapping", parse_error("gait: 0.54\n").c_str());
  STRCMP_CONTAINS("scenarios/x.yaml:1: obstacles: expected a list", parse_error("obstacles: {type: rigid}\n").c_str());
  STRCMP_CONTAINS("sensors.encoder_bits: expected a whole number",
                  parse_error("sensors: {encoder_bits: 16.5}\n").c_str());
}

TEST(ScenarioRejects, NegativeLength) {
  const std::string m =
      parse_error("obstacles:\n  - {type: bungee, x: 0.6, height: 0.2}\n  - {type: rope, x: 1.0, height: -0.15}\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:3: obstacles[1].height: -0.15 m is negative: a height must be in [0.005, 1] m",
                  m.c_str());
  STRCMP_CONTAINS("obstacles[0].slack: -0.05 m is negative",
                  parse_error("obstacles:\n  - {type: rope, x: 1, slack: -0.05}\n").c_str());
  STRCMP_CONTAINS("gait.body_height: -0.27 m is negative", parse_error("gait: {body_height: -0.27}\n").c_str());
}

TEST(ScenarioRejects, NegativeStiffness) {
  const std::string m = parse_error("obstacles:\n  - type: bungee\n    x: 0.6\n    stiffness: -250\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:4: obstacles[0].stiffness: -250 N/m is negative: a stiffness must be in [1, ",
                  m.c_str());
}

TEST(ScenarioRejects, InfeasiblePeriodSaysTheMinimum) {
  const std::string m = parse_error("robot: spirit40\ngait:\n  duty: 0.5\n  period: 0.25\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:4: gait.period: 0.25 s is too short: a swing needs at least 0.314159 s at 20 rad/s",
                  m.c_str());
}

TEST(ScenarioRejects, PeriodNotWholeTicks) {
  STRCMP_CONTAINS("scenarios/x.yaml:1: gait.period: 0.5405 s is not a whole number of 1 ms control ticks",
                  parse_error("gait: {period: 0.5405}\n").c_str());
}

// 575 ticks and a 345-tick stance are whole; the rule broken is the trot's:
// BL and FR are offset by half a period, 287.5 ticks.
TEST(ScenarioRejects, OddPeriodNamesTheTrotsHalfPeriod) {
  const std::string m = parse_error("gait: {period: 0.575, duty: 0.6}\n");
  check_one_line(m);
  STRCMP_CONTAINS(
      "scenarios/x.yaml:1: gait.period: 0.575 s (575 ticks): the BL/FR pair is offset by half a period, so the "
      "trot's half period (0.2875 s) must be a whole number of 1 ms control ticks",
      m.c_str());
  // The nearest periods that keep every rule at duty 0.6 (whole stance too): 0.57 and 0.58 s.
  STRCMP_CONTAINS("the period must be an even number of ticks (at duty 0.6: e.g. 0.57 or 0.58 s)", m.c_str());
  CHECK(m.find("stance") == std::string::npos);
  STRCMP_EQUAL("", parse_error("gait: {period: 0.57, duty: 0.6}\n").c_str());
  STRCMP_EQUAL("", parse_error("gait: {period: 0.58, duty: 0.6}\n").c_str());
  // The file's line of the period, not of the gait.
  STRCMP_CONTAINS("scenarios/x.yaml:3: gait.period: 0.575 s (575 ticks): the BL/FR pair",
                  parse_error("gait:\n  duty: 0.6\n  period: 0.575\n").c_str());
}

TEST(ScenarioRejects, StanceNotWholeTicksNamesTheStance) {
  const std::string m = parse_error("gait:\n  period: 0.54\n  duty: 0.6005\n");
  STRCMP_CONTAINS(
      "scenarios/x.yaml:3: gait.duty: the stance time duty x period = 0.6005 x 0.54 s = 0.32427 s must be a whole "
      "number (at least 1) of 1 ms control ticks",
      m.c_str());
}

TEST(ScenarioRejects, OutOfRangeValues) {
  STRCMP_CONTAINS("gait.duty: 1 is too large: must be in [0.5, 0.99]", parse_error("gait: {duty: 1.0}\n").c_str());
  STRCMP_CONTAINS("gait.speed: 3 m/s is too large: |speed| must be in [0.01, 2] m/s",
                  parse_error("gait: {speed: 3}\n").c_str());
  STRCMP_CONTAINS("controller.retract_vel: 40 rad/s is too large",
                  parse_error("controller: {retract_vel: 40}\n").c_str());
  STRCMP_CONTAINS("controller.tau_contact_end: 3 N m is above tau_contact_start",
                  parse_error("controller: {tau_contact_start: 2.0, tau_contact_end: 3.0}\n").c_str());
  STRCMP_CONTAINS("controller.observer_gain: 1000 1/s is too large: must be in [0.1, 999.9999] 1/s",
                  parse_error("controller: {observer_gain: 1000}\n").c_str());
  STRCMP_CONTAINS("sim.course_length: -3 m has the wrong sign", parse_error("sim: {course_length: -3}\n").c_str());
}

TEST(ScenarioRejects, UnknownObstacleType) {
  const std::string m = parse_error("obstacles:\n  - {type: bungie, x: 0.6}\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:2: obstacles[0].type: unknown obstacle type 'bungie'", m.c_str());
}

TEST(ScenarioRejects, KeyOfAnotherObstacleType) {
  STRCMP_CONTAINS("obstacles[0].slack: does not apply to a rigid obstacle (its keys: type, x, height)",
                  parse_error("obstacles:\n  - {type: rigid, x: 2.0, slack: 0.05}\n").c_str());
  STRCMP_CONTAINS("obstacles[0]: missing key 'x'", parse_error("obstacles:\n  - {type: rigid, height: 0.1}\n").c_str());
  STRCMP_CONTAINS("obstacles[0]: missing key 'type'", parse_error("obstacles:\n  - {x: 2.0}\n").c_str());
}

TEST(ScenarioRejects, UnknownStrategy) {
  const std::string m = parse_error("controller:\n  strategy: fast\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:2: controller.strategy: unknown strategy 'fast'", m.c_str());
}

TEST(ScenarioRejects, EveryKnownStrategyIsRunnable) {
  for (int k = 0; k < untangle::kSwingStrategyCount; ++k) {
    const std::string name = sim_runner::strategy_name(static_cast<sim_runner::Strategy>(k));
    STRCMP_EQUAL("", runnable_error("controller: {strategy: " + name + "}\n").c_str());
  }
  STRCMP_EQUAL("", runnable_error("robot: spirit40\n").c_str());
}

TEST(ScenarioRejects, DuplicateKey) {
  STRCMP_CONTAINS("scenarios/x.yaml:3: gait.period: duplicate key",
                  parse_error("gait:\n  period: 0.54\n  period: 0.6\n").c_str());
}

TEST(ScenarioRejects, YamlSyntaxErrorHasALine) {
  const std::string m = parse_error("gait:\n  period: [0.54\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:", m.c_str());
  STRCMP_CONTAINS("YAML syntax", m.c_str());
}

TEST(ScenarioRejects, MissingFile) {
  try {
    sim_runner::load_scenario("/nonexistent/dir/s.yaml");
    FAIL("no error");
  } catch (const ScenarioError& e) {
    STRCMP_CONTAINS("/nonexistent/dir/s.yaml: cannot open", e.what());
  }
}

TEST_GROUP(ScenarioDefaults){};

TEST(ScenarioDefaults, EmptyFileIsEveryDefault) {
  const Scenario s = parse_scenario("", "dir/empty.yaml");
  STRCMP_EQUAL("empty", s.name.c_str());
  STRCMP_EQUAL("spirit40", s.robot.c_str());
  CHECK(s.controller.strategy == sim_runner::Strategy::kOurs);
  DOUBLES_EQUAL(15.0, s.controller.retract_vel_radps, 0.0);
  DOUBLES_EQUAL(2.0, s.controller.tau_push_Nm, 0.0);
  DOUBLES_EQUAL(2.0, s.controller.tau_contact_start_Nm, 0.0);
  DOUBLES_EQUAL(2.0, s.controller.tau_contact_end_Nm, 0.0);
  DOUBLES_EQUAL(0.1, s.controller.min_switch_s, 0.0);
  DOUBLES_EQUAL(0.135, s.controller.t_down_s, 0.0);
  DOUBLES_EQUAL(0.04, s.controller.t_up_s, 0.0);
  DOUBLES_EQUAL(25.0, s.controller.observer_gain_per_s, 0.0);
  DOUBLES_EQUAL(0.03, s.controller.reset_window_s, 0.0);
  DOUBLES_EQUAL(0.54, s.gait.period_s, 0.0);
  DOUBLES_EQUAL(0.5, s.gait.duty, 0.0);
  DOUBLES_EQUAL(0.5, s.gait.speed_mps, 0.0);
  DOUBLES_EQUAL(0.27, s.gait.body_height_m, 0.0);
  DOUBLES_EQUAL(0.07, s.gait.ground_clearance_m, 0.0);
  LONGS_EQUAL(16, s.sensors.encoder_bits);
  DOUBLES_EQUAL(0.05, s.sensors.current_noise_A, 0.0);
  DOUBLES_EQUAL(20.0, s.sim.duration_s, 0.0);
  CHECK(s.sim.seed == 1);
  DOUBLES_EQUAL(3.0, s.sim.course_length_m, 0.0);
  CHECK(s.obstacles.empty());
}

TEST(ScenarioDefaults, PartialSectionsKeepTheOtherDefaults) {
  const Scenario s =
      parse_scenario("gait: {speed: 0.4}\nobstacles:\n  - {type: rope, x: 1.5, slack: 0.05}\n", "p.yaml");
  DOUBLES_EQUAL(0.4, s.gait.speed_mps, 0.0);
  DOUBLES_EQUAL(0.54, s.gait.period_s, 0.0);
  LONGS_EQUAL(1, static_cast<long>(s.obstacles.size()));
  const untangle::sim::ObstacleSpec& o = s.obstacles[0];
  CHECK(o.type == untangle::sim::ObstacleType::kRope);
  DOUBLES_EQUAL(1.5, o.x_m, 0.0);
  DOUBLES_EQUAL(0.05, o.slack_m.value(), 0.0);
  CHECK(!o.height_m.has_value());  // left for obstacle_defaults
  LONGS_EQUAL(3, o.source_line);
  LONGS_EQUAL(1, s.line_of("gait.speed"));
  LONGS_EQUAL(1, s.line_of("gait.period"));  // not set: the enclosing key's line
}

TEST(ScenarioDefaults, ShippedScenariosParse) {
  const char* names[] = {"free_walk", "four_bungee", "rigid_bar", "wire"};
  for (const char* n : names) {
    const Scenario s = sim_runner::load_scenario(std::string(SCENARIOS_DIR) + "/" + n + ".yaml");
    STRCMP_EQUAL(n, s.name.c_str());
    CHECK(s.controller.strategy == sim_runner::Strategy::kDefault);
  }
  const Scenario course = sim_runner::load_scenario(std::string(SCENARIOS_DIR) + "/four_bungee.yaml");
  LONGS_EQUAL(4, static_cast<long>(course.obstacles.size()));
  DOUBLES_EQUAL(1.36, course.obstacles[3].x_m, 0.0);
  DOUBLES_EQUAL(0.152, course.obstacles[3].height_m.value(), 0.0);
}

// ---- limits

TEST_GROUP(ScenarioLimits){};

TEST(ScenarioLimits, ADirectoryIsNotAScenario) {
  try {
    sim_runner::load_scenario(SCENARIOS_DIR);
    FAIL("a directory was read as a scenario");
  } catch (const ScenarioError& e) {
    STRCMP_EQUAL((std::string(SCENARIOS_DIR) + ": is a directory, not a scenario file").c_str(), e.what());
  }
}

TEST(ScenarioLimits, AnEndlessFileIsRefusedNotReadForever) {
  try {
    sim_runner::load_scenario("/dev/zero");
    FAIL("/dev/zero was read as a scenario");
  } catch (const ScenarioError& e) {
    STRCMP_EQUAL("/dev/zero: larger than 16 MB, not a scenario file", e.what());
  }
}

// Every numeric key: 1e-300 (a typo for a real value) and 1e300 are refused,
// each with its key and its bounds; only the keys whose physical minimum is 0
// take the tiny value.
TEST(ScenarioLimits, EveryNumberHasAPhysicalMinimumAndMaximum) {
  struct Key {
    const char* section;  ///< YAML before the value
    const char* after;    ///< YAML after it
    const char* path;
    bool tiny_ok;
  };
  const Key keys[] = {
      {"controller: {retract_vel: ", "}\n", "controller.retract_vel", false},
      {"controller: {tau_push: ", "}\n", "controller.tau_push", true},
      {"controller: {tau_contact_start: ", "}\n", "controller.tau_contact_start", false},
      {"controller: {tau_contact_end: ", "}\n", "controller.tau_contact_end", false},
      {"controller: {min_switch: ", "}\n", "controller.min_switch", false},
      {"controller: {t_down: ", "}\n", "controller.t_down", false},
      {"controller: {t_up: ", "}\n", "controller.t_up", false},
      {"controller: {observer_gain: ", "}\n", "controller.observer_gain", false},
      {"controller: {reset_window: ", "}\n", "controller.reset_window", false},
      {"controller: {level3_clearance: ", "}\n", "controller.level3_clearance", false},
      {"controller: {level3_speed_factor: ", "}\n", "controller.level3_speed_factor", false},
      {"gait: {period: ", "}\n", "gait.period", false},
      {"gait: {duty: ", "}\n", "gait.duty", false},
      {"gait: {speed: ", "}\n", "gait.speed", false},
      {"gait: {body_height: ", "}\n", "gait.body_height", false},
      {"gait: {ground_clearance: ", "}\n", "gait.ground_clearance", false},
      {"sensors: {current_noise: ", "}\n", "sensors.current_noise", true},
      {"sim: {duration: ", "}\n", "sim.duration", false},
      {"sim: {course_length: ", "}\n", "sim.course_length", false},
      {"obstacles:\n  - {type: bungee, x: 1, height: ", "}\n", "obstacles[0].height", false},
      {"obstacles:\n  - {type: bungee, x: 1, stiffness: ", "}\n", "obstacles[0].stiffness", false},
      {"obstacles:\n  - {type: rope, x: 1, slack: ", "}\n", "obstacles[0].slack", true},
      {"obstacles:\n  - {type: wire, x: 1, break_force: ", "}\n", "obstacles[0].break_force", false},
      {"obstacles:\n  - {type: net, x: 1, length: ", "}\n", "obstacles[0].length", false},
      {"obstacles:\n  - {type: net, x: 1, mesh: ", "}\n", "obstacles[0].mesh", false},
      {"obstacles:\n  - {type: vines, x: 1, depth: ", "}\n", "obstacles[0].depth", false},
      {"obstacles:\n  - {type: vines, x: 1, density: ", "}\n", "obstacles[0].density", false},
      {"obstacles:\n  - {type: rigid, x: ", "}\n", "obstacles[0].x", true},
  };
  for (const Key& k : keys) {
    const std::string tiny = parse_error(std::string(k.section) + "1e-300" + k.after);
    const std::string huge = parse_error(std::string(k.section) + "1e300" + k.after);
    if (k.tiny_ok) {
      STRCMP_EQUAL("", tiny.c_str());
    } else {
      STRCMP_CONTAINS((std::string(k.path) + ": 1e-300").c_str(), tiny.c_str());
    }
    STRCMP_CONTAINS((std::string(k.path) + ": 1e+300").c_str(), huge.c_str());
    check_one_line(huge);
  }
  // The bounds the brief names, in the message.
  STRCMP_CONTAINS("sim.duration: 1e-300 s is too small: a trial's duration must be in [0.1, 600] s",
                  parse_error("sim: {duration: 1e-300}\n").c_str());
  STRCMP_CONTAINS("gait.speed: -1e-300 m/s is too small: |speed| must be in [0.01, 2] m/s",
                  parse_error("gait: {speed: -1e-300}\n").c_str());
  STRCMP_CONTAINS("sim.course_length: 1e-300 m is too small: |course_length| must be in [0.05, 1000] m",
                  parse_error("sim: {course_length: 1e-300}\n").c_str());
  // The edges themselves are accepted; a time may be 0 (off) but not under a tick.
  STRCMP_EQUAL("", parse_error("sim: {duration: 0.1, course_length: 0.05}\ngait: {speed: 0.01}\n").c_str());
  STRCMP_EQUAL("", parse_error("controller: {min_switch: 0}\n").c_str());
  STRCMP_CONTAINS("controller.min_switch: 0.0005 s is too small: must be 0 or in [0.001, 2] s",
                  parse_error("controller: {min_switch: 0.0005}\n").c_str());
}

TEST(ScenarioLimits, ObstacleCountIsBounded) {
  std::string text = "obstacles:\n";
  for (int i = 0; i < 64; ++i) text += "  - {type: rigid, x: " + std::to_string(i) + "}\n";
  STRCMP_EQUAL("", parse_error(text).c_str());
  text += "  - {type: rigid, x: 70}\n";
  const std::string m = parse_error(text);
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:66: obstacles[64]: more than 64 obstacles: a scenario holds at most 64", m.c_str());
}

TEST(ScenarioLimits, StrandCountIsBounded) {
  using untangle::sim::ObstacleSpec;
  using untangle::sim::ObstacleType;
  ObstacleSpec net;
  net.type = ObstacleType::kNet;
  net.length_m = 1.0;
  net.mesh_m = 0.14;
  LONGS_EQUAL(8, sim_runner::strand_count(net));  // 0, 0.14, ..., 0.98
  net.length_m = 0.28;
  LONGS_EQUAL(3, sim_runner::strand_count(net));  // both ends included
  ObstacleSpec vines;
  vines.type = ObstacleType::kVines;
  vines.length_m = 2.5;
  vines.density_per_m = 10.0;
  LONGS_EQUAL(25, sim_runner::strand_count(vines));
  LONGS_EQUAL(1, sim_runner::strand_count(ObstacleSpec{}));
  // 4000 vines + a 1001-strand net: 5001, over the bound; each alone is under it.
  const char* vines_text = "  - {type: vines, x: 1, length: 20, density: 200}\n";
  const char* net_text = "  - {type: net, x: 1, length: 20, mesh: 0.02}\n";
  STRCMP_EQUAL("", parse_error(std::string("obstacles:\n") + vines_text).c_str());
  const std::string m = parse_error(std::string("obstacles:\n") + vines_text + net_text);
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:1: obstacles: 5001 strands in all is above 4096", m.c_str());
  STRCMP_CONTAINS("[0] 4000, [1] 1001", m.c_str());
}

// The stiffness limit: semi-implicit Euler on m x'' = -k x is stable for
// omega dt < 2; the limit holds omega dt <= 1 on the lightest contact mass.
TEST(ScenarioLimits, StiffnessLimitIsTheClosedForm) {
  DOUBLES_EQUAL(2.0 * 0.25 / 1e-6, sim_runner::max_contact_stiffness_Npm(1e-3, 2.0, 0.5), 1e-6);
  // m_eff = (N^2 J_knee + I_lower about the knee) / (L_lower + r_toe)^2, the
  // Spirit-40 numbers written out: rotor 12^2 x 1.24e-4, shin 0.096 kg at
  // 0.092 m with I_yy 4.7e-4, toe 0.015 kg at 0.206 m (a 2 cm sphere).
  const double rotor = 144.0 * 1.24e-4;
  const double lower = 4.7e-4 + 0.096 * 0.092 * 0.092 + 0.015 * 0.206 * 0.206 + 0.4 * 0.015 * 0.02 * 0.02;
  const double m_eff = (rotor + lower) / (0.226 * 0.226);
  DOUBLES_EQUAL(m_eff, sim_runner::lightest_contact_mass_kg(), 1e-12);
  DOUBLES_EQUAL(0.387, m_eff, 0.001);
  const double dt = 1e-3 / 3.0;
  DOUBLES_EQUAL(dt, sim_runner::plant_step_s(), 1e-15);
  const double k_max = m_eff / (dt * dt);
  DOUBLES_EQUAL(k_max, sim_runner::max_contact_stiffness_Npm(), 1e-6);
  // Why: symplectic Euler on the lightest mass at the limit stays bounded; at
  // omega dt just over 2 it diverges.
  auto peak_after = [&](double k) {
    double x = 1e-3, v = 0.0, peak = 0.0;
    for (int i = 0; i < 3000; ++i) {
      v -= k / m_eff * x * dt;
      x += v * dt;
      peak = std::max(peak, std::fabs(x));
    }
    return peak;
  };
  CHECK(peak_after(k_max) < 2e-3);
  CHECK(peak_after(4.1 * k_max) > 1.0);
}

TEST(ScenarioLimits, StiffnessAboveThePlantsLimitIsRefusedWithItsDerivation) {
  const std::string m = parse_error("obstacles:\n  - {type: bungee, x: 0.6, stiffness: 1e8}\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:2: obstacles[0].stiffness: 1e+08 N/m is above 3.48", m.c_str());
  STRCMP_CONTAINS("e+06 N/m, the stiffest contact the 0.333333 ms plant step integrates (omega dt <= 1 on the 0.387",
                  m.c_str());
  STRCMP_CONTAINS("kg lightest contact mass", m.c_str());
  const double k_max = sim_runner::max_contact_stiffness_Npm();
  char at[64], over[64];
  std::snprintf(at, sizeof at, "%.17g", k_max * 0.999);
  std::snprintf(over, sizeof over, "%.17g", k_max * 1.001);
  STRCMP_EQUAL("", parse_error(std::string("obstacles:\n  - {type: net, x: 0.6, stiffness: ") + at + "}\n").c_str());
  STRCMP_CONTAINS("is above",
                  parse_error(std::string("obstacles:\n  - {type: rope, x: 0.6, stiffness: ") + over + "}\n").c_str());
}

TEST(ScenarioLimits, LongAndBinaryValuesAreCutAndEscaped) {
  const std::string big(2 * 1024 * 1024, 'a');
  const std::string m = parse_error("robot: " + big + "\n");
  check_one_line(m);
  CHECK(m.size() < 200);
  STRCMP_CONTAINS("scenarios/x.yaml:1: robot: unknown robot 'aaaa", m.c_str());
  STRCMP_CONTAINS("a\xE2\x80\xA6'", m.c_str());
  // A YAML escape puts raw control bytes in a value: they come out as \xNN.
  const std::string b = parse_error("controller: {strategy: \"fa\\x01\\x7fst\"}\n");
  check_one_line(b);
  STRCMP_CONTAINS("unknown strategy 'fa\\x01\\x7Fst'", b.c_str());
  // A long key is cut in the path too.
  const std::string k = parse_error("gait: {" + std::string(5000, 'k') + ": 1}\n");
  check_one_line(k);
  CHECK(k.size() < 700);
  STRCMP_EQUAL("ab", sim_runner::shown_value("ab").c_str());
  STRCMP_EQUAL("\\x00\\x0A\\xFF", sim_runner::shown_value(std::string("\0\n\xff", 3)).c_str());
  LONGS_EQUAL(60 + 3,
              static_cast<long>(sim_runner::shown_value(std::string(100, 'x')).size()));  // 60 + the ellipsis' 3 bytes
}

TEST(ScenarioLimits, ASecondDocumentIsRefused) {
  const std::string m = parse_error("gait: {speed: 0.4}\n---\ngait: {speed: 0.3}\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:2: a second YAML document", m.c_str());
  // A leading marker opens the first document, not a second.
  STRCMP_EQUAL("", parse_error("---\ngait: {speed: 0.4}\n").c_str());
  STRCMP_CONTAINS("scenarios/x.yaml:3: a second YAML document",
                  parse_error("---\ngait: {speed: 0.4}\n---\nsim: {}\n").c_str());
}

TEST(ScenarioLimits, DocumentMarkersAndEndsAreCountedFromTheText) {
  // "..." ends a document: content after it is a second one.
  STRCMP_CONTAINS("scenarios/x.yaml:3: a second YAML document",
                  parse_error("gait: {speed: 0.4}\n...\nsim: {}\n").c_str());
  // A trailing end marker, comments and a directive are not documents.
  STRCMP_EQUAL("", parse_error("%YAML 1.2\n---\ngait: {speed: 0.4}\n...\n# done\n").c_str());
  // A marker line carrying content ("--- {...}") is one document.
  STRCMP_EQUAL("", parse_error("--- {gait: {speed: 0.4}}\n").c_str());
  // A "%" line inside a document ends it (yaml-cpp would read no further and
  // drop what follows): refused as a second document, on its line.
  STRCMP_CONTAINS("scenarios/x.yaml:3: a second YAML document",
                  parse_error("robot: spirit40\nsim: {duration: 0.1}\n%YAML 1.2\nsim: {duration: 600}\n").c_str());
  // A byte order mark before a comment and a leading marker is one document.
  STRCMP_EQUAL("", parse_error("\xEF\xBB\xBF# c\n---\ngait: {speed: 0.4}\n").c_str());
  STRCMP_EQUAL("", parse_error("\xEF\xBB\xBF%YAML 1.2\n---\ngait: {speed: 0.4}\n").c_str());
  // "----" is not a marker: a scalar at the top level, refused as not a mapping.
  STRCMP_CONTAINS("scenarios/x.yaml:1:", parse_error("----\n").c_str());
}

// yaml-cpp 0.7's LoadAll spins forever on a stray top-level flow indicator
// (found by fuzz/fuzz_scenario_reader); the reader must answer, with the line.
TEST(ScenarioLimits, AStrayFlowIndicatorIsRefusedNotAHang) {
  for (const char* text : {",,", ",", ", x", "#comment\n,, \xc0\x92"}) {
    const std::string m = parse_error(text);
    check_one_line(m);
    STRCMP_CONTAINS("not a scenario: the top level must be a mapping", m.c_str());
  }
  STRCMP_CONTAINS("scenarios/x.yaml:2: not a scenario", parse_error("# c\n,,\n").c_str());
  // An empty file and a comment-only file are still every default.
  STRCMP_EQUAL("", parse_error("").c_str());
  STRCMP_EQUAL("", parse_error("# nothing set\n\n").c_str());
}

TEST(ScenarioLimits, YamlTagsAreRefused) {
  const std::string m = parse_error("robot: spirit40\ngait: {speed: !!float 0.4}\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:2: gait.speed: YAML tag '!!float' is not read", m.c_str());
  STRCMP_CONTAINS("scenarios/x.yaml:1: robot: YAML tag '!foo' is not read",
                  parse_error("robot: !foo spirit40\n").c_str());
  STRCMP_CONTAINS("YAML tag '!!str'", parse_error("controller: {strategy: !!str default}\n").c_str());
  STRCMP_CONTAINS("obstacles[0]: YAML tag '!!map'", parse_error("obstacles:\n  - !!map {type: rigid, x: 1}\n").c_str());
}

// ours_plus's switches: booleans, and only under ours_plus; force_scale in
// [0.1, 10] and within the stiffness the plant step integrates.
TEST(ScenarioRejects, OursPlusSwitchesAndForceScale) {
  STRCMP_CONTAINS("scenarios/x.yaml:1: controller.plus_free_by_load: expected true or false",
                  parse_error("controller: {strategy: ours_plus, plus_free_by_load: 1}\n").c_str());
  STRCMP_CONTAINS(
      "scenarios/x.yaml:1: controller.plus_retract_again: applies to strategy ours_plus only; the strategy is ours",
      parse_error("controller: {strategy: ours, plus_retract_again: false}\n").c_str());
  STRCMP_EQUAL("", parse_error("controller: {strategy: ours_plus, plus_retract_again: false}\n").c_str());
  STRCMP_CONTAINS("obstacles[0].force_scale: 20 is too large: a force_scale must be in [0.1, 10]",
                  parse_error("obstacles:\n  - {type: bungee, x: 0.6, force_scale: 20}\n").c_str());
  STRCMP_CONTAINS("obstacles[0].force_scale: 9 makes the bungee 1.8e+07 N/m, above the",
                  parse_error("obstacles:\n  - {type: bungee, x: 0.6, stiffness: 2e6, force_scale: 9}\n").c_str());
  STRCMP_CONTAINS("obstacles[0].force_scale: does not apply to a rope obstacle",
                  parse_error("obstacles:\n  - {type: rope, x: 0.6, force_scale: 2}\n").c_str());
}
