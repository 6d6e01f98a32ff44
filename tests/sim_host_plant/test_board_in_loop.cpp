// The board in the loop: simulated sensors -> the firmware's BoardCore ->
// estimates. Checked against ground truth the board cannot see: free walking
// raises no detection, and a force on the shin is estimated as the
// low-passed J^T f the plant really felt.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <Eigen/Core>

#include "sim_plant/simulation.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;

namespace {

/// A constant world force on the middle of the FL shin, on while that leg swings.
class SwingShinForce : public ExternalLoads {
 public:
  SwingShinForce(const GaitScheduler& gait, int64_t steps_per_tick, const Vec2d& force_N)
      : gait_(gait), steps_per_tick_(steps_per_tick), force_(force_N) {}
  void apply(const Plant& plant, int64_t step, ExternalLoadSet& out) override {
    const int64_t tick = step / steps_per_tick_;
    if (tick < 1000 || gait_.phase(0, tick).stance) return;  // after start-up, in swing only
    out.add_link_force(plant, 0, 1, Vec3<double>(0.1, 0.0, 0.0), force_);
  }

 private:
  const GaitScheduler& gait_;
  int64_t steps_per_tick_;
  Vec2d force_;
};

}  // namespace

TEST_GROUP(BoardInLoop){};

// Free walking at 0.5 m/s: with the swing-start reset, the estimate stays
// well below the 2 N m threshold through every swing and nothing is detected.
TEST(BoardInLoop, FreeWalkingNeverDetects) {
  Simulation sim(SimulationConfig{});
  double worst_opposing = 0.0;
  int swing_ticks = 0;
  for (int64_t k = 0; k < 6000; ++k) {
    sim.step();
    for (int i = 0; i < kLegCount; ++i) {
      const LegTickState& l = sim.state().legs[static_cast<size_t>(i)];
      CHECK_FALSE(l.stuck);
      LONGS_EQUAL(0, l.board_faults);
      if (!l.stance && k > 1000) {
        worst_opposing = std::max(worst_opposing, std::max(l.opposing_Nm(0), l.opposing_Nm(1)));
        ++swing_ticks;
      }
    }
  }
  std::printf("\n  free walk 6 s: worst s_j r_j in swing %.3f N m over %d leg-ticks (threshold 2 N m)\n",
              worst_opposing, swing_ticks);
  CHECK_TRUE(swing_ticks > 4000);
  CHECK_TRUE(worst_opposing < 1.0);
}

// A 10 N force against travel (plus a little lift) on the swinging shin: the
// estimate follows the true torque through the observer's own 40 ms low-pass.
TEST(BoardInLoop, ShinForceIsEstimatedAsJacobianTransposeForce) {
  SimulationConfig cfg;
  Simulation sim(cfg);
  SwingShinForce load(sim.gait(), sim.plant_steps_per_tick(), Vec2d(-10.0, 2.0));
  sim.plant().set_external_loads(&load);
  const double decay = std::exp(-25.0 * cfg.control_period_s);
  Vec2d filtered = Vec2d::Zero();
  bool was_swing = false;
  bool airborne = false;        // the toe has left the ground this swing
  bool touched_ground = false;  // ... and come down again: the ground is an external force too
  double worst_error = 0.0;
  double peak_true = 0.0;
  int compared = 0;
  bool detected = false;
  for (int64_t k = 0; k < 3000; ++k) {
    sim.step();
    const LegTickState& l = sim.state().legs[0];
    const bool swing = !l.stance;
    if (swing && !was_swing) {
      filtered.setZero();  // the board re-initialises at lift-off (30 ms hold)
      airborne = false;
      touched_ground = false;
    }
    was_swing = swing;
    if (!swing) continue;
    filtered = decay * filtered + (1.0 - decay) * l.obstacle_torque_Nm;
    detected = detected || l.stuck;
    airborne = airborne || !l.in_contact;
    touched_ground = touched_ground || (airborne && l.in_contact);
    // Compare from 120 ms into the swing (the hold window plus two time
    // constants) until the toe comes down on the ground again.
    const GaitPhase p = sim.gait().phase(0, sim.tick() - 1);
    if (k > 1000 && p.ticks_into_mode > 120 && !touched_ground) {
      worst_error = std::max(worst_error, (l.residual_Nm - filtered).cwiseAbs().maxCoeff());
      peak_true = std::max(peak_true, l.obstacle_torque_Nm.cwiseAbs().maxCoeff());
      ++compared;
    }
  }
  std::printf("\n  shin force: worst |r - lowpass(J^T f)| %.3f N m, peak |J^T f| %.2f N m, over %d ticks\n",
              worst_error, peak_true, compared);
  CHECK_TRUE(compared > 300);
  CHECK_TRUE(peak_true > 1.5);
  // The estimate's own error (sensor noise, quantisation, the 30 ms hold
  // delaying the rise by e^{-K t} of it) stays a small fraction of the torque.
  CHECK_TRUE(worst_error < 0.15 * peak_true);
  CHECK_TRUE(detected);
}

// The knee-forward baseline: the mirrored legs stand with the knees ahead of
// the hips, walk at the commanded speed, and the board's sign convention,
// computed from the mirrored axes, still says "no contact" while free.
TEST(BoardInLoop, KneeForwardPostureWalks) {
  SimulationConfig cfg;
  cfg.plant.posture = LegPosture::kKneeForward;
  Simulation sim(cfg);
  for (int i = 0; i < kLegCount; ++i) {
    const Leg& leg = sim.plant().leg(i);
    const Vec2d knee = leg.knee_position(sim.plant().leg_state(i).q);
    CHECK_TRUE(knee.x() > sim.plant().hip_offset_m(i).x() + 0.05);
  }
  const double x0 = sim.state().body_position_m.x();
  double worst = 0.0;
  for (int64_t k = 0; k < 4000; ++k) {
    sim.step();
    for (const LegTickState& l : sim.state().legs) {
      CHECK_FALSE(l.stuck);
      if (!l.stance && k > 1000) worst = std::max(worst, l.opposing_Nm.maxCoeff());
    }
  }
  const double speed = (sim.state().body_position_m.x() - x0) / 4.0;
  std::printf("\n  knee forward: mean speed %.3f m/s over 4 s (with start-up), worst s_j r_j in swing %.3f N m\n", speed,
              worst);
  CHECK_TRUE(speed > 0.4);
  CHECK_TRUE(worst < 1.0);
}
