// Each injected fault kind in the closed loop (the board on the simulator's
// port, the planner on the link): what the board must do, checked tick by
// tick against the injection's own schedule.
//   sensor kinds: flagged in their own tick, that leg at zero torque while
//                 flagged, back to the planner's commands on good data;
//   damaged frames: rejected and counted in the tick they arrive, the last
//                 good command runs on, the link stays live;
//   link loss: LINK_TIMEOUT and the damped hold once the timeout runs out,
//                 live again with the first frame back;
//   late tick: flagged in the first tick the board runs again;
//   repeated tick: flagged, the core not run, zero torque that tick.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "firmware/board_supervisor.hpp"
#include "sim_plant/simulation.hpp"

#include "CppUTest/TestHarness.h"

using namespace untangle;
using namespace untangle::sim;

namespace {

constexpr int64_t kAt = 1500;  // after start-up, mid-walk

SimulationConfig with_fault(FaultKind kind, int64_t ticks, int leg = 0, int joint = 1) {
  SimulationConfig c;
  FaultEvent e;
  e.kind = kind;
  e.start_tick = kAt;
  e.ticks = ticks;
  e.leg = leg;
  e.joint = joint;
  c.faults.events.push_back(e);
  return c;
}

/// Steps until the board has run tick `tick` (the state then is that tick's).
void run_to(Simulation& sim, int64_t tick) {
  while (sim.tick() < tick && !sim.fault()) sim.step();
}

bool leg_unpowered(const Simulation& sim, int leg) {
  return sim.port().last().tau_command_Nm[static_cast<size_t>(leg)].norm() == 0.0;
}

}  // namespace

TEST_GROUP(FaultInjection){};

TEST(FaultInjection, SensorFaultsAreFlaggedInTheirTickAndTheLegRecovers) {
  // A count jump is a one-tick glitch here: a count that stays offset is
  // caught on its first tick, then taken as the angle (one absolute encoder
  // cannot tell a settled offset from motion), and caught again when it ends.
  const FaultKind kinds[] = {FaultKind::kSensorDropout, FaultKind::kStaleEncoder, FaultKind::kCountJump,
                             FaultKind::kCurrentSpike, FaultKind::kInvalidRaw};
  for (FaultKind kind : kinds) {
    const int64_t ticks = kind == FaultKind::kCountJump ? 1 : 3;
    Simulation sim(with_fault(kind, ticks));
    run_to(sim, kAt - 1);
    CHECK_EQUAL(0, sim.state().legs[0].board_faults);
    CHECK_FALSE(leg_unpowered(sim, 0));
    for (int64_t k = kAt; k < kAt + ticks; ++k) {
      run_to(sim, k);
      CHECK_TEXT(sim.port().last().core.sensor_faults[0] != 0, fault_kind_name(kind));
      CHECK_TEXT(leg_unpowered(sim, 0), fault_kind_name(kind));
      CHECK_TEXT(sim.port().last().core.sensor_faults[1] == 0, fault_kind_name(kind));  // other legs untouched
      CHECK_TEXT((sim.state().board_faults & (link::kFaultEncoder | link::kFaultCurrentSensor)) != 0, fault_kind_name(kind));
    }
    run_to(sim, kAt + ticks);  // good data again
    CHECK_TEXT(sim.port().last().core.sensor_faults[0] == 0, fault_kind_name(kind));
    CHECK_TEXT(!leg_unpowered(sim, 0), fault_kind_name(kind));
    run_to(sim, 3000);
    CHECK_TEXT(!sim.fault() && !has_fallen(sim.plant()), fault_kind_name(kind));
    CHECK_TEXT(sim.state().body_position_m.x() > 0.5, fault_kind_name(kind));  // it walked on
    LONGS_EQUAL(1, sim.port().fault_counts().flagged[static_cast<size_t>(kind)]);
    LONGS_EQUAL(ticks, sim.port().fault_counts().zero_torque_leg_ticks);
  }
}

TEST(FaultInjection, DamagedFramesAreRejectedAndTheLinkStaysLive) {
  const FaultKind kinds[] = {FaultKind::kFrameCorrupt, FaultKind::kFrameDuplicate, FaultKind::kFrameReorder,
                             FaultKind::kFrameDrop};
  for (FaultKind kind : kinds) {
    Simulation sim(with_fault(kind, 5));
    run_to(sim, kAt);
    const uint32_t before = sim.port().last().rejected_frames;
    // Through the window and after it, tick by tick: the board keeps running
    // the planner's commands (its last good frame), never the hold.
    for (int64_t k = kAt; k < kAt + 50; ++k) {
      run_to(sim, k);
      CHECK_TEXT(!sim.state().safe_mode && !sim.port().last().core.link_timed_out, fault_kind_name(kind));
      for (int i = 0; i < kLegCount; ++i) CHECK_TEXT(!leg_unpowered(sim, i), fault_kind_name(kind));
    }
    const uint32_t rejected = sim.port().last().rejected_frames - before;
    if (kind == FaultKind::kFrameDrop) {
      LONGS_EQUAL(0, rejected);  // nothing arrives to reject
    } else {
      CHECK_TEXT(rejected >= 1, fault_kind_name(kind));
      LONGS_EQUAL(1, sim.port().fault_counts().flagged[static_cast<size_t>(kind)]);
    }
    run_to(sim, 3000);
    CHECK_TEXT(!sim.fault() && !has_fallen(sim.plant()) && sim.state().body_position_m.x() > 0.5, fault_kind_name(kind));
  }
}

TEST(FaultInjection, LinkLossPastTheTimeoutHoldsDampedThenRecovers) {
  const SimulationConfig cfg = with_fault(FaultKind::kLinkLoss, 150);
  const int64_t timeout = static_cast<int64_t>(cfg.board.link_timeout_ticks);
  Simulation sim(cfg);
  // The last frame to arrive came in tick kAt - 1 (the one sent in kAt - 1
  // was lost on the way), and the receiver counts that tick as the first of
  // the timeout's: the hold starts in tick kAt - 1 + timeout - 1.
  run_to(sim, kAt + timeout - 3);
  CHECK_FALSE(sim.state().safe_mode);  // the last good command runs until the timeout runs out
  run_to(sim, kAt + timeout - 2);
  CHECK_TRUE(sim.state().safe_mode);
  CHECK((sim.state().board_faults & link::kFaultLinkTimeout) != 0);
  // The damped hold: no spring, no feed-forward: tau = -kd qd_damping on
  // every joint (the speed the actuator law damps with), within its limit.
  for (int64_t k = kAt + timeout - 2; k < kAt + 150 && !has_fallen(sim.plant()); ++k) {
    run_to(sim, k);
    const SimBoardTick& b = sim.port().last();
    for (int i = 0; i < kLegCount; ++i) {
      const size_t l = static_cast<size_t>(i);
      for (int j = 0; j < kLegJoints; ++j) {
        const double limit = sim.plant().leg(i).params().joints[j].tau_max_Nm;
        const double want = std::clamp(-static_cast<double>(cfg.board.hold_kd_Nmsprad) * b.damping_speed_radps[l](j), -limit, limit);
        DOUBLES_EQUAL(want, b.tau_command_Nm[l](j), 1e-5);
      }
    }
  }
  LONGS_EQUAL(1, sim.port().fault_counts().flagged[static_cast<size_t>(FaultKind::kLinkLoss)]);
  if (!has_fallen(sim.plant())) {
    run_to(sim, kAt + 151);  // the first frame back, sent in kAt + 150, arrives in the next tick
    CHECK_FALSE(sim.state().safe_mode);
  }
  CHECK_FALSE(sim.fault());
}

TEST(FaultInjection, LateAndRepeatedTicksAreFlagged) {
  {
    Simulation sim(with_fault(FaultKind::kLateTick, 2));
    run_to(sim, kAt + 1);
    CHECK_FALSE(sim.port().last().ran);  // the board missed kAt and kAt + 1
    run_to(sim, kAt + 2);
    CHECK_TRUE(sim.port().last().ran);
    CHECK((sim.state().tick_faults & kTickLate) != 0);
    run_to(sim, kAt + 3);
    LONGS_EQUAL(0, sim.state().tick_faults);
    run_to(sim, 3000);
    CHECK(!sim.fault() && !has_fallen(sim.plant()));
  }
  {
    Simulation sim(with_fault(FaultKind::kRepeatedTick, 1));
    run_to(sim, kAt);
    CHECK((sim.state().tick_faults & kTickRepeated) != 0);
    for (int i = 0; i < kLegCount; ++i) CHECK(leg_unpowered(sim, i));  // hold still: nothing new was measured
    LONGS_EQUAL(2, static_cast<long>(sim.port().calls().size()));
    CHECK_FALSE(sim.port().calls()[1].core_ran);
    run_to(sim, kAt + 1);
    LONGS_EQUAL(0, sim.state().tick_faults);
    run_to(sim, 3000);
    CHECK(!sim.fault() && !has_fallen(sim.plant()));
  }
}
