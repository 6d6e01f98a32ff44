#include "sim_runner/simulation_setup.hpp"

#include <cmath>
#include <string>

// Defined by CMake when sim_host/obstacles is built.
#ifndef SIM_RUNNER_HAVE_OBSTACLE_FIELD
#define SIM_RUNNER_HAVE_OBSTACLE_FIELD 0
#endif
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
#include "sim_obstacles/obstacle_field.hpp"
#endif

namespace sim_runner {

using untangle::sim::ConfigError;
using untangle::sim::GaitParams;
using untangle::sim::GaitScheduler;
using untangle::sim::Simulation;
using untangle::sim::SimulationConfig;

uint64_t trial_seed(uint64_t base_seed, int trial) { return base_seed + static_cast<uint64_t>(trial); }

uint64_t seeded_value(uint64_t seed, uint64_t stream) {
  // splitmix64 of seed ^ (stream * golden ratio): one step is enough to make
  // neighbouring seeds (k and k + 1 are the rule) look unrelated.
  uint64_t z = seed ^ (stream * 0x9E3779B97F4A7C15ull);
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace {

constexpr uint64_t kPhaseStream = 1;  ///< seeded_value stream of the initial gait phase

}  // namespace

int64_t initial_phase_shift_ticks(uint64_t seed, int64_t period_ticks) {
  const int64_t spread = period_ticks / 10;
  if (spread <= 0) return 0;
  return static_cast<int64_t>(seeded_value(seed, kPhaseStream) % static_cast<uint64_t>(spread));
}

namespace {

untangle::SwingStrategy swing_strategy_of(Strategy s) {
  switch (s) {
    case Strategy::kOurs: return untangle::SwingStrategy::kOurs;
    case Strategy::kDefault: return untangle::SwingStrategy::kDefault;
    case Strategy::kHighStep: return untangle::SwingStrategy::kHighStep;
    case Strategy::kKneeForward: return untangle::SwingStrategy::kKneeForward;
    case Strategy::kAlwaysRetract: return untangle::SwingStrategy::kAlwaysRetract;
  }
  return untangle::SwingStrategy::kDefault;
}

/// The paper's high-step baseline: the default swing with this clearance.
constexpr double kHighStepClearance_m = 0.20;

}  // namespace

SimulationConfig simulation_config(const Scenario& s, uint64_t seed) {
  SimulationConfig c;
  c.control_period_s = kControlPeriod_s;
  c.controller.gait = s.gait;
  // The seeded phase: whole ticks, so the offsets stay whole ticks (validate_gait).
  const int64_t period_ticks = static_cast<int64_t>(std::llround(s.gait.period_s / kControlPeriod_s));
  const int64_t shift = initial_phase_shift_ticks(seed, period_ticks);
  for (double& offset : c.controller.gait.phase_offset) {
    const int64_t base = static_cast<int64_t>(std::llround(offset * static_cast<double>(period_ticks)));
    offset = static_cast<double>((base + shift) % period_ticks) / static_cast<double>(period_ticks);
  }
  // The board in the loop: sensors (seeded noise), observer, detector.
  untangle::sim::BoardSettings& b = c.board;
  b.sensors.encoder_bits = s.sensors.encoder_bits;
  b.sensors.current_noise_A = s.sensors.current_noise_A;
  b.sensors.seed = seed;
  b.travel = s.gait.speed_mps < 0.0 ? untangle::TravelDirection::kBackward : untangle::TravelDirection::kForward;
  b.observer.period_s = static_cast<float>(kControlPeriod_s);
  for (float& k : b.observer.gain_per_s) k = static_cast<float>(s.controller.observer_gain_per_s);
  b.observer.reset_window_s = static_cast<float>(s.controller.reset_window_s);
  b.detector.period_s = static_cast<float>(kControlPeriod_s);
  b.detector.tau_contact_start_Nm = static_cast<float>(s.controller.tau_contact_start_Nm);
  b.detector.tau_contact_end_Nm = static_cast<float>(s.controller.tau_contact_end_Nm);
  b.detector.t_up_s = static_cast<float>(s.controller.t_up_s);
  b.detector.free_on_knee_only = s.controller.free_on_knee_only;
  // The strategy: the reaction runs on the board (ours, always_retract); the
  // two open-loop baselines change what the planner asks for.
  b.strategy = swing_strategy_of(s.controller.strategy);
  b.reaction.retract_vel_radps = static_cast<float>(s.controller.retract_vel_radps);
  b.reaction.tau_push_Nm = static_cast<float>(s.controller.tau_push_Nm);
  b.reaction.min_switch_s = static_cast<float>(s.controller.min_switch_s);
  b.reaction.t_down_s = static_cast<float>(s.controller.t_down_s);
  b.reaction.entrapped_after = static_cast<uint8_t>(s.controller.entrapped_after);
  b.scalar = s.controller.fixed_point_board ? untangle::sim::BoardScalar::kQ20 : untangle::sim::BoardScalar::kFloat;
  c.controller.level3_enabled = s.controller.level3;
  c.controller.level3_clearance_m = s.controller.level3_clearance_m;
  c.controller.level3_speed_factor = s.controller.level3_speed_factor;
  if (s.controller.strategy == Strategy::kHighStep) c.controller.gait.ground_clearance_m = kHighStepClearance_m;
  // Knees point away from the travel direction (DESIGN.md s.2: walking
  // backward uses the mirrored posture), except in the knee-forward baseline,
  // where they point toward it.
  const bool backward = s.gait.speed_mps < 0.0;
  const bool knees_toward_travel = s.controller.strategy == Strategy::kKneeForward;
  c.plant.posture = backward != knees_toward_travel ? untangle::sim::LegPosture::kKneeForward
                                                    : untangle::sim::LegPosture::kKneeBackward;
  return c;
}

bool obstacle_models_available() { return SIM_RUNNER_HAVE_OBSTACLE_FIELD != 0; }

void attach_obstacle_field(const Scenario& s, uint64_t seed, TrialSimulation& t) {
  if (s.obstacles.empty()) return;
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
  untangle::sim::ObstacleFieldConfig config;
  config.aisle_origin_x_m = 0.0;  // the Simulation stands the body centre at world x = 0
  config.travel_sign = s.gait.speed_mps < 0.0 ? -1.0 : 1.0;
  config.plant_steps_per_tick = t.sim->plant_steps_per_tick();
  config.seed = seed;  // vines: a seeded tangle, different per trial like the noise
  auto field = std::make_unique<untangle::sim::ObstacleField>(s.obstacles, config);
  const untangle::sim::ObstacleField* view = field.get();
  t.obstacles_cleared = [view]() { return view->cleared_count(); };
  t.contacts = [view]() -> const std::vector<untangle::sim::ContactRecord>& { return view->tick_truth().contacts; };
  t.sim->plant().set_external_loads(field.get());
  t.obstacles = std::move(field);
#else
  (void)seed;
  (void)t;
  throw ScenarioError(s.message("obstacles", "the obstacle models are not built"));
#endif
}

void check_runnable(const Scenario& s) {
  if (!s.obstacles.empty() && !obstacle_models_available())
    throw ScenarioError(s.message("obstacles", std::to_string(s.obstacles.size()) +
                                                   " obstacle(s), but the obstacle models (sim_host/obstacles) are not built "
                                                   "yet; only obstacle-free scenarios run today"));
  // The simulator's own checks, and a dry stand-up: a pose the robot cannot
  // stand in is refused here, before any file is written.
  try {
    untangle::sim::validate_simulation_config(simulation_config(s, s.sim.seed));
    const TrialSimulation dry = make_trial_simulation(s, s.sim.seed);
  } catch (const ConfigError& e) {
    if (e.status() != untangle::sim::GaitStatus::kOk) {
      const std::string m = gait_refusal_message(s, e.status(), kControlPeriod_s);
      if (!m.empty()) throw ScenarioError(m + " (simulator: " + e.what() + ")");
    }
    throw ScenarioError(s.message("gait", e.what()));
  } catch (const std::invalid_argument& e) {
    // The board or the obstacle models refused a value the reader let through.
    throw ScenarioError(s.message(s.obstacles.empty() ? "controller" : "obstacles", e.what()));
  }
}

TrialSimulation make_trial_simulation(const Scenario& s, uint64_t seed) {
  TrialSimulation t;
  t.sim = std::make_unique<Simulation>(simulation_config(s, seed));
  attach_obstacle_field(s, seed, t);
  return t;
}

}  // namespace sim_runner
