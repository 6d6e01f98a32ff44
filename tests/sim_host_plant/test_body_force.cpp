// The planner's body-force estimate (ours_plus body_hold) in the closed loop,
// against the force the plant really put on the body (ground truth the
// planner cannot see): a scripted constant force on the torso, and free
// walking, forward and backward, with sensor and IMU noise.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include <Eigen/LU>

#include "sim_plant/simulation.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;

namespace {

/// A constant world force on the torso's front face from tick `from`.
class TorsoForce : public ExternalLoads {
 public:
  TorsoForce(int64_t steps_per_tick, int64_t from_tick, const Vec2d& force_N)
      : steps_per_tick_(steps_per_tick), from_(from_tick), force_(force_N) {}
  void apply(const Plant& plant, int64_t step, ExternalLoadSet& out) override {
    if (step / steps_per_tick_ < from_) return;
    out.add_body_force(plant, force_, plant.body_to_world(Vec2d(0.1675, 0.0)));
  }

 private:
  int64_t steps_per_tick_;
  int64_t from_;
  Vec2d force_;
};

/// A wall at torso height: a spring (k N/m) on the torso's front face beyond world x `wall_m`.
class TorsoWall : public ExternalLoads {
 public:
  TorsoWall(double wall_m, double k_Npm) : wall_m_(wall_m), k_(k_Npm) {}
  void apply(const Plant& plant, int64_t, ExternalLoadSet& out) override {
    const Vec2d face = plant.body_to_world(Vec2d(0.1675, 0.0));
    if (face.x() > wall_m_) out.add_body_force(plant, Vec2d(-k_ * (face.x() - wall_m_), 0.0), face);
  }

 private:
  double wall_m_, k_;
};

SimulationConfig body_hold_config(double speed_mps) {
  SimulationConfig c;
  c.controller.gait.speed_mps = speed_mps;
  c.controller.body_hold_enabled = true;
  c.board.travel = speed_mps < 0.0 ? TravelDirection::kBackward : TravelDirection::kForward;
  c.plant.posture = speed_mps < 0.0 ? LegPosture::kKneeForward : LegPosture::kKneeBackward;
  return c;
}

const NominalController& nominal(const Simulation& sim) {
  return dynamic_cast<const NominalController&>(sim.controller());
}


/// Two first-order low-passes in series, as the estimator's (the observer's 1/K_O, then its output filter).
struct TwoFilters {
  double tau1, tau2, dt, y1 = 0.0, y2 = 0.0;
  double step(double x) {
    y1 += (x - y1) * dt / (tau1 + dt);
    y2 += (y1 - y2) * dt / (tau2 + dt);
    return y2;
  }
};

}  // namespace

TEST_GROUP(BodyForce){};

// A constant 20 N against travel on the torso's front face from 3 s (the
// robot walks on, slower): the planner's estimate, its baseline taken in the
// free walk before, against the force the plant put on the body through the
// same two filters; held within a second.
TEST(BodyForce, TorsoForceIsEstimatedFromTheMomentumBalance) {
  SimulationConfig c = body_hold_config(0.5);
  c.controller.level4_enabled = false;
  Simulation sim(c);
  const int64_t from = 3000;
  TorsoForce load(sim.plant_steps_per_tick(), from, Vec2d(-20.0, 0.0));
  sim.plant().set_external_loads(&load);
  const BodyForceConfig<double>& bf = nominal(sim).body_force().config();
  TwoFilters truth{bf.input_time_constant_s, bf.output_time_constant_s, c.control_period_s};
  double worst_free = 0.0, sum_err = 0.0, worst_err = 0.0;
  int n = 0;
  int64_t held_at = -1;
  for (int64_t k = 0; k < 7000; ++k) {
    sim.step();
    const double true_against = truth.step(-sim.state().torso_force_N.x());
    const BodyForceOutput<double>& o = nominal(sim).body_force().output();
    if (k > 1000 && k < from) {
      worst_free = std::max(worst_free, std::fabs(o.against_travel_N));
      CHECK_FALSE(sim.state().body_held);
    }
    if (held_at < 0 && sim.state().body_held) held_at = k;
    if (k >= from + 1000) {
      const double err = o.against_travel_N - true_against;
      sum_err += err;
      worst_err = std::max(worst_err, std::fabs(err));
      ++n;
    }
  }
  const double mean_err = sum_err / n;
  std::printf("\n  20 N on the torso: estimate - truth mean %.2f N, worst %.2f N over 3 s; held %.3f s after it began;"
              " free walk before it: worst |against travel| %.2f N\n",
              mean_err, worst_err, static_cast<double>(held_at - from) * 1e-3, worst_free);
  CHECK_TRUE(held_at > from && held_at < from + 1000);
  CHECK_TRUE(std::fabs(mean_err) < 3.0);
  CHECK_TRUE(worst_err < 8.0);
}

// 60 s of free walking forward and backward with the default sensor and IMU
// noise: the body is never flagged held.
TEST(BodyForce, FreeWalkingNeverFlagsTheBody) {
  for (double speed : {0.5, -0.5}) {
    SimulationConfig c = body_hold_config(speed);
    Simulation sim(c);
    double worst = 0.0;
    for (int64_t k = 0; k < 60000; ++k) {
      sim.step();
      CHECK_FALSE(sim.state().body_held);
      if (k > 500) worst = std::max(worst, nominal(sim).body_force().output().against_travel_N);
    }
    std::printf("\n  free walk 60 s at %+.1f m/s: largest estimate against travel %.2f N (held above %.0f N)\n", speed,
                worst, nominal(sim).body_force().config().held_threshold_N);
    CHECK_TRUE(std::fabs(sim.state().body_position_m.x()) > 25.0);  // it walked
    LONGS_EQUAL(0, nominal(sim).level4_backups());
  }
}

// A wall at torso height that no raise clears: level 3 raises the body, then
// level 4 backs up level4_backup_m (off the wall) with the walk-backward flag
// in the planner's frames, walks on into the wall again, and does it at most
// level4_max_backups times.
TEST(BodyForce, Level4BacksUpWithTheBackwardFlagThenRetries) {
  SimulationConfig c = body_hold_config(0.5);
  Simulation sim(c);
  TorsoWall load(0.8, 1000.0);
  sim.plant().set_external_loads(&load);
  bool backed = false, flagged = false;
  double farthest = 0.0, lowest_after = 1e9;
  double max_raise = 0.0;
  for (int64_t k = 0; k < 9000; ++k) {
    sim.step();
    const NominalController& nc = nominal(sim);
    max_raise = std::max(max_raise, nc.body_raise_now_m());
    if (nc.body_hold_phase() == NominalController::BodyHoldPhase::kBackingUp) {
      backed = true;
      flagged = flagged || nc.travel_reversed();
      lowest_after = std::min(lowest_after, sim.state().body_position_m.x());
    } else if (!backed) {
      farthest = std::max(farthest, sim.state().body_position_m.x());
    }
  }
  const NominalController& nc = nominal(sim);
  std::printf("\n  held for good: raised %.3f m (limit %.3f m), backed up from %.3f m to %.3f m, %d back-ups\n", max_raise,
              nc.body_raise_limit_m(), farthest, lowest_after, nc.level4_backups());
  CHECK_TRUE(backed && flagged);
  CHECK_TRUE(max_raise > 0.02);
  CHECK_TRUE(farthest - lowest_after >= c.controller.level4_backup_m - 0.02);
  CHECK_TRUE(farthest - lowest_after <= c.controller.level4_backup_m + 0.08);  // the back-up's stopping distance
  LONGS_EQUAL(c.controller.level4_max_backups, nc.level4_backups());
}
