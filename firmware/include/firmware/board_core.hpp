// The motor board's per-tick computation, independent of any port: the same
// code runs in the firmware image and, through the host port, inside
// sim_host. One tick:
//   1. planner bytes -> link receiver (COBS, CRC, sequence checks; the last
//      good command is kept; a timeout is reported);
//   2. per leg, per joint: raw encoder and current counts -> q, qd, tau;
//   3. per leg: a stance -> swing transition in the planner's leg mode is the
//      (planned) lift-off: the observer's re-initialisation window opens and
//      the detector's swing clock starts;
//   4. per leg: observer step, and in swing the detector;
//   5. per leg: the swing reaction (on the sagittal hip-knee chain; ab/ad, if
//      any, holds), which either leaves the planner's nominal swing alone or
//      supplies the leg's joint targets;
//   6. telemetry out (estimates, decisions, commands, faults).
// Everything is fixed-size; the loop count is the same every tick.
#pragma once

#include <cstdint>

#include "hal/joint_sensor.hpp"
#include "hal/link/frames.hpp"
#include "hal/link/link_receiver.hpp"
#include "observer/entanglement_detector.hpp"
#include "observer/momentum_observer.hpp"
#include "leg_model/spirit40_params.hpp"
#include "reaction/swing_reaction.hpp"

namespace untangle {

/// Most planner bytes a single tick carries (a whole command frame is 125).
constexpr int kMaxPlannerBytesPerTick = 160;

template <int NLegs, int Dof> struct BoardTickInput {
  uint32_t tick;                               ///< the board's control tick
  RawJointSample joints[NLegs][Dof];
  uint16_t planner_byte_count;                 ///< bytes that arrived from the planner since the last tick
  uint8_t planner_bytes[kMaxPlannerBytesPerTick];
};

template <typename T, int NLegs, int Dof> struct BoardTickOutput {
  T q_rad[NLegs][Dof];
  T qd_radps[NLegs][Dof];
  T tau_measured_Nm[NLegs][Dof];
  T residual_Nm[NLegs][Dof];     ///< observer estimate r
  T opposing_Nm[NLegs][Dof];     ///< s_j r_j
  bool in_swing[NLegs];
  bool stuck[NLegs];
  uint8_t sensor_faults[NLegs];  ///< OR of the leg's JointSensorFault bits
  uint8_t observer_faults[NLegs];
  bool link_timed_out;
  // The reaction's outputs (recorded in the replay file too).
  ReactionState reaction_state[NLegs];
  bool overrides_nominal[NLegs];     ///< true: `command` replaces the planner's swing for this leg
  JointTarget<T> command[NLegs][Dof];  ///< joint targets while overriding (ab/ad holds)
  bool entrapped[NLegs];
  uint8_t reaction_faults[NLegs];
};

enum class BoardConfigStatus : uint8_t {
  kOk = 0,
  kBadLegParams,
  kBadObserverConfig,
  kBadDetectorConfig,
  kBadSensorConfig,
  kBadReactionConfig,
};

const char* to_string(BoardConfigStatus s);

template <typename Model, int NLegs> struct BoardConfig {
  using T = typename Model::Scalar;
  static constexpr int kDof = Model::kDof;
  typename Model::Params legs[NLegs];
  ObserverConfig<T, kDof> observer;
  DetectorConfig<T> detector;
  JointSensorConfig<T> sensors[NLegs][kDof];
  ReactionParams<T> reaction;
  SwingStrategy strategy = SwingStrategy::kOurs;
  TravelDirection travel = TravelDirection::kForward;
  uint32_t link_timeout_ticks = 100;
};

template <typename Model, int NLegs> class BoardCore {
 public:
  using T = typename Model::Scalar;
  static constexpr int kDof = Model::kDof;
  using Config = BoardConfig<Model, NLegs>;
  using Input = BoardTickInput<NLegs, kDof>;
  using Output = BoardTickOutput<T, NLegs, kDof>;
  using Vector = typename Model::Vector;

  BoardCore() : receiver_(100) {
    for (int i = 0; i < NLegs; ++i) observers_[i].attach(models_[i]);
  }
  // The observers point at the models inside this object: not copyable.
  BoardCore(const BoardCore&) = delete;
  BoardCore& operator=(const BoardCore&) = delete;

  BoardConfigStatus configure(const Config& cfg) {
    for (int i = 0; i < NLegs; ++i) {
      if (models_[i].set_params(cfg.legs[i]) != ParamStatus::kOk) return BoardConfigStatus::kBadLegParams;
      if (observers_[i].configure(cfg.observer) != ObserverConfigStatus::kOk)
        return BoardConfigStatus::kBadObserverConfig;
      if (detectors_[i].configure(cfg.detector, cfg.legs[i], cfg.travel) != DetectorConfigStatus::kOk)
        return BoardConfigStatus::kBadDetectorConfig;
      for (int j = 0; j < kDof; ++j)
        if (!sensors_[i][j].configure(cfg.sensors[i][j])) return BoardConfigStatus::kBadSensorConfig;
      if (sagittal_[i].set_params(sagittal_params(cfg.legs[i])) != ParamStatus::kOk)
        return BoardConfigStatus::kBadLegParams;
      ReactionParams<T> rp = cfg.reaction;
      rp.period_s = cfg.observer.period_s;
      if (reactions_[i].configure(rp, sagittal_[i], cfg.strategy, cfg.travel) != ReactionConfigStatus::kOk)
        return BoardConfigStatus::kBadReactionConfig;
      was_swing_[i] = false;
      ticks_since_liftoff_[i] = 0;
      swing_ticks_[i] = 0;
    }
    receiver_ = link::LinkReceiver<link::PlannerCommand>(cfg.link_timeout_ticks);
    period_s_ = cfg.observer.period_s;
    ticks_per_ms_ = T(0.001) / period_s_;
    configured_ = true;
    return BoardConfigStatus::kOk;
  }

  bool configured() const { return configured_; }

  void tick(const Input& in, Output& out) {
    feed_planner(in);
    const link::PlannerCommand& cmd = receiver_.last_good();
    out.link_timed_out = receiver_.link_timed_out();
    for (int i = 0; i < NLegs; ++i) leg_tick(i, in, cmd, out);
  }

  const Model& model(int leg) const { return models_[leg]; }
  /// The planner's last accepted command and its sequence number.
  const link::PlannerCommand& command() const { return receiver_.last_good(); }
  uint16_t last_command_seq() const { return receiver_.last_sequence(); }
  const link::LinkStats& link_stats() const { return receiver_.stats(); }

 private:
  void feed_planner(const Input& in) {
    const int n = in.planner_byte_count < kMaxPlannerBytesPerTick ? in.planner_byte_count : kMaxPlannerBytesPerTick;
    receiver_.feed(in.planner_bytes, static_cast<std::size_t>(n));
    receiver_.tick();
  }

  static constexpr int kHip = kDof - 2;
  static constexpr int kKnee = kDof - 1;

  /// The hip-knee chain the reaction works on: the leg itself when planar,
  /// its sagittal part (ab/ad at zero) when spirit3.
  static LegParams<T, 2> sagittal_params(const LegParams<T, 2>& p) { return p; }
  static LegParams<T, 2> sagittal_params(const LegParams<T, 3>& p) { return sagittal_leg_params(p); }

  /// A leg swings when a live planner says so; on a timed-out link every leg
  /// is held (damped hold), never in swing.
  bool leg_in_swing(const link::PlannerCommand& cmd, int leg) const {
    return !receiver_.link_timed_out() && leg < link::kNumLegs && cmd.mode == link::BoardMode::kWalk &&
           cmd.legs[leg].mode == link::LegMode::kSwing;
  }

  void leg_tick(int i, const Input& in, const link::PlannerCommand& cmd, Output& out) {
    Vector q;
    Vector qd;
    Vector tau;
    uint8_t sensor_faults = 0;
    bool speeds_valid = true;
    for (int j = 0; j < kDof; ++j) {
      const JointReading<T> r = sensors_[i][j].update(in.joints[i][j], in.tick);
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
    if (swing && !was_swing_[i]) {
      observers_[i].start_swing();
      detectors_[i].start_swing();
      ticks_since_liftoff_[i] = 0;
      // Planned swing length in ticks, from the planner's milliseconds.
      swing_ticks_[i] = rounded_count(ticks_per_ms_, cmd.legs[i].swing_duration_ms);
    }
    was_swing_[i] = swing;
    MomentumObserver<Model>& obs = observers_[i];
    // A sensor fault is a missing sample for the observer: it holds r and
    // re-seeds on the next good one (a period of 0 is refused by design).
    // A speed held over a gap is not integrated either (see JointReading).
    if (sensor_faults == 0 && !speeds_valid) {
      obs.skip_sample();
      out.observer_faults[i] = kObserverFaultNone;
    } else {
      const T elapsed = sensor_faults == 0 ? period_s_ : T(0);
      out.observer_faults[i] = obs.step(q, qd, tau, elapsed);
    }
    const Vector& r = obs.residual();
    bool stuck = false;
    bool free_now = true;
    for (int j = 0; j < kDof; ++j) out.opposing_Nm[i][j] = T(0);
    if (swing) {
      const DetectorOutput<T, kDof> d = detectors_[i].update(r);
      stuck = d.stuck;
      free_now = d.free_condition && !d.input_fault;
      for (int j = 0; j < kDof; ++j) out.opposing_Nm[i][j] = d.opposing_Nm[j];
    }
    react(i, swing, stuck, free_now, q, qd, cmd, out);
    if (swing && ticks_since_liftoff_[i] < (1 << 30)) ++ticks_since_liftoff_[i];
    for (int j = 0; j < kDof; ++j) out.residual_Nm[i][j] = r(j);
    out.in_swing[i] = swing;
    out.stuck[i] = stuck;
    out.sensor_faults[i] = sensor_faults;
  }

  void react(int i, bool swing, bool stuck, bool free_now, const Vector& q, const Vector& qd,
             const link::PlannerCommand& cmd, Output& out) {
    SwingInput<T> in{};
    in.swing = swing;
    in.ticks_to_touchdown = swing_ticks_[i] - ticks_since_liftoff_[i];
    in.stuck = stuck;
    in.free_condition = free_now;
    in.q_rad = Vec2<T>(q(kHip), q(kKnee));
    in.qd_radps = Vec2<T>(qd(kHip), qd(kKnee));
    // The planner gives the foothold relative to the hip; the reaction works
    // in the chain's base frame.
    const auto& hip = sagittal_[i].params().joints[0].origin_m;
    const link::LegCommand& leg = cmd.legs[i < link::kNumLegs ? i : 0];
    in.foothold_m = Vec2<T>(hip.x() + static_cast<T>(leg.foothold_x_m), hip.z() + static_cast<T>(leg.foothold_z_m));
    const SwingOutput<T> r = reactions_[i].update(in);
    out.reaction_state[i] = r.state;
    out.overrides_nominal[i] = r.overrides_nominal;
    out.entrapped[i] = r.entrapped;
    out.reaction_faults[i] = r.faults;
    for (int j = 0; j < kDof; ++j) out.command[i][j] = JointTarget<T>{q(j), T(0), T(0), T(0), T(0)};
    if (r.overrides_nominal) {
      out.command[i][kHip] = r.joints[0];
      out.command[i][kKnee] = r.joints[1];
      // ab/ad (spirit3) holds where it is while the sagittal chain reacts.
      for (int j = 0; j < kHip; ++j)
        out.command[i][j] = JointTarget<T>{q(j), T(0), cfg_hold_kp_, cfg_hold_kd_, T(0)};
    }
  }

  Model models_[NLegs];
  PlanarLeg<T> sagittal_[NLegs];
  SwingReaction<T> reactions_[NLegs];
  int32_t ticks_since_liftoff_[NLegs] = {};
  int32_t swing_ticks_[NLegs] = {};
  T cfg_hold_kp_ = T(10);
  T cfg_hold_kd_ = T(1);
  MomentumObserver<Model> observers_[NLegs];
  EntanglementDetector<T, kDof> detectors_[NLegs];
  JointSensor<T> sensors_[NLegs][kDof];
  link::LinkReceiver<link::PlannerCommand> receiver_;
  bool was_swing_[NLegs] = {};
  T period_s_ = T(0.001);
  T ticks_per_ms_ = T(1);
  bool configured_ = false;
};

}  // namespace untangle
