// The link means what it says: the board takes the planner's per-joint
// commands, its parameter updates, strategy, direction and escalation
// acknowledgement, checks them, applies settings at a leg's lift-off (never
// mid-swing), and refuses a bad set with the documented fault bit.
#include <cmath>
#include <cstdint>

#include "fw_test_support.hpp"

#include "CppUTest/TestHarness.h"

using namespace fw_test;

namespace {

/// A board fed still samples and one planner frame per tick.
struct Rig {
  Board board;
  link::LinkTransmitter tx;
  Board::Output out{};
  uint32_t t = 0;

  Rig() { CHECK(board.configure(default_planar_board_config<4>()) == BoardConfigStatus::kOk); }
  void step(const link::PlannerCommand& cmd) {
    Input in = still_input(t++);
    add_frame(in, tx, cmd);
    board.tick(in, out);
  }
};

link::ParamUpdate param(link::ParamId id, int32_t micro) { return link::ParamUpdate{id, micro}; }

}  // namespace

TEST_GROUP(LinkSettings){};

// A stance leg runs the planner's impedance command: tau = tau_ff + kp (q_des - q) + kd (0 - qd),
// the still pose giving qd = 0.
TEST(LinkSettings, StanceLegRunsThePlannersJointCommand) {
  Rig r;
  link::PlannerCommand cmd = walk_command(-1);
  cmd.legs[2].joints[2] = link::JointCommandWire{1.5f, 0.0f, 10.0f, 1.0f, 0.25f};  // FR knee
  for (int k = 0; k < 3; ++k) r.step(cmd);
  DOUBLES_EQUAL(0.25 + 10.0 * (1.5 - static_cast<double>(r.out.core.q_rad[2][1])), r.out.tau_command_Nm[2][1], 1e-5);
  // The board mode DAMPED_HOLD overrides the joint commands: damping only, the leg still.
  cmd.mode = link::BoardMode::kDampedHold;
  r.step(cmd);
  DOUBLES_EQUAL(0.0, r.out.tau_command_Nm[2][1], 1e-6);
}

// A parameter update sent mid-swing reaches the swinging leg only at its
// next lift-off; a stance leg takes it at its own next lift-off.
TEST(LinkSettings, ParameterUpdateAppliesAtTheNextLiftOffNotMidSwing) {
  Rig r;
  link::PlannerCommand swing0 = walk_command(0);
  for (int k = 0; k < 5; ++k) r.step(swing0);  // leg 0 in swing
  link::PlannerCommand with = swing0;
  with.param_count = 1;
  with.params[0] = param(link::ParamId::kTauContactStart, 3500000);  // 3.5 N m
  r.step(with);
  CHECK_FALSE(r.out.core.param_rejected);
  DOUBLES_EQUAL(3.5, r.board.core().requested_settings().detector.tau_contact_start_Nm, 1e-6);
  DOUBLES_EQUAL(2.0, r.board.core().detector_config(0).tau_contact_start_Nm, 1e-6);  // mid-swing: unchanged
  for (int k = 0; k < 5; ++k) r.step(swing0);
  DOUBLES_EQUAL(2.0, r.board.core().detector_config(0).tau_contact_start_Nm, 1e-6);
  const link::PlannerCommand stance = walk_command(-1);
  r.step(stance);  // touchdown
  DOUBLES_EQUAL(2.0, r.board.core().detector_config(0).tau_contact_start_Nm, 1e-6);
  r.step(swing0);  // the next lift-off
  DOUBLES_EQUAL(3.5, r.board.core().detector_config(0).tau_contact_start_Nm, 1e-6);
  DOUBLES_EQUAL(2.0, r.board.core().detector_config(1).tau_contact_start_Nm, 1e-6);  // leg 1 has not lifted off
}

// The value is the wire count itself: 0.1 s exactly (100000 micro-units) and
// a 31-bit count come through without a float in the way.
TEST(LinkSettings, ParameterValueIsTheExactCount) {
  DOUBLES_EQUAL(0.1, value_of_micro<double>(100000), 0.0);
  DOUBLES_EQUAL(806.0928, value_of_micro<double>(806092800), 1e-12);
  DOUBLES_EQUAL(-999.999999, value_of_micro<double>(-999999999), 1e-12);
  CHECK_EQUAL(8.060928f, value_of_micro<float>(8060928));
}

// A set the board cannot run (end threshold above start; an observer gain
// with K_O T >= 1; an id the board does not own; a fractional swing count)
// is refused whole: the fault bit is raised and nothing changes.
TEST(LinkSettings, InvalidUpdateIsRefusedWholeWithTheFault) {
  const link::ParamUpdate bad[] = {
      param(link::ParamId::kTauContactEnd, 5000000),    // 5 N m > start 2 N m
      param(link::ParamId::kObserverGain, 1000000000),  // 1000 /s: K_O T = 1
      param(link::ParamId::kGroundClearance, 100000),   // the planner's own
      param(link::ParamId::kEntrappedSwings, 2500000),  // 2.5 swings
  };
  for (const link::ParamUpdate& b : bad) {
    Rig r;
    link::PlannerCommand cmd = walk_command(-1);
    cmd.param_count = 2;
    cmd.params[0] = param(link::ParamId::kRetractVel, 12000000);  // fine alone
    cmd.params[1] = b;
    r.step(cmd);
    CHECK_TRUE(r.out.core.param_rejected);
    CHECK((r.out.board_faults & link::kFaultParamRejected) != 0);
    DOUBLES_EQUAL(15.0, r.board.core().requested_settings().reaction.retract_vel_radps, 1e-6);
    const link::BoardStatus st = r.board.status(LoopTiming{}, 1);
    CHECK((st.faults & link::kFaultParamRejected) != 0);
    // The next frame without updates clears the condition.
    r.step(walk_command(-1));
    CHECK_FALSE(r.out.core.param_rejected);
  }
}

// Strategy and direction from the frame, at the lift-off: default -> always_retract.
TEST(LinkSettings, StrategyFromTheFrameAppliesAtLiftOff) {
  Rig r;
  link::PlannerCommand cmd = walk_command(-1);
  cmd.strategy = static_cast<uint8_t>(SwingStrategy::kAlwaysRetract);
  r.step(cmd);
  CHECK(r.board.core().strategy(0) == SwingStrategy::kOurs);  // boot setting until lift-off
  link::PlannerCommand swing = walk_command(0);
  swing.strategy = cmd.strategy;
  r.step(swing);
  CHECK(r.board.core().strategy(0) == SwingStrategy::kAlwaysRetract);
  CHECK(r.out.core.reaction_state[0] == ReactionState::kRetract);  // always_retract retracts at once
  CHECK(r.board.core().strategy(1) == SwingStrategy::kOurs);
}

// Status frames report what was measured and decided, in the link's joint slots.
TEST(LinkSettings, StatusCarriesTheMeasuredJoints) {
  Rig r;
  for (int k = 0; k < 3; ++k) r.step(walk_command(-1));
  const link::BoardStatus st = r.board.status(LoopTiming{}, 1);
  for (int i = 0; i < 4; ++i) {
    DOUBLES_EQUAL(r.out.core.q_rad[i][0], st.joints[i][1].q_rad, 0.0);
    DOUBLES_EQUAL(r.out.core.q_rad[i][1], st.joints[i][2].q_rad, 0.0);
    DOUBLES_EQUAL(r.out.core.tau_measured_Nm[i][1], st.joints[i][2].tau_Nm, 0.0);
    DOUBLES_EQUAL(0.0, st.joints[i][0].q_rad, 0.0);  // no ab/ad on a planar leg
  }
}

// The watchdog's reset is reported once, in the next status frame.
TEST(LinkSettings, WatchdogResetIsReportedOnce) {
  Rig r;
  r.board.note_watchdog_reset();
  r.step(walk_command(-1));
  CHECK((r.board.status(LoopTiming{}, 1).faults & link::kFaultWatchdog) != 0);
  r.step(walk_command(-1));
  CHECK((r.board.status(LoopTiming{}, 1).faults & link::kFaultWatchdog) == 0);
}

// Escalation: three swings stuck in a row raise ENTRAPPED; the planner's
// acknowledgement (the rising edge of level3_accepted) restarts the count at
// the leg's next lift-off, so ENTRAPPED then means stuck again under level 3.
TEST(LinkSettings, EscalationAcknowledgementRestartsTheCountAtLiftOff) {
  Rig r;
  const BoardConfig<Model, 4> cfg = default_planar_board_config<4>();
  const double per_count = static_cast<double>(cfg.sensors[0][1].torque_constant_NmpA * cfg.sensors[0][1].current_lsb_A);
  // A knee torque of -8 N m against the still pose: r_knee ~ +8 N m, s_knee = +1 walking forward.
  const int16_t pushed = static_cast<int16_t>(std::lround(-8.0 / per_count));
  auto step = [&](const link::PlannerCommand& cmd) {
    Input in = still_input(r.t++);
    in.joints[0][1].current_counts = pushed;
    add_frame(in, r.tx, cmd);
    r.board.tick(in, r.out);
  };
  link::PlannerCommand swing = walk_command(0);
  link::PlannerCommand stance = walk_command(-1);
  swing.strategy = stance.strategy = static_cast<uint8_t>(SwingStrategy::kOurs);
  auto swing_then_stance = [&](bool accepted) {
    swing.level3_accepted = stance.level3_accepted = accepted;
    bool stuck = false;
    for (int k = 0; k < 270; ++k) {
      step(swing);
      stuck = stuck || r.out.core.stuck[0];
    }
    for (int k = 0; k < 270; ++k) step(stance);
    return stuck;
  };
  for (int n = 1; n <= 3; ++n) {
    CHECK_TRUE(swing_then_stance(false));
    LONGS_EQUAL(n, r.out.core.consecutive_stuck_swings[0]);
  }
  CHECK_TRUE(r.out.core.entrapped[0]);
  CHECK_TRUE(r.board.status(LoopTiming{}, 1).legs[0].entrapped);
  // Accepted during stance: nothing changes until the lift-off.
  swing.level3_accepted = stance.level3_accepted = true;
  step(stance);
  CHECK_TRUE(r.out.core.entrapped[0]);
  step(swing);  // lift-off: acknowledged
  CHECK_FALSE(r.out.core.entrapped[0]);
  LONGS_EQUAL(0, r.out.core.consecutive_stuck_swings[0]);
  for (int k = 0; k < 269; ++k) step(swing);
  for (int k = 0; k < 270; ++k) step(stance);
  LONGS_EQUAL(1, r.out.core.consecutive_stuck_swings[0]);  // still stuck under level 3: counting again
  // The acknowledgement is an edge: kept true, it does not clear the next escalation.
  CHECK_TRUE(swing_then_stance(true));
  CHECK_TRUE(swing_then_stance(true));
  LONGS_EQUAL(3, r.out.core.consecutive_stuck_swings[0]);
  CHECK_TRUE(r.out.core.entrapped[0]);
  step(swing);
  CHECK_TRUE(r.out.core.entrapped[0]);
}

// A repeated tick does not run the core but keeps its planner bytes: a frame
// split across it is whole on the next tick.
TEST(LinkSettings, RepeatedTickKeepsItsPlannerBytes) {
  Rig r;
  r.step(walk_command(-1));
  const uint32_t accepted = r.board.core().link_stats().frames_accepted;
  Input frame = still_input(r.t);
  add_frame(frame, r.tx, walk_command(-1));
  const uint16_t half = static_cast<uint16_t>(frame.planner_byte_count / 2);
  Input first = still_input(r.t);
  first.planner_byte_count = half;
  std::memcpy(first.planner_bytes, frame.planner_bytes, half);
  r.board.tick(first, r.out);
  Input repeated = still_input(r.t);  // the same tick number again
  repeated.planner_byte_count = static_cast<uint16_t>(frame.planner_byte_count - half);
  std::memcpy(repeated.planner_bytes, frame.planner_bytes + half, repeated.planner_byte_count);
  r.board.tick(repeated, r.out);
  CHECK((r.out.tick_faults & kTickRepeated) != 0);
  LONGS_EQUAL(accepted + 1, r.board.core().link_stats().frames_accepted);
  LONGS_EQUAL(0, r.board.core().link_stats().rejected_total());
}

// TOUCHDOWN_LATE: still in swing on the first tick past the planned swing.
TEST(LinkSettings, TouchdownLateFromTheFirstTickPastThePlannedSwing) {
  Rig r;
  link::PlannerCommand swing = walk_command(0);
  swing.legs[0].swing_duration_ms = 10;  // 10 ticks: swing ticks 0..9 after lift-off
  for (int k = 0; k < 10; ++k) {
    r.step(swing);
    CHECK_FALSE(r.out.core.touchdown_late[0]);
  }
  r.step(swing);  // the 11th tick in swing
  CHECK_TRUE(r.out.core.touchdown_late[0]);
  CHECK_TRUE(r.board.status(LoopTiming{}, 1).legs[0].touchdown_late);
  r.step(walk_command(-1));  // touchdown
  CHECK_FALSE(r.out.core.touchdown_late[0]);
}
