// YAML -> Scenario, strictly. yaml-cpp gives every node a mark (0-based line),
// which every message carries (1-based). Scalars are parsed here, not by
// yaml-cpp's as<double>(), which would take "nan", ".inf", "0x10" and quoted
// strings as numbers.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <set>

#include <yaml-cpp/yaml.h>

#include "sim_runner/scenario.hpp"

namespace sim_runner {

namespace detail {
std::string scenario_name_of(const std::string& path);
}  // namespace detail

namespace {

using untangle::sim::ObstacleSpec;
using untangle::sim::ObstacleType;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

int line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

/// Levenshtein distance, for "did you mean" on a misspelt key.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// Plain decimal: [+-] digits [. digits] [(e|E) [+-] digits]. YAML's other
/// spellings of numbers (.inf, .nan, 0x.., 0o..) are refused on purpose.
bool is_decimal(const std::string& s) {
  std::size_t i = 0;
  auto digits = [&]() {
    const std::size_t start = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    return i - start;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t n = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    n += digits();
  }
  if (n == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

bool is_unsigned_integer(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

/// One accepted range of a number, and how to say it.
struct Range {
  double lo;
  double hi;
  bool lo_open;  ///< lo itself is excluded
  const char* unit;
  const char* rule;  ///< what the range means, in words
};

constexpr double kHuge = 1e9;
// The rule texts are part of the messages: "a length must be > 0" etc.
constexpr Range kPositiveLength{0.0, kHuge, true, "m", "is negative or zero: a length must be > 0 m"};
// A net finer than 2 cm is a sheet, not strands: its strand count would grow
// without bound (1e-7 m took gigabytes).
constexpr Range kNetMesh{0.02, 1.0, false, "m", "is out of range: a net's mesh must be in [0.02, 1] m"};
constexpr Range kNonNegativeLength{0.0, kHuge, false, "m", "is negative: a length must be >= 0 m"};
constexpr Range kPositiveStiffness{0.0, kHuge, true, "N/m", "is negative or zero: a stiffness must be > 0 N/m"};
constexpr Range kPositiveForce{0.0, kHuge, true, "N", "is negative or zero: a force must be > 0 N"};
constexpr Range kPositiveDensity{0.0, 200.0, true, "1/m", "is out of range: strands per metre must be in (0, 200]"};
// Nets and tangles are built strand by strand: bound their extent too.
constexpr Range kObstacleExtent{0.0, 20.0, true, "m", "is out of range: an obstacle's length must be in (0, 20] m"};
constexpr Range kAnyPosition{-1e3, 1e3, false, "m", "is out of range: must be within +-1000 m"};

class Reader {
 public:
  explicit Reader(Scenario& s) : s_(s) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path, const std::string& rule) const {
    throw ScenarioError(s_.file + ":" + std::to_string(line_of(at)) + ": " + (path.empty() ? "(top level)" : path) + ": " + rule);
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
    if (n.Tag() == "!" || !is_decimal(text)) fail(n, path, "expected a number, got " + describe(n));
    errno = 0;
    const double v = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(v)) fail(n, path, "\"" + text + "\" is out of the range of a double");
    return v;
  }

  double number_in(const YAML::Node& n, const std::string& path, const Range& r) const {
    const double v = number(n, path);
    const bool low = r.lo_open ? !(v > r.lo) : !(v >= r.lo);
    if (low || v > r.hi) fail(n, path, num(v) + " " + r.unit + " " + r.rule);
    return v;
  }

  uint64_t unsigned_integer(const YAML::Node& n, const std::string& path, uint64_t lo, uint64_t hi) const {
    if (!n.IsScalar() || n.Tag() == "!" || !is_unsigned_integer(n.Scalar()))
      fail(n, path, "expected a whole number >= 0, got " + describe(n));
    errno = 0;
    const unsigned long long v = std::strtoull(n.Scalar().c_str(), nullptr, 10);
    if (errno == ERANGE || v < lo || v > hi)
      fail(n, path, n.Scalar() + " is out of range: must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<uint64_t>(v);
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
    if (n.Tag() == "!") return "the string \"" + n.Scalar() + "\"";
    return "\"" + n.Scalar() + "\"";
  }

 private:
  static std::string unknown_key_rule(const std::string& name, const std::vector<Field>& fields) {
    std::string best;
    std::size_t best_d = 3;  // suggest only close spellings
    std::string known;
    for (const Field& f : fields) {
      known += known.empty() ? "" : ", ";
      known += f.name;
      const std::size_t d = edit_distance(name, f.name);
      if (d < best_d) {
        best_d = d;
        best = f.name;
      }
    }
    std::string rule = "unknown key";
    if (!best.empty()) rule += " (did you mean '" + best + "'?)";
    return rule + "; known keys: " + known;
  }

  Scenario& s_;
};

// ---- one function per section

void read_controller(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  ControllerSettings& c = s.controller;
  auto in = [&r](double& target, Range range) {
    return [&r, &target, range](const YAML::Node& v, const std::string& p) { target = r.number_in(v, p, range); };
  };
  // Ranges: what the joints and the detector can physically mean (speed and
  // torque limits of DESIGN.md section 2), not tuning advice.
  r.read_map(n, path,
             {{"strategy",
               [&](const YAML::Node& v, const std::string& p) {
                 const std::string name = r.name(v, p);
                 if (!parse_strategy(name, c.strategy))
                   r.fail(v, p, "unknown strategy '" + name + "' (ours, default, high_step, knee_forward, always_retract)");
               }},
              {"retract_vel", in(c.retract_vel_radps, {0.0, 37.7, true, "rad/s", "is out of range: must be in (0, 37.7] rad/s (the hip speed limit)"})},
              {"tau_push", in(c.tau_push_Nm, {0.0, 32.0, false, "N m", "is out of range: must be in [0, 32] N m (the knee torque limit)"})},
              {"tau_contact_start", in(c.tau_contact_start_Nm, {0.0, 100.0, true, "N m", "is out of range: must be in (0, 100] N m"})},
              {"tau_contact_end", in(c.tau_contact_end_Nm, {0.0, 100.0, true, "N m", "is out of range: must be in (0, 100] N m"})},
              {"min_switch", in(c.min_switch_s, {0.0, 10.0, false, "s", "is out of range: must be in [0, 10] s"})},
              {"t_down", in(c.t_down_s, {0.0, 10.0, false, "s", "is out of range: must be in [0, 10] s"})},
              {"t_up", in(c.t_up_s, {0.0, 1.0, false, "s", "is out of range: must be in [0, 1] s"})},
              {"observer_gain", in(c.observer_gain_per_s, {0.0, 1e4, true, "1/s", "is out of range: must be > 0 1/s"})},
              {"reset_window", in(c.reset_window_s, {0.0, 10.0, false, "s", "is out of range: must be in [0, 10] s"})},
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
                   r.fail(v, p, "unknown board build '" + name + "' (float, q20)");
                 c.fixed_point_board = name == "q20";
               }},
              {"level3", [&](const YAML::Node& v, const std::string& p) { c.level3 = r.flag(v, p); }},
              {"level3_clearance", in(c.level3_clearance_m, {0.0, 0.3, true, "m", "is out of range: must be in (0, 0.3] m"})},
              {"level3_speed_factor", in(c.level3_speed_factor, {0.0, 1.0, true, "", "is out of range: must be in (0, 1]"})}});
}

void read_gait(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  untangle::sim::GaitParams& g = s.gait;
  auto in = [&r](double& target, Range range) {
    return [&r, &target, range](const YAML::Node& v, const std::string& p) { target = r.number_in(v, p, range); };
  };
  // Single-key ranges here; feasibility (period vs joint speed, whole ticks,
  // reach) is sim_plant's validate_gait, in check_scenario.
  r.read_map(n, path,
             {{"period", in(g.period_s, {0.0, 10.0, true, "s", "is out of range: must be in (0, 10] s"})},
              {"duty", in(g.duty, {0.0, 1.0, true, "", "is out of range: must be in (0, 1)"})},
              {"speed", in(g.speed_mps, {-2.0, 2.0, false, "m/s", "is out of range: |speed| must be <= 2 m/s"})},
              {"body_height", in(g.body_height_m, kPositiveLength)},
              {"ground_clearance", in(g.ground_clearance_m, kPositiveLength)}});
  if (!(g.duty < 1.0)) r.fail(n["duty"], path + ".duty", num(g.duty) + " is out of range: must be in (0, 1)");
}

void read_sensors(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  SensorSettings& c = s.sensors;
  r.read_map(n, path,
             {{"encoder_bits",
               [&](const YAML::Node& v, const std::string& p) {
                 c.encoder_bits = static_cast<int>(r.unsigned_integer(v, p, 8, 24));
               }},
              {"current_noise", [&](const YAML::Node& v, const std::string& p) {
                 c.current_noise_A = r.number_in(v, p, {0.0, 10.0, false, "A", "is out of range: must be in [0, 10] A"});
               }}});
}

void read_sim(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  SimSettings& c = s.sim;
  r.read_map(n, path,
             {{"duration",
               [&](const YAML::Node& v, const std::string& p) {
                 c.duration_s = r.number_in(v, p, {0.0, 3600.0, true, "s", "is out of range: must be in (0, 3600] s"});
               }},
              {"seed", [&](const YAML::Node& v, const std::string& p) { c.seed = r.unsigned_integer(v, p, 0, UINT64_MAX); }},
              {"course_length", [&](const YAML::Node& v, const std::string& p) {
                 c.course_length_m = r.number_in(v, p, {-1e3, 1e3, false, "m", "is out of range: must be within +-1000 m"});
                 if (c.course_length_m == 0.0) r.fail(v, p, "0 m: a course must have a length");
               }}});
}

/// The keys each obstacle type takes (besides type and x), DESIGN.md section 5.
std::vector<std::string> obstacle_keys(ObstacleType t) {
  switch (t) {
    case ObstacleType::kBungee:
    case ObstacleType::kSoftBungee: return {"height", "stiffness"};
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
// built yet); the list is DESIGN.md section 5's.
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
           "unknown obstacle type '" + type_name + "' (bungee, soft_bungee, rope, rigid, wire, net, vines)");
  if (!n["x"]) r.fail(n, path, "missing key 'x' (position along the aisle, m)");

  auto opt = [&r](std::optional<double>& target, Range range) {
    return [&r, &target, range](const YAML::Node& v, const std::string& p) { target = r.number_in(v, p, range); };
  };
  // Every key any type takes; the type's own list filters them below.
  const std::vector<Reader::Field> all = {
      {"type", [](const YAML::Node&, const std::string&) {}},
      {"x", [&](const YAML::Node& v, const std::string& p) { spec.x_m = r.number_in(v, p, kAnyPosition); }},
      {"height", opt(spec.height_m, kPositiveLength)},
      {"length", opt(spec.length_m, kObstacleExtent)},
      {"depth", opt(spec.depth_m, kPositiveLength)},
      {"density", opt(spec.density_per_m, kPositiveDensity)},
      {"mesh", opt(spec.mesh_m, kNetMesh)},
      {"slack", opt(spec.slack_m, kNonNegativeLength)},
      {"break_force", opt(spec.break_force_N, kPositiveForce)},
      {"stiffness", opt(spec.stiffness_Npm, kPositiveStiffness)}};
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
      r.fail(key_node, path + "." + key, "does not apply to a " + type_name + " obstacle (its keys: " + list + ")");
    }
  }
  std::vector<Reader::Field> fields;
  for (const Reader::Field& f : all)
    for (const std::string& a : allowed)
      if (a == f.name) fields.push_back(f);
  r.read_map(n, path, fields);
  s.obstacles.push_back(spec);
}

void read_obstacles(Reader& r, Scenario& s, const YAML::Node& n, const std::string& path) {
  if (n.IsNull()) return;  // "obstacles:" with nothing after it: none
  if (!n.IsSequence()) r.fail(n, path, "expected a list of obstacles (- {type: ..., x: ...}), got " + Reader::describe(n));
  std::size_t index = 0;
  for (const YAML::Node& item : n) {
    read_obstacle(r, s, item, path + "[" + std::to_string(index) + "]");
    ++index;
  }
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& file) {
  Scenario s;
  s.file = file;
  s.name = detail::scenario_name_of(file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // e.msg is yaml-cpp's text without its own "yaml-cpp: error at line" prefix.
    throw ScenarioError(file + ":" + std::to_string(e.mark.is_null() ? 0 : e.mark.line + 1) + ": YAML syntax: " + e.msg);
  }
  if (root.IsNull()) {
    check_scenario(s);
    return s;  // an empty file: every default
  }
  Reader r(s);
  try {
    r.read_map(root, "",
               {{"robot",
                 [&](const YAML::Node& v, const std::string& p) {
                   s.robot = r.name(v, p);
                   if (s.robot != "spirit40") r.fail(v, p, "unknown robot '" + s.robot + "' (only spirit40)");
                 }},
                {"controller", [&](const YAML::Node& v, const std::string& p) { read_controller(r, s, v, p); }},
                {"gait", [&](const YAML::Node& v, const std::string& p) { read_gait(r, s, v, p); }},
                {"sensors", [&](const YAML::Node& v, const std::string& p) { read_sensors(r, s, v, p); }},
                {"sim", [&](const YAML::Node& v, const std::string& p) { read_sim(r, s, v, p); }},
                {"obstacles", [&](const YAML::Node& v, const std::string& p) { read_obstacles(r, s, v, p); }}});
  } catch (const YAML::Exception& e) {
    // A conversion yaml-cpp itself refused (should not happen: scalars are read as text).
    throw ScenarioError(file + ":" + std::to_string(e.mark.is_null() ? 0 : e.mark.line + 1) + ": " + e.msg);
  }
  check_scenario(s);
  return s;
}

}  // namespace sim_runner
