// A strict reader over yaml-cpp nodes for robot files, in the style of the
// scenario reader: every key known, every number a plain decimal inside a
// stated range, every refusal one line "<file>:<line>: <key path>: <rule>".
// (The robots library sits below sim_host, so it cannot use sim_runner's
// reader; the grammar of a plain decimal is the same.)
#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "robots/key_text.hpp"

namespace untangle {
namespace robots {
namespace detail {

using robots::is_plain_decimal;

/// A number for a message: 6 significant digits.
std::string num(double v);

/// One accepted range of a number and how to say it.
struct Range {
  double lo;
  double hi;
  const char* unit;      ///< "" for a pure number
  std::string rule;      ///< "a mass must be in (0, 1000] kg"
  bool lo_open = false;  ///< lo itself is refused (a mass of 0)
};

/// 1-based line of a node (0 when yaml-cpp has none).
int line_of(const YAML::Node& n);

class StrictYaml {
 public:
  explicit StrictYaml(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  /// The file's one YAML document; a syntax error is "<file>:<line>: YAML syntax: ...".
  YAML::Node load() const;
  void refuse_second_document(const std::string& text) const;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path, const std::string& rule) const;
  [[noreturn]] void fail_at_line(int line, const std::string& path, const std::string& rule) const;

  using FieldReader = std::function<void(const YAML::Node& value, const std::string& path)>;
  struct Field {
    const char* name;
    FieldReader read;
    bool required = false;
  };

  /// `node` is a mapping of known, unique keys; each is read; a required one missing is refused.
  void read_map(const YAML::Node& node, const std::string& path, const std::vector<Field>& fields) const;

  double number(const YAML::Node& n, const std::string& path) const;
  double number_in(const YAML::Node& n, const std::string& path, const Range& r) const;
  /// A sequence of three numbers, each inside `r`.
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& path, const Range& r) const;
  std::string name(const YAML::Node& n, const std::string& path) const;
  /// A sequence of `count` names.
  std::vector<std::string> names(const YAML::Node& n, const std::string& path, std::size_t count) const;

  /// Every key read so far, by path, with its 1-based line.
  const std::map<std::string, int>& key_lines() const { return key_lines_; }

 private:
  std::string file_;
  mutable std::map<std::string, int> key_lines_;
};

}  // namespace detail
}  // namespace robots
}  // namespace untangle
