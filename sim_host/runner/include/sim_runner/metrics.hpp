// The metrics of summary.json (DESIGN.md section 5), from the ticks of one
// trial. Definitions (the README's wording):
//
//   travel sign d      +1 walking forward (gait.speed > 0), -1 backward. "Along
//                      travel" means d times the world x value.
//   obstacle contact   a tick at which an obstacle touches a link of that leg
//                      (TickState ground truth obstacle_links != 0). A tick is a
//                      contact tick when any leg has obstacle contact.
//   settle time        |speed| / start acceleration + one gait period: the speed
//                      ramp and the first step, excluded from the free figures.
//   P_f_W              mean electrical power (TickState::electrical_power_W: per
//                      joint tau qd + (tau/kt)^2 R, clamped at 0, no regeneration
//                      credit, summed over the 8 joints) over the free ticks: at
//                      or after the settle time, no obstacle contact on any leg.
//   P_o_W              the same mean over the contact ticks (any time).
//   v_f_mps, v_o_mps   mean body speed along travel over the same two tick sets.
//                      Each of the four is null when its tick set is empty.
//   distance_m         body x along travel at the end (the body starts at 0).
//   duration_s         simulated time at which the trial ended (success, stall
//                      or timeout).
//   obstacles_cleared  obstacles behind the rearmost point of every leg (and the
//                      torso) at the end, touching nothing: the obstacle field's
//                      own rule (ObstacleField::cleared, from its strands). The
//                      fallback without a field: the far edge (x, plus length
//                      along travel for net and vines) behind every leg's hip,
//                      knee and toe, less the toe radius.
//   retractions        entries into RETRACT (reaction state 0 -> 1), all legs.
//   detection          a rising edge of the detector's `stuck` on a leg, at t_d.
//                      It is true when that leg had obstacle contact at some tick
//                      in [t_d - 0.1 s, t_d] (0.1 s = 2.5 observer time
//                      constants: the estimate lags the force), else false.
//   contact episode    a run of obstacle-contact ticks on one leg, gaps of up to
//                      0.02 s merged. It is detected when `stuck` rises in
//                      [start, end + 0.1 s], or is already set at its start.
//   missed_detections  episodes that were not detected although, at some swing
//                      tick, the true obstacle torque opposed travel by more than
//                      tau_contact_start on the knee (s_knee tau_knee), or on the
//                      hip once t_up has passed since lift-off (the detector's
//                      own rule, applied to the ground truth).
//   detection_latency_s  mean over detected episodes with a rising edge of
//                      (first rising edge - first contact tick of the episode);
//                      null when there is none.
//   false_detections   detections that are not true.
// Aggregate (all trials): success and obstacles_* and retractions and the
// detection counts are sums (success = number of trials that succeeded);
// distance_m, duration_s, P_*, v_* are means over the trials that have a value;
// detection_latency_s is the mean over all detected episodes of all trials.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim_plant/sim_fault.hpp"
#include "sim_plant/simulation.hpp"

namespace sim_runner {

/// Reaction states as logged (CSV) and counted; 0 until the reaction lands.
enum class ReactionState : uint8_t { kNominal = 0, kRetract = 1, kExtendAdvance = 2, kExtendDescend = 3 };

struct MetricsSettings {
  double travel_sign = 1.0;
  double settle_s = 1.04;
  double gait_period_s = 0.54;
  double gait_duty = 0.5;
  double tau_contact_start_Nm = 2.0;
  double t_up_s = 0.04;
  /// s_j per leg (hip, knee): the sign of a torque that opposes travel.
  std::array<untangle::sim::Vec2d, untangle::sim::kLegCount> opposing_sign{};
  double detection_window_s = 0.1;   ///< a detection is true if contact was seen this long before it
  double episode_gap_s = 0.02;       ///< contact gaps up to this long do not end an episode
  std::vector<double> obstacle_far_x_m;  ///< far edge of each obstacle (world x)
};

struct TrialMetrics {
  int trial = 0;
  uint64_t seed = 0;
  bool success = false;
  std::string outcome;  ///< "success", "stall", "timeout", "fall" or "sim_fault"
  /// Set when outcome is "sim_fault": what tripped, when, and the contact behind it.
  std::optional<untangle::sim::SimFault> fault;
  int obstacles_cleared = 0;
  int obstacles_total = 0;
  double distance_m = 0.0;
  double duration_s = 0.0;
  std::optional<double> P_f_W, P_o_W, v_f_mps, v_o_mps;
  int retractions = 0;
  int true_detections = 0;
  int false_detections = 0;
  int missed_detections = 0;
  int contact_episodes = 0;
  std::vector<double> latencies_s;  ///< one per detected episode with a rising edge
  std::optional<double> detection_latency_s;  ///< mean of latencies_s
};

/// Per-leg geometry the metrics need beyond TickState, computed by the runner
/// from the plant: the rearmost x of the leg (world).
using LegRearX = std::array<double, untangle::sim::kLegCount>;
using LegReaction = std::array<ReactionState, untangle::sim::kLegCount>;

/// Obstacles whose far edge is behind every leg.
int obstacles_behind(const std::vector<double>& far_x_m, double travel_sign, const LegRearX& rear_x_m);

/// Collects the ticks of one trial (a few bytes per leg and tick) and scores
/// them at the end: the detection rules need to look both ways in time.
class MetricsRecorder {
 public:
  explicit MetricsRecorder(const MetricsSettings& settings);
  /// One tick; `obstacles_cleared` is the count of obstacles behind every leg now.
  void add(const untangle::sim::TickState& s, int obstacles_cleared, const LegReaction& reaction);
  /// The metrics; `outcome` is "success", "stall" or "timeout".
  TrialMetrics finish(const std::string& outcome) const;

 private:
  struct LegTick {
    bool contact;
    bool stuck;
    bool significant;  ///< swing, and the true torque opposes travel above the threshold
  };
  struct Figures {
    double sum = 0.0;
    int64_t count = 0;
    std::optional<double> mean() const;
  };
  void score_leg(int leg, TrialMetrics& m) const;

  MetricsSettings settings_;
  std::vector<double> time_s_;
  std::array<std::vector<LegTick>, untangle::sim::kLegCount> legs_;
  Figures power_free_, power_contact_, speed_free_, speed_contact_;
  int retractions_ = 0;
  LegReaction last_reaction_{};
  int last_cleared_ = 0;
  double last_x_m_ = 0.0;
  double last_time_s_ = 0.0;
};

/// Mean over trials of the values that exist (nullopt if none).
std::optional<double> mean_of(const std::vector<std::optional<double>>& values);

}  // namespace sim_runner
