// A robot other than Spirit-40, as data (robots/go1/go1.yaml over go1.urdf),
// walked end to end by the simulator with the board in the loop: the plant
// takes the file's legs and body, the board its legs and soft stops formed
// from their geometry, and the published detector and reaction clear a bungee
// the default swing stalls on, with no false detection on a free walk.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "leg_model/planar_leg.hpp"
#include "sim_plant/plant.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"
#include "sim_runner/trial.hpp"

#include <CppUTest/TestHarness.h>

namespace {

const std::string kGo1 = std::string(ROBOTS_DIR) + "/go1/go1.yaml";

std::string go1_walk(const char* strategy, double direction, const std::string& obstacles) {
  const std::string d = direction > 0 ? "" : "-";
  return "robot: {file: " + kGo1 + "}\ncontroller: {strategy: " + strategy + "}\n" +
         "gait: {period: 0.54, duty: 0.5, speed: " + d + "0.5, body_height: 0.27, ground_clearance: 0.07}\n" +
         "sim: {duration: 10.0, seed: 3, course_length: " + d + "2.0}\n" + obstacles;
}

sim_runner::TrialMetrics run_walk(const std::string& text, int trial = 0) {
  const sim_runner::Scenario s = sim_runner::parse_scenario(text, "go1_walk.yaml");
  return sim_runner::run_trial(s, trial, sim_runner::trial_seed(s.sim.seed, trial), nullptr);
}

std::string message_of(const std::string& text) {
  try {
    sim_runner::parse_scenario(text, "scenarios/robot.yaml");
  } catch (const sim_runner::ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_GROUP(RobotFileWalk){};

// The plant is the file's robot: its legs and body, and so its mass.
TEST(RobotFileWalk, PlantCarriesTheFilesLegsAndBody) {
  const sim_runner::Scenario s = sim_runner::parse_scenario(go1_walk("ours", 1.0, ""), "go1_walk.yaml");
  CHECK(s.robot_description != nullptr);
  const untangle::sim::Plant plant(sim_runner::simulation_config(s, 1).plant);
  const untangle::robots::RobotDescription& d = *s.robot_description;
  double expected_kg = d.body.torso_mass_kg + 4.0 * d.body.hip_pod_mass_kg;
  for (int i = 0; i < 4; ++i) {
    const auto& leg3 = d.legs[static_cast<std::size_t>(i)];
    expected_kg += leg3.links[1].mass_kg + leg3.links[2].mass_kg;  // thigh, shin (+ foot); ab/ad is the pod
    const auto& p = plant.leg(i).params();
    // The planar hip is the ab/ad origin plus the ab/ad-to-hip offset.
    DOUBLES_EQUAL(leg3.joints[0].origin_m.x() + leg3.joints[1].origin_m.x(), p.joints[0].origin_m.x(), 1e-15);
    DOUBLES_EQUAL(leg3.joints[2].origin_m.z(), p.joints[1].origin_m.z(), 1e-15);
    DOUBLES_EQUAL(leg3.joints[2].rotor_inertia_kgm2, p.joints[1].rotor_inertia_kgm2, 1e-18);
  }
  DOUBLES_EQUAL(expected_kg, plant.total_mass_kg(), 1e-12);
  // Not Spirit-40's 13.3 kg.
  CHECK_TRUE(std::fabs(plant.total_mass_kg() - 13.3) > 0.05);
}

// The board gets soft stops the Go1's joints can reach (Spirit's 0.3 rad knee
// is outside a Go1 knee's range): for a leg hanging straight down at q = 0
// about +y, the thigh 0.5 rad above the horizontal behind the hip is
// q = pi / 2 + 0.5; the knee's 0.3 rad fold lies beyond its -2.721 rad limit,
// so the stop is 0.05 rad inside that limit.
TEST(RobotFileWalk, BoardSoftStopsComeFromTheGo1sGeometry) {
  const sim_runner::Scenario s = sim_runner::parse_scenario(go1_walk("ours", 1.0, ""), "go1_walk.yaml");
  const untangle::ReactionParams<float>& r = sim_runner::simulation_config(s, 1).board.reaction;
  const auto& knee = s.robot_description->legs[0].joints[2];
  DOUBLES_EQUAL(M_PI / 2.0 + 0.5, r.hip_soft_stop_rad, 1e-5);
  DOUBLES_EQUAL(knee.q_min_rad + 0.05, r.knee_soft_stop_rad, 1e-5);
}

// Free walks forward and backward (the mirrored posture), with the default
// sensor noise: the course is walked and nothing is detected.
TEST(RobotFileWalk, FreeWalkHasNoFalseDetections) {
  for (double direction : {1.0, -1.0}) {
    for (int trial = 0; trial < 2; ++trial) {
      const sim_runner::TrialMetrics m = run_walk(go1_walk("ours", direction, ""), trial);
      CHECK_TRUE_TEXT(m.success, m.outcome.c_str());
      LONGS_EQUAL(0, m.false_detections);
      LONGS_EQUAL(0, m.retractions);
    }
  }
}

// A bungee at the shin: the published method detects it and clears it; the
// default swing, with no reaction, stalls on it.
TEST(RobotFileWalk, BungeeIsDetectedAndCleared) {
  const std::string bungee = "obstacles:\n  - {type: bungee, x: 0.60, height: 0.16}\n";
  const sim_runner::TrialMetrics ours = run_walk(go1_walk("ours", 1.0, bungee));
  CHECK_TRUE_TEXT(ours.success, ours.outcome.c_str());
  LONGS_EQUAL(1, ours.obstacles_cleared);
  CHECK_TRUE(ours.true_detections >= 1);
  CHECK_TRUE(ours.retractions >= 1);
  LONGS_EQUAL(0, ours.false_detections);
  const sim_runner::TrialMetrics plain = run_walk(go1_walk("default", 1.0, bungee));
  CHECK_FALSE(plain.success);
  LONGS_EQUAL(0, plain.obstacles_cleared);
}

// The plant's ground is level: a robot file whose gravity is not along -z is
// refused, not walked with the plant's own 9.81 m/s^2 while the board's model
// used the file's.
TEST(RobotFileWalk, GravityNotAlongMinusZIsRefused) {
  std::ifstream in(std::string(ROBOTS_DIR) + "/spirit40.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string path = "robot_file_walk_up_gravity.yaml";
  std::string robot = text.str();
  robot.replace(robot.find("gravity_mps2: [0, 0, -9.81]"), 27, "gravity_mps2: [0, 0, 9.81]");
  std::ofstream(path) << robot;
  std::string m;
  try {
    const sim_runner::Scenario s = sim_runner::parse_scenario(
        "robot: {file: " + std::filesystem::absolute(path).string() + "}\n", "scenarios/robot.yaml");
    (void)sim_runner::simulation_config(s, 1);
  } catch (const sim_runner::ScenarioError& e) {
    m = e.what();
  }
  STRCMP_CONTAINS("robot: the robot file's gravity_mps2 [0, 0, 9.81] is not along -z", m.c_str());
}

// A robot the scenario cannot use is one line naming the scenario, the key
// and what is wrong.
TEST(RobotFileWalk, BadRobotKeysAreRefusedWithTheirKey) {
  std::string m = message_of("robot: go1\n");
  STRCMP_CONTAINS("scenarios/robot.yaml:1: robot: unknown robot 'go1'", m.c_str());
  STRCMP_CONTAINS("{file: ROBOT.yaml}", m.c_str());
  m = message_of("gait: {speed: 0.5}\nrobot: {file: no_such_robot.yaml}\n");
  STRCMP_CONTAINS("scenarios/robot.yaml:2: robot.file: the robot file is refused: ", m.c_str());
  STRCMP_CONTAINS("scenarios/no_such_robot.yaml", m.c_str());  // resolved beside the scenario
  m = message_of("robot: {}\n");
  STRCMP_CONTAINS("robot: a robot given as a mapping needs its file", m.c_str());
  m = message_of("robot: {file: " + kGo1 + ", name: x}\n");
  STRCMP_CONTAINS("robot.name: ", m.c_str());
  CHECK_EQUAL(std::string::npos, m.find('\n'));
}
