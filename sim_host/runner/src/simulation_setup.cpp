#include "sim_runner/simulation_setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "reaction/soft_stops.hpp"
#include "sim_runner/board_limits.hpp"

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
constexpr uint64_t kImuStream = 2;    ///< ... of the planner's IMU noise (its own: no other draw moves)

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// The retraction's soft stops for the board: the robot file's, or formed from
/// its legs' geometry and limits (reaction/soft_stops.hpp) as the plant has
/// them (posture applied) for the scenario's travel; the built-in Spirit-40
/// keeps the published ones (ReactionParams' defaults). The board has one set
/// for every leg, so a derived set must lie inside every leg's range.
void set_soft_stops(const Scenario& s, const untangle::sim::PlantConfig& plant, untangle::ReactionParams<float>& r) {
  if (s.robot_description == nullptr) return;
  const untangle::robots::RobotSoftStops& given = s.robot_description->soft_stops;
  const std::array<untangle::LegParams<double, 2>, untangle::sim::kLegCount> legs =
      plant.posture == untangle::sim::LegPosture::kKneeForward ? untangle::sim::knee_forward_legs(plant.legs)
                                                               : plant.legs;
  untangle::PlanarLeg<double> front_left;
  if (front_left.set_params(legs[0]) != untangle::ParamStatus::kOk)
    throw ScenarioError(s.message("robot", "the front-left leg is refused by the planar model"));
  const untangle::TravelDirection travel =
      s.gait.speed_mps < 0.0 ? untangle::TravelDirection::kBackward : untangle::TravelDirection::kForward;
  const untangle::SoftStops<double> derived = untangle::derived_soft_stops(front_left, travel);
  const double hip = given.hip_rad.value_or(derived.hip_rad);
  const double knee = given.knee_rad.value_or(derived.knee_rad);
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const auto& j = legs[i].joints;
    if (!(hip >= j[0].q_min_rad && hip <= j[0].q_max_rad && knee >= j[1].q_min_rad && knee <= j[1].q_max_rad))
      throw ScenarioError(s.message(
          "robot", std::string("the soft stops (hip ") + num(hip) + ", knee " + num(knee) + " rad) lie outside the " +
                       untangle::sim::leg_name(static_cast<int>(i)) +
                       " leg's joint limits in this posture: give soft_stops in the robot file"));
  }
  r.hip_soft_stop_rad = static_cast<float>(hip);
  r.knee_soft_stop_rad = static_cast<float>(knee);
}

/// The plant's gravity from the robot file's (one value for the board's model
/// and the plant): the planar plant needs it along -z.
void set_gravity(const Scenario& s, untangle::sim::PlantConfig& plant) {
  if (s.robot_description == nullptr) return;
  const untangle::Vec3<double>& g = s.robot_description->legs[0].gravity_mps2;
  if (g.x() != 0.0 || g.y() != 0.0 || !(g.z() < 0.0))
    throw ScenarioError(s.message("robot", "the robot file's gravity_mps2 [" + num(g.x()) + ", " + num(g.y()) + ", " +
                                               num(g.z()) + "] is not along -z, as the simulator's ground is level"));
  plant.gravity_mps2 = -g.z();
}

}  // namespace

double current_lsb_A_for(const std::array<untangle::LegParams<double, 2>, untangle::sim::kLegCount>& legs) {
  double largest_A = 0.0;
  for (const untangle::LegParams<double, 2>& p : legs)
    for (const untangle::JointParams<double>& j : p.joints) largest_A = std::max(largest_A, j.tau_max_Nm / j.torque_constant_NmpA);
  const double needed_A = untangle::sim::kCurrentAdcHeadroom * largest_A / untangle::sim::kCurrentAdcFullScaleCounts;
  const double step_A = 0.0005;
  return std::max(untangle::sim::SensorSettings{}.current_lsb_A, std::ceil(needed_A / step_A) * step_A);
}

int64_t initial_phase_shift_ticks(uint64_t seed, int64_t period_ticks) {
  const int64_t spread = period_ticks / 10;
  if (spread <= 0) return 0;
  return static_cast<int64_t>(seeded_value(seed, kPhaseStream) % static_cast<uint64_t>(spread));
}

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
  for (const FaultSpec& f : s.faults) {
    untangle::sim::FaultEvent e;
    e.kind = f.kind;
    e.start_tick = static_cast<int64_t>(std::llround(f.at_s / kControlPeriod_s));
    e.ticks = std::max<int64_t>(1, static_cast<int64_t>(std::llround(f.duration_s / kControlPeriod_s)));
    e.leg = f.leg;
    e.joint = f.joint;
    e.counts = f.counts;
    c.faults.events.push_back(e);
  }
  // The board in the loop: sensors (seeded noise), observer, detector.
  untangle::sim::BoardSettings& b = c.board;
  b.sensors.encoder_bits = s.sensors.encoder_bits;
  b.sensors.current_noise_A = s.sensors.current_noise_A;
  b.sensors.current_bias_A = s.mismatch.current_bias_A;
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
  // The strategy: the reaction runs on the board (ours, ours_plus, always_retract); the
  // two open-loop baselines change what the planner asks for.
  b.strategy = s.controller.strategy;
  b.reaction.retract_vel_radps = static_cast<float>(s.controller.retract_vel_radps);
  b.reaction.tau_push_Nm = static_cast<float>(s.controller.tau_push_Nm);
  b.reaction.min_switch_s = static_cast<float>(s.controller.min_switch_s);
  b.reaction.t_down_s = static_cast<float>(s.controller.t_down_s);
  b.reaction.entrapped_after = static_cast<uint8_t>(s.controller.entrapped_after);
  b.reaction.plus_parts = s.controller.plus_parts;
  b.scalar = s.controller.fixed_point_board ? untangle::sim::BoardScalar::kQ20 : untangle::sim::BoardScalar::kFloat;
  c.controller.level3_enabled = s.controller.level3;
  c.controller.level3_clearance_m = s.controller.level3_clearance_m;
  c.controller.level3_speed_factor = s.controller.level3_speed_factor;
  // body_hold is the planner's part of ours_plus (the board ignores its bit).
  c.controller.body_hold_enabled =
      s.controller.strategy == Strategy::kOursPlus && (s.controller.plus_parts & untangle::kPlusBodyHold) != 0;
  // Its two terms pass one filter: the board's observer's (1/K_O), and its
  // swing-start carry stands in for the board's re-initialisation, if there is one.
  c.controller.body_force.input_time_constant_s = 1.0 / s.controller.observer_gain_per_s;
  c.controller.body_force.observer_resets_at_swing_start = s.controller.reset_window_s > 0.0;
  c.imu.accel_noise_mps2 = s.sensors.imu_accel_noise_mps2;
  c.imu.gyro_noise_radps = s.sensors.imu_gyro_noise_radps;
  c.imu.pitch_noise_rad = s.sensors.imu_pitch_noise_rad;
  c.imu.seed = seeded_value(seed, kImuStream);
  if (s.controller.strategy == Strategy::kHighStep) c.controller.gait.ground_clearance_m = kHighStepClearance_m;
  // Knees point away from the travel direction (docs/METHOD.md section 3: walking
  // backward uses the mirrored posture), except in the knee-forward baseline,
  // where they point toward it.
  const bool backward = s.gait.speed_mps < 0.0;
  const bool knees_toward_travel = s.controller.strategy == Strategy::kKneeForward;
  c.plant.posture = backward != knees_toward_travel ? untangle::sim::LegPosture::kKneeForward
                                                    : untangle::sim::LegPosture::kKneeBackward;
  c.plant.legs = planar_legs(s);
  c.plant.mismatch = {s.mismatch.leg_mass, s.mismatch.joint_friction, s.mismatch.torque_constant};
  c.plant.body = robot_body(s);
  set_gravity(s, c.plant);
  b.sensors.current_lsb_A = current_lsb_A_for(c.plant.legs);
  set_soft_stops(s, c.plant, b.reaction);
  return c;
}

bool obstacle_models_available() { return SIM_RUNNER_HAVE_OBSTACLE_FIELD != 0; }

#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
namespace {

/// The obstacle field a trial of `s` builds: the aisle at world x = 0 (the
/// Simulation stands the body centre there), the travel's sign, the robot's
/// upper-link thickness (the torso, pods, shin and toe come from the plant).
untangle::sim::ObstacleFieldConfig field_config(const Scenario& s, uint64_t seed, int64_t plant_steps_per_tick) {
  untangle::sim::ObstacleFieldConfig config;
  config.aisle_origin_x_m = 0.0;
  config.travel_sign = s.gait.speed_mps < 0.0 ? -1.0 : 1.0;
  config.plant_steps_per_tick = plant_steps_per_tick;
  config.seed = seed;  // vines: a seeded tangle, different per trial like the noise
  if (s.robot_description != nullptr) config.geometry.upper_link_radius_m = s.robot_description->thigh_radius_m;
  return config;
}

}  // namespace
#endif

std::vector<std::string> contact_geometry_lines(const Scenario& s) {
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
  const untangle::sim::Plant plant(simulation_config(s, s.sim.seed).plant);
  return untangle::sim::describe_contact_geometry(plant, field_config(s, s.sim.seed, 1).geometry);
#else
  (void)s;
  return {};
#endif
}

void attach_obstacle_field(const Scenario& s, uint64_t seed, TrialSimulation& t) {
  if (s.obstacles.empty()) return;
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
  auto field = std::make_unique<untangle::sim::ObstacleField>(s.obstacles,
                                                              field_config(s, seed, t.sim->plant_steps_per_tick()));
  const untangle::sim::ObstacleField* view = field.get();
  t.obstacles_cleared = [view]() { return view->cleared_count(); };
  t.contacts = [view]() -> const std::vector<untangle::sim::ContactRecord>& { return view->tick_truth().contacts; };
  t.sim->plant().set_external_loads(field.get());
  t.field = field.get();
  t.obstacles = std::move(field);
#else
  (void)seed;
  (void)t;
  throw ScenarioError(s.message("obstacles", "the obstacle models are not built"));
#endif
}

namespace {

/// Millimetres, rounded away from the robot: a value the user can write back.
std::string mm_up(double v) { return num(std::ceil(v * 1e3 - 1e-9) / 1e3); }
std::string mm_down(double v) { return num(std::floor(v * 1e3 + 1e-9) / 1e3); }

#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
std::string surface_name(int leg, untangle::sim::ContactFeature f) {
  if (leg < 0) return "the torso box";
  std::string name = untangle::sim::contact_feature_name(f);  // "hip_pod" -> "hip pod"
  for (char& c : name)
    if (c == '_') c = ' ';
  return std::string("the ") + untangle::sim::leg_name(leg) + " " + name;
}

std::string obstacle_words(untangle::sim::ObstacleType t) {
  using untangle::sim::ObstacleType;
  switch (t) {
    case ObstacleType::kBungee: return "the bungee";
    case ObstacleType::kSoftBungee: return "the soft bungee";
    case ObstacleType::kRope: return "the rope";
    case ObstacleType::kRigid: return "the rigid bar";
    case ObstacleType::kWire: return "the wire";
    case ObstacleType::kNet: return "the net";
    case ObstacleType::kVines: return "the vines";
  }
  return "the obstacle";
}

/// "ahead of x = A m ..., or behind x = B m" for a robot covering [lo, hi] (world x = aisle x).
std::string clear_sides(double lo, double hi, double travel_sign, const std::string& what_ahead,
                        const std::string& what_behind) {
  const std::string ahead = travel_sign > 0.0 ? what_ahead + " x = " + mm_up(hi) : what_ahead + " x = " + mm_down(lo);
  const std::string behind = travel_sign > 0.0 ? what_behind + " x = " + mm_down(lo) : what_behind + " x = " + mm_up(hi);
  return ahead + " m, or " + behind + " m";
}
#endif

}  // namespace

std::vector<ObstacleStartConflict> obstacles_inside_standing_robot(const Scenario& s) {
  std::vector<ObstacleStartConflict> out;
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
  using namespace untangle::sim;
  if (s.obstacles.empty()) return out;
  // The robot as a trial stands it (the Simulation constructor's stand-up),
  // and the field a trial builds (world x = aisle x: the body starts at 0).
  const Simulation sim(simulation_config(s, s.sim.seed));
  const Plant& plant = sim.plant();
  const ObstacleFieldConfig config = field_config(s, s.sim.seed, sim.plant_steps_per_tick());
  const ObstacleField field(s.obstacles, config);
  const std::vector<RobotSurface> surfaces = robot_surfaces(plant, field.geometry());
  const double margin = kStartClearance_m;
  const std::string margin_words = " (clear by " + num(margin * 100.0) + " cm of every surface)";
  const std::vector<StrandOverlap> inside = field.strands_inside_robot(plant, margin);
  for (int i = 0; i < field.obstacle_count(); ++i) {
    const ObstacleSpec& o = field.spec(i);
    if (o.type == ObstacleType::kVines) {
      if (strand_count(o) == 0) continue;
      const double z_lo = *o.depth_m * kVinesLowestFraction, z_hi = *o.depth_m;
      const double x0 = o.x_m, x1 = o.x_m + *o.length_m;
      // The surface the region meets first (in robot_surfaces' order).
      const RobotSurface* hit = nullptr;
      for (const RobotSurface& r : surfaces) {
        XInterval e;
        if (surface_band_extent(r, z_lo, z_hi, margin, e) && e.hi > x0 && e.lo < x1) {
          hit = &r;
          break;
        }
      }
      if (hit == nullptr) continue;
      const std::vector<XInterval> cover = robot_band_cover(surfaces, z_lo, z_hi, margin);
      const double lo = cover.front().lo, hi = cover.back().hi;
      const std::string ahead = config.travel_sign > 0.0 ? "start it at x >= " + mm_up(hi) + " m (ahead of the robot)"
                                                         : "start it at x <= " + mm_down(lo - *o.length_m) +
                                                               " m (its far end ahead of the robot)";
      const std::string behind = config.travel_sign > 0.0 ? "x <= " + mm_down(lo - *o.length_m) + " m (behind it)"
                                                          : "x >= " + mm_up(hi) + " m (behind it)";
      out.push_back({static_cast<std::size_t>(i),
                     "the vines over x " + num(x0) + " to " + num(x1) + " m, " + num(z_lo) + " to " + num(z_hi) +
                         " m high, reach inside the standing robot (" + surface_name(hit->leg, hit->feature) +
                         "): their strands are drawn at random over that region for each trial's seed, so the whole "
                         "tangle is refused; it must start clear of the robot" + margin_words +
                         ", which covers x " + mm_down(lo) + " to " + mm_up(hi) + " m at these heights: " + ahead +
                         ", or " + behind});
      continue;
    }
    for (const StrandOverlap& v : inside) {
      if (v.obstacle != i) continue;
      // The stretch of robot round the strand at its height: the nearest clear x either side.
      double lo = v.x_m, hi = v.x_m;
      for (const XInterval& e : robot_band_cover(surfaces, v.z_m, v.z_m, margin))
        if (e.lo < v.x_m && v.x_m < e.hi) lo = e.lo, hi = e.hi;
      std::string what;
      if (o.type == ObstacleType::kNet)
        what = "the net's strand at x " + num(v.x_m) + " m, height " + num(v.z_m) + " m (strands every " +
               num(*o.mesh_m) + " m from x " + num(o.x_m) + " m)";
      else
        what = obstacle_words(o.type) + " at x " + num(v.x_m) + " m, height " + num(v.z_m) + " m";
      out.push_back({static_cast<std::size_t>(i),
                     what + " starts inside the standing robot (" + surface_name(v.leg, v.feature) + "); " +
                         (o.type == ObstacleType::kNet ? "every strand" : "obstacles") + " must start clear of it" +
                         margin_words + ": " + clear_sides(lo, hi, config.travel_sign, "ahead of", "behind") +
                         " at this height"});
      break;
    }
  }
#else
  (void)s;
#endif
  return out;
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
    // The board or the obstacle models refused a value the reader let through:
    // named by the key it is about.
    const std::string what = e.what();
    if (what.rfind("board", 0) == 0) {
      const BoardKey* k = board_refused_key(s);
      if (k != nullptr) {
        const double v = s.controller.*k->member;
        throw ScenarioError(s.message(std::string("controller.") + k->key,
                                      num(v) + " " + k->unit + " is refused by the board's " + k->part + " (" + what +
                                          "): it accepts at most " +
                                          number_at_most(board_max(*k, s.controller.fixed_point_board)) + " " + k->unit));
      }
      throw ScenarioError(s.message("controller", "the board refused this combination of settings (" + what + ")"));
    }
    if (what.rfind("sensors.", 0) == 0) throw ScenarioError(s.message(what.substr(0, what.find(' ')), what));
    throw ScenarioError(s.message(s.obstacles.empty() ? "controller" : "obstacles", what));
  }
  const std::vector<ObstacleStartConflict> conflicts = obstacles_inside_standing_robot(s);
  if (!conflicts.empty()) {
    // On the obstacle's own line (its list item), not the `obstacles:` key's.
    const std::size_t i = conflicts.front().obstacle;
    const int line = s.obstacles[i].source_line > 0 ? s.obstacles[i].source_line : s.line_of("obstacles");
    throw ScenarioError(shown_value(s.file, 1024) + ":" + std::to_string(line) + ": obstacles[" + std::to_string(i) +
                        "]: " + conflicts.front().rule);
  }
}

TrialSimulation make_trial_simulation(const Scenario& s, uint64_t seed) {
  TrialSimulation t;
  t.sim = std::make_unique<Simulation>(simulation_config(s, seed));
  attach_obstacle_field(s, seed, t);
  return t;
}

}  // namespace sim_runner
