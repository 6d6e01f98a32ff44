// What the motor board runs around BoardCore each tick (the core itself is
// board_core.hpp and stays port-free):
//   - tick continuity: a tick number seen twice (or going backwards) is not
//     fed to the core (its sensors and observer assume one period per call)
//     and the previous outputs are held; a tick that comes late (a gap) is
//     run and flagged. Either is flagged in the tick it happens and clears on
//     the next good tick;
//   - actuator commands: where the core's reaction overrides the nominal
//     swing, its joint targets (impedance); elsewhere the command set by the
//     layer above (the nominal swing / stance controller; zero torque by
//     default). All pass through actuator_torque(), so every torque sent is
//     finite and within the joint's limit. A leg with a sensor fault gets
//     zero torque; on a link timeout every joint gets the damped hold (safe mode);
//   - board fault bits (link::FaultBit) and the board -> planner status
//     frame (telemetry): estimates, stuck per leg, consecutive stuck swings,
//     faults, loop statistics.
// Fixed-size, no heap, same work every tick.
#pragma once

#include <cstdint>

#include "firmware/board_core.hpp"
#include "hal/actuator.hpp"
#include "hal/clock.hpp"
#include "hal/fault.hpp"
#include "hal/link/frames.hpp"

namespace untangle {

enum TickFault : uint8_t {
  kTickOk = 0,
  kTickRepeated = 1u << 0,  ///< same (or an earlier) tick number again: core not run, outputs held
  kTickLate = 1u << 1,      ///< ticks were skipped since the last one
};

template <typename Model, int NLegs> class BoardSupervisor {
 public:
  using Core = BoardCore<Model, NLegs>;
  using T = typename Core::T;
  static constexpr int kDof = Core::kDof;
  using Config = typename Core::Config;
  using Input = typename Core::Input;
  using CoreOutput = typename Core::Output;

  struct Output {
    CoreOutput core;
    T tau_command_Nm[NLegs][kDof];   ///< what goes to the drivers
    uint8_t actuator_faults[NLegs];  ///< OR of the leg's ActuatorFault bits
    uint8_t tick_faults;             ///< TickFault bits of this tick
    uint32_t board_faults;           ///< link::FaultBit of this tick
  };

  BoardSupervisor() = default;
  BoardSupervisor(const BoardSupervisor&) = delete;
  BoardSupervisor& operator=(const BoardSupervisor&) = delete;

  /// Configures the core; torque limits come from the legs' parameters.
  /// `hold_kd_Nmsprad` is the safe mode's damping.
  BoardConfigStatus configure(const Config& cfg, T hold_kd_Nmsprad = T(0.5)) {
    const BoardConfigStatus s = core_.configure(cfg);
    if (s != BoardConfigStatus::kOk) return s;
    for (int i = 0; i < NLegs; ++i) {
      for (int j = 0; j < kDof; ++j) {
        limits_[i][j].tau_max_Nm = cfg.legs[i].joints[j].tau_max_Nm;
        commands_[i][j] = JointCommand<T>{};
      }
    }
    hold_ = damped_hold_command(hold_kd_Nmsprad);
    have_tick_ = false;
    last_ = Output{};
    for (int i = 0; i < NLegs; ++i) {
      was_swing_[i] = false;
      stuck_this_swing_[i] = false;
      consecutive_stuck_[i] = 0;
    }
    fault_set_ = FaultSet{};
    reported_overruns_ = 0;
    return s;
  }

  /// The command for one joint from the layer above; used from the next tick.
  void set_command(int leg, int joint, const JointCommand<T>& cmd) {
    if (leg >= 0 && leg < NLegs && joint >= 0 && joint < kDof) commands_[leg][joint] = cmd;
  }

  void tick(const Input& in, Output& out) {
    uint8_t tick_faults = kTickOk;
    if (have_tick_) {
      // Signed distance modulo 2^32: a wrap of the counter is one step ahead.
      const int32_t ahead = static_cast<int32_t>(in.tick - last_tick_);
      if (ahead <= 0) tick_faults = kTickRepeated;
      else if (ahead > 1) tick_faults = kTickLate;
    }
    if (tick_faults & kTickRepeated) {
      out = last_;
      // Nothing new was measured: hold still rather than repeat an active command.
      for (int i = 0; i < NLegs; ++i)
        for (int j = 0; j < kDof; ++j) out.tau_command_Nm[i][j] = T(0);
      out.tick_faults = tick_faults;
      return;
    }
    core_.tick(in, out.core);
    last_tick_ = in.tick;
    have_tick_ = true;
    uint32_t faults = out.core.link_timed_out ? static_cast<uint32_t>(link::kFaultLinkTimeout) : 0u;
    for (int i = 0; i < NLegs; ++i) {
      const uint8_t sf = out.core.sensor_faults[i];
      if (sf & (kJointSensorEncoderJump | kJointSensorStale | kJointSensorNotConfigured)) faults |= link::kFaultEncoder;
      if (sf & kJointSensorCurrentRange) faults |= link::kFaultCurrentSensor;
      uint8_t af = 0;
      for (int j = 0; j < kDof; ++j) {
        const JointCommand<T> off{};
        const JointCommand<T> reaction = from_target(out.core.command[i][j]);
        const JointCommand<T>& cmd = sf != 0                        ? off
                                     : out.core.link_timed_out      ? hold_
                                     : out.core.overrides_nominal[i] ? reaction
                                                                     : commands_[i][j];
        const ActuatorOutput<T> a =
            actuator_torque(cmd, out.core.q_rad[i][j], out.core.qd_radps[i][j], limits_[i][j]);
        out.tau_command_Nm[i][j] = a.tau_Nm;
        af = static_cast<uint8_t>(af | a.faults);
      }
      if (af & kActuatorSaturated) faults |= link::kFaultTorqueSaturated;
      out.actuator_faults[i] = af;
    }
    out.tick_faults = tick_faults;
    out.board_faults = faults;
    fault_set_.update(faults);
    count_stuck_swings(out.core);
    last_ = out;
  }

  /// The status frame for the planner, from the last tick's outputs and the
  /// loop's timing (`sub_ticks_per_us`: the clock's sub-ticks per microsecond,
  /// e.g. 25 for SysTick at 25 MHz). Starts a new fault reporting period.
  link::BoardStatus status(const LoopTiming& timing, uint32_t sub_ticks_per_us) {
    link::BoardStatus st{};
    const CoreOutput& c = last_.core;
    // The mode running: the planner's, unless the link timed out (safe mode).
    st.mode = c.link_timed_out ? link::BoardMode::kDampedHold : core_.command().mode;
    st.last_command_seq = core_.last_command_seq();
    uint32_t faults = fault_set_.take_report();
    if (timing.overruns != reported_overruns_) faults |= link::kFaultLoopOverrun;
    reported_overruns_ = timing.overruns;
    st.faults = faults;
    // The wire carries abad, hip, knee; a planar leg (hip, knee) fills the last two.
    constexpr int kFirst = link::kJointsPerLeg - kDof;
    static_assert(kFirst >= 0, "more joints than the link carries");
    for (int i = 0; i < NLegs && i < link::kNumLegs; ++i) {
      for (int j = 0; j < kDof; ++j) st.joint_torque_est_Nm[i][kFirst + j] = static_cast<float>(c.residual_Nm[i][j]);
      st.legs[i].stuck = c.stuck[i];
      st.legs[i].consecutive_stuck_swings = consecutive_stuck_[i];
      // Same numbering on the wire as in the core (0 nominal .. 3 extend-descend).
      st.legs[i].reaction = static_cast<link::ReactionState>(static_cast<uint8_t>(c.reaction_state[i]));
      st.legs[i].entrapped = c.entrapped[i];
    }
    st.loop.overruns = timing.overruns;
    const uint32_t per_us = sub_ticks_per_us == 0 ? 1u : sub_ticks_per_us;
    st.loop.worst_tick_us = timing.worst_sub_ticks / per_us;
    st.loop.tick_counter = timing.ticks;
    const uint32_t rejected = core_.link_stats().rejected_total();
    st.rx_rejected_frames = static_cast<uint16_t>(rejected > 0xFFFFu ? 0xFFFFu : rejected);
    return st;
  }

  uint8_t consecutive_stuck_swings(int leg) const { return consecutive_stuck_[leg]; }

  const Core& core() const { return core_; }
  /// The impedance command for a reaction target (what tick() hands the actuator law).
  static JointCommand<T> from_target(const JointTarget<T>& t) {
    JointCommand<T> c;
    c.mode = ActuatorMode::kImpedance;
    c.tau_ff_Nm = t.tau_ff_Nm;
    c.q_des_rad = t.q_des_rad;
    c.qd_des_radps = t.qd_des_radps;
    c.kp_Nmprad = t.kp_Nmprad;
    c.kd_Nmsprad = t.kd_Nmsprad;
    return c;
  }

  const FaultSet& faults() const { return fault_set_; }
  const ActuatorLimits<T>& limits(int leg, int joint) const { return limits_[leg][joint]; }

 private:

  /// A swing that ended with the leg stuck at any time counts; a free one resets.
  void count_stuck_swings(const CoreOutput& c) {
    for (int i = 0; i < NLegs; ++i) {
      if (c.in_swing[i] && c.stuck[i]) stuck_this_swing_[i] = true;
      if (was_swing_[i] && !c.in_swing[i]) {
        if (stuck_this_swing_[i]) {
          if (consecutive_stuck_[i] < 255) ++consecutive_stuck_[i];
        } else {
          consecutive_stuck_[i] = 0;
        }
        stuck_this_swing_[i] = false;
      }
      was_swing_[i] = c.in_swing[i];
    }
  }

  Core core_;
  ActuatorLimits<T> limits_[NLegs][kDof];
  JointCommand<T> commands_[NLegs][kDof];
  JointCommand<T> hold_{};
  FaultSet fault_set_{};
  Output last_{};
  uint32_t last_tick_ = 0;
  bool have_tick_ = false;
  bool was_swing_[NLegs] = {};
  bool stuck_this_swing_[NLegs] = {};
  uint8_t consecutive_stuck_[NLegs] = {};
  uint32_t reported_overruns_ = 0;
};

}  // namespace untangle
