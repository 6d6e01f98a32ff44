// A sweep file (docs/SWEEP.md): a base scenario and the values of some of its
// keys to run it at. Every point is the base scenario's YAML tree with the
// point's values written in at their key paths ("obstacles[0].height",
// "controller.strategy", the paths the scenario reader names in its messages),
// emitted and read back by parse_scenario and check_runnable: a point is
// checked by the same strict reader as a scenario file, and a point the reader
// refuses is one ScenarioError naming the point and its values.
//
// Points: the Cartesian product of the axes (the first axis varies slowest),
// each combined with every random sample when `samples` is given (samples
// vary fastest). Sample j's value of key m is lo + u (hi - lo), u in [0, 1)
// from seeded_value(samples.seed, j * keys + m): the same on every host.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim_runner/scenario.hpp"

namespace sim_runner {

/// At most this many points in one sweep, and this many point x trial jobs
/// (100,000 trials of a few simulated seconds are a day on a 2-core machine:
/// a larger study is several sweeps, or a coarser grid).
constexpr std::size_t kMaxSweepPoints = 100000;
constexpr std::size_t kMaxSweepJobs = 100000;
/// Trials per point, as `sim_host run --trials`.
constexpr int kMaxSweepTrials = 10000;

/// One axis (or sample key): the scenario key it sets and its values, each as
/// the plain YAML scalar written into the scenario (numbers in their shortest
/// round-trip form, so the CSV shows exactly what the scenario read).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;  ///< grid axes: every value; sample keys: empty
  double lo = 0.0, hi = 0.0;        ///< sample keys: the interval drawn from
  bool sampled = false;
  bool linked = false;              ///< a `linked:` key: its i-th value goes with every linked key's i-th
  int line = 0;                     ///< where the sweep file names it
};

struct SweepPoint {
  std::vector<std::string> values;  ///< one per column (Sweep::axes, in order)
  std::string yaml;                 ///< the point's scenario, as the reader read it
  uint64_t base_seed = 0;           ///< trial k runs base_seed + k: the sweep's seed, else the point's sim.seed
};

struct Sweep {
  std::string file;                 ///< as given, for messages
  std::string name;                 ///< `name:` or the file's stem
  std::string base_file;            ///< the base scenario's path (empty: inline)
  int trials = 1;
  std::optional<uint64_t> seed;     ///< the sweep's seed; else each point's sim.seed
  std::vector<SweepAxis> axes;      ///< grid axes, then sample keys: the value columns
  std::size_t grid_points = 1;
  std::size_t samples = 0;          ///< 0: no samples
  std::vector<SweepPoint> points;
  std::string identity;             ///< 16 hex digits: a hash of everything the rows depend on (sim_host's version too)

  std::size_t jobs() const { return points.size() * static_cast<std::size_t>(trials); }
  /// The point's scenario, read again (it read once when the sweep was loaded).
  Scenario scenario(std::size_t point) const;
  /// "obstacles[0].height = 0.12, controller.strategy = ours"
  std::string values_text(std::size_t point) const;
};

/// Overrides from the command line.
struct SweepOverrides {
  std::optional<int> trials;
  std::optional<uint64_t> seed;
};

/// Reads a sweep file and checks every point (ScenarioError, one line).
Sweep load_sweep(const std::string& path, const SweepOverrides& overrides = {});
/// The same from text; `file` names it in messages and anchors a relative
/// `scenario:` path (its directory).
Sweep parse_sweep(const std::string& text, const std::string& file, const SweepOverrides& overrides = {});

/// The values of a range {from, to, step}: from + i step for i = 0 .. n - 1,
/// n = floor((to - from) / step + 1e-9) + 1 (0.05 to 0.26 by 0.01 is 22
/// values, whichever way the division rounds), each rounded to 12
/// significant digits (0.05 + 7 x 0.01 is 0.12, not 0.12000000000000001).
/// Throws std::invalid_argument for a zero step, a step pointing away from
/// `to`, more than `max_count` values, or a step so small that two values
/// round to the same (a point would run twice).
std::vector<double> range_values(double from, double to, double step, std::size_t max_count);

/// `yaml` (a mapping's text) with `value` written as a plain scalar at
/// `key_path`; missing mappings on the way are created, a list index must
/// exist. Throws ScenarioError("<key_path>: <rule>") for a path that cannot be
/// walked (an index past the list, a value where a mapping is needed). For
/// tests and for the sweep itself.
std::string scenario_with_value(const std::string& yaml, const std::string& key_path, const std::string& value);

/// The shortest decimal text that reads back as `v` (%.15g, %.16g or %.17g).
std::string shortest_number(double v);

}  // namespace sim_runner
