// Fixed-tick closed loop: plant, the board (the firmware's loop on the
// simulator's port), and the planner at the link's other end.
//
// Time is an integer control tick (1 ms default). In tick k the board samples
// the plant and runs (the planner's frame of tick k - 1 arrived before it),
// the planner reads the board's status of tick k and sends its frame, and the
// plant steps over [k, k + 1] under the board's torque commands, held over
// the plant's substeps (1/3 ms default: 3 per tick). Nothing is accumulated
// in floating-point seconds, so a run is exactly repeatable.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "sim_plant/controller.hpp"
#include "sim_plant/gait.hpp"
#include "sim_plant/invariants.hpp"
#include "sim_plant/plant.hpp"
#include "sim_plant/fault_injection.hpp"
#include "sim_plant/sim_imu.hpp"
#include "sim_plant/sim_planner.hpp"
#include "sim_plant/sim_port.hpp"

namespace untangle {
namespace sim {

/// A configuration the simulator refuses (gait infeasible, steps not whole, ...).
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(GaitStatus status, const std::string& what) : std::invalid_argument(what), status_(status) {}
  GaitStatus status() const { return status_; }

 private:
  GaitStatus status_;
};

struct SimulationConfig {
  PlantConfig plant{};
  NominalControllerConfig controller{};
  double control_period_s = 1e-3;  ///< must be a whole number of plant steps
  BoardSettings board{};           ///< sensors, observer, detector, reaction: the board in the loop
  FaultSchedule faults{};          ///< what the scenario injects into the board's drivers, link and clock
  ImuSettings imu{};               ///< the planner's body IMU (read only by ours_plus's body_hold)
  /// Checked after every plant step (invariants.hpp). body_speed_mps <= 0:
  /// derived from the gait (body_speed_limit_mps).
  InvariantLimits invariants{true, 2.0, 0.0};
};

struct LegTickState {
  Vec2d q = Vec2d::Zero();
  Vec2d qd = Vec2d::Zero();
  Vec2d tau_command_Nm = Vec2d::Zero();  ///< the board's (saturated) command over the last tick
  Vec2d tau_applied_Nm = Vec2d::Zero();  ///< after the motor envelope, at the last plant step
  Vec2d contact_force_N = Vec2d::Zero(); ///< ground force on the toe (world x, z)
  bool in_contact = false;
  bool slipping = false;
  double slip_m = 0.0;                   ///< slide of the toe since this contact began
  bool stance = true;                    ///< not in swing on the board this tick (the plan it runs is the last tick's)
  double phase = 0.0;
  IkStatus ik = IkStatus::kOk;
  // What the board sees and concludes (sensors -> observer -> detector).
  Vec2d q_measured = Vec2d::Zero();      ///< from the encoder counts
  Vec2d qd_measured = Vec2d::Zero();     ///< the board's velocity estimate
  Vec2d tau_measured_Nm = Vec2d::Zero(); ///< from the phase current and kt
  Vec2d residual_Nm = Vec2d::Zero();     ///< observer estimate r of tau_ext
  Vec2d opposing_Nm = Vec2d::Zero();     ///< s_j r_j: the part that opposes travel
  bool stuck = false;                    ///< detector's latched decision
  ReactionState reaction = ReactionState::kNominal;  ///< the board's swing reaction
  bool reaction_overrides = false;       ///< the board's targets replaced the nominal swing this tick
  bool entrapped = false;
  uint8_t board_faults = 0;              ///< observer / sensor fault bits this tick (the two ORed: their bits overlap)
  uint8_t sensor_faults = 0;             ///< the board's JointSensorFault bits this tick, OR over the leg's joints
  uint8_t observer_faults = 0;           ///< the board's ObserverFault bits this tick
  // Ground truth the hardware cannot see.
  Vec2d obstacle_torque_Nm = Vec2d::Zero();  ///< true J^T F of obstacle and scripted forces (not the ground)
  uint8_t obstacle_links = 0;                ///< bit 0 upper, bit 1 lower link touched by an obstacle
  Vec2d toe_world_m = Vec2d::Zero();         ///< the toe centre (world x, z), from the plant's kinematics
};

struct TickState {
  int64_t tick = 0;
  double time_s = 0.0;                   ///< tick * control period (computed, not accumulated)
  Vec2d body_position_m = Vec2d::Zero();
  Vec2d body_velocity_mps = Vec2d::Zero();
  double body_pitch_rad = 0.0;           ///< about +y, nose down positive (Plant::body_pitch_rad)
  std::array<LegTickState, kLegCount> legs{};
  bool torso_contact = false;            ///< ground truth: an obstacle presses on the torso
  Vec2d torso_force_N = Vec2d::Zero();   ///< ground truth: the obstacles' and scripted forces on the body (world x, z)
  bool body_held = false;                ///< the planner's body-held decision (ours_plus body_hold; else false)
  uint8_t tick_faults = 0;               ///< the supervisor's TickFault bits this tick
  uint32_t board_faults = 0;             ///< link::FaultBit this tick
  bool safe_mode = false;                ///< the board holds every joint damped (link timed out)
  /// Electrical power over the last tick, averaged over its plant steps: per
  /// joint, mechanical tau qd plus copper loss (tau / kt)^2 R, each joint's sum
  /// clamped at 0 (no regeneration credit: a joint that brakes draws nothing
  /// but gives nothing back to the battery either), summed over the 8 joints.
  double electrical_power_W = 0.0;
};

class Simulation {
 public:
  /// Validates the gait and the steps (throws ConfigError with a status) and
  /// puts the robot standing on four feet under the hips at the gait's body height.
  explicit Simulation(const SimulationConfig& config);
  /// Same, with a custom controller (a reaction strategy, a test rig).
  Simulation(const SimulationConfig& config, std::unique_ptr<Controller> controller);

  /// One control tick. After a fault (fault()) the plant is no longer
  /// stepped: the state stays as it was when the invariant tripped.
  void step();
  /// The first invariant the plant broke, if any.
  const std::optional<SimFault>& fault() const { return fault_; }
  void run_ticks(int64_t ticks) {
    for (int64_t k = 0; k < ticks; ++k) step();
  }

  const TickState& state() const { return state_; }
  const Plant& plant() const { return plant_; }
  Plant& plant() { return plant_; }
  const GaitScheduler& gait() const { return gait_; }
  int64_t tick() const { return tick_; }
  int64_t plant_steps_per_tick() const { return substeps_; }
  double control_period_s() const { return config_.control_period_s; }
  /// The planner's last controller output (plans, footholds, IK status).
  const ControllerOutput& last_output() const { return planner_->output(); }
  const SimPort& port() const { return *port_; }
  SimPlanner& planner() { return *planner_; }
  const SimPlanner& planner() const { return *planner_; }
  const Controller& controller() const { return planner_->controller(); }

 private:
  void stand_up();
  /// The board's tick and then the planner's, at the current tick.
  void run_board_and_planner();
  void record(double energy_J);

  SimulationConfig config_;
  Plant plant_;
  GaitScheduler gait_;
  std::unique_ptr<SimPort> port_;
  std::unique_ptr<SimPlanner> planner_;
  SimBodyImu imu_;
  int64_t substeps_ = 10;
  int64_t tick_ = 0;
  InvariantMonitor monitor_;
  std::optional<SimFault> fault_;
  TickState state_{};
};

/// Validates a simulation config: the gait against the control period and the
/// plant step against the control period. Throws ConfigError.
void validate_simulation_config(const SimulationConfig& config);

}  // namespace sim
}  // namespace untangle
