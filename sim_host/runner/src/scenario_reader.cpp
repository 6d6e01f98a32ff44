// YAML -> Scenario, strictly. yaml-cpp gives every node a mark (0-based line),
// which every message carries (1-based). Scalars are parsed here, not by
// yaml-cpp's as<double>(), which would take "nan", ".inf", "0x10" and quoted
// strings as numbers.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <set>

#include <yaml-cpp/yaml.h>

#include "robots/key_text.hpp"
#include "robots/robot_file.hpp"
#include "sim_runner/board_limits.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"

namespace sim_runner {

namespace detail {
std::string scenario_name_of(const std::string& path);

/// `text` as one YAML document (YAML::Load), or a ScenarioError
/// "<file>:<line>: YAML syntax: <yaml-cpp's reason>". Shared with the sweep reader.
YAML::Node load_yaml_document(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // e.msg is yaml-cpp's text without its own "yaml-cpp: error at line" prefix.
    throw ScenarioError(shown_value(file, 1024) + ":" + std::to_string(e.mark.is_null() ? 0 : e.mark.line + 1) +
                        ": YAML syntax: " + shown_value(e.msg, 200));
  }
}
}  // namespace detail

namespace {

using untangle::sim::ObstacleSpec;
using untangle::sim::ObstacleType;

std::string num(double v) { return untangle::robots::message_number(v); }

int line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

bool is_unsigned_integer(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

/// One accepted range of a number, and how to say it. Every quantity has a
/// physical minimum (a value below it means nothing to the robot or the plant
/// and only hides a typo such as 1e-300) and, where one exists, a maximum.
struct Range {
  double lo;
  double hi;
  const char* unit;
  std::string rule;        ///< the range and why, in words: "a cord's height must be in [0.005, 1] m (...)"
  bool magnitude = false;  ///< the bounds hold for |value| (a signed quantity: speed, course length)
  bool zero_ok = false;    ///< 0 itself is accepted too (a time that may be off)
};

// The rule texts are part of the messages.
const Range kCordHeight{0.005, 1.0, "m",
                            "a height must be in [0.005, 1] m (lower, a cord lies on the ground; above 1 m "
                            "nothing of the robot reaches it)"};
const Range kForceScale{0.1, 10.0, "", "a force_scale must be in [0.1, 10] (times the paper's bungee force law)"};
const Range kVinesDepth{0.005, 1.0, "m", "a tangle's depth must be in [0.005, 1] m (the robot is under 1 m tall)"};
// A net finer than 2 cm is a sheet, not strands: its strand count would grow
// without bound (1e-7 m took gigabytes).
const Range kNetMesh{0.02, 1.0, "m", "a net's mesh must be in [0.02, 1] m"};
const Range kSlack{0.0, 1.0, "m", "a rope's slack must be in [0, 1] m (with more it never goes taut under the 0.4 m legs)"};
const Range kBreakForce{0.1, 1e4, "N",
                            "a break force must be in [0.1, 10000] N (the 12 kg robot exerts nowhere near 10 kN: "
                            "for an unbreakable cord use a rope or a rigid bar)"};
const Range kDensity{0.1, 200.0, "1/m", "strands per metre must be in [0.1, 200]"};
// Nets and tangles are built strand by strand: bound their extent too.
const Range kObstacleExtent{0.05, 20.0, "m", "an obstacle's length must be in [0.05, 20] m"};
const Range kAnyPosition{-1e3, 1e3, "m", "a position must be within +-1000 m"};
/// A time that may be 0 (off) and otherwise lasts at least one control tick.
Range time_range(double hi, const std::string& rule) { return Range{1e-3, hi, "s", rule, false, true}; }

/// A time the board also bounds: 0 (off) or at least one control tick, and at
/// most the board's own limit for that key (board_limits.hpp), found from the board.
Range board_time_range(const char* key) {
  const BoardKey* k = board_key(key);
  const double hi = board_max(*k, false);
  const std::string max = number_at_most(hi);
  return time_range(hi, "must be 0 or in [0.001, " + max + "] s (at least one 1 ms control tick; at most " + max +
                            " s, the longest the board's " + k->part + " accepts)");
}

class Reader {
 public:
  explicit Reader(Scenario& s) : s_(s) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path, const std::string& rule) const {
    throw ScenarioError(shown_value(s_.file, 1024) + ":" + std::to_string(line_of(at)) + ": " +
                        (path.empty() ? "(top level)" : shown_value(path)) + ": " + rule);
  }

  using FieldReader = std::function<void(const YAML::Node& value, const std::string& path)>;
  struct Field {
    const char* name;
    FieldReader read;
  };

  /// Checks `node` is a mapping of known, unique keys and reads each one.
  void read_map(const YAML::Node& node, const std::string& path, const std::vector<Field>& fields) {
    if (!node.IsMap()) fail(node, path, "expected a mapping of keys (key: value), got " + describe(node));
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      // Copies: `it->` yields a temporary proxy, a reference into it dangles.
      const YAML::Node key = it->first;
      const YAML::Node value = it->second;
      if (!key.IsScalar()) fail(key, path, "a key must be a plain name");
      const std::string name = key.Scalar();
      const std::string key_path = path.empty() ? name : path + "." + name;
      if (!seen.insert(name).second) fail(key, key_path, "duplicate key");
      const Field* field = nullptr;
      for (const Field& f : fields)
        if (name == f.name) field = &f;
      if (field == nullptr) fail(key, key_path, unknown_key_rule(name, fields));
      s_.key_lines[key_path] = line_of(key);
      field->read(value, key_path);
    }
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a number, got " + describe(n));
    const std::string& text = n.Scalar();
    // A quoted scalar ("0.5") is a string in YAML: a number was meant to be written plainly.
    if (n.Tag() == "!" || !is_plain_decimal(text)) fail(n, path, "expected a number, got " + describe(n));
    errno = 0;
    const double v = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(v)) fail(n, path, "\"" + shown_value(text) + "\" is out of the range of a double");
    return v;
  }

  double number_in(const YAML::Node& n, const std::string& path, const Range& r) const {
    const double v = number(n, path);
    const double m = r.magnitude ? std::fabs(v) : v;
    if (r.zero_ok && v == 0.0) return v;
    if (m >= r.lo && m <= r.hi) return v;
    const char* what = (v < 0.0 && !r.magnitude && r.lo >= 0.0) ? "is negative"
                       : v == 0.0                              ? "is zero"
                       : m < r.lo                              ? "is too small"
                                                               : "is too large";
    fail(n, path, num(v) + (r.unit[0] != '\0' ? std::string(" ") + r.unit : std::string()) + " " + what + ": " + r.rule);
  }

  uint64_t unsigned_integer(const YAML::Node& n, const std::string& path, uint64_t lo, uint64_t hi) const {
    if (!n.IsScalar() || n.Tag() == "!" || !is_unsigned_integer(n.Scalar()))
      fail(n, path, "expected a whole number >= 0, got " + describe(n));
    errno = 0;
    const unsigned long long v = std::strtoull(n.Scalar().c_str(), nullptr, 10);
    if (errno == ERANGE || v < lo || v > hi)
      fail(n, path, shown_value(n.Scalar()) + " is out of range: must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<uint64_t>(v);
  }

  /// A strand's stiffness: at least 1 N/m, at most what the plant step integrates.
  double stiffness(const YAML::Node& n, const std::string& path) const {
    const double k_max = max_contact_stiffness_Npm(planar_legs(s_));
    const double v = number(n, path);
    if (v <= 0.0) fail(n, path, num(v) + " N/m " + (v < 0.0 ? "is negative" : "is zero") + ": a stiffness must be in [1, " + num(k_max) + "] N/m");
    if (v < 1.0) fail(n, path, num(v) + " N/m is too small: a stiffness must be at least 1 N/m (softer pushes under 0.5 N over the whole leg)");
    if (v > k_max)
      fail(n, path, num(v) + " N/m is above " + num(k_max) + " N/m, the stiffest contact the " + num(plant_step_s() * 1e3) +
                        " ms plant step integrates (omega dt <= " + num(kContactOmegaDt) + " on the " +
                        num(lightest_contact_mass_kg(planar_legs(s_))) +
                        " kg lightest contact mass, the lower leg at the toe: k <= m (omega dt)^2 / dt^2)");
    return v;
  }

  std::string name(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, path, "expected a name, got " + describe(n));
    return n.Scalar();
  }

  bool flag(const YAML::Node& n, const std::string& path) const {
    if (n.IsScalar() && n.Tag() != "!") {
      if (n.Scalar() == "true") return true;
      if (n.Scalar() == "false") return false;
    }
    fail(n, path, "expected true or false, got " + describe(n));
  }

  static std::string describe(const YAML::Node& n) {
    if (n.IsNull()) return "nothing (null)";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    if (n.Tag() == "!") return "the string \"" + shown_value(n.Scalar()) + "\"";
    return "\"" + shown_value(n.Scalar()) + "\"";
  }

 private:
  static std::string unknown_key_rule(const std::string& name, const std::vector<Field>& fields) {
    std::vector<std::string> known;
    for (const Field& f : fields) known.push_back(f.name);
    return untangle::robots::unknown_key_rule(name, known);
  }

  Scenario& s_;
};

// ---- one function per section

/// K_O: at least 0.1 1/s, at most what the (float) board's observer accepts
/// (K_O T < 1 as it holds T); the Q20 build's lower limit is check_scenario's.
Range observer_gain_range() {
  const double hi = board_max(*board_key("observer_gain"), false);
  return Range{0.1, hi, "1/s",
               "must be in [0.1, " + number_at_most(hi) +
                   "] 1/s (0.1: a 10 s time constant, longer than any swing; at most the board observer's limit, "
                   "K_O T < 1 at the 1 ms control tick)"};
}

void read_controller(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  ControllerSettings& c = s.controller;
  // Below 0.01 N m a threshold is under a sixth of the estimate's free-walk
  // noise (~0.064 N m): it detects noise, nothing else.
  const Range kThreshold{0.01, 100.0, "N m", "a threshold must be in [0.01, 100] N m"};
  auto in = [&r](double& target, Range range) {
    return [&r, &target, range](const YAML::Node& v, const std::string& p) { target = r.number_in(v, p, range); };
  };
  // Ranges: what the joints and the detector can physically mean (speed and
  // torque limits of docs/METHOD.md section 1), not tuning advice.
  std::vector<Reader::Field> fields = {
             {"strategy",
               [&](const YAML::Node& v, const std::string& p) {
                 const std::string name = r.name(v, p);
                 if (!parse_strategy(name, c.strategy))
                   r.fail(v, p, "unknown strategy '" + shown_value(name) + "' (" + strategy_names() + ")");
               }},
              {"retract_vel", in(c.retract_vel_radps, {0.1, 37.7, "rad/s",
                                                        "must be in [0.1, 37.7] rad/s (0.1 rad/s: about one 16-bit encoder "
                                                        "count per 1 ms tick; 37.7 rad/s: the hip speed limit)"})},
              {"tau_push", in(c.tau_push_Nm, {0.0, 32.0, "N m", "must be in [0, 32] N m (the knee torque limit)"})},
              {"tau_contact_start", in(c.tau_contact_start_Nm, kThreshold)},
              {"tau_contact_end", in(c.tau_contact_end_Nm, kThreshold)},
              {"min_switch", in(c.min_switch_s, board_time_range("min_switch"))},
              {"t_down", in(c.t_down_s, board_time_range("t_down"))},
              {"t_up", in(c.t_up_s, board_time_range("t_up"))},
              {"observer_gain", in(c.observer_gain_per_s, observer_gain_range())},
              {"reset_window", in(c.reset_window_s, board_time_range("reset_window"))},
              {"entrapped_after",
               [&](const YAML::Node& v, const std::string& p) {
                 // The board counts stuck swings in 8 bits (saturating at 255).
                 c.entrapped_after = static_cast<int>(r.unsigned_integer(v, p, 1, 255));
               }},
              {"free_on_knee_only", [&](const YAML::Node& v, const std::string& p) { c.free_on_knee_only = r.flag(v, p); }},
              {"board",
               [&](const YAML::Node& v, const std::string& p) {
                 const std::string name = r.name(v, p);
                 if (name != "float" && name != "q20")
                   r.fail(v, p, "unknown board build '" + shown_value(name) + "' (float, q20)");
                 c.fixed_point_board = name == "q20";
               }},
              {"level3", [&](const YAML::Node& v, const std::string& p) { c.level3 = r.flag(v, p); }},
              {"level3_clearance", in(c.level3_clearance_m, {0.01, 0.3, "m", "must be in [0.01, 0.3] m"})},
              {"level3_speed_factor", in(c.level3_speed_factor, {0.05, 1.0, "", "must be in [0.05, 1]"})}};
  // ours_plus's additions, one switch each (ignored by the other strategies, as on the board).
  for (const untangle::PlusPartName& part : untangle::kPlusPartNames) {
    const uint8_t bit = part.part;
    fields.push_back({part.key, [&r, &c, bit](const YAML::Node& v, const std::string& p) {
                        c.plus_parts = r.flag(v, p) ? static_cast<uint8_t>(c.plus_parts | bit)
                                                    : static_cast<uint8_t>(c.plus_parts & ~bit);
                      }});
  }
  r.read_map(n, path, fields);
}

void read_gait(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  untangle::sim::GaitParams& g = s.gait;
  auto in = [&r](double& target, Range range) {
    return [&r, &target, range](const YAML::Node& v, const std::string& p) { target = r.number_in(v, p, range); };
  };
  // Single-key ranges here; feasibility (period vs joint speed, whole ticks,
  // reach) is sim_plant's validate_gait, in check_scenario.
  r.read_map(n, path,
  // (the period's minimum is the joint speed's, the duty's the whole stance tick)
             {{"period", in(g.period_s, {1e-3, kMaxGaitPeriod_s, "s",
                                         "a period must be in [0.001, " + num(kMaxGaitPeriod_s) +
                                             "] s (a trot at walking speeds steps every 0.3-1 s; a longer period is a "
                                             "quasi-static gait the trot controller does not model)"})},
              {"duty", in(g.duty, {kMinTrotDuty, 0.99, "",
                                   "must be in [" + num(kMinTrotDuty) +
                                       ", 0.99]: below 0.5 the trot has a flight phase (no foot on the ground), which "
                                       "the stance controller, a walking trot, does not support; above 0.99 the swing "
                                       "is under 1% of the period"})},
              {"speed", in(g.speed_mps, {0.01, 2.0, "m/s",
                                         "|speed| must be in [0.01, 2] m/s (under 1 cm/s the body's progress is lost in "
                                         "its sway and the trial can only stall)",
                                         true})},
              {"body_height", in(g.body_height_m, {untangle::sim::kMinBodyHeight_m, untangle::sim::kMaxBodyHeight_m, "m",
                                                   "must be in [0.15, 0.37] m, the trot controller's range (measured "
                                                   "on Spirit-40: at most 0.9 of its stretched 0.412 m leg, for knee "
                                                   "travel in the stride and the height law, and the knee folded less "
                                                   "than about 145 degrees); a robot file's shorter legs lower the top"})},
              {"ground_clearance", in(g.ground_clearance_m, {0.01, 0.35, "m",
                                                             "must be at least 0.01 m (a swing lifts the toe off the "
                                                             "ground) and below body_height - 0.05 m"})}});
}

void read_sensors(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  SensorSettings& c = s.sensors;
  r.read_map(n, path,
             {{"encoder_bits",
               [&](const YAML::Node& v, const std::string& p) {
                 c.encoder_bits = static_cast<int>(r.unsigned_integer(v, p, 8, 24));
               }},
              {"current_noise", [&](const YAML::Node& v, const std::string& p) {
                 c.current_noise_A = r.number_in(v, p, {0.0, 10.0, "A", "must be in [0, 10] A"});
               }},
              {"imu_accel_noise", [&](const YAML::Node& v, const std::string& p) {
                 c.imu_accel_noise_mps2 = r.number_in(v, p, {0.0, 10.0, "m/s^2", "must be in [0, 10] m/s^2"});
               }},
              {"imu_gyro_noise", [&](const YAML::Node& v, const std::string& p) {
                 c.imu_gyro_noise_radps = r.number_in(v, p, {0.0, 1.0, "rad/s", "must be in [0, 1] rad/s"});
               }},
              {"imu_pitch_noise", [&](const YAML::Node& v, const std::string& p) {
                 c.imu_pitch_noise_rad = r.number_in(v, p, {0.0, 0.1, "rad", "must be in [0, 0.1] rad"});
               }}});
}

/// The relative errors of the true robot against the model: at most half
/// either way (a leg 50 % heavier, a motor half again as strong, is a wrong
/// robot file, not a calibration error).
const Range kRelativeError{-0.5, 0.5, "",
                           "a relative error must be in [-0.5, 0.5] (the true robot's value is (1 + e) times the model's)"};

void read_mismatch(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  MismatchSettings& m = s.mismatch;
  auto in = [&r](double& target, Range range) {
    return [&r, &target, range](const YAML::Node& v, const std::string& p) { target = r.number_in(v, p, range); };
  };
  // The bias may reach the phase-current ADC's rail either way, no further:
  // beyond it no reading is a current at all.
  const double span_A = untangle::sim::kCurrentAdcFullScaleCounts * current_lsb_A_for(planar_legs(s));
  r.read_map(n, path,
             {{"leg_mass", in(m.leg_mass, kRelativeError)},
              {"joint_friction", in(m.joint_friction, kRelativeError)},
              {"torque_constant", in(m.torque_constant, kRelativeError)},
              {"current_bias", in(m.current_bias_A, {-span_A, span_A, "A",
                                                     "a current bias must be within the phase-current ADC's range, [" +
                                                         num(-span_A) + ", " + num(span_A) + "] A"})}});
}

/// A robot file named in a scenario is found beside the scenario (a relative
/// path is relative to the scenario's directory), as an include would be.
std::string resolved_beside(const std::string& scenario_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(scenario_file).parent_path() / p).lexically_normal().string();
}

/// `robot: spirit40` (the built-in) or `robot: {file: ROBOT.yaml}`.
void read_robot(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  if (n.IsScalar()) {
    s.robot = r.name(n, path);
    if (s.robot != "spirit40")
      r.fail(n, path,
             "unknown robot '" + shown_value(s.robot) + "': spirit40 is built in, any other robot is {file: ROBOT.yaml}");
    return;
  }
  std::string file;
  r.read_map(n, path, {{"file", [&](const YAML::Node& v, const std::string& p) { file = r.name(v, p); }}});
  if (file.empty()) r.fail(n, path, "a robot given as a mapping needs its file: {file: ROBOT.yaml}");
  s.robot_file = resolved_beside(s.file, file);
  try {
    s.robot_description =
        std::make_shared<const untangle::robots::RobotDescription>(untangle::robots::load_robot_file(s.robot_file));
  } catch (const untangle::robots::RobotFileError& e) {
    r.fail(n["file"], path + ".file", std::string("the robot file is refused: ") + e.what());
  }
  s.robot = s.robot_description->name;
}

void read_sim(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  SimSettings& c = s.sim;
  r.read_map(n, path,
             {{"duration",
               [&](const YAML::Node& v, const std::string& p) {
                 // 600 s is 600 000 ticks: ~300 MB of CSV log and ~15 MB of metric ticks per trial.
                 c.duration_s = r.number_in(v, p, {0.1, 600.0, "s", "a trial's duration must be in [0.1, 600] s"});
               }},
              {"seed", [&](const YAML::Node& v, const std::string& p) { c.seed = r.unsigned_integer(v, p, 0, UINT64_MAX); }},
              {"course_length", [&](const YAML::Node& v, const std::string& p) {
                 c.course_length_m = r.number_in(
                     v, p, {0.05, 1e3, "m", "|course_length| must be in [0.05, 1000] m (under 5 cm is the body's sway)", true});
               }}});
}

/// The keys each obstacle type takes (besides type and x), as docs/SCENARIO.md lists them.
std::vector<std::string> obstacle_keys(ObstacleType t) {
  switch (t) {
    case ObstacleType::kBungee:
    case ObstacleType::kSoftBungee: return {"height", "stiffness", "force_scale"};
    case ObstacleType::kRope: return {"height", "slack", "stiffness"};
    case ObstacleType::kRigid: return {"height"};
    case ObstacleType::kWire: return {"height", "break_force"};
    case ObstacleType::kNet: return {"length", "height", "mesh", "stiffness"};
    case ObstacleType::kVines: return {"length", "depth", "density"};
  }
  return {};
}

struct ObstacleTypeName {
  ObstacleType type;
  const char* name;
};
// The runner's own copy of the names (sim_obstacles' parse_obstacle_type is not
// built yet); the list is docs/SCENARIO.md's.
constexpr ObstacleTypeName kObstacleTypes[] = {{ObstacleType::kBungee, "bungee"}, {ObstacleType::kSoftBungee, "soft_bungee"},
                                               {ObstacleType::kRope, "rope"},     {ObstacleType::kRigid, "rigid"},
                                               {ObstacleType::kWire, "wire"},     {ObstacleType::kNet, "net"},
                                               {ObstacleType::kVines, "vines"}};

void read_obstacle(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  if (!n.IsMap()) r.fail(n, path, "expected a mapping (e.g. {type: bungee, x: 0.6, height: 0.2}), got " + Reader::describe(n));
  const YAML::Node type_node = n["type"];
  if (!type_node) r.fail(n, path, "missing key 'type' (bungee, soft_bungee, rope, rigid, wire, net, vines)");
  ObstacleSpec spec;
  spec.source_line = line_of(n);
  const std::string type_name = r.name(type_node, path + ".type");
  bool known = false;
  for (const ObstacleTypeName& t : kObstacleTypes) {
    if (type_name == t.name) {
      spec.type = t.type;
      known = true;
    }
  }
  if (!known)
    r.fail(type_node, path + ".type",
           "unknown obstacle type '" + shown_value(type_name) + "' (bungee, soft_bungee, rope, rigid, wire, net, vines)");
  if (!n["x"]) r.fail(n, path, "missing key 'x' (position along the aisle, m)");

  auto opt = [&r](std::optional<double>& target, Range range) {
    return [&r, &target, range](const YAML::Node& v, const std::string& p) { target = r.number_in(v, p, range); };
  };
  // Every key any type takes; the type's own list filters them below.
  const std::vector<Reader::Field> all = {
      {"type", [](const YAML::Node&, const std::string&) {}},
      {"x", [&](const YAML::Node& v, const std::string& p) { spec.x_m = r.number_in(v, p, kAnyPosition); }},
      {"height", opt(spec.height_m, kCordHeight)},
      {"length", opt(spec.length_m, kObstacleExtent)},
      {"depth", opt(spec.depth_m, kVinesDepth)},
      {"density", opt(spec.density_per_m, kDensity)},
      {"mesh", opt(spec.mesh_m, kNetMesh)},
      {"slack", opt(spec.slack_m, kSlack)},
      {"break_force", opt(spec.break_force_N, kBreakForce)},
      {"stiffness", [&](const YAML::Node& v, const std::string& p) { spec.stiffness_Npm = r.stiffness(v, p); }},
      {"force_scale", opt(spec.force_scale, kForceScale)}};
  std::vector<std::string> allowed = obstacle_keys(spec.type);
  allowed.insert(allowed.begin(), {"type", "x"});
  // A key of another type is a clearer error than "unknown key".
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node key_node = it->first;
    if (!key_node.IsScalar()) continue;
    const std::string key = key_node.Scalar();
    bool is_any = false;
    for (const Reader::Field& f : all) is_any = is_any || key == f.name;
    bool is_allowed = false;
    for (const std::string& a : allowed) is_allowed = is_allowed || key == a;
    if (is_any && !is_allowed) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      r.fail(key_node, path + "." + key, "does not apply to a " + shown_value(type_name) + " obstacle (its keys: " + list + ")");
    }
  }
  std::vector<Reader::Field> fields;
  for (const Reader::Field& f : all)
    for (const std::string& a : allowed)
      if (a == f.name) fields.push_back(f);
  r.read_map(n, path, fields);
  if (spec.force_scale) {
    // The scaled law's stiffer part must still be one the plant step integrates.
    const double k_Npm = *untangle::sim::obstacle_defaults(spec).stiffness_Npm * *spec.force_scale;
    const double k_max = max_contact_stiffness_Npm(planar_legs(s));
    if (k_Npm > k_max)
      r.fail(n["force_scale"], path + ".force_scale",
             num(*spec.force_scale) + " makes the bungee " + num(k_Npm) + " N/m, above the " + num(k_max) +
                 " N/m the plant step integrates");
  }
  s.obstacles.push_back(spec);
}

void read_obstacles(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  if (n.IsNull()) return;  // "obstacles:" with nothing after it: none
  if (!n.IsSequence()) r.fail(n, path, "expected a list of obstacles (- {type: ..., x: ...}), got " + Reader::describe(n));
  std::size_t index = 0;
  for (const YAML::Node& item : n) {
    if (index == kMaxObstacles)
      r.fail(item, path + "[" + std::to_string(index) + "]",
             "more than " + std::to_string(kMaxObstacles) + " obstacles: a scenario holds at most " +
                 std::to_string(kMaxObstacles) + " (each is a field of strands checked at every plant step)");
    read_obstacle(r, s, item, path + "[" + std::to_string(index) + "]");
    ++index;
  }
}

constexpr const char* kLegNames[] = {"FL", "BL", "FR", "BR"};
constexpr const char* kJointNames[] = {"hip", "knee"};

int index_of_name(Reader& r, const YAML::Node& v, const std::string& path, const char* const* names, int count,
                  const std::string& what) {
  const std::string name = r.name(v, path);
  std::string list;
  for (int k = 0; k < count; ++k) {
    if (name == names[k]) return k;
    list += std::string(k == 0 ? "" : ", ") + names[k];
  }
  r.fail(v, path, "unknown " + what + " '" + shown_value(name) + "' (" + list + ")");
}

void read_fault(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  using untangle::sim::FaultKind;
  if (!n.IsMap()) r.fail(n, path, "expected a mapping (e.g. {kind: link_loss, at: 1.0, duration: 0.2}), got " + Reader::describe(n));
  std::string kinds;
  for (int k = 0; k < untangle::sim::kFaultKindCount; ++k)
    kinds += std::string(k == 0 ? "" : ", ") + untangle::sim::fault_kind_name(static_cast<FaultKind>(k));
  const YAML::Node kind_node = n["kind"];
  if (!kind_node) r.fail(n, path, "missing key 'kind' (" + kinds + ")");
  FaultSpec f;
  f.source_line = line_of(n);
  const std::string kind = r.name(kind_node, path + ".kind");
  if (!untangle::sim::fault_kind_from_name(kind, f.kind))
    r.fail(kind_node, path + ".kind", "unknown fault kind '" + shown_value(kind) + "' (" + kinds + ")");
  if (!n["at"]) r.fail(n, path, "missing key 'at' (when it starts, s from the trial's start)");
  const bool sensor = untangle::sim::fault_kind_is_sensor(f.kind);
  if (sensor && (!n["leg"] || !n["joint"]))
    r.fail(n, path, "a " + kind + " fault acts on one joint: give 'leg' (FL, BL, FR, BR) and 'joint' (hip, knee)");
  std::vector<Reader::Field> fields = {
      {"kind", [](const YAML::Node&, const std::string&) {}},
      {"at", [&](const YAML::Node& v, const std::string& p) {
         f.at_s = r.number_in(v, p, {0.0, 600.0, "s", "a fault's start must be in [0, 600] s", false, true});
       }},
      {"duration", [&](const YAML::Node& v, const std::string& p) {
         f.duration_s = r.number_in(v, p, {0.001, 60.0, "s", "a fault lasts [0.001, 60] s (at least one control tick)"});
       }}};
  if (sensor) {
    fields.push_back({"leg", [&](const YAML::Node& v, const std::string& p) { f.leg = index_of_name(r, v, p, kLegNames, 4, "leg"); }});
    fields.push_back(
        {"joint", [&](const YAML::Node& v, const std::string& p) { f.joint = index_of_name(r, v, p, kJointNames, 2, "joint"); }});
  }
  if (f.kind == FaultKind::kCountJump)
    fields.push_back({"counts", [&](const YAML::Node& v, const std::string& p) {
                        const double c = r.number_in(v, p, {1.0, 1.0e6, "counts",
                                                            "a count jump's offset must be in [1, 1e6] counts either way",
                                                            true});
                        if (c != std::floor(c)) r.fail(v, p, "a count jump's offset is a whole number of counts");
                        f.counts = static_cast<int32_t>(c);
                      }});
  r.read_map(n, path, fields);
  s.faults.push_back(f);
}

void read_faults(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  if (n.IsNull()) return;
  if (!n.IsSequence()) r.fail(n, path, "expected a list of faults (- {kind: ..., at: ...}), got " + Reader::describe(n));
  std::size_t index = 0;
  for (const YAML::Node& item : n) {
    if (index == kMaxFaults)
      r.fail(item, path + "[" + std::to_string(index) + "]",
             "more than " + std::to_string(kMaxFaults) + " faults: a scenario holds at most " + std::to_string(kMaxFaults));
    read_fault(r, s, item, path + "[" + std::to_string(index) + "]");
    ++index;
  }
}

/// YAML's tags, shown as written: "tag:yaml.org,2002:str" was "!!str".
std::string tag_as_written(const std::string& tag) {
  const std::string core = "tag:yaml.org,2002:";
  if (tag.rfind(core, 0) == 0) return "!!" + tag.substr(core.size());
  return tag;
}

/// A tag would change what a value is (!!str 5 is a string, !foo anything at
/// all); this reader reads plain values only, so every tag is refused.
/// yaml-cpp gives an untagged node "?" (plain) or "!" (quoted).
void refuse_tags(const Reader& r, const YAML::Node& n, const std::string& path) {
  const std::string& tag = n.Tag();
  if (!tag.empty() && tag != "?" && tag != "!")
    r.fail(n, path, "YAML tag '" + shown_value(tag_as_written(tag)) +
                        "' is not read: write the plain value without a tag (tags are not part of the scenario format)");
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const YAML::Node key = it->first;
      const YAML::Node value = it->second;
      const std::string name = key.IsScalar() ? key.Scalar() : std::string("?");
      const std::string sub = path.empty() ? name : path + "." + name;
      refuse_tags(r, key, sub);
      refuse_tags(r, value, sub);
    }
  } else if (n.IsSequence()) {
    std::size_t i = 0;
    for (const YAML::Node& item : n) refuse_tags(r, item, path + "[" + std::to_string(i++) + "]");
  }
}

/// Where the documents of a YAML text start, from its lines alone: a line
/// beginning "---" (followed by a blank or the line's end) starts a document,
/// one beginning "..." ends the open one, and a line of content (anything but
/// blanks, a comment, or a "%" directive before the first document) starts one
/// when none is open. YAML forbids both markers inside a scalar at the start
/// of a line, so the count is exact without parsing.
struct DocumentScan {
  int second_document_line = 0;  ///< 1-based; 0: at most one document
  int first_content_line = 0;    ///< 1-based; 0: nothing but blanks, comments, directives, markers
};

bool is_marker(const std::string& l, const char* marker) {
  return l.rfind(marker, 0) == 0 && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
}

bool is_content(const std::string& l) {
  const std::size_t k = l.find_first_not_of(" \t\r");
  return k != std::string::npos && l[k] != '#';
}

DocumentScan scan_documents(const std::string& text) {
  DocumentScan scan;
  int line = 1, documents = 0;
  bool open = false;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(start, end - start);
    if (line == 1 && l.rfind("\xEF\xBB\xBF", 0) == 0) l.erase(0, 3);  // a UTF-8 byte order mark
    // A "%" line inside an open document ends it (yaml-cpp then reads no
    // further): a second document, whatever follows.
    const bool directive_in_document = open && !l.empty() && l[0] == '%';
    const bool starts_document = is_marker(l, "---") || directive_in_document ||
                                 (!open && is_content(l) && !is_marker(l, "...") && !(documents == 0 && l[0] == '%'));
    if (starts_document) {
      open = true;
      if (++documents == 2) scan.second_document_line = line;
    } else if (is_marker(l, "...")) {
      open = false;
    }
    const bool content = is_marker(l, "---") ? is_content(l.substr(3)) : (is_content(l) && !is_marker(l, "...") && l[0] != '%');
    if (content && scan.first_content_line == 0) scan.first_content_line = line;
    start = end + 1;
    ++line;
  }
  return scan;
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& file) {
  Scenario s;
  s.file = file;
  s.name = detail::scenario_name_of(file);
  // The documents are counted from the text, and the one document is read
  // with YAML::Load: yaml-cpp 0.7's LoadAll never returns on a stray flow
  // indicator at the top level (a file holding only ",," spins forever;
  // found by fuzz/fuzz_scenario_reader).
  const DocumentScan scan = scan_documents(text);
  if (scan.second_document_line != 0)
    throw ScenarioError(shown_value(file, 1024) + ":" + std::to_string(scan.second_document_line) +
                        ": a second YAML document (after ---): one scenario per file, and this one would be ignored");
  const YAML::Node root = detail::load_yaml_document(text, file);
  if (root.IsNull() && scan.first_content_line != 0)
    throw ScenarioError(shown_value(file, 1024) + ":" + std::to_string(scan.first_content_line) +
                        ": not a scenario: the top level must be a mapping of keys (e.g. gait: {speed: 0.5}), or the "
                        "file empty");
  Reader r(s);
  refuse_tags(r, root, "");
  if (root.IsNull()) {
    check_scenario(s);
    return s;  // an empty file: every default
  }
  try {
    // The robot first, wherever the file puts it: other keys' limits (the
    // stiffest strand the plant integrates) depend on its legs.
    const YAML::Node& top = root;
    if (top.IsMap() && top["robot"]) read_robot(r, s, top["robot"], "robot");
    r.read_map(root, "",
               {{"robot", [](const YAML::Node&, const std::string&) {}},  // read above
                {"controller", [&](const YAML::Node& v, const std::string& p) { read_controller(r, s, v, p); }},
                {"gait", [&](const YAML::Node& v, const std::string& p) { read_gait(r, s, v, p); }},
                {"sensors", [&](const YAML::Node& v, const std::string& p) { read_sensors(r, s, v, p); }},
                {"mismatch", [&](const YAML::Node& v, const std::string& p) { read_mismatch(r, s, v, p); }},
                {"sim", [&](const YAML::Node& v, const std::string& p) { read_sim(r, s, v, p); }},
                {"obstacles", [&](const YAML::Node& v, const std::string& p) { read_obstacles(r, s, v, p); }},
                {"faults", [&](const YAML::Node& v, const std::string& p) { read_faults(r, s, v, p); }}});
  } catch (const YAML::Exception& e) {
    // A conversion yaml-cpp itself refused (should not happen: scalars are read as text).
    throw ScenarioError(shown_value(file, 1024) + ":" + std::to_string(e.mark.is_null() ? 0 : e.mark.line + 1) + ": " +
                        shown_value(e.msg, 200));
  }
  check_scenario(s);
  return s;
}

}  // namespace sim_runner
