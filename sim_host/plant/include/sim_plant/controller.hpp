// The controller seam and the nominal ("default" strategy) Quad-SDK-style
// walking controller.
//
// The seam: a controller is the planner's control law. It sees only a
// ControllerInput (the joints as the board's status frames report them, the
// gait phase, the body estimate) and returns a ControllerOutput (per-joint
// impedance commands, footholds). The planner (sim_planner.hpp) sends the
// commands over the link; the board's actuator law turns them into torque
// (or its reaction overrides them), so there is no joint law here.
//
// NominalController (Quad-SDK "default", docs/METHOD.md section 5), every control tick:
//   Body force law (what the stance feet must put on the robot, m = 13.3 kg):
//     f_z = m (g + kp_z (h_ref - z) - kd_z vz),  f_x = m (a_ref + k_v (v_ref - vx)),
//     v_ref ramps from 0 to the gait speed at 1 m/s^2 (a_ref its slope),
//     shared equally by the legs the schedule has in stance, each foot's
//     |f_x| capped at 0.5 f_z (planned friction below the ground's 0.7).
//     So the torso moves forward only through what the stance feet push.
//     Pitch: the vertical shares are shifted front to back (least squares,
//     total kept) so that the stance forces' moment about the torso centre is
//     -I (kp theta + kd theta'), I = pitch inertia; each share kept >= 0.
//   Stance leg: q_des = IK(toe where it is along the ground, on the ground, torso at
//     (x measured, h_ref)); qd_des = J^-1 (-v_ref, 0); tau_ff = G(q) - J^T f
//     - friction_model(qd_des) (the last cancels the joint friction that
//     would otherwise drag the torso: 0.05 m/s of speed error without it).
//   Swing leg: toe from its lift-off point to the Raibert foothold (hip x at
//     mid-stance of the coming stance, predicted from the measured speed and
//     re-planned every tick), x by one rest-to-rest Hermite, z by two to the
//     apex; q_des = IK, qd_des = J^-1 v, qdd_des = J^-1 (a - Jdot qd), tau_ff =
//     M qdd_des + C qd + G (inverse dynamics of the fixed-base leg).
//   Gains kp 10, kd 1 in both (the board's actuator law, kp (q_des - q) +
//   kd (qd_des - qd) + tau_ff, saturated at tau_max, runs them). An IK
//   failure holds the last valid q_des and is reported in LegCommand::ik.
#pragma once

#include <array>
#include <cstdint>

#include "hal/actuator.hpp"
#include "hal/body_imu.hpp"
#include "observer/body_force_estimator.hpp"
#include "sim_plant/gait.hpp"
#include "sim_plant/leg_ik.hpp"
#include "sim_plant/plant.hpp"

namespace untangle {
namespace sim {

/// What the board measures on one leg.
struct LegMeasurement {
  Vec2d q = Vec2d::Zero();     ///< joint angles, rad (URDF convention)
  Vec2d qd = Vec2d::Zero();    ///< joint speeds, rad/s
  Vec2d tau = Vec2d::Zero();   ///< joint torque from the motor current, N m
};

/// The torso state the planner knows (MOCAP / state estimate on hardware;
/// the true state for now).
struct BodyEstimate {
  Vec2d position_m = Vec2d::Zero();    ///< (x, z), z above the ground
  Vec2d velocity_mps = Vec2d::Zero();
  double pitch_rad = 0.0;              ///< about +y, nose down positive
  double pitch_rate_radps = 0.0;
};

struct ControllerInput {
  int64_t tick = 0;
  double control_period_s = 1e-3;
  std::array<LegMeasurement, kLegCount> legs{};
  std::array<GaitPhase, kLegCount> gait{};
  BodyEstimate body{};
  std::array<bool, kLegCount> entrapped{};  ///< the board's ENTRAPPED per leg (escalation)
  /// The board's stuck or a reaction running, per leg: a leg busy with an obstacle.
  std::array<bool, kLegCount> leg_busy{};
  /// The board's residual r per leg (hip, knee), from its status frame.
  std::array<Vec2d, kLegCount> residual_Nm{};
  bool residuals_valid = true;  ///< no sensor fault in the status (a faulted joint's r is held, not measured)
  BodyImuSample<double> imu{};  ///< the planner's body IMU (sim_imu.hpp)
};

/// One joint's impedance targets as the planner forms them: the board's own
/// command type (hal/actuator.hpp) in double, before the link quantises it.
using JointCommand = ::untangle::JointCommand<double>;

struct LegCommand {
  std::array<JointCommand, kLegJoints> joints{};
  bool stance = true;
  IkStatus ik = IkStatus::kOk;   ///< kOk, or why the last IK failed (the previous target is held)
  Vec2d foot_target_m = Vec2d::Zero();  ///< world (x, z) of the toe-centre target
  Vec2d foothold_m = Vec2d::Zero();     ///< world (x, z) of the planned touchdown point (the toe now, in stance)
  double clearance_m = 0.0;             ///< the swing's apex above the ground (0 in stance)
};

struct ControllerOutput {
  std::array<LegCommand, kLegCount> legs{};
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual ControllerOutput compute(const ControllerInput& in) = 0;
  /// True while the controller runs the escalation response the board offers
  /// (ENTRAPPED -> level 3): the planner acknowledges it in its frames.
  virtual bool escalation_accepted() const { return false; }
  /// True while the controller walks against the scenario's travel (level 4's
  /// back-up): the planner then flips the frames' walk-backward flag.
  virtual bool travel_reversed() const { return false; }
  /// The body-held decision (ours_plus body_hold), false when it does not run.
  virtual bool body_held() const { return false; }
  /// True while level 4 backs up and walks back to where the back-up began:
  /// progress lost on purpose (the trial's stall window restarts meanwhile).
  virtual bool recovering() const { return false; }
  /// Level 4's back-ups so far.
  virtual int level4_backups() const { return 0; }
};

/// What the controller knows of the robot: the model (Plant::model_leg), the
/// true robot unless the scenario sets a mismatch.
struct RobotModel {
  std::array<Leg, kLegCount> legs{};
  double total_mass_kg = 0.0;
  /// About the torso centre: torso, pods, and each leg's mass taken at its hip.
  double pitch_inertia_kgm2 = 0.0;
  double gravity_mps2 = 9.81;
  double ground_height_m = 0.0;
};
RobotModel robot_model_of(const Plant& plant);

struct NominalControllerConfig {
  GaitParams gait{};
  double kp_swing_Nmprad = 10.0;
  double kd_swing_Nmsprad = 1.0;
  double kp_stance_Nmprad = 10.0;
  double kd_stance_Nmsprad = 1.0;
  /// Body velocity law: f_x = m_total (a_ref + k_v (v_ref - v)).
  double velocity_gain_per_s = 4.0;
  /// Body height law: f_z = m_total (g + kp (h_ref - z) - kd vz).
  double height_kp_per_s2 = 100.0;
  double height_kd_per_s = 20.0;
  /// Body pitch law: the stance feet's vertical forces are shared so that
  /// they put M_y = -I (kp theta + kd theta') on the torso (level is 0). Same
  /// bandwidth as the height law (10 rad/s, critically damped).
  double pitch_kp_per_s2 = 100.0;
  double pitch_kd_per_s = 20.0;
  /// The controller keeps each foot's |f_x| below this times f_z (below the
  /// ground's true friction, so planned forces do not slip).
  double planned_friction_coefficient = 0.5;
  /// Stance feed-forward cancels the model's joint friction at the planned joint speed.
  bool stance_friction_compensation = true;
  /// The joint speeds the controller damps with (and the dynamics take): its
  /// own difference of the board's measured angles over N ticks, (q_k -
  /// q_{k-N}) / (N T), not the board's one-tick speed. Two reasons. (1) The
  /// board differences the encoder over one tick, so one count is a 2 pi /
  /// (2^bits T) spike: 24.5 rad/s at 8 bits and 1 ms, 24.5 N m through kd = 1,
  /// which saturates the joints; over N ticks the error is one count / (N T).
  /// (2) A saturated joint puts its phase current at the ADC rail, the board
  /// flags the reading and holds the last good one (joint_sensor.hpp): angle
  /// and speed frozen. A held 24.5 rad/s spike keeps the command saturated and
  /// so the reading held: the hip pushed at its limit for a whole swing (8-bit
  /// trot, period 1 s: FR hip at +21 N m from 0.89 s to 1.24 s, its toe
  /// dragged on the ground, the robot fell at 5.1 s). A frozen angle gives a
  /// zero difference instead, and the loop lets go. 0: the board's speed as it is.
  int joint_speed_window_ticks = 8;
  /// Stride limit. A stance foot sweeps v duty T under its hip (from +half to
  /// -half of it about the hip), so a gait whose sweep does not fit the legs'
  /// workspace at the body height cannot be walked: the stance legs straighten
  /// (the body sags, the knee loses its lever on the vertical force) and the
  /// swing's foothold leaves the reach, and the torso, free to pitch, falls.
  /// The half stride is the largest toe offset from the hip, along the ground
  /// at the commanded height, with every leg's IK inside its joint limits and
  /// the hip-toe distance within this share of the stretched leg (the knee
  /// kept bent enough to push). The speed command is capped at
  /// 2 half / (duty T) and the Raibert foothold kept within half of the hip.
  double stride_reach_fraction = 0.9;
  /// ... and no stance toe closer than this to passing under the body centre
  /// (a front toe trailing its hip by more than 0.226 m - this, a back toe
  /// leading its hip likewise): in the two-foot stance of a trot the centre
  /// must stay between the feet (2 s trot at 0.2 m: the front toe 1.5 cm behind
  /// the centre, the back foot unloaded, pitched over at 0.96 s).
  double support_margin_m = 0.05;
  bool stride_limit_enabled = true;
  /// stance_reach_guard (below) on.
  bool stance_reach_guard_enabled = true;
  /// The speed command ramps from 0 at this acceleration (start-up).
  double start_acceleration_mps2 = 1.0;
  /// Escalation, the paper's level 3: while the board reports a leg ENTRAPPED,
  /// and for level3_hold_periods gait periods after, swing higher and walk
  /// slower. The planner acknowledges it in its frames; the board then
  /// restarts that leg's stuck-swing count at its next lift-off, so ENTRAPPED
  /// rising again means the leg is still stuck under level 3.
  bool level3_enabled = false;
  double level3_clearance_m = 0.12;
  double level3_speed_factor = 0.6;
  double level3_hold_periods = 4.0;
  /// ours_plus's body_hold (PlusPart kPlusBodyHold, the planner's part): the
  /// planner estimates the external force on the body from the whole robot's
  /// momentum balance (observer/body_force_estimator.hpp: its IMU, the board's
  /// residuals) and, while the body is held, runs level 3 (level3_clearance_m,
  /// level3_speed_factor; whatever level3_enabled says, which is the ENTRAPPED
  /// trigger's switch) with the body raised toward body_raise_m at
  /// body_raise_rate_mps. Still held after level4_after_periods gait periods of
  /// it: level 4, back up level4_backup_m at level4_backup_speed_mps, then walk
  /// on (retry) with the body raised and the level-3 clearance, at most
  /// level4_max_backups times. Off: nothing of it runs (every output as before).
  bool body_hold_enabled = false;
  BodyForceConfig<double> body_force{};  ///< its mass and period are the robot's and the tick's
  /// The most the body is raised; kept within the legs' reach (the stride the
  /// level-3 speed needs, the joint limits, stride_reach_fraction) and the
  /// body-height range: body_raise_limit_m() says what is used.
  double body_raise_m = 0.08;
  /// 0.1 m/s: 8 cm in 0.8 s, 1.5 gait periods, inside the 2 s a held trial
  /// has before it stalls; the height law (10 rad/s) follows the ramp 1 cm
  /// behind (v / w), and the stance knees turn about 0.5 rad/s more. Half of
  /// it (0.05 m/s) freed 4 fewer of the 21 rigid-bar torso trials: README,
  /// "The body held".
  double body_raise_rate_mps = 0.1;
  /// The body counts as held only when no leg has been busy (the board's
  /// stuck, or its reaction running) for this many gait periods: a cord on a
  /// shin in stance maps through the foot's Jacobian into a body force
  /// (measured without it: the bungee at 0.14-0.17 m on the back shins
  /// flagged the body, and the raised body kept the cord there). 0.25 (0.135
  /// s) was chosen on the grid, the development set: 0.5 and 1 period lost
  /// torso holds whose legs were busy too (README, "The body held").
  double body_hold_leg_quiet_periods = 0.25;
  bool level4_enabled = true;
  /// Level 4 only for a body still held after this long at level 3 (with the
  /// raise done): backing up sooner, after 1 period, dragged the front legs'
  /// thighs back into stiff cords and lost trials (README, "The body held").
  double level4_after_periods = 2.0;
  double level4_backup_m = 0.15;
  double level4_backup_speed_mps = 0.3;
  int level4_max_backups = 2;
};

class NominalController : public Controller {
 public:
  NominalController(const NominalControllerConfig& config, const RobotModel& model);
  ControllerOutput compute(const ControllerInput& in) override;
  /// The acknowledgement answers the board's ENTRAPPED only (the body-held
  /// level 3 is the planner's own: acknowledging it would hide a rising edge).
  bool escalation_accepted() const override { return level3_ticks_left_ > 0; }
  bool travel_reversed() const override { return body_phase_ == BodyHoldPhase::kBackingUp; }
  bool recovering() const override { return body_phase_ != BodyHoldPhase::kNone; }
  bool body_held() const override { return body_held_now_; }

  /// The ramped speed and acceleration reference at a tick.
  void speed_reference(int64_t tick, double dt, double& v_ref, double& a_ref) const;
  const NominalControllerConfig& config() const { return config_; }
  /// The largest toe offset from the hip along the ground the stride may use (stride_reach_fraction).
  double half_stride_m() const { return half_stride_m_; }
  /// The fastest the gait's stride allows: 2 half_stride / (duty T).
  double stride_speed_limit_mps() const;
  /// True while the level-3 response (higher clearance, slower body) runs.
  bool level3_active() const { return level3_ticks_left_ > 0 || body_level3_ticks_left_ > 0; }

  /// body_hold's state (body_hold_enabled).
  enum class BodyHoldPhase : uint8_t {
    kNone = 0,       ///< walking (level 3 may run: the body is or was held)
    kBackingUp = 1,  ///< level 4: walking back level4_backup_m before the retry
    kRetrying = 2,   ///< level 4: walking on again, until back where the back-up began
  };
  BodyHoldPhase body_hold_phase() const { return body_phase_; }
  const BodyForceEstimator<double, kLegCount>& body_force() const { return body_force_; }
  /// The body's raise now, and the most it is raised (within the legs' reach).
  double body_raise_now_m() const { return raise_m_; }
  double body_raise_limit_m() const { return raise_limit_m_; }
  int level4_backups() const override { return backups_; }
  /// The body height the controller holds: the gait's plus the raise.
  double body_height_m() const { return config_.gait.body_height_m + raise_m_; }

 private:
  struct LegMemory {
    bool initialised = false;
    bool was_stance = true;
    Vec2d liftoff_m = Vec2d::Zero();    ///< world toe position at lift-off
    Vec2d touchdown_m = Vec2d::Zero();  ///< world toe position at touchdown
    Vec2d q_des = Vec2d::Zero();        ///< last valid IK result
  };
  static constexpr int kMaxSpeedWindow = 64;
  /// The board's last angles (ring), for the speed over joint_speed_window_ticks.
  struct SpeedWindow {
    std::array<Vec2d, kMaxSpeedWindow + 1> q{};
    int count = 0;  ///< angles held (at most window + 1)
    int next = 0;   ///< slot of the next angle
  };
  /// The input with each joint speed replaced by the controller's own (joint_speed_window_ticks).
  ControllerInput filtered_input(const ControllerInput& in);
  void stance_leg(int i, const ControllerInput& in, const Vec2d& leg_force, double v_ref, LegCommand& out);
  /// Start-up and disturbances: caps |v_ref| so that no stance toe is swept
  /// past the legs' reach behind its hip before its planned lift-off (a leg
  /// that stood under its hip at the start has a whole stance, not half of
  /// one, to sweep: at the full speed it would straighten).
  void stance_reach_guard(const ControllerInput& in, double& v_ref, double& a_ref) const;
  /// Each stance foot's force on the robot (world): the body force shared
  /// equally, the vertical shares shifted front to back for the pitch moment.
  std::array<Vec2d, kLegCount> stance_forces(const ControllerInput& in, double f_x, double f_z) const;
  void swing_leg(int i, const ControllerInput& in, LegCommand& out);

  void update_level3(const ControllerInput& in);
  /// body_hold: the highest raise the legs' reach allows, and the reach there.
  void set_up_body_raise();
  /// The raise one tick closer to its target, at body_raise_rate_mps.
  void step_raise(double dt);
  /// body_hold: the estimator, the level-3 raise and level 4 (no-op when off).
  void update_body_hold(const ControllerInput& in);
  /// body_hold's speed: the back-up, and a slew at start_acceleration_mps2
  /// whenever its response runs (its speed steps would jerk the trot).
  void body_hold_speed(double dt, double& v_ref, double& a_ref);
  /// The legs' reach toward -x, +x and the half stride at the height held now.
  const std::array<double, 2>& reach_now_m() const { return raise_m_ > 0.0 ? raised_reach_m_ : reach_m_; }
  double half_stride_now_m() const { return raise_m_ > 0.0 ? raised_half_stride_m_ : half_stride_m_; }
  /// By this tick's estimated pose (pitch_).
  Vec2d torso_to_world(const BodyEstimate& b, const Vec2d& p_torso) const;
  Vec2d world_to_torso(const Vec2d& v_world) const;

  NominalControllerConfig config_;
  RobotModel model_;
  int64_t level3_ticks_left_ = 0;
  // body_hold
  BodyForceEstimator<double, kLegCount> body_force_{};
  bool body_force_configured_ = false;
  BodyHoldPhase body_phase_ = BodyHoldPhase::kNone;
  int64_t body_level3_ticks_left_ = 0;
  int64_t held_at_level3_ticks_ = 0;
  double raise_m_ = 0.0;
  double raise_target_m_ = 0.0;
  double raise_limit_m_ = 0.0;
  std::array<double, 2> raised_reach_m_{};
  double raised_half_stride_m_ = 0.0;
  double backup_start_x_m_ = 0.0;
  int64_t retry_ticks_ = 0;
  int64_t legs_quiet_ticks_ = 0;
  bool body_held_now_ = false;
  int backups_ = 0;
  bool slewing_ = false;
  double last_v_ref_mps_ = 0.0;
  std::array<double, 2> reach_m_{};  ///< toe offset from the hip the legs reach toward -x, +x
  double half_stride_m_ = 0.0;
  std::array<LegMemory, kLegCount> memory_{};
  std::array<SpeedWindow, kLegCount> speed_window_{};
  // This tick's evaluations, shared by every leg's computation.
  SinCos<double> pitch_{0.0, 1.0};
  std::array<SagittalState<double>, kLegCount> chain_{};
  std::array<Vec2d, kLegCount> toe_torso_{};  ///< each toe centre in the torso frame, from chain_
};

}  // namespace sim
}  // namespace untangle
