// A seeded random scenario: YAML text over the whole scenario schema
// (scenario.hpp, scenario_reader.cpp), for property tests and `sim_host soak`.
//
// Every key of controller, gait, sensors and sim may appear (each is present
// or left to its default at random), every obstacle type with every one of its
// keys, 0 to 6 obstacles (overlapping ones on purpose), forward and backward
// walking (negative speed and course_length), every strategy and both board
// builds. Values are drawn over the whole range the reader accepts: its
// boundaries, uniformly, across decades, and more often in the range where the
// robot meets the obstacle. The cross-key rules (a trot's whole ticks, a swing
// the joints can make, the thresholds' order, the times shorter than the
// swing, the course's sign, a trot duty >= kMinTrotDuty and a period <=
// kMaxGaitPeriod_s, the board's own limits from board_limits.hpp, high_step's
// body height) are honoured with the defaults of the keys left out, and an
// obstacle drawn inside the standing robot (obstacles_inside_standing_robot)
// is drawn again, up to 8 times, then left out; so every scenario is one the
// reader and check_runnable accept: a refusal is a generator bug, or a reader
// that is wrong.
//
// Deterministic and the same on every platform: the draws are integers from
// splitmix64 (seeded_value), numbers are written as decimal strings built from
// integers (no libm, no printf of a computed double), and the reader's strtod
// is correctly rounded.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim_runner/metrics.hpp"
#include "sim_runner/scenario.hpp"

namespace sim_runner {

struct RandomScenarioOptions {
  /// sim.duration is drawn in [min, max] s (whole hundredths of a second).
  double min_duration_s = 1.0;
  double max_duration_s = 4.0;
  int max_obstacles = 6;  ///< 0 .. max obstacles (<= 6)
  /// Strands (net: length/mesh + 1, vines: density x length, others 1) over
  /// all obstacles, at most; the reader's own bound kMaxStrands applies too.
  long max_strands = kMaxStrands;
};

struct RandomScenario {
  uint64_t seed = 0;
  std::string name;  ///< "random_<seed>"
  std::string yaml;  ///< the whole file, rerunnable with `sim_host run`
};

/// The scenario of `seed`. Same seed and options, same text, on every host.
RandomScenario random_scenario(uint64_t seed, const RandomScenarioOptions& options = {});

/// parse_scenario(r.yaml, r.name + ".yaml"), then check_runnable. Throws
/// ScenarioError when refused (which the generator promises never happens).
Scenario parse_random_scenario(const RandomScenario& r);

// ---- what every trial must satisfy, whatever the scenario

/// Body speeds (v_f, v_o, |distance| / duration) may exceed the commanded
/// |speed| by this factor plus kSpeedSlack_mps: sway, the stance push and a
/// stumble are not 50 % faster than the gait, a launch is.
constexpr double kSpeedFactor = 1.5;
constexpr double kSpeedSlack_mps = 0.15;
/// Progress (distance along travel) is bounded by what the gait walks at its
/// plausible top speed (kSpeedFactor x |speed| + kSpeedSlack_mps) in the
/// trial's time, plus kProgressSlack_m for the legs' compliance and sway at
/// the start. Not by |speed| x duration alone: cords the robot has stretched
/// push it along as they let go (measured, random seed 662: a net under the
/// feet took the body 0.36 m in 3 s at a 0.01 m/s command, the net taking
/// energy from the robot, not giving it). Against travel (an obstacle pushing
/// the body back) the speed bound, |distance| / duration, is the bound.
constexpr double kProgressSlack_m = 0.05;

/// How far the standing robot reaches along the aisle either side of its
/// start: its farthest hip plus the hip pod's radius (Spirit-40: 0.281 m).
double standing_reach_m(const Scenario& s);
/// A net or vines whose strands span the standing robot's reach: the legs
/// push off those strands as footholds, so the speed and progress rules do not
/// apply to its trials (trial_violations skips those two, no other rule).
bool field_under_standing_robot(const Scenario& s);

/// The rules a trial of `s` broke, one line each ("" rules broken: empty):
/// outcome sim_fault (with the invariant, values and contact) or unknown; a
/// figure not finite; a body speed above kSpeedFactor x |speed| +
/// kSpeedSlack_mps; progress above that speed x duration + kProgressSlack_m
/// (both not for a field under the standing robot);
/// a success short of the course; a duration past
/// sim.duration. A sim_fault trial is checked for finite figures only.
std::vector<std::string> trial_violations(const Scenario& s, const TrialMetrics& m);

/// One line of a trial's figures, for failure reports.
std::string trial_figures(const TrialMetrics& m);

}  // namespace sim_runner
