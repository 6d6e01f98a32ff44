// The reaction in the closed loop (the board's SwingReaction through the
// simulator): mechanisms, not the paper's figures. A leg caught on a cord
// retracts, slides it off and lands; a free swing never retracts; a late hit
// latches into the next swing.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <Eigen/Core>

#include "sim_obstacles/obstacle_field.hpp"
#include "sim_plant/simulation.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;

namespace {

SimulationConfig config_with(SwingStrategy strategy) {
  SimulationConfig c;
  c.board.strategy = strategy;
  return c;
}

ObstacleSpec bungee(double x_m, double height_m) {
  ObstacleSpec s;
  s.type = ObstacleType::kBungee;
  s.x_m = x_m;
  s.height_m = height_m;
  return s;
}

struct Run {
  Simulation sim;
  ObstacleField field;
  Run(SwingStrategy strategy, const std::vector<ObstacleSpec>& specs)
      : sim(config_with(strategy)), field(specs, field_config(sim)) {
    sim.plant().set_external_loads(&field);
  }
  static ObstacleFieldConfig field_config(const Simulation& s) {
    ObstacleFieldConfig c;
    c.plant_steps_per_tick = s.plant_steps_per_tick();
    c.aisle_origin_x_m = s.plant().body_position().x();
    return c;
  }
};

}  // namespace

TEST_GROUP(ReactionClosedLoop){};

// A bungee at 0.203 m catches the front legs. Ours detects, retracts, gets
// free and walks on past it; the default controller, same gait, does not.
TEST(ReactionClosedLoop, CaughtLegRetractsSlidesOffAndLands) {
  Run ours(SwingStrategy::kOurs, {bungee(0.6, 0.203)});
  int retract_ticks = 0;
  int landed_after_retract = 0;
  bool was_retract[kLegCount] = {};
  for (int64_t k = 0; k < 8000 && !ours.field.all_cleared(); ++k) {
    ours.sim.step();
    for (int i = 0; i < kLegCount; ++i) {
      const LegTickState& l = ours.sim.state().legs[static_cast<size_t>(i)];
      if (l.reaction == ReactionState::kRetract) {
        ++retract_ticks;
        was_retract[i] = true;
      }
      if (was_retract[i] && l.stance && l.in_contact) {
        ++landed_after_retract;
        was_retract[i] = false;
      }
    }
  }
  std::printf("\n  ours on a bungee at 0.203 m: cleared %d, body at %.3f m after %.2f s, %d retract ticks, %d landings\n",
              ours.field.cleared_count(), ours.sim.state().body_position_m.x(), ours.sim.state().time_s, retract_ticks,
              landed_after_retract);
  CHECK_TRUE(retract_ticks > 0);
  CHECK_TRUE(landed_after_retract > 0);
  CHECK_TRUE(ours.field.all_cleared());

  Run baseline(SwingStrategy::kDefault, {bungee(0.6, 0.203)});
  baseline.sim.run_ticks(8000);
  std::printf("  default on the same bungee: cleared %d, body at %.3f m after 8 s\n", baseline.field.cleared_count(),
              baseline.sim.state().body_position_m.x());
  CHECK_FALSE(baseline.field.all_cleared());
}

// Free walking with ours: the reaction never leaves NOMINAL.
TEST(ReactionClosedLoop, FreeSwingNeverRetracts) {
  Simulation sim(config_with(SwingStrategy::kOurs));
  for (int64_t k = 0; k < 5000; ++k) {
    sim.step();
    for (const LegTickState& l : sim.state().legs) {
      CHECK(l.reaction == ReactionState::kNominal);
      CHECK_FALSE(l.reaction_overrides);
    }
  }
}

namespace {

/// Pushes the FL shin against travel late in one swing only, the first to
/// start after `swing_after_tick` (its last 100 of 270 ticks: less than
/// t_down = 135 before touchdown).
class LateHit : public ExternalLoads {
 public:
  LateHit(const GaitScheduler& gait, int64_t steps_per_tick, int64_t swing_after_tick)
      : gait_(gait), steps_per_tick_(steps_per_tick), after_(swing_after_tick) {}
  void apply(const Plant& plant, int64_t step, ExternalLoadSet& out) override {
    const int64_t tick = step / steps_per_tick_;
    const GaitPhase p = gait_.phase(0, tick);
    const int64_t swing_start = tick - p.ticks_into_mode;
    if (p.stance || swing_start < after_ || swing_start >= after_ + gait_.period_ticks()) return;
    if (p.mode_ticks - p.ticks_into_mode > 100) return;
    out.add_link_force(plant, 0, 1, Vec3<double>(0.12, 0.0, 0.0), Vec2d(-25.0, 0.0));
  }

 private:
  const GaitScheduler& gait_;
  int64_t steps_per_tick_;
  int64_t after_;
};

}  // namespace

// A hit in the last t_down of a swing: the leg extends anyway (no retraction
// in that swing) and its next swing starts in RETRACT (the paper's Fig. 6).
TEST(ReactionClosedLoop, LateHitLatchesIntoNextSwing) {
  Simulation sim(config_with(SwingStrategy::kOurs));
  LateHit hit(sim.gait(), sim.plant_steps_per_tick(), 1500);
  sim.plant().set_external_loads(&hit);
  bool detected_late = false;
  bool retract_in_hit_swing = false;
  bool next_swing_starts_retracting = false;
  int swings_after_hit = 0;
  bool was_stance = true;
  for (int64_t k = 0; k < 3000; ++k) {
    sim.step();
    const LegTickState& l = sim.state().legs[0];
    const bool swing_start = was_stance && !l.stance;
    was_stance = l.stance;
    if (detected_late && swing_start) {
      ++swings_after_hit;
      if (swings_after_hit == 1) next_swing_starts_retracting = l.reaction == ReactionState::kRetract;
    }
    if (!l.stance && l.stuck && k > 1500 && swings_after_hit == 0) {
      detected_late = true;
      if (l.reaction == ReactionState::kRetract) retract_in_hit_swing = true;
    }
  }
  CHECK_TRUE(detected_late);
  CHECK_FALSE(retract_in_hit_swing);
  CHECK_TRUE(swings_after_hit >= 1);
  CHECK_TRUE(next_swing_starts_retracting);
}

namespace {

/// A force against travel on the FL shin in every swing after start-up: the
/// leg is stuck swing after swing.
class EverySwingHit : public ExternalLoads {
 public:
  EverySwingHit(const GaitScheduler& gait, int64_t steps_per_tick) : gait_(gait), steps_per_tick_(steps_per_tick) {}
  void apply(const Plant& plant, int64_t step, ExternalLoadSet& out) override {
    const int64_t tick = step / steps_per_tick_;
    if (tick < 1000 || gait_.phase(0, tick).stance) return;
    out.add_link_force(plant, 0, 1, Vec3<double>(0.12, 0.0, 0.0), Vec2d(-25.0, 0.0));
  }

 private:
  const GaitScheduler& gait_;
  int64_t steps_per_tick_;
};

}  // namespace

// Escalation: after entrapped_after (3) consecutive stuck swings the board
// raises ENTRAPPED; with level 3 enabled the planner then swings higher and
// walks slower, and without it nothing changes.
TEST(ReactionClosedLoop, EntrappedLegRaisesLevelThree) {
  for (bool level3 : {false, true}) {
    SimulationConfig c = config_with(SwingStrategy::kOurs);
    c.controller.level3_enabled = level3;
    Simulation sim(c);
    EverySwingHit hit(sim.gait(), sim.plant_steps_per_tick());
    sim.plant().set_external_loads(&hit);
    int64_t entrapped_at = -1;
    for (int64_t k = 0; k < 4000 && entrapped_at < 0; ++k) {
      sim.step();
      if (sim.state().legs[0].entrapped) entrapped_at = k;
    }
    CHECK_TRUE(entrapped_at > 1000);
    // At least three swings (540-tick period) after the hits began.
    CHECK_TRUE(entrapped_at >= 1000 + 2 * sim.gait().period_ticks());
    const auto& controller = dynamic_cast<const NominalController&>(sim.controller());
    sim.step();
    CHECK_EQUAL(level3, controller.level3_active());
  }
}
