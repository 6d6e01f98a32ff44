// The walking plant of the host simulator: a Spirit-40 in the sagittal plane.
//
// Bodies and masses
//   - The torso is a planar rigid body: position (x, z) of its centre and pitch
//     about +y (nose down positive, the URDF convention), torso 7.388 kg,
//     Iyy 0.1285 kg m^2 (Spirit-40 URDF `body`).
//   - Rigid with the torso: the four hip pods, 0.575 kg each, COM on the ab/ad
//     joint at the hip (the planar leg has no ab/ad joint), Iyy 6.7e-4 kg m^2.
//     So the body is 9.688 kg with Iyy = 0.1285 + 4 (0.575 x 0.2263^2 +
//     6.7e-4) = 0.249 kg m^2 about its centre. The motor rotors' mass is part of these.
//   - Each leg: the planar PlanarLeg<double> of leg_model, upper link 0.792 kg
//     and lower link + toe 0.111 kg, with reflected rotor inertia on M's
//     diagonal. 4 x 0.903 = 3.612 kg. Total robot 13.300 kg.
//
// Equations of motion (exact, Lagrange / Kane, no pseudo-force approximation)
//   Coordinates nu = (r, theta, q_1..q_4): r the torso centre in the world,
//   theta its pitch, q_i leg i's joint angles. Every mass point of a leg is at
//   w = r + R(theta) p(q_i), p in the torso frame, so with S the derivative of
//   a rotation (leg_model's perp) and J = dp/dq:
//     w' = r' + R (theta' S p + J q_i'),
//     w'' = r'' + R (theta'' S p + J q_i'' + bias),
//     bias = Jdot q' - theta'^2 p + 2 theta' S (J q')   (centripetal, Coriolis).
//   A link's angle is theta + phi(q), phi linear in q, so its angular
//   acceleration has no bias term. Kane's equations in the torso frame
//   (premultiplying the r row by R^T, unknowns x = (R^T r'', theta'')):
//     r:      m x_r + c x_th + sum A_i q_i''            = m g_b + sum R^T F - sum m bias
//     theta:  c.x_r + I x_th + sum b_i . q_i''          = sum moments about the centre - sum m S p . bias
//     leg i:  A_i^T x_r + b_i x_th + M_i q_i''          = tau_m + tau_f + tau_stop + J^T F_b + A_i^T g_b - sum m J^T bias
//   with m the robot's mass, c = sum m S p (first moment, pods included),
//   I = I_torso + sum (m |p|^2 + Iyy) about the centre, A_i = sum m J,
//   b_i = sum (m J^T S p + Iyy dphi/dq), M_i leg i's mass matrix (rotors on
//   the diagonal), g_b gravity and F_b the forces in the torso frame. The
//   motors sit in the hip pods: a rotor of inertia J and gear ratio N spins
//   at theta' + N q', so it adds N^2 J to M_i's diagonal, N J to b_i and J to I. The
//   system is solved exactly by eliminating each q_i'' (Schur complement: one
//   3x3 solve for the body, one 2x2 per leg). With the pitch locked
//   (PlantConfig::pitch_locked) the theta row and column drop out and the
//   torso is the level point mass of the paper's assumption.
//
// Integrator: semi-implicit (symplectic) Euler at a fixed step (1/3 ms
//   default, three per 1 ms control tick): velocities from the accelerations
//   at the start of the step, then positions from the new velocities. It is
//   first order but symplectic, so with no dissipation the energy error stays
//   bounded (it does not drift), which RK4 does not guarantee; with stiff
//   springs it is stable for omega * dt < 2 (ground: about 0.1; the rigid
//   bar on the lightest contact mass: 0.67). The step is what limits the
//   simulator's speed: 1/3 ms walks as 0.1 ms did (speed, height, slip and
//   power agree to 3 digits) at three times the speed. One force evaluation per
//   step, so it is four times cheaper than RK4, and the contact/friction state
//   updates once per step (RK4's sub-stages would see a hybrid switch mid-step).
//
// Ground contact (toe sphere, radius from the leg params, 0.02 m)
//   Normal: spring-damper on the penetration d = r_toe - (z_toe - z_ground),
//     N = max(0, k_n d + c_n dd) (no pulling).
//   Tangential: a stiff spring-damper to an anchor point laid down at
//     touchdown, capped by mu N; when capped the anchor is dragged with the
//     foot (it slips). So a loaded foot sticks (creeps < 1 mm) and an overloaded
//     one slips, with Coulomb's law as the cap.
//
// Motor: the commanded torque is limited by a torque-speed envelope (full
//   torque up to a corner speed, then falling linearly to zero at the speed
//   limit, in the motoring direction; braking torque is never limited), so the
//   motors cannot drive a joint above its speed limit. The plant's velocity is
//   not clamped (that would break the momentum balance): external forces can
//   in principle push a joint beyond the limit, as on the real robot.
// Joint friction: the true Coulomb + viscous friction, with the model's
//   smoothed sign (smoothing 0.1 rad/s) so that the explicit integrator does
//   not chatter around zero speed.
// Joint end stops: a stiff rotational spring-damper outside the URDF limits.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "robots/robot_description.hpp"

namespace untangle {
namespace sim {

constexpr int kLegCount = 4;
constexpr int kLegJoints = 2;  // hip, knee

using Vec2d = Eigen::Vector2d;
using Mat2d = Eigen::Matrix2d;
using Leg = PlanarLeg<double>;

/// Legs in Spirit order; index = the Corner value.
constexpr Corner kCorners[kLegCount] = {Corner::kFrontLeft, Corner::kBackLeft, Corner::kFrontRight,
                                        Corner::kBackRight};
const char* leg_name(int leg);

/// The legs in the mirrored posture, knees forward: at each corner the mirror
/// image (front to back, about its own hip) of the leg at the other end, whose
/// joint limits are the ones a turned-around robot has there.
std::array<LegParams<double, 2>, kLegCount> knee_forward_legs(const std::array<LegParams<double, 2>, kLegCount>& legs);

struct ContactParams {
  double normal_stiffness_Npm = 2.0e4;      ///< 3 mm sag per foot standing on four feet
  double normal_damping_Nspm = 300.0;       ///< about critical for the ~1 kg the foot carries with it
  double tangential_stiffness_Npm = 2.0e4;
  double tangential_damping_Nspm = 300.0;
  double friction_coefficient = 0.7;        ///< assumed (indoor floor)
  double ground_height_m = 0.0;
};

struct MotorEnvelope {
  bool enabled = true;
  /// Fraction of the speed limit up to which the full torque is available
  /// (assumed; a current-limited region, then the voltage-limited line).
  double corner_speed_fraction = 0.5;
};

struct EndStopParams {
  bool enabled = true;
  double stiffness_Nmprad = 300.0;
  double damping_Nmsprad = 3.0;
};

/// How the true robot (the plant) differs from the robot the board and the
/// planner know (the model, PlantConfig::legs): relative errors e, each
/// factor (1 + e); 0 is the model exactly, and then every product is x * 1.0,
/// so the plant is bit for bit the one without a mismatch.
struct PlantMismatch {
  double leg_mass = 0.0;         ///< thigh and shin (all four legs): masses and inertias about their COM
  double joint_friction = 0.0;   ///< every joint's Coulomb and viscous friction
  /// The motors' torque per ampere: the driver turns the board's torque into
  /// current with the model's k_t, the motor makes (1 + e) k_t per ampere, so
  /// the joint gets (1 + e) times the command (after the envelope, which is a
  /// current limit in command units). The current the board reads back is the
  /// true one, applied torque / ((1 + e) k_t).
  double torque_constant = 0.0;
};

/// `model` with `mismatch` applied: the true leg the plant integrates.
LegParams<double, 2> mismatched_leg(const LegParams<double, 2>& model, const PlantMismatch& mismatch);

/// Knees pointing backward (Spirit's normal stance) or forward (mirrored).
enum class LegPosture : uint8_t { kKneeBackward = 0, kKneeForward = 1 };

/// The torso's side view and inertia and the hip pods rigid with it (the
/// robot's, robots/robot_description.hpp; Spirit-40's by default).
using BodyParams = robots::RobotBody;

/// The built-in legs: Spirit-40's four planar legs, knees backward, Corner order.
std::array<LegParams<double, 2>, kLegCount> spirit40_planar_legs();

struct PlantConfig {
  double step_s = 1.0e-3 / 3.0;   ///< fixed integration step
  LegPosture posture = LegPosture::kKneeBackward;
  /// The robot's legs, knees backward (its normal stance), Corner order; the
  /// knee-forward posture mirrors them (knee_forward_legs). Gravity is set by
  /// the plant from gravity_mps2. These are the model the board and the
  /// planner know; the plant integrates them with `mismatch` applied.
  std::array<LegParams<double, 2>, kLegCount> legs = spirit40_planar_legs();
  PlantMismatch mismatch{};
  double gravity_mps2 = 9.81;     ///< magnitude, along -z
  BodyParams body{};
  bool body_fixed = false;        ///< torso held in place (legs-in-the-air rigs)
  bool pitch_locked = false;      ///< torso held level (translation free): the paper's fixed-torso assumption
  bool ground_contact = true;
  bool joint_friction = true;
  ContactParams contact{};
  MotorEnvelope motor{};
  EndStopParams end_stops{};
};

/// One foot's contact state.
struct FootContact {
  bool active = false;      ///< toe touches the ground this step
  bool slipping = false;    ///< the tangential force is at the friction cap
  double anchor_x_m = 0.0;  ///< tangential spring anchor (world x)
  Vec2d force_N = Vec2d::Zero();  ///< ground force on the foot (world x, z)
  double penetration_m = 0.0;
  double slip_m = 0.0;      ///< anchor travel since this contact began (how far it slid)
};

struct LegJointState {
  Vec2d q = Vec2d::Zero();
  Vec2d qd = Vec2d::Zero();
};

/// One leg's link rotations at one q, evaluated once and reused for every
/// point, Jacobian and centripetal term the plant needs in a step (the leg
/// model re-evaluates sin/cos on every call, which made up 85 % of a step).
/// Same arithmetic as leg_model's SagittalGeometry::point(), so the results
/// are bit-identical to PlanarLeg::point_position / point_jacobian.
struct LegKinematics {
  LegKinematics() = default;
  LegKinematics(const Leg& leg, const Vec2d& q);
  /// From link rotations already evaluated (the leg's chain_state()).
  LegKinematics(const Leg& leg, const SinCos<double>& upper_link, const SinCos<double>& lower_link);
  Vec2d point(int link, const Vec3<double>& offset) const;      ///< in the torso frame
  Mat2d jacobian(int link, const Vec3<double>& offset) const;   ///< d point / dq
  /// Jdot qd of that point: -(p - hip) w_u^2 on the upper link, -(knee - hip) w_u^2 - (p - knee) w_l^2 on the lower.
  Vec2d centripetal(int link, const Vec3<double>& offset, const Vec2d& qd) const;

  Vec2d hip = Vec2d::Zero();  ///< hip joint in the torso frame
  Vec2d knee_rel = Vec2d::Zero();  ///< knee - hip
  SinCos<double> upper{0.0, 1.0};
  SinCos<double> lower{0.0, 1.0};
  double hip_sign = 1.0;
  double knee_sign = 1.0;
};

class Plant;

/// Forces other than the ground's, for one plant step: obstacles, scripted
/// test forces. Each force acts at a point fixed in a leg link or on the torso;
/// the set keeps what the plant needs (J^T F per leg, the sum on the robot)
/// and what ground truth needs (the torque on each leg).
struct ExternalLoadSet {
  // Eigen's fixed-size types are not zeroed by {}: start from clear().
  ExternalLoadSet() { clear(); }
  std::array<Vec2d, kLegCount> leg_torque_Nm{};  ///< sum of J^T F over the forces on each leg
  std::array<Vec2d, kLegCount> leg_force_N{};    ///< sum of the forces on each leg (world x, z)
  Vec2d torso_force_N = Vec2d::Zero();           ///< forces on the body itself (torso, hip pods), world (x, z)
  /// Moment of every force in the set about the body centre (the torso origin),
  /// about +y (the pitch axis; positive pitches the nose down): the pitch
  /// equation's generalised force.
  double body_moment_Nm = 0.0;
  std::array<uint8_t, kLegCount> links_touched{};  ///< bit 0 upper link, bit 1 lower link

  void clear();
  /// A force (world x, z) at `offset_m`, given in link `link`'s frame (0 upper, 1 lower) of leg `leg`.
  void add_link_force(const Plant& plant, int leg, int link, const Vec3<double>& offset_m, const Vec2d& force_N);
  /// A force (world x, z) on the body (torso or a hip pod: parts rigid with the
  /// torso, so no joint torque) at a world point.
  void add_body_force(const Plant& plant, const Vec2d& force_N, const Vec2d& point_world_m);
  Vec2d total_force_N() const;
};

/// A source of external loads, asked once per plant step before integration
/// with the state at the start of the step. Obstacles and scripted profiles
/// implement it; the plant does not know which.
class ExternalLoads {
 public:
  virtual ~ExternalLoads() = default;
  virtual void apply(const Plant& plant, int64_t plant_step, ExternalLoadSet& out) = 0;

  // What the plant's invariant checks ask of a source after each step (sim_fault.hpp).
  /// A passive source (springs, dampers: obstacles) returns the elastic energy
  /// it holds now; the invariant monitor then checks that its net work on the
  /// robot stays <= 0 (a passive source gives back no more than it took) and
  /// reports the stored energy beside a trip. A source that may do work of
  /// its own (a scripted test force) returns nullopt.
  virtual std::optional<double> passive_stored_energy_J() const { return std::nullopt; }
  /// Empty, or a description of a force of the last apply() that its law does
  /// not allow (the force, the law's bound, the obstacle and surface).
  virtual std::string law_violation() const { return {}; }
  /// Empty, or the contact of the last apply() with the largest force
  /// ("obstacle 2 (net) on BL toe, 1.2e6 N"): named in a fault report.
  virtual std::string largest_contact() const { return {}; }
};

class Plant {
 public:
  explicit Plant(const PlantConfig& config);

  const PlantConfig& config() const { return config_; }
  /// The true leg the plant integrates (PlantConfig::mismatch applied).
  const Leg& leg(int i) const { return legs_[static_cast<size_t>(i)]; }
  /// The leg as the board and the planner know it (PlantConfig::legs, in the
  /// plant's posture): leg(i) when there is no mismatch.
  const Leg& model_leg(int i) const { return model_legs_[static_cast<size_t>(i)]; }
  double total_mass_kg() const { return total_mass_kg_; }
  /// The robot's mass with the model's legs (what the planner assumes).
  double model_total_mass_kg() const { return model_total_mass_kg_; }
  double body_mass_kg() const { return body_mass_kg_; }
  /// Torso and hip pods about the torso centre (the legs' share depends on q).
  double body_pitch_inertia_kgm2() const { return body_pitch_inertia_kgm2_; }
  double leg_mass_kg(int i) const;
  Vec2d hip_offset_m(int i) const;  ///< hip joint relative to the torso centre

  // ---- state
  /// The torso's pose: position (x, z) of its centre, velocity, and pitch
  /// about +y (the URDF convention: positive pitches the nose down), with its rate.
  void set_body(const Vec2d& position_m, const Vec2d& velocity_mps, double pitch_rad = 0.0,
                double pitch_rate_radps = 0.0);
  double body_pitch_rad() const { return pitch_; }
  double body_pitch_rate_radps() const { return pitch_rate_; }
  double body_pitch_acceleration_radps2() const { return pitch_acc_; }
  /// The torso's rotation (sin, cos of the pitch), as leg_model's rotate() takes it.
  const SinCos<double>& body_rotation() const { return body_rot_; }
  /// A point given in the torso frame (x forward, z up at zero pitch), in the world.
  Vec2d body_to_world(const Vec2d& body_point_m) const {
    return body_pos_ + SagittalGeometry<double>::rotate(body_rot_, body_point_m);
  }
  /// A world direction (a force, a velocity) in the torso frame: rotated by -pitch.
  Vec2d world_to_body_direction(const Vec2d& v) const {
    return SagittalGeometry<double>::rotate(SinCos<double>{-body_rot_.sin, body_rot_.cos}, v);
  }
  /// The world velocity of a point fixed in the torso frame.
  Vec2d body_point_velocity(const Vec2d& body_point_m) const {
    using G = SagittalGeometry<double>;
    return body_vel_ + pitch_rate_ * G::perp(G::rotate(body_rot_, body_point_m));
  }
  void set_leg(int i, const Vec2d& q, const Vec2d& qd);
  const Vec2d& body_position() const { return body_pos_; }
  const Vec2d& body_velocity() const { return body_vel_; }
  const Vec2d& body_acceleration() const { return body_acc_; }
  const LegJointState& leg_state(int i) const { return joints_[static_cast<size_t>(i)]; }
  const FootContact& contact(int i) const { return contact_[static_cast<size_t>(i)]; }
  /// Motor torque actually applied in the last step (after the envelope).
  const Vec2d& applied_torque(int i) const { return applied_[static_cast<size_t>(i)]; }
  /// External torque on leg i from the ground in the last step (J^T F).
  const Vec2d& ground_torque(int i) const { return ground_tau_[static_cast<size_t>(i)]; }
  /// Leg i's link rotations at its current q (kept up to date whenever q
  /// changes): load sources read positions and Jacobians here instead of
  /// evaluating the trigonometry again.
  const LegKinematics& kinematics(int i) const { return kin_[static_cast<size_t>(i)]; }
  /// Loads other than the ground's (obstacles, scripted forces) in the last step.
  const ExternalLoadSet& external_loads() const { return loads_; }
  /// Attach a load source (not owned; nullptr detaches). Asked every step.
  void set_external_loads(ExternalLoads* source) { load_source_ = source; }
  int64_t steps() const { return steps_; }

  Vec2d foot_world(int i) const;
  Vec2d foot_world_velocity(int i) const;

  /// One integration step with these motor torque commands (held over the step).
  void step(const std::array<Vec2d, kLegCount>& tau_command_Nm);

  // ---- invariants
  double kinetic_energy_J() const;
  double potential_energy_J() const;
  Vec2d total_momentum_Nspm() const;  ///< sum of m v over every mass point (world)
  /// The robot's energy and the work done on it, step by step (the invariant
  /// monitor's ledger). Work over a step is each held force times the mean of
  /// the velocities at the step's two ends, the pairing under which the
  /// semi-implicit Euler step's energy error is second order per step.
  struct EnergyLedger {
    double initial_J = 0.0;        ///< kinetic + potential at the first step's start
    double current_J = 0.0;        ///< kinetic + potential at the last step's start
    double actuator_J = 0.0;       ///< motor torques (after the envelope), up to that instant
    double friction_J = 0.0;       ///< joint friction (<= 0)
    double end_stop_J = 0.0;       ///< joint end stops (spring-dampers)
    double ground_J = 0.0;         ///< ground forces on the feet
    double external_J = 0.0;       ///< the load source's forces (obstacles)
    double ground_stored_J = 0.0;  ///< elastic energy in the ground's springs at that instant
    double ground_stored_initial_J = 0.0;  ///< ... at the first step's start (the feet stand pressed in)
    /// What the ground has given the robot: its work less what its springs
    /// took in since the start. A passive ground keeps this <= 0.
    double ground_given_J() const { return ground_J + ground_stored_J - ground_stored_initial_J; }
    double throughput_J = 0.0;     ///< sum over steps of every source's |work|: the energy that flowed
    int64_t steps = 0;             ///< steps whose start the ledger has seen
    /// (E - E_0) - sum of work: zero for exact integration.
    double residual_J() const {
      return (current_J - initial_J) - (actuator_J + friction_J + end_stop_J + ground_J + external_J);
    }
  };
  /// As of the start of the last step (the state before its integration):
  /// energies of that state, and the work of every step before it, so that
  /// the balance compares quantities of one instant.
  const EnergyLedger& energy_ledger() const { return ledger_; }
  const ExternalLoads* external_load_source() const { return load_source_; }

  /// Motor torque the envelope lets through for `command` at joint speed qd,
  /// times the torque-constant factor (1 + mismatch.torque_constant).
  double motor_torque(int i, int joint, double command_Nm, double qd_radps) const;

 private:
  struct LegTerms;
  void leg_terms(int i, LegTerms& t) const;
  double joint_stop_torque(int i, int joint) const;
  double stored_energy_J(const std::array<LegTerms, kLegCount>& terms) const;
  Vec2d contact_force(int i, const Vec2d& foot, const Vec2d& velocity, FootContact& c) const;

  PlantConfig config_;
  std::array<Leg, kLegCount> legs_{};
  std::array<Leg, kLegCount> model_legs_{};
  double torque_factor_ = 1.0;  ///< 1 + mismatch.torque_constant
  double body_mass_kg_ = 0.0;
  double total_mass_kg_ = 0.0;
  double model_total_mass_kg_ = 0.0;
  Vec2d gravity_ = Vec2d::Zero();
  Vec2d body_pos_ = Vec2d::Zero();
  Vec2d body_vel_ = Vec2d::Zero();
  Vec2d body_acc_ = Vec2d::Zero();
  double pitch_ = 0.0;
  double pitch_rate_ = 0.0;
  double pitch_acc_ = 0.0;
  SinCos<double> body_rot_{0.0, 1.0};
  std::array<LegJointState, kLegCount> joints_{};
  std::array<FootContact, kLegCount> contact_{};
  std::array<Vec2d, kLegCount> applied_{};
  std::array<Vec2d, kLegCount> ground_tau_{};
  void refresh_kinematics(int i);
  std::array<SagittalState<double>, kLegCount> chain_{};  ///< leg model's chain state at the current q
  std::array<LegKinematics, kLegCount> kin_{};
  ExternalLoads* load_source_ = nullptr;
  ExternalLoadSet loads_{};
  int64_t steps_ = 0;
  // Constants of the body (torso and hip pods) in the torso frame.
  Vec2d body_first_moment_ = Vec2d::Zero();  ///< sum m S p over the pods
  Vec2d body_mass_moment_ = Vec2d::Zero();   ///< sum m p over the pods
  double body_pitch_inertia_kgm2_ = 0.0;     ///< torso + pods about the centre
  EnergyLedger ledger_{};
  /// The last step's work, folded into the ledger at the next step's start.
  struct StepWork {
    double actuator_J = 0.0, friction_J = 0.0, end_stop_J = 0.0, ground_J = 0.0, external_J = 0.0, throughput_J = 0.0;
  };
  StepWork pending_{};
};


/// A fall: the torso pitched beyond this (about 29 degrees: the trot's feet
/// can no longer be placed under the body), or a corner of the torso box on
/// the ground. The paper reports the default controller falling in vines.
constexpr double kFallPitch_rad = 0.5;
bool has_fallen(const Plant& plant);

/// The centripetal (Jdot qd) accelerations of a point fixed in a link of the
/// planar chain, relative to the hip: for the upper link -a w_u^2, for the
/// lower -(knee) w_u^2 - (point - knee) w_l^2, w the links' angular rates.
Vec2d centripetal_acceleration(const Leg& leg, const Vec2d& q, const Vec2d& qd, int link, const Vec3<double>& offset);

}  // namespace sim
}  // namespace untangle
