#include "strict_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "robots/key_text.hpp"
#include "robots/robot_file.hpp"

namespace untangle {
namespace robots {
namespace detail {

namespace {

std::string describe(const YAML::Node& n) {
  if (n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  std::string s = n.Scalar();
  if (s.size() > 40) s = s.substr(0, 40) + "...";
  return "\"" + s + "\"";
}

std::string unknown_key_rule(const std::string& name, const std::vector<StrictYaml::Field>& fields) {
  std::vector<std::string> known;
  for (const StrictYaml::Field& f : fields) known.push_back(f.name);
  return robots::unknown_key_rule(name, known);
}

}  // namespace

std::string num(double v) { return untangle::robots::message_number(v); }

int line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

/// YAML::Load reads the first document and drops the rest without a word: a
/// document marker after content ("---" or "..." at a line's start) is refused.
void StrictYaml::refuse_second_document(const std::string& text) const {
  bool content = false;
  int line = 1;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string row = text.substr(start, end - start);
    const bool marker = (row.rfind("---", 0) == 0 || row.rfind("...", 0) == 0) &&
                        (row.size() == 3 || row[3] == ' ' || row[3] == '\t' || row[3] == '\r');
    if (marker && content)
      throw RobotFileError(file_ + ":" + std::to_string(line) +
                           ": (file): a second YAML document: a robot file is one");
    const std::size_t first = row.find_first_not_of(" \t\r");
    if (!marker && first != std::string::npos && row[first] != '#') content = true;
    start = end + 1;
    ++line;
  }
}

YAML::Node StrictYaml::load() const {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file_, ec))
    throw RobotFileError(file_ + ":0: (file): cannot be read: " +
                         (std::filesystem::exists(file_, ec) ? "not a regular file" : "no such file"));
  std::ifstream in(file_, std::ios::binary);
  if (!in) throw RobotFileError(file_ + ":0: (file): cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  refuse_second_document(text.str());
  try {
    return YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw RobotFileError(file_ + ":" + std::to_string(e.mark.is_null() ? 0 : e.mark.line + 1) +
                         ": YAML syntax: " + e.msg);
  }
}

void StrictYaml::fail(const YAML::Node& at, const std::string& path, const std::string& rule) const {
  fail_at_line(line_of(at), path, rule);
}

void StrictYaml::fail_at_line(int line, const std::string& path, const std::string& rule) const {
  throw RobotFileError(file_ + ":" + std::to_string(line) + ": " + (path.empty() ? "(top level)" : path) + ": " + rule);
}

void StrictYaml::read_map(const YAML::Node& node, const std::string& path, const std::vector<Field>& fields) const {
  if (!node.IsMap()) fail(node, path, "expected a mapping of keys (key: value), got " + describe(node));
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;  // copies: it-> is a temporary proxy
    const YAML::Node value = it->second;
    if (!key.IsScalar()) fail(key, path, "a key must be a plain name");
    const std::string name = key.Scalar();
    const std::string key_path = path.empty() ? name : path + "." + name;
    if (!seen.insert(name).second) fail(key, key_path, "duplicate key");
    const Field* field = nullptr;
    for (const Field& f : fields)
      if (name == f.name) field = &f;
    if (field == nullptr) fail(key, key_path, unknown_key_rule(name, fields));
    key_lines_[key_path] = line_of(key);
    field->read(value, key_path);
  }
  for (const Field& f : fields) {
    if (f.required && seen.count(f.name) == 0)
      fail(node, path.empty() ? std::string(f.name) : path + "." + f.name, "required key missing");
  }
}

double StrictYaml::number(const YAML::Node& n, const std::string& path) const {
  // A plain scalar's tag is "?": a quoted one ("!") is a string, and an
  // explicit tag (!!float, !foo) asks for a reading this file does not give.
  if (!n.IsScalar() || n.Tag() != "?" || !is_plain_decimal(n.Scalar()))
    fail(n, path, "expected a number (a plain decimal such as 0.25 or 1.2e-4), got " + describe(n));
  const double v = std::strtod(n.Scalar().c_str(), nullptr);
  if (!std::isfinite(v)) fail(n, path, "\"" + n.Scalar() + "\" is out of the range of a double");
  return v;
}

double StrictYaml::number_in(const YAML::Node& n, const std::string& path, const Range& r) const {
  const double v = number(n, path);
  const bool low = r.lo_open ? !(v > r.lo) : !(v >= r.lo);
  if (!low && v <= r.hi) return v;
  const std::string unit = r.unit[0] != '\0' ? std::string(" ") + r.unit : std::string();
  const char* what = (v <= 0.0 && r.lo >= 0.0) ? (v == 0.0 ? "is zero" : "is negative")
                     : low                     ? "is too small"
                                               : "is too large";
  fail(n, path, num(v) + unit + " " + what + ": " + r.rule);
}

Eigen::Vector3d StrictYaml::vec3(const YAML::Node& n, const std::string& path, const Range& r) const {
  if (!n.IsSequence() || n.size() != 3) fail(n, path, "expected a list of three numbers [x, y, z], got " + describe(n));
  Eigen::Vector3d v;
  for (std::size_t k = 0; k < 3; ++k)
    v(static_cast<Eigen::Index>(k)) = number_in(n[k], path + "[" + std::to_string(k) + "]", r);
  return v;
}

std::string StrictYaml::name(const YAML::Node& n, const std::string& path) const {
  if (!n.IsScalar() || n.Scalar().empty()) fail(n, path, "expected a name, got " + describe(n));
  return n.Scalar();
}

std::vector<std::string> StrictYaml::names(const YAML::Node& n, const std::string& path, std::size_t count) const {
  if (!n.IsSequence() || n.size() != count)
    fail(n, path, "expected a list of " + std::to_string(count) + " names, got " + describe(n));
  std::vector<std::string> out;
  for (std::size_t k = 0; k < count; ++k) {
    const std::string item = path + "[" + std::to_string(k) + "]";
    key_lines_[item] = line_of(n[k]);  // a list item is a key of its own in messages
    out.push_back(name(n[k], item));
  }
  return out;
}

}  // namespace detail
}  // namespace robots
}  // namespace untangle
