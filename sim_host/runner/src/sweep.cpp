// Sweep files -> checked points (sweep.hpp). The base scenario's YAML tree is
// edited with yaml-cpp, emitted, and read by parse_scenario: the sweep knows no
// scenario key itself, so the schema stays in one place (scenario_reader.cpp).
#include "sim_runner/sweep.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "hal/version.hpp"

#include "sim_runner/simulation_setup.hpp"

namespace sim_runner {

namespace detail {
std::string scenario_name_of(const std::string& path);
YAML::Node load_yaml_document(const std::string& text, const std::string& file);  // scenario_reader.cpp
}  // namespace detail

namespace {

int line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

// ---------------------------------------------------------------- key paths

struct PathStep {
  std::string name;  ///< a mapping key
  std::vector<std::size_t> indices;  ///< then list indices, in order ("a[0][1]")
};

bool is_name_char(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; }

/// "obstacles[0].height" -> {obstacles [0]}, {height}. Throws std::invalid_argument.
std::vector<PathStep> parse_key_path(const std::string& path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  const std::string rule = "not a key path (names joined by '.', list entries as [i], e.g. obstacles[0].height)";
  while (true) {
    PathStep step;
    while (i < path.size() && is_name_char(path[i])) step.name += path[i++];
    if (step.name.empty()) throw std::invalid_argument(rule);
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      const std::string digits = close == std::string::npos ? "" : path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
        throw std::invalid_argument(rule);
      step.indices.push_back(static_cast<std::size_t>(std::strtoul(digits.c_str(), nullptr, 10)));
      i = close + 1;
    }
    steps.push_back(step);
    if (i == path.size()) return steps;
    if (path[i] != '.') throw std::invalid_argument(rule);
    ++i;
  }
}

/// The value of `key` in mapping `map`, without creating it; an undefined node if absent.
YAML::Node find_key(const YAML::Node& map, const std::string& key) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node k = it->first;
    if (k.IsScalar() && k.Scalar() == key) return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

/// Writes `value` (a plain scalar) at `path` in `root`, in place.
void set_value(YAML::Node root, const std::string& path, const std::string& value) {
  std::vector<PathStep> steps;
  try {
    steps = parse_key_path(path);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(path + ": " + e.what());
  }
  YAML::Node cur = root;  // a handle: reset() moves it, assignment writes through it
  std::string walked;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const PathStep& step = steps[s];
    const bool last = s + 1 == steps.size();
    if (cur.IsNull()) cur = YAML::Node(YAML::NodeType::Map);  // "sim:" with nothing after it
    if (!cur.IsMap())
      throw ScenarioError(path + ": " + (walked.empty() ? std::string("the scenario") : walked) +
                          " is not a mapping in the base scenario: the path cannot go on to '" + step.name + "'");
    walked += (walked.empty() ? "" : ".") + step.name;
    YAML::Node child = find_key(cur, step.name);
    if (!child.IsDefined()) {
      if (!step.indices.empty())
        throw ScenarioError(path + ": the base scenario has no " + walked +
                            " list: an axis sets the values of list entries that exist, it does not add entries");
      if (last) {
        cur[step.name] = YAML::Node(value);
        return;
      }
      cur[step.name] = YAML::Node(YAML::NodeType::Map);
      child = find_key(cur, step.name);
    }
    cur.reset(child);
    for (std::size_t index : step.indices) {
      if (!cur.IsSequence() || index >= cur.size()) {
        const std::size_t n = cur.IsSequence() ? cur.size() : 0;
        throw ScenarioError(path + ": the base scenario's " + walked + " has " + std::to_string(n) + " entr" +
                            (n == 1 ? "y" : "ies") + (n == 0 ? "" : " (indices 0 to " + std::to_string(n - 1) + ")") +
                            ": an axis sets the values of list entries that exist, it does not add entries");
      }
      walked += "[" + std::to_string(index) + "]";
      YAML::Node item = cur[index];
      cur.reset(item);
    }
    if (last) {
      if (cur.IsMap() || cur.IsSequence())
        throw ScenarioError(path + ": is a " + std::string(cur.IsMap() ? "mapping" : "list") +
                            " in the base scenario, not a value: address one of its keys");
      cur = YAML::Node(value);
    }
  }
}

// ---------------------------------------------------------------- emitting

/// Emits the tree as read: quoted scalars stay quoted (the reader refuses a
/// quoted number), flow collections stay flow.
void emit(YAML::Emitter& e, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: e << YAML::Null; return;
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!") {
        e << YAML::DoubleQuoted << n.Scalar();
      } else {
        e << n.Scalar();
      }
      return;
    case YAML::NodeType::Sequence:
      e << (n.Style() == YAML::EmitterStyle::Flow ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
      for (const YAML::Node& item : n) emit(e, item);
      e << YAML::EndSeq;
      return;
    case YAML::NodeType::Map:
      e << (n.Style() == YAML::EmitterStyle::Flow ? YAML::Flow : YAML::Block) << YAML::BeginMap;
      for (auto it = n.begin(); it != n.end(); ++it) {
        e << YAML::Key;
        emit(e, it->first);
        e << YAML::Value;
        emit(e, it->second);
      }
      e << YAML::EndMap;
      return;
  }
}

std::string emitted(const YAML::Node& root) {
  YAML::Emitter e;
  emit(e, root);
  if (!e.good()) throw std::logic_error("sweep: the YAML emitter failed: " + e.GetLastError());
  return std::string(e.c_str()) + "\n";
}

// ---------------------------------------------------------------- the sweep file

class SweepReader {
 public:
  SweepReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& rule) const {
    throw ScenarioError(shown_value(file_, 1024) + ":" + std::to_string(line_of(at)) + ": " +
                        (key.empty() ? std::string("(top level)") : shown_value(key)) + ": " + rule);
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Tag() == "!" || !is_plain_decimal(n.Scalar())) fail(n, key, "expected a number, got " + describe(n));
    const double v = std::strtod(n.Scalar().c_str(), nullptr);
    if (!std::isfinite(v)) fail(n, key, "out of the range of a double");
    return v;
  }

  uint64_t whole(const YAML::Node& n, const std::string& key, uint64_t lo, uint64_t hi) const {
    const bool digits = n.IsScalar() && n.Tag() != "!" && !n.Scalar().empty() &&
                        n.Scalar().find_first_not_of("0123456789") == std::string::npos;
    if (!digits) fail(n, key, "expected a whole number >= 0, got " + describe(n));
    errno = 0;
    const unsigned long long v = std::strtoull(n.Scalar().c_str(), nullptr, 10);
    if (errno == ERANGE || v < lo || v > hi)
      fail(n, key, shown_value(n.Scalar()) + " is out of range: must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<uint64_t>(v);
  }

  /// A mapping whose keys are all in `known` and unique (yaml-cpp keeps duplicates).
  void check_map(const YAML::Node& n, const std::string& key, const std::vector<std::string>& known) const {
    if (!n.IsMap()) fail(n, key, "expected a mapping (key: value), got " + describe(n));
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const YAML::Node k = it->first;
      const std::string name = k.IsScalar() ? k.Scalar() : "?";
      const std::string path = key.empty() ? name : key + "." + name;
      if (!seen.insert(name).second) fail(k, path, "duplicate key");
      if (known.empty()) continue;
      bool ok = false;
      std::string list;
      for (const std::string& w : known) {
        ok = ok || w == name;
        list += (list.empty() ? "" : ", ") + w;
      }
      if (!ok) fail(k, path, "unknown key; a sweep's keys: " + list);
    }
  }

  static std::string describe(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing (null)";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "\"" + shown_value(n.Scalar()) + "\"";
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string read_text(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ScenarioError(shown_value(path, 1024) + ": is a directory, not " + what + " (a YAML file)");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ScenarioError(shown_value(path, 1024) + ": cannot read " + what + ": " +
                        (errno != 0 ? std::strerror(errno) : "cannot open it"));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A grid axis: a list of plain values, or a range {from, to, step}
/// (`section`: where the file names it, "axes" or "linked").
SweepAxis read_axis(const SweepReader& r, const YAML::Node& key, const YAML::Node& value, const std::string& section = "axes") {
  SweepAxis axis;
  axis.key = key.Scalar();
  axis.line = line_of(key);
  const std::string where = section + "." + axis.key;
  if (value.IsSequence()) {
    if (value.size() == 0) r.fail(value, where, "an empty list: an axis needs at least one value");
    std::set<std::string> seen;
    for (const YAML::Node& v : value) {
      if (!v.IsScalar() || v.Scalar().empty()) r.fail(v, where, "expected a plain value (number, name, true/false), got " + SweepReader::describe(v));
      // Numbers in one form, so the CSV and the scenario agree on the text.
      const std::string text = (v.Tag() != "!" && is_plain_decimal(v.Scalar())) ? shortest_number(r.number(v, where)) : v.Scalar();
      if (section == "axes" && !seen.insert(text).second) r.fail(v, where, "the value " + shown_value(text) + " is listed twice");
      axis.values.push_back(text);
    }
    return axis;
  }
  if (value.IsMap()) {
    r.check_map(value, where, {"from", "to", "step"});
    for (const char* k : {"from", "to", "step"})
      if (!find_key(value, k).IsDefined()) r.fail(value, where, std::string("a range needs from, to and step (missing ") + k + ")");
    const double from = r.number(find_key(value, "from"), where + ".from");
    const double to = r.number(find_key(value, "to"), where + ".to");
    const double step = r.number(find_key(value, "step"), where + ".step");
    try {
      for (double v : range_values(from, to, step, kMaxSweepPoints)) axis.values.push_back(shortest_number(v));
    } catch (const std::invalid_argument& e) {
      r.fail(value, where, e.what());
    }
    // The same rule as a list's: no value twice (range_values refuses a step
    // below its rounding; this keeps the rule whatever it does).
    std::set<std::string> seen;
    for (const std::string& v : axis.values)
      if (!seen.insert(v).second) r.fail(value, where, "the range gives the value " + shown_value(v) + " twice");
    return axis;
  }
  r.fail(value, where, "expected a list of values or a range {from, to, step}, got " + SweepReader::describe(value));
}

/// Strips the reader's "<file>:<line>: " so a point's message names the sweep, not emitted lines.
std::string without_location(const std::string& message, const std::string& file) {
  const std::string prefix = shown_value(file, 1024) + ":";
  if (message.rfind(prefix, 0) != 0) return message;
  std::size_t i = prefix.size();
  while (i < message.size() && message[i] >= '0' && message[i] <= '9') ++i;
  if (message.compare(i, 2, ": ") == 0) i += 2;
  return message.substr(i);
}

uint64_t fnv1a(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

std::string shortest_number(double v) {
  char buf[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::vector<double> range_values(double from, double to, double step, std::size_t max_count) {
  if (step == 0.0) throw std::invalid_argument("a step of 0 never reaches 'to'");
  const double spans = (to - from) / step;
  if (spans < -1e-9) throw std::invalid_argument("the step points away from 'to' (from " + shortest_number(from) + " to " +
                                                 shortest_number(to) + " needs a step of the other sign)");
  // 1e-9 of a step absorbs the division's rounding either way: (0.26 - 0.05) / 0.01 is 20.999999999999996.
  const double whole = std::floor(spans + 1e-9);
  if (whole + 1.0 > static_cast<double>(max_count))
    throw std::invalid_argument("more than " + std::to_string(max_count) + " values");
  const std::size_t n = static_cast<std::size_t>(whole) + 1;
  std::vector<double> values;
  for (std::size_t i = 0; i < n; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", from + static_cast<double>(i) * step);
    const double v = std::strtod(buf, nullptr);
    // Two steps that round to one printed value would run one point twice.
    if (!values.empty() && v == values.back())
      throw std::invalid_argument("the step " + shortest_number(step) + " is below the values' resolution (12 significant "
                                  "digits): " + shortest_number(values.back()) + " would be given twice");
    values.push_back(v);
  }
  return values;
}

std::string scenario_with_value(const std::string& yaml, const std::string& key_path, const std::string& value) {
  YAML::Node root = YAML::Load(yaml);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  set_value(root, key_path, value);
  return emitted(root);
}

Scenario Sweep::scenario(std::size_t point) const {
  return parse_scenario(points.at(point).yaml, base_file.empty() ? file : base_file);
}

std::string Sweep::values_text(std::size_t point) const {
  std::string t;
  for (std::size_t a = 0; a < axes.size(); ++a)
    t += (a == 0 ? "" : ", ") + axes[a].key + " = " + points.at(point).values[a];
  return t;
}

Sweep load_sweep(const std::string& path, const SweepOverrides& overrides) {
  return parse_sweep(read_text(path, "the sweep file"), path, overrides);
}

namespace {

/// The base scenario's tree: a file (relative to the sweep file) or an inline mapping.
YAML::Node base_tree(const SweepReader& r, const YAML::Node& node, Sweep& sweep) {
  if (node.IsScalar() && !node.Scalar().empty()) {
    const std::string given = node.Scalar();
    sweep.base_file = (!given.empty() && given[0] == '/') ? given : directory_of(r.file()) + given;
    // The base must read on its own: its own errors point at its own lines.
    try {
      load_scenario(sweep.base_file);
    } catch (const ScenarioError& e) {
      r.fail(node, "scenario", e.what());
    }
    YAML::Node tree = YAML::Load(read_text(sweep.base_file, "the base scenario"));
    return tree.IsNull() ? YAML::Node(YAML::NodeType::Map) : tree;
  }
  if (node.IsMap()) {
    YAML::Node tree = YAML::Clone(node);
    try {
      parse_scenario(emitted(tree), r.file());
    } catch (const ScenarioError& e) {
      r.fail(node, "scenario", without_location(e.what(), r.file()));
    }
    return tree;
  }
  r.fail(node, "scenario", "expected the base scenario's path or an inline scenario mapping, got " + SweepReader::describe(node));
}

void read_samples(const SweepReader& r, const YAML::Node& n, Sweep& sweep, uint64_t& sample_seed) {
  r.check_map(n, "samples", {"count", "seed", "keys"});
  const YAML::Node count = find_key(n, "count");
  const YAML::Node keys = find_key(n, "keys");
  if (!count.IsDefined()) r.fail(n, "samples", "missing key 'count' (how many random points)");
  if (!keys.IsDefined()) r.fail(n, "samples", "missing key 'keys' (key: [lo, hi] for each sampled key)");
  sweep.samples = static_cast<std::size_t>(r.whole(count, "samples.count", 1, kMaxSweepPoints));
  const YAML::Node seed = find_key(n, "seed");
  sample_seed = seed.IsDefined() ? r.whole(seed, "samples.seed", 0, UINT64_MAX) : 1;
  r.check_map(keys, "samples.keys", {});
  if (keys.size() == 0) r.fail(keys, "samples.keys", "no keys: give key: [lo, hi] for each sampled key");
  for (auto it = keys.begin(); it != keys.end(); ++it) {
    const YAML::Node k = it->first;
    const YAML::Node v = it->second;
    const std::string where = "samples.keys." + k.Scalar();
    if (!v.IsSequence() || v.size() != 2) r.fail(v, where, "expected [lo, hi], got " + SweepReader::describe(v));
    SweepAxis axis;
    axis.key = k.Scalar();
    axis.line = line_of(k);
    axis.sampled = true;
    axis.lo = r.number(v[0], where);
    axis.hi = r.number(v[1], where);
    if (!(axis.lo < axis.hi)) r.fail(v, where, "lo must be below hi");
    for (const SweepAxis& a : sweep.axes)
      if (a.key == axis.key) r.fail(k, where, "also an axis: a key is either a grid axis or sampled");
    sweep.axes.push_back(axis);
  }
}

/// u in [0, 1) for sample j, key m.
double sample_unit(uint64_t seed, std::size_t j, std::size_t m, std::size_t keys) {
  const uint64_t bits = seeded_value(seed, static_cast<uint64_t>(j) * keys + m);
  return static_cast<double>(bits >> 11) * (1.0 / 9007199254740992.0);  // 53 bits
}

/// `linked:` keys -> equally long lists: one grid dimension whose i-th point
/// sets every linked key to its i-th value (variants that are not a product,
/// as an ablation's "each part off in turn"). Appended after the axes.
void read_linked(const SweepReader& r, const YAML::Node& n, Sweep& sweep) {
  r.check_map(n, "linked", {});
  if (n.size() == 0) r.fail(n, "linked", "no keys: give key: [values], every list as long");
  std::size_t count = 0;
  for (auto it = n.begin(); it != n.end(); ++it) {
    SweepAxis axis = read_axis(r, it->first, it->second, "linked");
    if (!it->second.IsSequence()) r.fail(it->second, "linked." + axis.key, "expected a list of values (a linked key has no range)");
    axis.linked = true;
    for (const SweepAxis& a : sweep.axes)
      if (a.key == axis.key) r.fail(it->first, "linked." + axis.key, "also an axis: a key is either a grid axis or linked");
    if (count != 0 && axis.values.size() != count)
      r.fail(it->second, "linked." + axis.key,
             std::to_string(axis.values.size()) + " values where the first linked key has " + std::to_string(count) +
                 ": every linked list must be as long");
    count = axis.values.size();
    sweep.axes.push_back(axis);
  }
  if (sweep.grid_points > kMaxSweepPoints / count)
    r.fail(n, "linked", "the grid has more than " + std::to_string(kMaxSweepPoints) + " points");
  sweep.grid_points *= count;
}

/// A key the scenario has no such key for is the sweep file's error, on the axis' line.
void check_key_exists(const SweepReader& r, const YAML::Node& base, const SweepAxis& axis, const std::string& value,
                      const std::string& scenario_file) {
  YAML::Node tree = YAML::Clone(base);
  const std::string where = (axis.sampled ? "samples.keys." : axis.linked ? "linked." : "axes.") + axis.key;
  const std::string file_line = shown_value(r.file(), 1024) + ":" + std::to_string(axis.line) + ": " + shown_value(where) + ": ";
  try {
    set_value(tree, axis.key, value);
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    const std::string own = axis.key + ": ";  // set_value's messages start with the path, which file_line names
    throw ScenarioError(file_line + (m.rfind(own, 0) == 0 ? m.substr(own.size()) : m));
  }
  try {
    parse_scenario(emitted(tree), scenario_file);
  } catch (const ScenarioError& e) {
    const std::string m = without_location(e.what(), scenario_file);
    // The reader names the key it could not place; a prefix of the axis' path.
    const std::size_t colon = m.find(": ");
    const std::string key = colon == std::string::npos ? "" : m.substr(0, colon);
    const std::string rule = colon == std::string::npos ? m : m.substr(colon + 2);
    const bool unknown = rule.rfind("unknown key", 0) == 0 || rule.rfind("does not apply", 0) == 0;
    if (unknown && axis.key.compare(0, key.size(), key) == 0)
      throw ScenarioError(file_line + "not a key of the scenario: " + key + ": " + rule);
  }
}

}  // namespace

Sweep parse_sweep(const std::string& text, const std::string& file, const SweepOverrides& overrides) {
  Sweep sweep;
  sweep.file = file;
  sweep.name = detail::scenario_name_of(file);
  SweepReader r(file);
  const YAML::Node root = detail::load_yaml_document(text, file);
  r.check_map(root, "", {"name", "scenario", "trials", "seed", "axes", "linked", "samples"});
  if (const YAML::Node n = find_key(root, "name"); n.IsDefined()) {
    const bool ok = n.IsScalar() && !n.Scalar().empty() && n.Scalar().find_first_not_of(
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") == std::string::npos && n.Scalar()[0] != '.';
    if (!ok) r.fail(n, "name", "expected a plain name (letters, digits, _ - .; it names the output directory), got " + SweepReader::describe(n));
    sweep.name = n.Scalar();
  }
  const YAML::Node scenario_node = find_key(root, "scenario");
  if (!scenario_node.IsDefined()) r.fail(root, "scenario", "missing: the base scenario (a path relative to the sweep file, or an inline mapping)");
  if (const YAML::Node n = find_key(root, "trials"); n.IsDefined())
    sweep.trials = static_cast<int>(r.whole(n, "trials", 1, kMaxSweepTrials));
  if (const YAML::Node n = find_key(root, "seed"); n.IsDefined()) sweep.seed = r.whole(n, "seed", 0, UINT64_MAX);
  if (overrides.trials) sweep.trials = *overrides.trials;
  if (overrides.seed) sweep.seed = overrides.seed;

  const YAML::Node axes = find_key(root, "axes");
  const YAML::Node linked = find_key(root, "linked");
  const YAML::Node samples = find_key(root, "samples");
  if (!axes.IsDefined() && !linked.IsDefined() && !samples.IsDefined())
    r.fail(root, "axes", "missing: a sweep needs axes, linked keys, samples, or some of them");
  if (axes.IsDefined()) {
    r.check_map(axes, "axes", {});
    if (axes.size() == 0) r.fail(axes, "axes", "no axes: give key: [values] or key: {from, to, step}");
    for (auto it = axes.begin(); it != axes.end(); ++it) {
      sweep.axes.push_back(read_axis(r, it->first, it->second));
      const std::size_t n = sweep.axes.back().values.size();
      if (sweep.grid_points > kMaxSweepPoints / n)
        r.fail(it->first, "axes", "the grid has more than " + std::to_string(kMaxSweepPoints) + " points");
      sweep.grid_points *= n;
    }
  }
  if (linked.IsDefined()) read_linked(r, linked, sweep);
  uint64_t sample_seed = 1;
  if (samples.IsDefined()) read_samples(r, samples, sweep, sample_seed);
  const std::size_t per_grid = sweep.samples == 0 ? 1 : sweep.samples;
  if (sweep.grid_points > kMaxSweepPoints / per_grid)
    r.fail(root, "samples", "grid points x samples is more than " + std::to_string(kMaxSweepPoints) + " points");
  const std::size_t point_count = sweep.grid_points * per_grid;
  if (point_count > kMaxSweepJobs / static_cast<std::size_t>(sweep.trials))
    r.fail(root, "trials", std::to_string(point_count) + " points x " + std::to_string(sweep.trials) + " trials is more than " +
                               std::to_string(kMaxSweepJobs) + " trials in one sweep");

  const YAML::Node base = base_tree(r, scenario_node, sweep);
  const std::string scenario_file = sweep.base_file.empty() ? file : sweep.base_file;
  for (const SweepAxis& a : sweep.axes)
    check_key_exists(r, base, a, a.sampled ? shortest_number(a.lo) : a.values.front(), scenario_file);

  std::vector<std::size_t> sampled;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a)
    if (sweep.axes[a].sampled) sampled.push_back(a);
  // The build is part of the identity: shards of different sim_host versions never merge.
  std::string canon = "untangle.sim_host.sweep 1\n" + std::string(UNTANGLE_VERSION_STRING) + "\n" + sweep.name + "\n" + std::to_string(sweep.trials) + "\n" +
                      (sweep.seed ? std::to_string(*sweep.seed) : std::string("-")) + "\n";
  for (const SweepAxis& a : sweep.axes) canon += a.key + "\n";
  for (std::size_t p = 0; p < point_count; ++p) {
    SweepPoint point;
    point.values.resize(sweep.axes.size());
    // Grid index: the first axis varies slowest.
    std::size_t g = p / per_grid;
    for (std::size_t a = sweep.axes.size(); a-- > 0;) {
      const SweepAxis& axis = sweep.axes[a];
      if (axis.sampled) continue;
      // The linked keys are one dimension: the first of them takes the index for all.
      if (axis.linked && a > 0 && sweep.axes[a - 1].linked) continue;
      const std::size_t i = g % axis.values.size();
      for (std::size_t b = a; b < sweep.axes.size() && (b == a || (axis.linked && sweep.axes[b].linked)); ++b)
        point.values[b] = sweep.axes[b].values[i];
      g /= axis.values.size();
    }
    for (std::size_t m = 0; m < sampled.size(); ++m) {
      const SweepAxis& axis = sweep.axes[sampled[m]];
      const double u = sample_unit(sample_seed, p % per_grid, m, sampled.size());
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", axis.lo + u * (axis.hi - axis.lo));
      point.values[sampled[m]] = shortest_number(std::strtod(buf, nullptr));
    }
    YAML::Node tree = YAML::Clone(base);
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) set_value(tree, sweep.axes[a].key, point.values[a]);
    point.yaml = emitted(tree);
    canon += point.values.empty() ? "" : point.values.front();
    for (std::size_t a = 1; a < point.values.size(); ++a) canon += "\x1f" + point.values[a];
    canon += "\n" + point.yaml + "\x1e";
    sweep.points.push_back(std::move(point));
    try {
      const Scenario s = sweep.scenario(p);
      check_runnable(s);
      const uint64_t seed = sweep.seed.value_or(s.sim.seed);
      if (seed > UINT64_MAX - static_cast<uint64_t>(sweep.trials - 1))
        throw ScenarioError("sim.seed: " + std::to_string(seed) + " would wrap: trial k runs seed + k, with " +
                            std::to_string(sweep.trials) + " trials");
      sweep.points.back().base_seed = seed;
    } catch (const ScenarioError& e) {
      throw ScenarioError(shown_value(file, 1024) + ": point " + std::to_string(p) + " (" + sweep.values_text(p) +
                          "): " + without_location(e.what(), scenario_file));
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(canon)));
  sweep.identity = hex;
  return sweep;
}

}  // namespace sim_runner
