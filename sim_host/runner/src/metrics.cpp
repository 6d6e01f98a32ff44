#include "sim_runner/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace sim_runner {

using untangle::sim::ContactFeature;
using untangle::sim::ContactRecord;
using untangle::sim::kLegCount;
using untangle::sim::TickState;
using untangle::sim::Vec2d;

const char* contact_leg_name(int leg) {
  if (leg < 0 || leg >= kLegCount) return "torso";
  return untangle::sim::leg_name(leg);
}

std::optional<double> ContactEpisode::swing_share() const {
  if (torso() || contact_ticks == 0) return std::nullopt;
  return static_cast<double>(swing_ticks) / static_cast<double>(contact_ticks);
}

ObserverLowPass::ObserverLowPass(double gain_per_s, double period_s) : decay_(std::exp(-gain_per_s * period_s)) {}

const Vec2d& ObserverLowPass::step(const Vec2d& tau) {
  r_ = decay_ * r_ + (1.0 - decay_) * tau;
  return r_;
}

bool MetricsRecorder::EpisodeKey::operator<(const EpisodeKey& o) const {
  return std::tie(obstacle, leg, feature) < std::tie(o.obstacle, o.leg, o.feature);
}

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

std::optional<double> energy_per_metre_Jpm(double energy_J, double distance_m) {
  if (!(distance_m >= kEnergyMinDistance_m)) return std::nullopt;
  return energy_J / distance_m;
}

std::array<TrialFigure, 8> trial_figures_of(const TrialMetrics& m) {
  return {{{"distance_m", m.distance_m},
           {"duration_s", m.duration_s},
           {"P_f_W", m.P_f_W},
           {"P_o_W", m.P_o_W},
           {"v_f_mps", m.v_f_mps},
           {"v_o_mps", m.v_o_mps},
           {"energy_per_m_Jpm", m.energy_per_m_Jpm},
           {"detection_latency_s", m.detection_latency_s}}};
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

MetricsRecorder::MetricsRecorder(const MetricsSettings& settings)
    : settings_(settings),
      observed_{ObserverLowPass(settings.observer_gain_per_s, settings.control_period_s),
                ObserverLowPass(settings.observer_gain_per_s, settings.control_period_s),
                ObserverLowPass(settings.observer_gain_per_s, settings.control_period_s),
                ObserverLowPass(settings.observer_gain_per_s, settings.control_period_s)} {
  last_reaction_.fill(ReactionState::kNominal);
}

int64_t MetricsRecorder::ticks_of(double seconds) const {
  return static_cast<int64_t>(std::llround(seconds / settings_.control_period_s));
}

void MetricsRecorder::add(const TickState& s, int obstacles_cleared, const LegReaction& reaction) {
  time_s_.push_back(s.time_s);
  bool any_contact = false;
  for (int i = 0; i < kLegCount; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const untangle::sim::LegTickState& l = s.legs[k];
    const untangle::sim::Vec2d& sign = settings_.opposing_sign[k];
    const double swing_time_s = (l.phase - settings_.gait_duty) * settings_.gait_period_s;
    const double thr = settings_.tau_contact_start_Nm;
    // The raw rule (missed_detections_raw).
    const bool hip_counts = swing_time_s >= settings_.t_up_s;
    const bool knee_opposes = sign(1) * l.obstacle_torque_Nm(1) > thr;
    const bool hip_opposes = hip_counts && sign(0) * l.obstacle_torque_Nm(0) > thr;
    const bool contact = l.obstacle_links != 0;
    // The observed torque: re-initialised at lift-off, held at 0 through the
    // reset window, else filtered; the hip armed from t_up, in whole ticks.
    const bool swing = !l.stance;
    const int64_t swing_ticks = ticks_of(swing_time_s);
    const int64_t reset_ticks = ticks_of(settings_.reset_window_s);
    ObserverLowPass& observed = observed_[k];
    if (swing && reset_ticks > 0 && (!was_swing_[k] || swing_ticks < reset_ticks)) {
      observed.reset();
    } else {
      observed.step(l.obstacle_torque_Nm);
    }
    was_swing_[k] = swing;
    const Vec2d& r = observed.value();
    const bool observed_opposes =
        sign(1) * r(1) > thr || (swing_ticks >= ticks_of(settings_.t_up_s) && sign(0) * r(0) > thr);
    legs_[k].push_back(
        {contact, l.stuck, swing, contact && swing && (knee_opposes || hip_opposes), swing && observed_opposes});
    any_contact = any_contact || contact;
    // Every entry into RETRACT, from NOMINAL or from EXTEND-ADVANCE (stuck again).
    if (last_reaction_[k] != ReactionState::kRetract && reaction[k] == ReactionState::kRetract) ++retractions_;
  }
  if (s.body_held && !last_body_held_) ++body_held_flags_;
  last_body_held_ = s.body_held;
  // An obstacle on the torso is contact too (it is not walking free).
  any_contact = any_contact || s.torso_contact;
  last_reaction_ = reaction;
  last_cleared_ = obstacles_cleared;
  last_x_m_ = s.body_position_m.x();
  last_time_s_ = s.time_s;
  const double v_along = settings_.travel_sign * s.body_velocity_mps.x();
  energy_J_ += s.electrical_power_W * settings_.control_period_s;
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

int DetectionScore::true_detections() const {
  return static_cast<int>(std::count(edge_is_true.begin(), edge_is_true.end(), true));
}
int DetectionScore::false_detections() const { return static_cast<int>(edge_is_true.size()) - true_detections(); }

DetectionScore score_detections(const std::vector<double>& time_s, const std::vector<bool>& contact,
                                const std::vector<bool>& stuck, double detection_window_s, double episode_gap_s) {
  DetectionScore out;
  const std::size_t n = time_s.size();
  // Rising edges of stuck.
  for (std::size_t k = 0; k < n; ++k)
    if (stuck[k] && (k == 0 || !stuck[k - 1])) out.edges.push_back(k);

  // Each detection: true if contact was seen in [t_d - window, t_d].
  for (std::size_t e : out.edges) {
    bool seen = false;
    for (std::size_t k = e + 1; k-- > 0;) {
      if (time_s[e] - time_s[k] > detection_window_s) break;
      if (contact[k]) {
        seen = true;
        break;
      }
    }
    out.edge_is_true.push_back(seen);
  }

  // Contact episodes, gaps up to episode_gap_s merged.
  std::size_t k = 0;
  while (k < n) {
    if (!contact[k]) {
      ++k;
      continue;
    }
    ScoredEpisode ep;
    ep.start = k;
    ep.end = k;
    while (k < n) {
      if (contact[k]) {
        ep.end = k;
      } else if (time_s[k] - time_s[ep.end] > episode_gap_s) {
        break;
      }
      ++k;
    }
    const double t_start = time_s[ep.start];
    const double t_last = time_s[ep.end] + detection_window_s;
    ep.detected = stuck[ep.start] && ep.start > 0 && stuck[ep.start - 1];  // latched from before
    for (std::size_t e : out.edges) {
      if (time_s[e] < t_start || time_s[e] > t_last) continue;
      ep.detected = true;
      ep.first_edge = e;
      break;  // the first rising edge of the episode
    }
    out.episodes.push_back(ep);
  }
  return out;
}

void MetricsRecorder::score_leg(int leg, TrialMetrics& m) const {
  const std::vector<LegTick>& ticks = legs_[static_cast<std::size_t>(leg)];
  const std::size_t n = ticks.size();
  std::vector<bool> contact(n), stuck(n);
  for (std::size_t k = 0; k < n; ++k) {
    contact[k] = ticks[k].contact;
    stuck[k] = ticks[k].stuck;
  }
  const DetectionScore score =
      score_detections(time_s_, contact, stuck, settings_.detection_window_s, settings_.episode_gap_s);
  m.true_detections += score.true_detections();
  m.false_detections += score.false_detections();
  for (const ScoredEpisode& ep : score.episodes) {
    bool significant = false;
    bool significant_observed = false;
    for (std::size_t j = ep.start; j <= ep.end; ++j) significant = significant || (ticks[j].contact && ticks[j].significant);
    // The observed torque from the first contact to the detection window after
    // the last, up to the leg's next contact.
    for (std::size_t j = ep.start; j < n; ++j) {
      if (j > ep.end && (ticks[j].contact || time_s_[j] - time_s_[ep.end] > settings_.detection_window_s)) break;
      significant_observed = significant_observed || ticks[j].significant_observed;
    }
    ++m.contact_episodes;
    if (ep.first_edge) m.latencies_s.push_back(time_s_[*ep.first_edge] - time_s_[ep.start]);
    if (significant && !ep.detected) ++m.missed_detections_raw;
    if (significant_observed && !ep.detected) ++m.missed_detections;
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
  m.energy_J = energy_J_;
  if (outcome != "sim_fault") m.energy_per_m_Jpm = energy_per_metre_Jpm(energy_J_, m.distance_m);
  m.retractions = retractions_;
  m.body_held_flags = body_held_flags_;
  for (int i = 0; i < kLegCount; ++i) score_leg(i, m);
  const std::size_t kept = std::min(episodes_.size(), kContactTimelineCap);
  m.contact_timeline.assign(episodes_.begin(), episodes_.begin() + static_cast<std::ptrdiff_t>(kept));
  m.contact_timeline_omitted = static_cast<int64_t>(episodes_.size() - kept);
  m.held_by = holding_episode(outcome);
  if (!m.latencies_s.empty()) {
    double sum = 0.0;
    for (double l : m.latencies_s) sum += l;
    m.detection_latency_s = sum / static_cast<double>(m.latencies_s.size());
  }
  return m;
}

void MetricsRecorder::add_contacts(const std::vector<ContactRecord>& contacts) {
  if (time_s_.empty()) return;  // no tick yet
  const int64_t tick = static_cast<int64_t>(time_s_.size()) - 1;
  const double t = time_s_.back();
  const int64_t gap_ticks = ticks_of(settings_.episode_gap_s);
  for (const ContactRecord& c : contacts) {
    const EpisodeKey key{c.obstacle, c.leg, static_cast<int>(c.feature)};
    const bool on_leg = c.leg >= 0 && c.leg < kLegCount;
    const bool swing = on_leg && legs_[static_cast<std::size_t>(c.leg)].back().swing;
    auto it = open_.find(key);
    // Merged if the ticks without this contact since its last one are no more than the gap.
    if (it != open_.end() && tick - episode_last_tick_[it->second] - 1 <= gap_ticks) {
      ContactEpisode& e = episodes_[it->second];
      e.peak_force_N = std::max(e.peak_force_N, c.peak_force_N);
      if (episode_last_tick_[it->second] != tick) {  // a repeated record of the same tick counts once
        e.end_s = t;
        ++e.contact_ticks;
        if (swing) ++e.swing_ticks;
        episode_last_tick_[it->second] = tick;
      }
      continue;
    }
    ContactEpisode e;
    e.obstacle = c.obstacle;
    if (c.obstacle >= 0 && static_cast<std::size_t>(c.obstacle) < settings_.obstacle_type.size())
      e.type = settings_.obstacle_type[static_cast<std::size_t>(c.obstacle)];
    e.leg = on_leg ? c.leg : -1;
    e.feature = c.feature;
    e.start_s = t;
    e.end_s = t;
    e.peak_force_N = c.peak_force_N;
    e.swing_at_start = swing;
    e.contact_ticks = 1;
    e.swing_ticks = swing ? 1 : 0;
    open_[key] = episodes_.size();
    episodes_.push_back(e);
    episode_last_tick_.push_back(tick);
  }
}

std::optional<ContactEpisode> MetricsRecorder::holding_episode(const std::string& outcome) const {
  if (outcome != "stall" && outcome != "timeout") return std::nullopt;
  if (time_s_.empty() || episodes_.empty()) return std::nullopt;
  const int64_t last = static_cast<int64_t>(time_s_.size()) - 1;
  const int64_t gap_ticks = ticks_of(settings_.episode_gap_s);
  const int64_t window_ticks = ticks_of(settings_.stall_window_s);
  // First the episodes still open at the end; else those in the last stall window.
  for (int64_t reach : {gap_ticks, window_ticks}) {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < episodes_.size(); ++i) {
      if (last - episode_last_tick_[i] > reach) continue;
      if (!best || episodes_[i].peak_force_N > episodes_[*best].peak_force_N) best = i;
    }
    if (best) return episodes_[*best];
  }
  return std::nullopt;
}

}  // namespace sim_runner
