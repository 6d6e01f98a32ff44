// The metrics of summary.json (docs/SCENARIO.md), from the ticks of one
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
//   energy_per_m_Jpm   electrical energy per metre walked: the same electrical
//                      power as P_f_W, summed over every tick of the trial
//                      (free, contact and settling alike) times the control
//                      period T, divided by distance_m. Null when distance_m
//                      is under kEnergyMinDistance_m (5 cm, the stall rule's
//                      progress: a robot walking in place has no energy per
//                      metre) and for a sim_fault.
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
//   body_held_flags    rising edges of the planner's body-held decision (ours_plus
//                      body_hold; 0 otherwise), level4_backups its level-4 back-ups.
//   detection          a rising edge of the detector's `stuck` on a leg, at t_d.
//                      It is true when that leg had obstacle contact at some tick
//                      in [t_d - 0.1 s, t_d] (0.1 s = 2.5 observer time
//                      constants: the estimate lags the force), else false.
//   contact episode    a run of obstacle-contact ticks on one leg, gaps of up to
//                      0.02 s merged. It is detected when `stuck` rises in
//                      [start, end + 0.1 s], or is already set at its start.
//   observed torque    what the observer could report of the true obstacle
//                      torque tau (TickState::obstacle_torque_Nm, per joint): tau
//                      through the observer's unit-gain first-order low-pass
//                      dr/dt = K_O (tau - r), K_O = observer_gain_per_s (25 1/s
//                      default), stepped by the exact exponential form at the
//                      control period T:
//                        r_k = e^{-K_O T} r_{k-1} + (1 - e^{-K_O T}) tau_k
//                      (a unit step gives r = 1 - e^{-K_O k T} after k ticks). At
//                      lift-off r is re-initialised to 0 and held at 0 for the
//                      ticks whose time since lift-off is under reset_window_s
//                      (30 ms: ticks 0..29 of the swing; the first filtered tick
//                      is tick 30, r = (1 - e^{-K_O T}) tau). A swing entered
//                      later than its first tick also starts from r = 0.
//                      reset_window_s = 0 turns the re-initialisation off, as on
//                      the observer. Time since lift-off is (phase - duty) *
//                      period, in whole ticks.
//   missed_detections  episodes that were not detected although the observed
//                      torque opposed travel by more than tau_contact_start on
//                      the knee (s_knee r_knee), or on the hip at t_up or later
//                      after lift-off (s_hip r_hip, t_up = 40 ms): the
//                      detector's own rule, applied to what the observer can
//                      see. Judged at the swing ticks from the episode's first
//                      contact to 0.1 s (the detection window) after its last,
//                      stopping at the leg's next contact tick (the lag of the
//                      filter can carry an estimate over the threshold after the
//                      force has gone, and the hip arms at t_up).
//   missed_detections_raw  the earlier rule: episodes not detected although, at
//                      some swing contact tick, the raw true torque tau opposed
//                      travel by more than tau_contact_start on the knee, or on
//                      the hip once t_up has passed. A short pulse the observer
//                      lags behind is missed raw but not filtered; raw >= filtered
//                      except where the filter's lag carries the estimate past
//                      the threshold after the contact (hip at t_up).
//   detection_latency_s  mean over detected episodes with a rising edge of
//                      (first rising edge - first contact tick of the episode);
//                      null when there is none.
//   false_detections   detections that are not true.
//
// Contact timeline (per trial, from the obstacle field's ContactRecords, one per
// obstacle, leg and feature each tick):
//   contact_timeline   the episodes of each (obstacle, leg, feature) (leg -1 and
//                      feature torso for the torso): runs of ticks with that
//                      contact, gaps of up to episode_gap_s (0.02 s: up to 20
//                      ticks without it) merged. start_s and end_s are the first
//                      and last contact tick, peak_force_N the largest record
//                      force. phase is the leg's at the first tick ("swing" or
//                      "stance", null for the torso), swing_share the share of
//                      the episode's contact ticks with the leg in swing (1 or 0
//                      when it does not span both; null for the torso). Ordered
//                      by start tick, then obstacle, leg, feature. At most
//                      kContactTimelineCap (256) episodes per trial are kept, the
//                      first by start; contact_timeline_omitted counts the rest.
//   held_by            for a stall or a timeout: the episode holding the robot,
//                      the one with the largest peak_force_N among the episodes
//                      still open at the trial's last tick (last contact no more
//                      than episode_gap_s before it); if none, among those with
//                      a contact in the last stall window (2 s); ties: the
//                      earliest. Empty otherwise (success, fall, sim_fault, or no
//                      contact in the window). Chosen from all episodes, kept or
//                      not.
// Aggregate (all trials): success and obstacles_* and retractions and the
// detection counts are sums (success = number of trials that succeeded);
// distance_m, duration_s, P_*, v_* are means over the trials that have a value;
// detection_latency_s is the mean over all detected episodes of all trials.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim_obstacles/contact_feature.hpp"
#include "sim_plant/fault_injection.hpp"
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
  double control_period_s = 1e-3;    ///< T: one tick
  double observer_gain_per_s = 25.0; ///< K_O of the observed torque
  double reset_window_s = 0.03;      ///< the observer's hold window after lift-off
  double stall_window_s = 2.0;       ///< held_by looks this far back when no episode is open
  std::vector<std::string> obstacle_type;  ///< type name per obstacle ("bungee", ...); may be empty
};

/// energy_per_m_Jpm is null below this distance (m): the stall rule's 5 cm of progress.
constexpr double kEnergyMinDistance_m = 0.05;

/// The definition of energy_per_m_Jpm above, on its two inputs.
std::optional<double> energy_per_metre_Jpm(double energy_J, double distance_m);

/// Episodes kept per trial in contact_timeline (the rest are counted).
constexpr std::size_t kContactTimelineCap = 256;

/// "FL", "BL", "FR", "BR" (untangle::sim::leg_name); "torso" for -1.
const char* contact_leg_name(int leg);

/// One contact episode of the timeline (definitions above).
struct ContactEpisode {
  int obstacle = 0;
  std::string type;       ///< the obstacle's type name; empty if unknown
  int leg = -1;           ///< 0..3 (FL BL FR BR), -1 torso
  untangle::sim::ContactFeature feature = untangle::sim::ContactFeature::kTorso;
  double start_s = 0.0;   ///< first contact tick
  double end_s = 0.0;     ///< last contact tick
  double peak_force_N = 0.0;
  bool swing_at_start = false;  ///< meaningless for the torso
  int64_t contact_ticks = 0;
  int64_t swing_ticks = 0;      ///< contact ticks with the leg in swing
  bool torso() const { return leg < 0; }
  /// swing_ticks / contact_ticks; nullopt for the torso.
  std::optional<double> swing_share() const;
};

/// The observed torque of the definitions above: one unit-gain first-order
/// low-pass per joint, exact exponential step.
class ObserverLowPass {
 public:
  ObserverLowPass(double gain_per_s, double period_s);
  void reset() { r_ = untangle::sim::Vec2d::Zero(); }
  /// r = e^{-K T} r + (1 - e^{-K T}) tau; returns the new r.
  const untangle::sim::Vec2d& step(const untangle::sim::Vec2d& tau);
  const untangle::sim::Vec2d& value() const { return r_; }

 private:
  double decay_;
  untangle::sim::Vec2d r_ = untangle::sim::Vec2d::Zero();
};

/// A trial with injected faults: what was injected, what the board flagged
/// (fault_injection.hpp), and how the robot came out of it. `response`:
///   walked_on       the board was out of the damped hold at the end and the
///                   body advanced >= 0.10 m after the last fault ended (or succeeded);
///   stopped_safely  the board was in its damped hold (link lost) at the end,
///                   or when the robot sank level to the ground under it;
///   halted          neither: out of the hold, but the walk did not resume;
///   unsafe          the plant left physics (sim_fault), or the robot fell
///                   while the board was not holding it damped, or tipped
///                   over (|pitch| > 0.5 rad) whether held or not.
struct FaultReport {
  untangle::sim::FaultCounts counts{};
  std::string response;
  double progress_after_m = 0.0;  ///< body travel after the last fault ended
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
  double energy_J = 0.0;                     ///< electrical energy over the whole trial
  std::optional<double> energy_per_m_Jpm;    ///< energy_J / distance_m (definition above)
  int retractions = 0;
  int body_held_flags = 0;  ///< rising edges of the planner's body-held decision (ours_plus body_hold)
  int level4_backups = 0;   ///< level 4's back-ups (ours_plus body_hold)
  int true_detections = 0;
  int false_detections = 0;
  int missed_detections = 0;      ///< against the observed (filtered) torque
  int missed_detections_raw = 0;  ///< against the raw true torque (the earlier rule)
  int contact_episodes = 0;
  std::vector<double> latencies_s;  ///< one per detected episode with a rising edge
  std::optional<double> detection_latency_s;  ///< mean of latencies_s
  /// The first kContactTimelineCap episodes by start; the count of the rest.
  std::vector<ContactEpisode> contact_timeline;
  int64_t contact_timeline_omitted = 0;
  /// The contact that held a stalled or timed-out trial (see above).
  std::optional<ContactEpisode> held_by;
  std::optional<FaultReport> faults;  ///< set when the scenario injected faults
};

/// The detection rules above (detection, contact episode, latency) on one
/// leg's ticks, from any source: the simulator's ground truth here, a user's
/// labelled log in `sim_host calibrate`. `time_s`, `contact` and `stuck` are
/// per tick, the same length.
struct ScoredEpisode {
  std::size_t start = 0;  ///< first contact tick (index)
  std::size_t end = 0;    ///< last contact tick (index)
  bool detected = false;
  std::optional<std::size_t> first_edge;  ///< the first rising edge in [start, end + window], if any
};
struct DetectionScore {
  std::vector<std::size_t> edges;        ///< rising edges of stuck (indices)
  std::vector<bool> edge_is_true;        ///< per edge: contact in [t_d - window, t_d]
  std::vector<ScoredEpisode> episodes;
  int true_detections() const;
  int false_detections() const;
};
DetectionScore score_detections(const std::vector<double>& time_s, const std::vector<bool>& contact,
                                const std::vector<bool>& stuck, double detection_window_s, double episode_gap_s);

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
  /// The obstacle field's contacts of the tick last passed to add() (call
  /// once per tick, after add; a tick without the call has no contacts).
  void add_contacts(const std::vector<untangle::sim::ContactRecord>& contacts);
  /// The metrics; `outcome` is "success", "stall" or "timeout".
  TrialMetrics finish(const std::string& outcome) const;

 private:
  struct LegTick {
    bool contact;
    bool stuck;
    bool swing;
    bool significant;           ///< swing, contact, and the raw true torque opposes travel above the threshold
    bool significant_observed;  ///< swing, and the observed torque opposes travel above the threshold
  };
  struct EpisodeKey {
    int obstacle, leg, feature;
    bool operator<(const EpisodeKey& o) const;
  };
  struct Figures {
    double sum = 0.0;
    int64_t count = 0;
    std::optional<double> mean() const;
  };
  void score_leg(int leg, TrialMetrics& m) const;
  std::optional<ContactEpisode> holding_episode(const std::string& outcome) const;
  int64_t ticks_of(double seconds) const;

  MetricsSettings settings_;
  std::vector<double> time_s_;
  std::array<std::vector<LegTick>, untangle::sim::kLegCount> legs_;
  Figures power_free_, power_contact_, speed_free_, speed_contact_;
  double energy_J_ = 0.0;  ///< sum over every tick of electrical power x control period
  int retractions_ = 0;
  int body_held_flags_ = 0;
  bool last_body_held_ = false;
  LegReaction last_reaction_{};
  int last_cleared_ = 0;
  double last_x_m_ = 0.0;
  double last_time_s_ = 0.0;
  // The observed torque per leg.
  std::array<ObserverLowPass, untangle::sim::kLegCount> observed_;
  std::array<bool, untangle::sim::kLegCount> was_swing_{};
  // The contact timeline: every episode, its last contact tick, the open one per key.
  std::vector<ContactEpisode> episodes_;
  std::vector<int64_t> episode_last_tick_;
  std::map<EpisodeKey, std::size_t> open_;
};

/// A trial's figures by their summary.json key (the ones a sim_fault makes
/// null): one list for every check and writer that walks them.
struct TrialFigure {
  const char* key;
  std::optional<double> value;
};
std::array<TrialFigure, 8> trial_figures_of(const TrialMetrics& m);

/// Mean over trials of the values that exist (nullopt if none).
std::optional<double> mean_of(const std::vector<std::optional<double>>& values);

}  // namespace sim_runner
