// A scenario file (docs/SCENARIO.md) as a checked value.
//
// Every key has a default (docs/SCENARIO.md), so an empty file is
// a valid scenario. Reading is strict: an unknown or misspelt key, a wrong
// type, a duplicate key, a negative length or stiffness, an out-of-range value
// or an infeasible gait is one ScenarioError whose message is a single line
//   <file>:<line>: <key path>: <rule>
// e.g. "scenarios/x.yaml:7: gait.period: 0.25 s is too short: a swing needs at
// least 0.314 s at 20 rad/s". Nothing is simulated or written before a
// scenario has been read and checked completely.
#pragma once

#include <cstddef>
#include <cstdint>
#include <array>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>


#include "robots/key_text.hpp"
#include "robots/robot_description.hpp"
#include "sim_obstacles/obstacle_spec.hpp"
#include "reaction/swing_reaction.hpp"
#include "sim_plant/fault_injection.hpp"
#include "sim_plant/gait.hpp"

namespace sim_runner {

/// A scenario the runner refuses. what() is the whole one-line message.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The swing strategy: the reaction layer's enum itself (one source for the
/// scenario, the board and the link's wire code).
using Strategy = untangle::SwingStrategy;

/// "ours", "default", "high_step", "knee_forward", "always_retract", "ours_plus".
const char* strategy_name(Strategy s);
/// Every name, ", "-separated, for messages.
std::string strategy_names();
/// False for an unknown name.
bool parse_strategy(const std::string& name, Strategy& s);

/// `controller:`. The reaction's parameters use the Quad-SDK names and
/// defaults; the board takes them at boot, range-checked here first.
struct ControllerSettings {
  Strategy strategy = Strategy::kOurs;  ///< the product's method
  double retract_vel_radps = 15.0;
  double tau_push_Nm = 2.0;
  double tau_contact_start_Nm = 2.0;
  double tau_contact_end_Nm = 2.0;
  double min_switch_s = 0.1;
  double t_down_s = 0.135;
  double t_up_s = 0.04;
  double observer_gain_per_s = 25.0;  ///< K_O (1/s, not Hz)
  double reset_window_s = 0.03;       ///< swing-start re-initialisation window
  int entrapped_after = 3;            ///< consecutive stuck swings before ENTRAPPED (assumed)
  uint8_t plus_parts = untangle::kPlusPartsAll;  ///< ours_plus's additions switched on (plus_<name> keys)
  bool free_on_knee_only = false;     ///< the reference's release rule (knee alone below tau_contact_end)
  bool fixed_point_board = false;     ///< `board: q20`: the FPU-less board's Q20 build in the loop (default `float`)
  bool level3 = false;                ///< escalation: on ENTRAPPED, higher clearance and slower body
  double level3_clearance_m = 0.12;   ///< (assumed)
  double level3_speed_factor = 0.6;   ///< (assumed)
};

/// `sensors:`. Noise is seeded by the trial's seed.
struct SensorSettings {
  int encoder_bits = 16;           ///< counts per joint-side turn = 2^bits
  double current_noise_A = 0.05;   ///< standard deviation of each phase-current reading (A, assumed unit)
  /// The planner's body IMU (read by ours_plus's body_hold only; its own
  /// random stream): RMS per 1 kHz sample, assumed (sim_plant/sim_imu.hpp).
  double imu_accel_noise_mps2 = 0.05;
  double imu_gyro_noise_radps = 0.005;
  double imu_pitch_noise_rad = 0.002;
};

/// `mismatch:`: how the simulated robot differs from the one the board and the
/// planner know (sim_plant's PlantMismatch, and the current sensor's offset).
/// Every value 0 (the default) is the model exactly, bit for bit.
struct MismatchSettings {
  double leg_mass = 0.0;          ///< relative: thigh and shin masses and inertias x (1 + e)
  double joint_friction = 0.0;    ///< relative: Coulomb and viscous joint friction x (1 + e)
  double torque_constant = 0.0;   ///< relative: the motors make (1 + e) x the torque per ampere the board assumes
  double current_bias_A = 0.0;    ///< added to every phase-current reading (A), all eight joints
};

/// `sim:`.
struct SimSettings {
  double duration_s = 20.0;        ///< a trial times out after this
  uint64_t seed = 1;               ///< trial k uses seed + k (--seed overrides)
  double course_length_m = 3.0;    ///< success: the body passes this (same sign as gait.speed)
};

/// One entry of the `faults:` section (README, "Fault injection").
struct FaultSpec {
  untangle::sim::FaultKind kind = untangle::sim::FaultKind::kSensorDropout;
  double at_s = 0.0;         ///< start, s from the trial's start
  double duration_s = 0.001; ///< how long it lasts (at least one control tick)
  int leg = 0;               ///< sensor kinds: FL 0, BL 1, FR 2, BR 3
  int joint = 0;             ///< sensor kinds: hip 0, knee 1
  int32_t counts = 1000;     ///< count_jump: the encoder's offset, counts
  int source_line = 0;
};
constexpr std::size_t kMaxFaults = 64;

struct Scenario {
  std::string file;                ///< as given, for messages
  std::string name;                ///< the file name without directory and extension
  std::string robot = "spirit40";  ///< the robot's name: built in, or its robot file's `name`
  std::string robot_file;          ///< `robot: {file: ...}` resolved against the scenario's directory; empty: built in
  /// The robot file's robot, null for the built-in Spirit-40 (planar_legs() gives the legs either way).
  std::shared_ptr<const untangle::robots::RobotDescription> robot_description;
  ControllerSettings controller{};
  untangle::sim::GaitParams gait{};  ///< period, duty, speed, body_height, ground_clearance from the file
  SensorSettings sensors{};
  MismatchSettings mismatch{};
  SimSettings sim{};
  std::vector<untangle::sim::ObstacleSpec> obstacles;  ///< unset values stay unset (obstacle_defaults fills them)
  std::vector<FaultSpec> faults;   ///< injected into the board's drivers, link and clock
  /// Line of every key the file set, by path ("gait.period", "obstacles[1].x").
  std::map<std::string, int> key_lines;

  /// The line of `key_path`, or of the nearest enclosing key the file set, or 0.
  int line_of(const std::string& key_path) const;
  /// "<file>:<line>: <key_path>: <rule>" (the line from line_of).
  std::string message(const std::string& key_path, const std::string& rule) const;
};

/// Reads and checks `text` (the file's contents); `file` names it in messages.
/// Throws ScenarioError.
Scenario parse_scenario(const std::string& text, const std::string& file);

/// Reads the file and parses it; an unreadable file is a ScenarioError too.
Scenario load_scenario(const std::string& path);

/// The checks across keys, after every key was read (parse_scenario calls it):
/// the gait against the joint speed and the control tick (through sim_plant's
/// validate_gait), the course's sign against the speed's, the thresholds'
/// order, the times against the swing. Throws ScenarioError.
void check_scenario(const Scenario& s);

/// The message for a gait the simulator refuses, on the key it is about. For
/// kPeriodNotWholeTicks it names the whole-tick rule that broke (the period,
/// the stance time, or a leg pair's phase offset such as the trot's half
/// period), with the numbers.
std::string gait_refusal_message(const Scenario& s, untangle::sim::GaitStatus status, double control_period_s);

// ---- limits a scenario is held to (each message states its limit)

/// The lowest trot duty: below 0.5 the two diagonal pairs are both in the air
/// for part of each half period (a flight phase, a running trot), which the
/// stance controller, a walking trot with a pair always on the ground, does
/// not support.
constexpr double kMinTrotDuty = 0.5;
/// The longest gait period (s). A trot at walking speeds steps every
/// 0.3-1 s (the paper's 0.54 s); at 2 s each diagonal pair already carries
/// the body alone for a second or more. Longer is a quasi-static gait that the
/// trot controller does not model (a 10 s period at 1 cm/s was seen to drift
/// off its course), so it is refused rather than run.
constexpr double kMaxGaitPeriod_s = 2.0;
/// What `strategy: high_step` swings at instead of gait.ground_clearance (the
/// paper's high-step baseline: the default swing with this clearance).
constexpr double kHighStepClearance_m = 0.20;


/// At most this many obstacles in one scenario.
constexpr std::size_t kMaxObstacles = 64;
/// At most this many strands over all obstacles (a net of length L and mesh m
/// has floor(L/m) + 1, vines lround(density x length), every other type 1).
/// Each strand is checked against four legs and the torso at every plant step
/// (3000 a simulated second); measured, 4000 vines cost ~0.4 s of compute per
/// simulated second with none touched, so 4096 keeps a 20 s trial under ~10 s
/// and the per-strand contact memory well under a megabyte.
constexpr long kMaxStrands = 4096;
/// The strands obstacle `o` builds (its unset values at their defaults).
long strand_count(const untangle::sim::ObstacleSpec& o);

/// The stiffest strand the plant integrates. Semi-implicit Euler on
/// m x'' = -k x is stable for omega dt < 2 (omega = sqrt(k / m)); a contact is
/// held to omega dt <= kContactOmegaDt = 1, a margin of 4 in k for accuracy and
/// for contacts stacking on one link. The mass is the lightest a strand can
/// meet: the lower leg seen at the toe,
///   m_eff = (N^2 J_knee + I_lower_about_knee) / (L_lower + r_toe)^2,
/// from the Spirit-40 leg parameters (~0.39 kg). k_max = m_eff (omega dt)^2 / dt^2.
constexpr double kContactOmegaDt = 1.0;
/// The four planar legs (knees backward) of the scenario's robot.
std::array<untangle::LegParams<double, 2>, 4> planar_legs(const Scenario& s);
/// The robot's body (torso, hip pods) of the scenario's robot.
untangle::robots::RobotBody robot_body(const Scenario& s);
/// On the lightest of `legs`; the no-argument form on Spirit-40's.
double lightest_contact_mass_kg(const std::array<untangle::LegParams<double, 2>, 4>& legs);
double lightest_contact_mass_kg();
double max_contact_stiffness_Npm(double plant_step_s, double mass_kg, double omega_dt);
/// At the plant's default step, on lightest_contact_mass_kg(legs), omega dt = kContactOmegaDt.
double max_contact_stiffness_Npm(const std::array<untangle::LegParams<double, 2>, 4>& legs);
/// The same on Spirit-40's legs.
double max_contact_stiffness_Npm();
/// The plant's fixed integration step (s).
double plant_step_s();

/// `text` as it may appear in a one-line message: bytes outside printable
/// ASCII as \xNN, and cut to `max_chars` characters (60 by default) with an
/// ellipsis (U+2026).
std::string shown_value(const std::string& text, std::size_t max_chars = 60);

/// The one number grammar of the scenario and sweep files, the logs
/// `observe` reads, the command line and the robot files (robots/key_text.hpp).
using untangle::robots::is_plain_decimal;

}  // namespace sim_runner
