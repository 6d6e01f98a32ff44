#include "sim_runner/metrics.hpp"

#include <algorithm>
#include <limits>

namespace sim_runner {

using untangle::sim::kLegCount;
using untangle::sim::TickState;

int obstacles_behind(const std::vector<double>& far_x_m, double travel_sign, const LegRearX& rear_x_m) {
  double rear_along = std::numeric_limits<double>::infinity();
  for (double x : rear_x_m) rear_along = std::min(rear_along, travel_sign * x);
  int n = 0;
  for (double far : far_x_m)
    if (rear_along > travel_sign * far) ++n;
  return n;
}

std::optional<double> MetricsRecorder::Figures::mean() const {
  if (count == 0) return std::nullopt;
  return sum / static_cast<double>(count);
}

std::optional<double> mean_of(const std::vector<std::optional<double>>& values) {
  double sum = 0.0;
  int n = 0;
  for (const std::optional<double>& v : values) {
    if (!v) continue;
    sum += *v;
    ++n;
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

MetricsRecorder::MetricsRecorder(const MetricsSettings& settings) : settings_(settings) {
  last_reaction_.fill(ReactionState::kNominal);
}

void MetricsRecorder::add(const TickState& s, int obstacles_cleared, const LegReaction& reaction) {
  time_s_.push_back(s.time_s);
  bool any_contact = false;
  for (int i = 0; i < kLegCount; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const untangle::sim::LegTickState& l = s.legs[k];
    const untangle::sim::Vec2d& sign = settings_.opposing_sign[k];
    const double swing_time_s = (l.phase - settings_.gait_duty) * settings_.gait_period_s;
    const bool hip_counts = swing_time_s >= settings_.t_up_s;
    const bool knee_opposes = sign(1) * l.obstacle_torque_Nm(1) > settings_.tau_contact_start_Nm;
    const bool hip_opposes = hip_counts && sign(0) * l.obstacle_torque_Nm(0) > settings_.tau_contact_start_Nm;
    const bool contact = l.obstacle_links != 0;
    legs_[k].push_back({contact, l.stuck, contact && !l.stance && (knee_opposes || hip_opposes)});
    any_contact = any_contact || contact;
    // Every entry into RETRACT, from NOMINAL or from EXTEND-ADVANCE (stuck again).
    if (last_reaction_[k] != ReactionState::kRetract && reaction[k] == ReactionState::kRetract) ++retractions_;
  }
  // An obstacle on the torso is contact too (it is not walking free).
  any_contact = any_contact || s.torso_contact;
  last_reaction_ = reaction;
  last_cleared_ = obstacles_cleared;
  last_x_m_ = s.body_position_m.x();
  last_time_s_ = s.time_s;
  const double v_along = settings_.travel_sign * s.body_velocity_mps.x();
  if (any_contact) {
    power_contact_.sum += s.electrical_power_W;
    ++power_contact_.count;
    speed_contact_.sum += v_along;
    ++speed_contact_.count;
  } else if (s.time_s >= settings_.settle_s) {
    power_free_.sum += s.electrical_power_W;
    ++power_free_.count;
    speed_free_.sum += v_along;
    ++speed_free_.count;
  }
}

void MetricsRecorder::score_leg(int leg, TrialMetrics& m) const {
  const std::vector<LegTick>& ticks = legs_[static_cast<std::size_t>(leg)];
  const std::size_t n = ticks.size();
  // Rising edges of stuck.
  std::vector<std::size_t> edges;
  for (std::size_t k = 0; k < n; ++k)
    if (ticks[k].stuck && (k == 0 || !ticks[k - 1].stuck)) edges.push_back(k);

  // Each detection: true if contact was seen in [t_d - window, t_d].
  for (std::size_t e : edges) {
    bool seen = false;
    for (std::size_t k = e + 1; k-- > 0;) {
      if (time_s_[e] - time_s_[k] > settings_.detection_window_s) break;
      if (ticks[k].contact) {
        seen = true;
        break;
      }
    }
    if (seen) {
      ++m.true_detections;
    } else {
      ++m.false_detections;
    }
  }

  // Contact episodes, gaps up to episode_gap_s merged.
  std::size_t k = 0;
  while (k < n) {
    if (!ticks[k].contact) {
      ++k;
      continue;
    }
    const std::size_t start = k;
    std::size_t end = k;
    bool significant = false;
    while (k < n) {
      if (ticks[k].contact) {
        end = k;
        significant = significant || ticks[k].significant;
      } else if (time_s_[k] - time_s_[end] > settings_.episode_gap_s) {
        break;
      }
      ++k;
    }
    ++m.contact_episodes;
    const double t_start = time_s_[start];
    const double t_last = time_s_[end] + settings_.detection_window_s;
    bool detected = ticks[start].stuck && start > 0 && ticks[start - 1].stuck;  // latched from before
    for (std::size_t e : edges) {
      if (time_s_[e] < t_start || time_s_[e] > t_last) continue;
      detected = true;
      m.latencies_s.push_back(time_s_[e] - t_start);
      break;  // the first rising edge of the episode
    }
    if (significant && !detected) ++m.missed_detections;
  }
}

TrialMetrics MetricsRecorder::finish(const std::string& outcome) const {
  TrialMetrics m;
  m.outcome = outcome;
  m.success = outcome == "success";
  m.obstacles_total = static_cast<int>(settings_.obstacle_far_x_m.size());
  m.obstacles_cleared = last_cleared_;
  m.distance_m = settings_.travel_sign * last_x_m_;
  m.duration_s = last_time_s_;
  m.P_f_W = power_free_.mean();
  m.P_o_W = power_contact_.mean();
  m.v_f_mps = speed_free_.mean();
  m.v_o_mps = speed_contact_.mean();
  m.retractions = retractions_;
  for (int i = 0; i < kLegCount; ++i) score_leg(i, m);
  if (!m.latencies_s.empty()) {
    double sum = 0.0;
    for (double l : m.latencies_s) sum += l;
    m.detection_latency_s = sum / static_cast<double>(m.latencies_s.size());
  }
  return m;
}

}  // namespace sim_runner
