#include "sim_plant/simulation.hpp"

#include <algorithm>
#include <cmath>

namespace untangle {
namespace sim {

void validate_simulation_config(const SimulationConfig& config) {
  const GaitStatus s = validate_gait(config.controller.gait, config.control_period_s);
  if (s != GaitStatus::kOk) {
    std::string what = std::string("gait refused: ") + to_string(s);
    if (s == GaitStatus::kPeriodTooShortForJointSpeed)
      what += " (period " + std::to_string(config.controller.gait.period_s) + " s < minimum " +
              std::to_string(minimum_gait_period_s(config.controller.gait)) + " s)";
    throw ConfigError(s, what);
  }
  const double n = std::round(config.control_period_s / config.plant.step_s);
  if (!(n >= 1.0) || std::fabs(n * config.plant.step_s - config.control_period_s) > 1e-12)
    throw ConfigError(GaitStatus::kPeriodNotWholeTicks, "control period must be a whole number of plant steps");
}

namespace {

const SimulationConfig& checked(const SimulationConfig& c) {
  validate_simulation_config(c);
  return c;
}

InvariantLimits limits_for(const SimulationConfig& c) {
  InvariantLimits l = c.invariants;
  if (!(l.body_speed_mps > 0.0))
    l.body_speed_mps = body_speed_limit_mps(c.controller.gait.speed_mps, c.controller.gait.body_height_m, c.plant.gravity_mps2);
  return l;
}

}  // namespace

Simulation::Simulation(const SimulationConfig& config) : Simulation(config, nullptr) {}

Simulation::Simulation(const SimulationConfig& config, std::unique_ptr<Controller> controller)
    : config_(checked(config)),
      plant_(config.plant),
      gait_(config.controller.gait, config.control_period_s),
      imu_(config.imu),
      substeps_(static_cast<int64_t>(std::llround(config.control_period_s / config.plant.step_s))),
      monitor_(limits_for(config)) {
  if (!controller) controller = std::make_unique<NominalController>(config_.controller, robot_model_of(plant_));
  stand_up();
  port_ = std::make_unique<SimPort>(config_.board, plant_, config_.control_period_s, config_.faults);
  planner_ = std::make_unique<SimPlanner>(PlannerSettings{config_.board.strategy, config_.board.travel},
                                          std::move(controller));
  run_board_and_planner();
  record(0.0);
}

void Simulation::stand_up() {
  // Standing: every toe under its hip, pressed into the ground by its static
  // share of the weight, torso at the gait's height, at rest.
  const ContactParams& c = config_.plant.contact;
  const double sag_m = plant_.total_mass_kg() * config_.plant.gravity_mps2 / (kLegCount * c.normal_stiffness_Npm);
  const double body_z = c.ground_height_m + config_.controller.gait.body_height_m;
  plant_.set_body(Vec2d(0.0, body_z), Vec2d::Zero());
  for (int i = 0; i < kLegCount; ++i) {
    const Leg& leg = plant_.leg(i);
    const double toe_z = c.ground_height_m + leg.params().foot_radius_m - sag_m;
    const Vec2d foot_rel(plant_.hip_offset_m(i).x(), toe_z - body_z);
    const IkResult ik = leg_inverse_kinematics(leg, foot_rel);
    if (ik.status != IkStatus::kOk)
      throw ConfigError(GaitStatus::kBadHeight, std::string("cannot stand at this height: ") + to_string(ik.status));
    plant_.set_leg(i, ik.q, Vec2d::Zero());
  }
}

void Simulation::run_board_and_planner() {
  port_->tick(plant_, tick_);
  std::array<Vec2d, kLegCount> hips{};
  for (int i = 0; i < kLegCount; ++i) hips[static_cast<size_t>(i)] = plant_.body_to_world(plant_.hip_offset_m(i));
  BodyEstimate body;
  body.position_m = plant_.body_position();
  body.velocity_mps = plant_.body_velocity();
  body.pitch_rad = plant_.body_pitch_rad();
  body.pitch_rate_radps = plant_.body_pitch_rate_radps();
  const std::vector<uint8_t> frame =
      planner_->step(tick_, port_->take_status_bytes(), body, gait_, hips, sin_cos(body.pitch_rad),
                     imu_.sample(plant_, tick_));
  if (!frame.empty()) port_->send_to_board(frame.data(), frame.size(), tick_);
}

void Simulation::step() {
  if (fault_) return;
  // The motors hold the board's last command over the plant's substeps.
  const std::array<Vec2d, kLegCount> tau = port_->last().tau_command_Nm;
  double energy_J = 0.0;
  for (int64_t s = 0; s < substeps_; ++s) {
    plant_.step(tau);
    fault_ = monitor_.check(plant_, tick_);
    if (fault_) break;
    // Electrical power at this plant step, from the torque applied during it
    // and the speed it reached (the same qd the positions advanced with).
    for (int i = 0; i < kLegCount; ++i) {
      const Leg& leg = plant_.leg(i);
      for (int j = 0; j < kLegJoints; ++j) {
        const JointParams<double>& jp = leg.params().joints[j];
        const double t = plant_.applied_torque(i)(j);
        const double current_A = t / jp.torque_constant_NmpA;
        const double p = t * plant_.leg_state(i).qd(j) + current_A * current_A * jp.winding_resistance_ohm;
        energy_J += std::max(0.0, p) * config_.plant.step_s;
      }
    }
  }
  ++tick_;
  if (!fault_) run_board_and_planner();  // no board sample of a state outside physics
  record(energy_J);
}

void Simulation::record(double energy_J) {
  state_.tick = tick_;
  state_.time_s = static_cast<double>(tick_) * config_.control_period_s;
  state_.body_position_m = plant_.body_position();
  state_.body_velocity_mps = plant_.body_velocity();
  state_.body_pitch_rad = plant_.body_pitch_rad();
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    LegTickState& l = state_.legs[k];
    const FootContact& c = plant_.contact(i);
    l.q = plant_.leg_state(i).q;
    l.qd = plant_.leg_state(i).qd;
    const SimBoardTick& board = port_->last();
    const ControllerOutput& plan = planner_->output();
    l.tau_command_Nm = board.tau_command_Nm[k];
    l.tau_applied_Nm = plant_.applied_torque(i);
    l.contact_force_N = c.force_N;
    l.in_contact = c.active;
    l.slipping = c.slipping;
    l.slip_m = c.slip_m;
    l.stance = !board.core.in_swing[i];
    l.phase = gait_.phase(i, tick_ > 0 ? tick_ - 1 : 0).phase;  // the plan the board runs came from the last tick
    l.ik = plan.legs[k].ik;
    const SimBoardOutput& b = board.core;
    for (int j = 0; j < kLegJoints; ++j) {
      l.q_measured(j) = static_cast<double>(b.q_rad[i][j]);
      l.qd_measured(j) = static_cast<double>(b.qd_radps[i][j]);
      l.tau_measured_Nm(j) = static_cast<double>(b.tau_measured_Nm[i][j]);
      l.residual_Nm(j) = static_cast<double>(b.residual_Nm[i][j]);
      l.opposing_Nm(j) = static_cast<double>(b.opposing_Nm[i][j]);
    }
    l.stuck = b.stuck[i];
    l.reaction = b.reaction_state[i];
    l.reaction_overrides = b.overrides_nominal[i];
    l.entrapped = b.entrapped[i];
    l.board_faults = static_cast<uint8_t>(b.sensor_faults[i] | b.observer_faults[i]);
    l.sensor_faults = b.sensor_faults[i];
    l.observer_faults = b.observer_faults[i];
    const ExternalLoadSet& loads = plant_.external_loads();
    l.obstacle_torque_Nm = loads.leg_torque_Nm[k];
    l.obstacle_links = loads.links_touched[k];
    l.toe_world_m = plant_.foot_world(i);
  }
  state_.torso_contact = plant_.external_loads().torso_force_N.squaredNorm() > 0.0;
  state_.torso_force_N = plant_.external_loads().torso_force_N;
  state_.body_held = planner_->controller().body_held();
  const SimBoardTick& board = port_->last();
  state_.tick_faults = board.tick_faults;
  state_.board_faults = board.board_faults;
  state_.safe_mode = board.core.link_timed_out;
  state_.electrical_power_W = energy_J / config_.control_period_s;
}

}  // namespace sim
}  // namespace untangle
