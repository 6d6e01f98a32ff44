// The motor board's per-tick computation, independent of any port: the same
// code runs in the firmware image and, through the simulator's port, inside
// sim_host (board_supervisor.hpp wraps it with the actuator policy, and
// board_loop.hpp is the one per-tick entry both call). One tick:
//   1. planner bytes -> link receiver (COBS, CRC, sequence checks; the last
//      good command is kept; a timeout is reported). A newly accepted frame's
//      settings (parameter updates, strategy, direction, the escalation
//      acknowledgement) are validated at once and applied to each leg at its
//      next lift-off, never mid-swing; a refused one raises param_rejected;
//   2. per leg, per joint: raw encoder and current counts -> q, qd, tau;
//   3. per leg: a stance -> swing transition in the planner's leg mode is the
//      (planned) lift-off: pending settings are applied, the observer's
//      re-initialisation window opens and the detector's swing clock starts;
//   4. per leg: observer step, and in swing the detector;
//   5. per leg: the swing reaction (on the sagittal hip-knee chain; ab/ad, if
//      any, holds), which either leaves the planner's joint commands alone or
//      supplies the leg's joint targets;
//   6. telemetry out (estimates, decisions, commands, faults).
// Everything is fixed-size and bounded: the per-leg work is the same every
// tick; a new frame's settings and a lift-off add a bounded amount.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "firmware/joint_sensor.hpp"
#include "hal/link/frames.hpp"
#include "hal/link/link_receiver.hpp"
#include "leg_model/setup_code.hpp"
#include "leg_model/spirit40_params.hpp"
#include "observer/entanglement_detector.hpp"
#include "observer/momentum_observer.hpp"
#include "reaction/swing_reaction.hpp"

namespace untangle {

// The link carries the reaction layer's enums as their numbers.
static_assert(kSwingStrategyCount == link::kStrategyCount, "strategy wire codes are SwingStrategy's values");
static_assert(static_cast<uint8_t>(SwingStrategy::kOursPlus) + 1 == kSwingStrategyCount, "dense strategy codes");
static_assert(kReactionStateCount == link::kReactionStateCount, "reaction wire codes are ReactionState's values");
static_assert(static_cast<uint8_t>(ReactionState::kExtendDescend) + 1 == kReactionStateCount, "dense state codes");

/// Most planner bytes a single tick reads from the UART's receive FIFO: two
/// whole command frames and their flush bytes. With one new frame a tick, a
/// backlog of N frames (after N missed ticks) drains one frame a tick, over
/// N ticks; a duplicated frame is read with the one it copies.
constexpr int kMaxPlannerBytesPerTick = 2 * static_cast<int>(link::kMaxWireFrameSize) + 2;

template <int NLegs, int Dof> struct BoardTickInput {
  uint32_t tick;  ///< the board's control tick
  RawJointSample joints[std::size_t{NLegs}][std::size_t{Dof}];
  uint16_t planner_byte_count;  ///< bytes that arrived from the planner since the last tick
  uint8_t planner_bytes[kMaxPlannerBytesPerTick];
};

template <typename T, int NLegs, int Dof> struct BoardTickOutput {
  T q_rad[std::size_t{NLegs}][std::size_t{Dof}];
  T qd_radps[std::size_t{NLegs}][std::size_t{Dof}];
  T tau_measured_Nm[std::size_t{NLegs}][std::size_t{Dof}];
  T residual_Nm[std::size_t{NLegs}][std::size_t{Dof}];  ///< observer estimate r
  T opposing_Nm[std::size_t{NLegs}][std::size_t{Dof}];  ///< s_j r_j
  bool in_swing[std::size_t{NLegs}];
  bool stuck[std::size_t{NLegs}];
  uint8_t sensor_faults[std::size_t{NLegs}];  ///< OR of the leg's JointSensorFault bits
  uint8_t observer_faults[std::size_t{NLegs}];
  bool link_timed_out;
  bool param_rejected;  ///< this tick's new planner frame carried settings the board refused
  // The reaction's outputs (recorded in the replay file too).
  ReactionState reaction_state[std::size_t{NLegs}];
  bool overrides_nominal[std::size_t{NLegs}];  ///< true: `command` replaces the planner's joint commands for this leg
  JointTarget<T> command[std::size_t{NLegs}][std::size_t{Dof}];  ///< joint targets while overriding (ab/ad holds)
  bool entrapped[std::size_t{NLegs}];
  uint8_t consecutive_stuck_swings[std::size_t{NLegs}];  ///< the reaction's count (escalation)
  bool touchdown_late[std::size_t{NLegs}];               ///< still in swing after the planned swing duration
  uint8_t reaction_faults[std::size_t{NLegs}];
};

enum class BoardConfigStatus : uint8_t {
  kOk = 0,
  kBadLegParams,
  kBadObserverConfig,
  kBadDetectorConfig,
  kBadSensorConfig,
  kBadReactionConfig,
  kSoftStopOutsideJointRange,  ///< the reaction's hip or knee soft stop lies outside a leg's joint limits
};

const char* to_string(BoardConfigStatus s);

/// What the planner may change at run time, every leg alike.
template <typename T, int Dof> struct BoardTunables {
  ObserverConfig<T, Dof> observer;
  DetectorConfig<T> detector;
  ReactionParams<T> reaction;
  SwingStrategy strategy = SwingStrategy::kOurs;
  TravelDirection travel = TravelDirection::kForward;
};

template <typename Model, int NLegs> struct BoardConfig {
  using T = typename Model::Scalar;
  static constexpr int kDof = Model::kDof;
  typename Model::Params legs[std::size_t{NLegs}];
  ObserverConfig<T, kDof> observer;
  DetectorConfig<T> detector;
  JointSensorConfig<T> sensors[std::size_t{NLegs}][std::size_t{kDof}];
  ReactionParams<T> reaction;
  SwingStrategy strategy = SwingStrategy::kOurs;  ///< until the planner's first frame says otherwise
  TravelDirection travel = TravelDirection::kForward;
  uint32_t link_timeout_ticks = 100;
  /// The joint speed the actuator law damps with: the angle's difference over
  /// this many ticks (1: the sensor's one-tick speed). One encoder count over
  /// one tick is 2 pi / (2^bits T): 24.5 rad/s at 8 bits and 1 ms, 24.5 N m
  /// through kd = 1, which saturates the joints; over N ticks it is 1/N of it.
  /// The observer keeps the one-tick speed (it is its own low-pass).
  int32_t damping_speed_window_ticks = 8;
};
constexpr int32_t kMaxDampingSpeedWindowTicks = 8;

/// A parameter value from its wire count of micro-units, without a float in
/// the way (the whole part and the fraction separately: |count| <= 1e9).
template <typename T> T value_of_micro(int32_t micro) {
  const int32_t whole = micro / 1000000;
  const int32_t fraction = micro - whole * 1000000;
  return static_cast<T>(whole) + ratio_of_counts(fraction, 1000000, T(0));
}

template <typename Model, int NLegs> class BoardCore {
 public:
  using T = typename Model::Scalar;
  static constexpr int kDof = Model::kDof;
  using Config = BoardConfig<Model, NLegs>;
  using Settings = BoardTunables<T, kDof>;
  using Input = BoardTickInput<NLegs, kDof>;
  using Output = BoardTickOutput<T, NLegs, kDof>;
  using Vector = typename Model::Vector;

  UNTANGLE_SETUP BoardCore() : receiver_(100) {
    for (LegChannel& leg : legs_) leg.observer.attach(leg.model);
  }
  // The observers point at the models inside this object: not copyable.
  BoardCore(const BoardCore&) = delete;
  BoardCore& operator=(const BoardCore&) = delete;

  // Set-up code runs once: built for size (cold), the per-tick path for speed.
  UNTANGLE_SETUP BoardConfigStatus configure(const Config& cfg) {
    Settings s;
    s.observer = cfg.observer;
    s.detector = cfg.detector;
    s.reaction = cfg.reaction;
    s.reaction.period_s = cfg.observer.period_s;
    s.strategy = cfg.strategy;
    s.travel = cfg.travel;
    for (int i = 0; i < NLegs; ++i) {
      LegChannel& leg = legs_[i];
      if (leg.model.set_params(cfg.legs[i]) != ParamStatus::kOk) return BoardConfigStatus::kBadLegParams;
      if (leg.observer.configure(s.observer) != ObserverConfigStatus::kOk) return BoardConfigStatus::kBadObserverConfig;
      if (leg.detector.configure(s.detector, cfg.legs[i], s.travel) != DetectorConfigStatus::kOk)
        return BoardConfigStatus::kBadDetectorConfig;
      for (int j = 0; j < kDof; ++j)
        if (!leg.sensors[j].configure(cfg.sensors[i][j])) return BoardConfigStatus::kBadSensorConfig;
      if constexpr (!kPlanar) {
        if (leg.sagittal_copy.set_params(sagittal_leg_params(cfg.legs[i])) != ParamStatus::kOk)
          return BoardConfigStatus::kBadLegParams;
      }
      const ReactionConfigStatus reaction = leg.reaction.configure(s.reaction, sagittal(leg), s.strategy, s.travel);
      if (reaction == ReactionConfigStatus::kSoftStopOutsideJointRange)
        return BoardConfigStatus::kSoftStopOutsideJointRange;
      if (reaction != ReactionConfigStatus::kOk) return BoardConfigStatus::kBadReactionConfig;
      leg.was_swing = false;
      leg.ticks_since_liftoff = 0;
      leg.swing_ticks = 0;
      leg.settings_version = 0;
      leg.escalation_acknowledged = false;
    }
    settings_ = s;
    settings_version_ = 0;
    level3_accepted_ = false;
    frames_seen_ = 0;
    receiver_ = link::LinkReceiver<link::PlannerCommand>(cfg.link_timeout_ticks);
    period_s_ = cfg.observer.period_s;
    ticks_per_ms_ = T(0.001) / period_s_;
    configured_ = true;
    return BoardConfigStatus::kOk;
  }

  bool configured() const { return configured_; }

  /// The tick's planner bytes into the receiver without a tick of its
  /// clock: a repeated tick (the supervisor does not run the core) must not
  /// lose the bytes that came with it, or cut a frame in half.
  void take_planner_bytes(const Input& in) { receive(in); }

  void tick(const Input& in, Output& out) {
    feed_planner(in);
    const link::PlannerCommand& cmd = receiver_.last_good();
    out.link_timed_out = receiver_.link_timed_out();
    out.param_rejected = take_new_frame_settings(cmd);
    for (int i = 0; i < NLegs; ++i) leg_tick(i, in, cmd, out);
  }

  const Model& model(int leg) const { return legs_[leg].model; }
  /// The planner's last accepted command and its sequence number.
  const link::PlannerCommand& command() const { return receiver_.last_good(); }
  uint16_t last_command_seq() const { return receiver_.last_sequence(); }
  const link::LinkStats& link_stats() const { return receiver_.stats(); }
  /// The settings the planner asked for last (each leg takes them at its next lift-off).
  const Settings& requested_settings() const { return settings_; }
  /// The settings a leg runs now.
  SwingStrategy strategy(int leg) const { return legs_[leg].reaction.strategy(); }
  const ReactionParams<T>& reaction_params(int leg) const { return legs_[leg].reaction.params(); }
  const DetectorConfig<T>& detector_config(int leg) const { return legs_[leg].detector.config(); }
  const ObserverConfig<T, kDof>& observer_config(int leg) const { return legs_[leg].observer.config(); }

 private:
  static constexpr bool kPlanar = std::is_same<Model, PlanarLeg<T>>::value;
  struct NoCopy {};

  /// Everything the board keeps for one leg.
  struct LegChannel {
    Model model;
    /// The hip-knee chain the reaction works on, when it is not the model
    /// itself (spirit3: its sagittal part, ab/ad at zero); see sagittal().
    std::conditional_t<kPlanar, NoCopy, PlanarLeg<T>> sagittal_copy;
    MomentumObserver<Model> observer;
    EntanglementDetector<T, kDof> detector;
    SwingReaction<T> reaction;
    JointSensor<T> sensors[std::size_t{kDof}];
    bool was_swing = false;
    int32_t ticks_since_liftoff = 0;
    int32_t swing_ticks = 0;               ///< the planned swing, from the planner's milliseconds
    uint32_t settings_version = 0;         ///< the requested settings this leg runs
    bool escalation_acknowledged = false;  ///< the planner's acknowledgement, taken at the next lift-off
  };

  void receive(const Input& in) {
    const int n = in.planner_byte_count < kMaxPlannerBytesPerTick ? in.planner_byte_count : kMaxPlannerBytesPerTick;
    receiver_.feed(in.planner_bytes, static_cast<std::size_t>(n));
  }
  void feed_planner(const Input& in) {
    receive(in);
    receiver_.tick();
  }

  /// A newly accepted frame's settings: the requested set with its updates
  /// applied, checked whole. True when the frame's settings were refused
  /// (none of them is taken: a half-applied set could be inconsistent).
  // Out of line and built for size (GCC's cold): it runs once per accepted
  // frame, not per leg, and its few hundred instructions matter less than
  // the 1.3 KB of text it costs at -O2 against the image's 28 KB budget.
  __attribute__((cold, noinline)) bool take_new_frame_settings(const link::PlannerCommand& cmd) {
    const uint32_t accepted = receiver_.stats().frames_accepted;
    if (accepted == frames_seen_) return false;
    frames_seen_ = accepted;
    Settings s = settings_;
    bool ok = cmd.strategy < kSwingStrategyCount;
    if (ok) s.strategy = static_cast<SwingStrategy>(cmd.strategy);
    s.travel = cmd.walk_backward ? TravelDirection::kBackward : TravelDirection::kForward;
    const int n = cmd.param_count < link::kMaxParamUpdates ? cmd.param_count : link::kMaxParamUpdates;
    for (int k = 0; k < n; ++k) ok = apply_update(cmd.params[k], s) && ok;
    ok = ok && legs_[0].observer.check(s.observer) == ObserverConfigStatus::kOk &&
         EntanglementDetector<T, kDof>::check(s.detector) == DetectorConfigStatus::kOk &&
         SwingReaction<T>::check(s.reaction) == ReactionConfigStatus::kOk;
    if (!ok) return true;
    // The acknowledgement is an event: its rising edge marks the legs that are
    // ENTRAPPED now, each takes it at its next lift-off (a planner that keeps
    // accepting does not clear later escalations unseen).
    if (cmd.level3_accepted && !level3_accepted_)
      for (LegChannel& leg : legs_) leg.escalation_acknowledged = leg.reaction.entrapped();
    level3_accepted_ = cmd.level3_accepted;
    if (!same_request(s, settings_, n)) {
      settings_ = s;
      ++settings_version_;
    }
    return false;
  }

  /// Nothing to re-apply when the frame only repeats what was asked.
  static bool same_request(const Settings& a, const Settings& b, int updates) {
    return updates == 0 && a.strategy == b.strategy && a.travel == b.travel;
  }

  /// One (id, value) onto a settings set; false for an id the board does not
  /// own or a value outside what the field can hold (the full checks follow).
  static bool apply_update(const link::ParamUpdate& u, Settings& s) {
    const T v = value_of_micro<T>(u.value_micro);
    switch (u.id) {
      case link::ParamId::kNone: return true;
      case link::ParamId::kRetractVel: s.reaction.retract_vel_radps = v; return true;
      case link::ParamId::kTauPush: s.reaction.tau_push_Nm = v; return true;
      case link::ParamId::kTauContactStart: s.detector.tau_contact_start_Nm = v; return true;
      case link::ParamId::kTauContactEnd: s.detector.tau_contact_end_Nm = v; return true;
      case link::ParamId::kMinSwitch: s.reaction.min_switch_s = v; return true;
      case link::ParamId::kTDown: s.reaction.t_down_s = v; return true;
      case link::ParamId::kTUp: s.detector.t_up_s = v; return true;
      case link::ParamId::kObserverGain:
        for (int j = 0; j < kDof; ++j) s.observer.gain_per_s[j] = v;
        return true;
      case link::ParamId::kResetWindow: s.observer.reset_window_s = v; return true;
      case link::ParamId::kEntrappedSwings:
        // A whole count of swings, 1..255.
        if (u.value_micro % 1000000 != 0 || u.value_micro < 1000000 || u.value_micro > 255000000) return false;
        s.reaction.entrapped_after = static_cast<uint8_t>(u.value_micro / 1000000);
        return true;
      case link::ParamId::kGroundClearance: return false;  // the planner's own: the board runs no nominal swing
    }
    return false;
  }

  /// At a leg's lift-off: the requested settings, if it does not run them yet,
  /// and the planner's acknowledgement of an escalation.
  UNTANGLE_SETUP void take_settings_at_liftoff(LegChannel& leg) {
    if (leg.escalation_acknowledged && leg.reaction.entrapped()) leg.reaction.acknowledge_escalation();
    leg.escalation_acknowledged = false;
    if (leg.settings_version == settings_version_) return;
    // Each part was checked when requested, so none of these refuses it now.
    // The observer takes its configuration in start_swing(), just after.
    leg.observer.request_config(settings_.observer);
    leg.detector.configure(settings_.detector, leg.model.params(), settings_.travel);
    leg.reaction.change_settings(settings_.reaction, settings_.strategy, settings_.travel);
    leg.settings_version = settings_version_;
  }

  static constexpr int kHip = kDof - 2;
  static constexpr int kKnee = kDof - 1;

  /// The hip-knee chain the reaction works on: the leg's own model when
  /// planar (no second copy: 316 B of RAM per leg in float), its sagittal
  /// part when spirit3.
  static const PlanarLeg<T>& sagittal(const LegChannel& leg) {
    if constexpr (kPlanar) {
      return leg.model;
    } else {
      return leg.sagittal_copy;
    }
  }

  /// A leg swings when a live planner says so; on a timed-out link every leg
  /// is held (damped hold), never in swing.
  bool leg_in_swing(const link::PlannerCommand& cmd, int leg) const {
    return !receiver_.link_timed_out() && leg < link::kNumLegs && cmd.mode == link::BoardMode::kWalk &&
           cmd.legs[leg].mode == link::LegMode::kSwing;
  }

  void leg_tick(int i, const Input& in, const link::PlannerCommand& cmd, Output& out) {
    LegChannel& leg = legs_[i];
    Vector q;
    Vector qd;
    Vector tau;
    uint8_t sensor_faults = 0;
    bool speeds_valid = true;
    for (int j = 0; j < kDof; ++j) {
      const JointReading<T> r = leg.sensors[j].update(in.joints[i][j], in.tick);
      speeds_valid = speeds_valid && r.speed_valid;
      q(j) = r.q_rad;
      qd(j) = r.qd_radps;
      tau(j) = r.tau_Nm;
      sensor_faults = static_cast<uint8_t>(sensor_faults | r.faults);
      out.q_rad[i][j] = r.q_rad;
      out.qd_radps[i][j] = r.qd_radps;
      out.tau_measured_Nm[i][j] = r.tau_Nm;
    }
    const bool swing = leg_in_swing(cmd, i);
    if (swing && !leg.was_swing) {
      take_settings_at_liftoff(leg);
      leg.observer.start_swing();
      leg.detector.start_swing();
      leg.ticks_since_liftoff = 0;
      leg.swing_ticks = rounded_count(ticks_per_ms_, cmd.legs[i].swing_duration_ms);
    }
    leg.was_swing = swing;
    // A sensor fault is a missing sample for the observer: it holds r and
    // re-seeds on the next good one (a period of 0 is refused by design).
    // A speed held over a gap is not integrated either (see JointReading).
    if (sensor_faults == 0 && !speeds_valid) {
      leg.observer.skip_sample();
      out.observer_faults[i] = kObserverFaultNone;
    } else {
      const T elapsed = sensor_faults == 0 ? period_s_ : T(0);
      out.observer_faults[i] = leg.observer.step(q, qd, tau, elapsed);
    }
    const Vector& r = leg.observer.residual();
    bool stuck = false;
    bool free_now = true;
    bool unloaded = true;
    for (int j = 0; j < kDof; ++j) out.opposing_Nm[i][j] = T(0);
    if (swing) {
      const DetectorOutput<T, kDof> d = leg.detector.update(r);
      stuck = d.stuck;
      free_now = d.free_condition && !d.input_fault;
      unloaded = d.unloaded_condition && !d.input_fault;
      for (int j = 0; j < kDof; ++j) out.opposing_Nm[i][j] = d.opposing_Nm[j];
    }
    react(i, swing, stuck, free_now, unloaded, q, qd, cmd, out);
    // The swing occupies ticks 0 .. swing_ticks - 1 after lift-off.
    out.touchdown_late[i] = swing && leg.ticks_since_liftoff >= leg.swing_ticks;
    if (swing && leg.ticks_since_liftoff < (1 << 30)) ++leg.ticks_since_liftoff;
    for (int j = 0; j < kDof; ++j) out.residual_Nm[i][j] = r(j);
    out.in_swing[i] = swing;
    out.stuck[i] = stuck;
    out.sensor_faults[i] = sensor_faults;
  }

  void react(int i, bool swing, bool stuck, bool free_now, bool unloaded, const Vector& q, const Vector& qd,
             const link::PlannerCommand& cmd, Output& out) {
    LegChannel& leg = legs_[i];
    SwingInput<T> in{};
    in.swing = swing;
    in.ticks_to_touchdown = leg.swing_ticks - leg.ticks_since_liftoff;
    in.stuck = stuck;
    in.free_condition = free_now;
    in.unloaded = unloaded;
    in.q_rad = Vec2<T>(q(kHip), q(kKnee));
    in.qd_radps = Vec2<T>(qd(kHip), qd(kKnee));
    const Vector& residual = leg.observer.residual();
    in.r_Nm = Vec2<T>(residual(kHip), residual(kKnee));
    // The planner gives the foothold relative to the hip; the reaction works
    // in the chain's base frame.
    const auto& hip = sagittal(leg).params().joints[0].origin_m;
    const link::LegCommand& planned = cmd.legs[i < link::kNumLegs ? i : 0];
    in.foothold_m =
        Vec2<T>(hip.x() + static_cast<T>(planned.foothold_x_m), hip.z() + static_cast<T>(planned.foothold_z_m));
    const SwingOutput<T> r = leg.reaction.update(in);
    out.reaction_state[i] = r.state;
    out.overrides_nominal[i] = r.overrides_nominal;
    out.entrapped[i] = r.entrapped;
    out.consecutive_stuck_swings[i] = r.consecutive_stuck_swings;
    out.reaction_faults[i] = r.faults;
    for (int j = 0; j < kDof; ++j) out.command[i][j] = JointTarget<T>{q(j), T(0), T(0), T(0), T(0)};
    if (r.overrides_nominal) {
      out.command[i][kHip] = r.joints[0];
      out.command[i][kKnee] = r.joints[1];
      // ab/ad (spirit3) holds where it is while the sagittal chain reacts.
      for (int j = 0; j < kHip; ++j) out.command[i][j] = JointTarget<T>{q(j), T(0), abad_hold_kp_, abad_hold_kd_, T(0)};
    }
  }

  T abad_hold_kp_ = T(10);  ///< N m/rad, the nominal swing's gains
  T abad_hold_kd_ = T(1);   ///< N m s/rad
  LegChannel legs_[std::size_t{NLegs}];
  link::LinkReceiver<link::PlannerCommand> receiver_;
  Settings settings_{};
  uint32_t settings_version_ = 0;
  uint32_t frames_seen_ = 0;
  bool level3_accepted_ = false;
  T period_s_ = T(0.001);
  T ticks_per_ms_ = T(1);
  bool configured_ = false;
};

}  // namespace untangle
