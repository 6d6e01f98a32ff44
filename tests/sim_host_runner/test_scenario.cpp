// Scenario files: every rejection is one line naming the file, the line and
// the rule; every key has its default.
#include <string>

#include <Eigen/Core>

#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"

#include <CppUTest/TestHarness.h>

using sim_runner::parse_scenario;
using sim_runner::Scenario;
using sim_runner::ScenarioError;

namespace {

/// The error message parse_scenario gives for `text`, or "" if it accepts it.
std::string parse_error(const std::string& text) {
  try {
    parse_scenario(text, "scenarios/x.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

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
  STRCMP_CONTAINS("gait.speed: expected a number, got the string \"0.5\"", parse_error("gait: {speed: \"0.5\"}\n").c_str());
  // YAML's own spellings of infinity are not numbers here.
  STRCMP_CONTAINS("sim.duration: expected a number", parse_error("sim: {duration: .inf}\n").c_str());
}

TEST(ScenarioRejects, WrongTypeForASection) {
  STRCMP_CONTAINS("scenarios/x.yaml:1: gait: expected a mapping", parse_error("gait: 0.54\n").c_str());
  STRCMP_CONTAINS("scenarios/x.yaml:1: obstacles: expected a list", parse_error("obstacles: {type: rigid}\n").c_str());
  STRCMP_CONTAINS("sensors.encoder_bits: expected a whole number", parse_error("sensors: {encoder_bits: 16.5}\n").c_str());
}

TEST(ScenarioRejects, NegativeLength) {
  const std::string m = parse_error("obstacles:\n  - {type: bungee, x: 0.6, height: 0.2}\n  - {type: rope, x: 1.0, height: -0.15}\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:3: obstacles[1].height: -0.15 m is negative or zero: a length must be > 0 m", m.c_str());
  STRCMP_CONTAINS("obstacles[0].slack: -0.05 m is negative", parse_error("obstacles:\n  - {type: rope, x: 1, slack: -0.05}\n").c_str());
  STRCMP_CONTAINS("gait.body_height: -0.27 m is negative", parse_error("gait: {body_height: -0.27}\n").c_str());
}

TEST(ScenarioRejects, NegativeStiffness) {
  const std::string m = parse_error("obstacles:\n  - type: bungee\n    x: 0.6\n    stiffness: -250\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:4: obstacles[0].stiffness: -250 N/m is negative or zero: a stiffness must be > 0 N/m",
                  m.c_str());
}

TEST(ScenarioRejects, InfeasiblePeriodSaysTheMinimum) {
  const std::string m = parse_error("robot: spirit40\ngait:\n  duty: 0.5\n  period: 0.25\n");
  check_one_line(m);
  STRCMP_CONTAINS("scenarios/x.yaml:4: gait.period: 0.25 s is too short: a swing needs at least 0.314159 s at 20 rad/s",
                  m.c_str());
}

TEST(ScenarioRejects, PeriodNotWholeTicks) {
  STRCMP_CONTAINS("gait.period: 0.5405 s at duty 0.5: the period and the stance time must be whole control ticks",
                  parse_error("gait: {period: 0.5405}\n").c_str());
}

TEST(ScenarioRejects, OutOfRangeValues) {
  STRCMP_CONTAINS("gait.duty: 1 is out of range: must be in (0, 1)", parse_error("gait: {duty: 1.0}\n").c_str());
  STRCMP_CONTAINS("gait.speed: 3 m/s is out of range", parse_error("gait: {speed: 3}\n").c_str());
  STRCMP_CONTAINS("controller.retract_vel: 40 rad/s is out of range", parse_error("controller: {retract_vel: 40}\n").c_str());
  STRCMP_CONTAINS("controller.tau_contact_end: 3 N m is above tau_contact_start",
                  parse_error("controller: {tau_contact_start: 2.0, tau_contact_end: 3.0}\n").c_str());
  STRCMP_CONTAINS("controller.observer_gain: 1000 1/s is too high: K_O T must be < 1",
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
  for (const char* name : {"ours", "default", "high_step", "knee_forward", "always_retract"})
    STRCMP_EQUAL("", runnable_error(std::string("controller: {strategy: ") + name + "}\n").c_str());
  STRCMP_EQUAL("", runnable_error("robot: spirit40\n").c_str());
}

TEST(ScenarioRejects, DuplicateKey) {
  STRCMP_CONTAINS("scenarios/x.yaml:3: gait.period: duplicate key", parse_error("gait:\n  period: 0.54\n  period: 0.6\n").c_str());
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
  const Scenario s = parse_scenario("gait: {speed: 0.4}\nobstacles:\n  - {type: rope, x: 1.5, slack: 0.05}\n", "p.yaml");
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
