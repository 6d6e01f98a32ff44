#include "sim_plant/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

#include "leg_model/planar_ik.hpp"

namespace untangle {
namespace sim {

namespace {

/// The link rotations of an evaluated chain, as the plant's kinematics helper.
LegKinematics kinematics_of(const Leg& leg, const SagittalState<double>& chain) {
  return LegKinematics(leg, SinCos<double>{chain.body[0].sin_theta, chain.body[0].cos_theta},
                       SinCos<double>{chain.body[1].sin_theta, chain.body[1].cos_theta});
}

}  // namespace

RobotModel robot_model_of(const Plant& plant) {
  RobotModel m;
  // The model, not the true legs: a planner knows the robot as described.
  for (int i = 0; i < kLegCount; ++i) m.legs[static_cast<size_t>(i)] = plant.model_leg(i);
  m.total_mass_kg = plant.model_total_mass_kg();
  m.pitch_inertia_kgm2 = plant.body_pitch_inertia_kgm2();
  for (int i = 0; i < kLegCount; ++i) {
    const auto& links = plant.model_leg(i).params().links;
    m.pitch_inertia_kgm2 += (links[0].mass_kg + links[1].mass_kg) * plant.hip_offset_m(i).squaredNorm();
  }
  m.gravity_mps2 = plant.config().gravity_mps2;
  m.ground_height_m = plant.config().contact.ground_height_m;
  return m;
}

namespace {

/// The largest toe offsets dx (5 mm steps) toward -x and +x such that every
/// leg reaches hip + (dx, -(h - r_toe)) inside its joint limits and within
/// `fraction` of its stretch, and no toe passes under the body centre closer
/// than `support_margin_m` (in a trot's two-foot stance the centre must stay
/// between the front and the back foot, or the pitch law has no foot left to
/// push on: it tips over the front one): {toward -x, toward +x}, both >= 0.
std::array<double, 2> reach_along_ground(const RobotModel& model, double body_height_m, double fraction,
                                         double support_margin_m) {
  constexpr double kStep_m = 0.005;
  constexpr double kMax_m = 1.0;
  std::array<double, 2> limit{kMax_m, kMax_m};
  for (const Leg& leg : model.legs) {
    double nearest = 0.0;
    double farthest = 0.0;
    planar_reach_limits(leg, nearest, farthest);
    const Vec2d hip(leg.params().joints[0].origin_m.x(), leg.params().joints[0].origin_m.z());
    const double dz = -(body_height_m - leg.params().foot_radius_m) - hip.y();
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? -1.0 : 1.0;
      double& lim = limit[static_cast<size_t>(side)];
      double dx = 0.0;
      while (dx + kStep_m <= lim) {
        const Vec2d rel(sign * (dx + kStep_m), dz);
        if (rel.norm() > fraction * farthest) break;
        if (leg_inverse_kinematics(leg, hip + rel).status != IkStatus::kOk) break;
        dx += kStep_m;
      }
      lim = dx;
    }
    // A front toe may trail its hip by at most the hip's offset less the margin; a back toe lead it likewise.
    const size_t trailing = hip.x() > 0.0 ? 0 : 1;
    limit[trailing] = std::max(0.0, std::min(limit[trailing], std::fabs(hip.x()) - support_margin_m));
  }
  return limit;
}

}  // namespace

NominalController::NominalController(const NominalControllerConfig& config, const RobotModel& model)
    : config_(config),
      model_(model),
      reach_m_(reach_along_ground(model, config.gait.body_height_m, config.stride_reach_fraction,
                                   config.support_margin_m)),
      half_stride_m_(std::min(reach_m_[0], reach_m_[1])) {
  if (config_.body_hold_enabled) set_up_body_raise();
}

void NominalController::set_up_body_raise() {
  // The highest body (5 mm steps, up to body_raise_m and the controller's
  // height range) at which the legs still reach the stride the level-3 speed
  // needs (v duty T / 2 either side of the hip, with a 25 % margin for the
  // Raibert foothold's speed term), and the level-3 apex stays
  // kMinApexBelowHip_m below the hips. The reach there is kept for the
  // stride limit and the reach guard while the body is raised.
  constexpr double kStep_m = 0.005;
  const double speed =
      std::max(std::fabs(config_.gait.speed_mps) * config_.level3_speed_factor, config_.level4_backup_speed_mps);
  const double needed_m = 1.25 * 0.5 * speed * config_.gait.duty * config_.gait.period_s;
  double best = 0.0;
  std::array<double, 2> best_reach = reach_m_;
  for (double raise = kStep_m; raise <= config_.body_raise_m + 1e-9; raise += kStep_m) {
    const double h = config_.gait.body_height_m + raise;
    if (h > kMaxBodyHeight_m + 1e-9) break;
    const std::array<double, 2> reach =
        reach_along_ground(model_, h, config_.stride_reach_fraction, config_.support_margin_m);
    if (std::min(reach[0], reach[1]) < needed_m) break;
    best = raise;
    best_reach = reach;
  }
  raise_limit_m_ = best;
  for (int side = 0; side < 2; ++side)
    raised_reach_m_[static_cast<size_t>(side)] = std::min(reach_m_[static_cast<size_t>(side)], best_reach[static_cast<size_t>(side)]);
  raised_half_stride_m_ = std::min(raised_reach_m_[0], raised_reach_m_[1]);
}

double NominalController::stride_speed_limit_mps() const {
  if (!config_.stride_limit_enabled) return std::numeric_limits<double>::infinity();
  return 2.0 * half_stride_now_m() / (config_.gait.duty * config_.gait.period_s);
}

Vec2d NominalController::torso_to_world(const BodyEstimate& b, const Vec2d& p_torso) const {
  return b.position_m + SagittalGeometry<double>::rotate(pitch_, p_torso);
}

Vec2d NominalController::world_to_torso(const Vec2d& v_world) const {
  return SagittalGeometry<double>::rotate(SinCos<double>{-pitch_.sin, pitch_.cos}, v_world);
}

void NominalController::update_level3(const ControllerInput& in) {
  if (!config_.level3_enabled) return;
  bool any = false;
  for (bool e : in.entrapped) any = any || e;
  const int64_t hold_ticks =
      static_cast<int64_t>(std::llround(config_.level3_hold_periods * config_.gait.period_s / in.control_period_s));
  if (any) {
    level3_ticks_left_ = hold_ticks;
  } else if (level3_ticks_left_ > 0) {
    --level3_ticks_left_;
  }
}

void NominalController::update_body_hold(const ControllerInput& in) {
  if (!config_.body_hold_enabled) return;
  const double dt = in.control_period_s;
  if (!body_force_configured_) {
    BodyForceConfig<double> c = config_.body_force;
    c.total_mass_kg = model_.total_mass_kg;
    c.period_s = dt;
    if (body_force_.configure(c) != BodyForceConfigStatus::kOk)
      throw std::invalid_argument("body_hold: the body-force estimator refused its configuration");
    body_force_configured_ = true;
  }
  BodyForceLegInput<double> legs[kLegCount];
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const Leg& leg = model_.legs[k];
    legs[i].residual_Nm = in.residual_Nm[k];
    legs[i].foot_jacobian_m = LegKinematics(leg, in.legs[k].q).jacobian(1, leg.params().foot_m);
    legs[i].valid = in.residuals_valid;
    legs[i].swing = !in.gait[k].stance;
  }
  const double course = config_.gait.speed_mps < 0.0 ? -1.0 : 1.0;
  const BodyForceOutput<double>& out = body_force_.step(in.imu, legs, course);
  const int64_t hold_ticks =
      static_cast<int64_t>(std::llround(config_.level3_hold_periods * config_.gait.period_s / dt));
  const int64_t level4_ticks =
      static_cast<int64_t>(std::llround(config_.level4_after_periods * config_.gait.period_s / dt));
  // A leg busy with an obstacle (stuck, or its reaction running) within the
  // last body_hold_leg_quiet_periods: the force is likely on that leg, off
  // its foot, where J_foot^-T r maps it wrongly and part of it lands in the
  // body force; the legs' own reaction has it.
  bool busy = false;
  for (bool b : in.leg_busy) busy = busy || b;
  legs_quiet_ticks_ = busy ? 0 : legs_quiet_ticks_ + 1;
  const int64_t quiet_ticks =
      static_cast<int64_t>(std::llround(config_.body_hold_leg_quiet_periods * config_.gait.period_s / dt));
  body_held_now_ = out.held && legs_quiet_ticks_ >= quiet_ticks;
  if (body_phase_ == BodyHoldPhase::kBackingUp) {
    body_level3_ticks_left_ = hold_ticks;  // the retry keeps level 3's clearance and speed
    if (course * (backup_start_x_m_ - in.body.position_m.x()) >= config_.level4_backup_m) {
      body_phase_ = BodyHoldPhase::kRetrying;  // walk on: the retry
      retry_ticks_ = 0;
    }
    step_raise(dt);
    return;
  }
  if (body_phase_ == BodyHoldPhase::kRetrying) {
    // Back where it was held, or out of the time the walk back takes (twice
    // the back-up at the level-3 speed, and two periods): the retry's
    // progress counts again (and a trial held there can stall).
    const double back_s = 2.0 * config_.level4_backup_m /
                              std::max(1e-3, std::fabs(config_.gait.speed_mps) * config_.level3_speed_factor) +
                          2.0 * config_.gait.period_s;
    ++retry_ticks_;
    if (course * (in.body.position_m.x() - backup_start_x_m_) >= 0.0 ||
        static_cast<double>(retry_ticks_) * dt >= back_s)
      body_phase_ = BodyHoldPhase::kNone;
  }
  if (body_held_now_) {
    body_level3_ticks_left_ = hold_ticks;
    raise_target_m_ = raise_limit_m_;
    ++held_at_level3_ticks_;
    if (config_.level4_enabled && held_at_level3_ticks_ >= level4_ticks && backups_ < config_.level4_max_backups) {
      body_phase_ = BodyHoldPhase::kBackingUp;
      backup_start_x_m_ = in.body.position_m.x();
      held_at_level3_ticks_ = 0;
      ++backups_;
    }
  } else {
    held_at_level3_ticks_ = 0;
    if (body_level3_ticks_left_ > 0) --body_level3_ticks_left_;
    if (body_level3_ticks_left_ == 0) raise_target_m_ = 0.0;
  }
  step_raise(dt);
}

void NominalController::step_raise(double dt) {
  // The raise, slowly, toward its target.
  const double step_m = config_.body_raise_rate_mps * dt;
  raise_m_ = raise_m_ < raise_target_m_ ? std::min(raise_target_m_, raise_m_ + step_m)
                                        : std::max(raise_target_m_, raise_m_ - step_m);
}

void NominalController::body_hold_speed(double dt, double& v_ref, double& a_ref) {
  if (!config_.body_hold_enabled) return;
  const bool responding = body_phase_ != BodyHoldPhase::kNone || body_level3_ticks_left_ > 0 || raise_m_ > 0.0;
  if (body_phase_ == BodyHoldPhase::kBackingUp) {
    const double course = config_.gait.speed_mps < 0.0 ? -1.0 : 1.0;
    v_ref = -course * config_.level4_backup_speed_mps;
    a_ref = 0.0;
  }
  if (responding || slewing_) {
    // From the last tick's reference toward this one's at the start-up acceleration.
    const double dv_max = config_.start_acceleration_mps2 * dt;
    const double dv = std::clamp(v_ref - last_v_ref_mps_, -dv_max, dv_max);
    slewing_ = responding || std::fabs(v_ref - (last_v_ref_mps_ + dv)) > 0.0;
    v_ref = last_v_ref_mps_ + dv;
    a_ref = dv / dt;
  }
  last_v_ref_mps_ = v_ref;
}

void NominalController::speed_reference(int64_t tick, double dt, double& v_ref, double& a_ref) const {
  const double speed = config_.gait.speed_mps * (level3_active() ? config_.level3_speed_factor : 1.0);
  const double reachable = std::clamp(speed, -stride_speed_limit_mps(), stride_speed_limit_mps());
  const double target = config_.gait.stand_still ? 0.0 : reachable;
  const double accel = config_.start_acceleration_mps2;
  const double ramp = accel * static_cast<double>(tick) * dt;
  if (ramp < std::fabs(target)) {
    v_ref = std::copysign(ramp, target);
    a_ref = std::copysign(accel, target);
  } else {
    v_ref = target;
    a_ref = 0.0;
  }
}

ControllerInput NominalController::filtered_input(const ControllerInput& raw) {
  ControllerInput in = raw;
  if (config_.joint_speed_window_ticks <= 0) return in;
  const int n = std::min(config_.joint_speed_window_ticks, kMaxSpeedWindow);
  const int slots = n + 1;
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    SpeedWindow& w = speed_window_[k];
    w.q[static_cast<size_t>(w.next)] = raw.legs[k].q;
    w.count = std::min(w.count + 1, slots);
    const int newest = w.next;
    w.next = (w.next + 1) % slots;
    if (w.count < 2) continue;  // one angle: the board's speed (zero at rest)
    // The oldest angle held: n ticks back once the window is full.
    const int span = w.count - 1;
    const int oldest = (newest - span + slots) % slots;
    in.legs[k].qd = (w.q[static_cast<size_t>(newest)] - w.q[static_cast<size_t>(oldest)]) /
                    (static_cast<double>(span) * raw.control_period_s);
  }
  return in;
}

ControllerOutput NominalController::compute(const ControllerInput& raw) {
  const ControllerInput in = filtered_input(raw);
  const double dt = in.control_period_s;
  double v_ref = 0.0;
  double a_ref = 0.0;
  update_level3(in);
  update_body_hold(in);
  speed_reference(in.tick, dt, v_ref, a_ref);
  body_hold_speed(dt, v_ref, a_ref);

  // Body force the stance feet must put on the robot: weight, a PD on height,
  // and the velocity law. Shared equally by the legs the schedule has in stance.
  const BodyEstimate& b = in.body;
  const double m = model_.total_mass_kg;
  const double z_ref = model_.ground_height_m + body_height_m();
  const double f_z = m * (model_.gravity_mps2 + config_.height_kp_per_s2 * (z_ref - b.position_m.y()) -
                          config_.height_kd_per_s * b.velocity_mps.y());
  // Once per tick: the torso's rotation, gravity in the pitched torso frame
  // (the feed-forward's G), and each leg's chain at the measured q.
  pitch_ = sin_cos(b.pitch_rad);
  const Vec2d gravity_torso = world_to_torso(Vec2d(0.0, -model_.gravity_mps2));
  for (Leg& leg : model_.legs) leg.set_gravity(Vec3<double>(gravity_torso.x(), 0.0, gravity_torso.y()));
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const Leg& leg = model_.legs[k];
    leg.chain_state(in.legs[k].q, chain_[k]);
    toe_torso_[k] = kinematics_of(leg, chain_[k]).point(1, leg.params().foot_m);
  }
  stance_reach_guard(in, v_ref, a_ref);
  const double f_x = m * (a_ref + config_.velocity_gain_per_s * (v_ref - b.velocity_mps.x()));
  const std::array<Vec2d, kLegCount> leg_forces = stance_forces(in, f_x, f_z);

  ControllerOutput out;
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    LegCommand& cmd = out.legs[k];
    LegMemory& mem = memory_[k];
    const Leg& leg = model_.legs[k];
    if (!mem.initialised) {
      mem.q_des = in.legs[k].q;
      mem.touchdown_m = torso_to_world(b, leg.foot_position(in.legs[k].q));
      mem.liftoff_m = mem.touchdown_m;
      mem.was_stance = in.gait[k].stance;
      mem.initialised = true;
    }
    if (in.gait[k].stance) {
      stance_leg(i, in, leg_forces[k], v_ref, cmd);
    } else {
      swing_leg(i, in, cmd);
    }
    cmd.stance = in.gait[k].stance;
    mem.was_stance = in.gait[k].stance;
  }
  return out;
}

void NominalController::stance_reach_guard(const ControllerInput& in, double& v_ref, double& a_ref) const {
  if (v_ref == 0.0 || !config_.stance_reach_guard_enabled) return;
  // The stance feet move against the travel relative to their hips: toward -x
  // walking forward, +x backward. Each must last to its lift-off.
  const double travel = v_ref > 0.0 ? 1.0 : -1.0;
  const double reach = travel > 0.0 ? reach_now_m()[0] : reach_now_m()[1];
  double cap = std::fabs(v_ref);
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const GaitPhase& g = in.gait[k];
    if (!g.stance) continue;
    const Leg& leg = model_.legs[k];
    const Vec2d hip(leg.params().joints[0].origin_m.x(), leg.params().joints[0].origin_m.z());
    // Along the ground: the toe relative to the hip, in the world's x.
    const double offset =
        SagittalGeometry<double>::rotate(pitch_, toe_torso_[k] - hip).x();
    const double left_m = std::max(0.0, reach + travel * offset);  // sweep left before the reach
    const double left_s = static_cast<double>(std::max<int64_t>(1, g.mode_ticks - g.ticks_into_mode)) * in.control_period_s;
    cap = std::min(cap, left_m / left_s);
  }
  if (cap < std::fabs(v_ref)) {
    v_ref = travel * cap;
    a_ref = 0.0;
  }
}

std::array<Vec2d, kLegCount> NominalController::stance_forces(const ControllerInput& in, double f_x,
                                                              double f_z) const {
  std::array<Vec2d, kLegCount> out{};
  for (Vec2d& f : out) f.setZero();
  const BodyEstimate& b = in.body;
  const SinCos<double>& pitch = pitch_;
  int n = 0;
  std::array<Vec2d, kLegCount> lever{};  // torso centre -> foot (world)
  double mean_x = 0.0;
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (!in.gait[k].stance) continue;
    lever[k] = SagittalGeometry<double>::rotate(pitch, toe_torso_[k]);
    mean_x += lever[k].x();
    ++n;
  }
  if (n == 0) return out;
  mean_x /= n;
  const double share_x = f_x / n;
  const double share_z = f_z / n;
  // Moment of the forces on the robot about its centre, about +y: d_z f_x - d_x f_z.
  // The feet carry the legs' weight too, whose moment about the centre
  // (m g d_x per link: the knees point back, so the legs' COM is behind it)
  // they must cancel as well as give the pitch law's moment.
  double weight_moment = 0.0;
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const Leg& leg = model_.legs[k];
    const SagittalState<double>& chain = chain_[k];
    for (int l = 0; l < 2; ++l)
      weight_moment += leg.params().links[l].mass_kg * model_.gravity_mps2 *
                       SagittalGeometry<double>::rotate(pitch, chain.body[l].p).x();
  }
  const double wanted = -model_.pitch_inertia_kgm2 *
                            (config_.pitch_kp_per_s2 * b.pitch_rad + config_.pitch_kd_per_s * b.pitch_rate_radps) -
                        weight_moment;
  double equal_share = 0.0;
  double spread = 0.0;
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (!in.gait[k].stance) continue;
    equal_share += lever[k].y() * share_x - lever[k].x() * share_z;
    spread += (lever[k].x() - mean_x) * (lever[k].x() - mean_x);
  }
  // delta_i = -lambda (d_x,i - mean): sums to zero, adds lambda * spread to the moment.
  const double lambda = spread > 1e-6 ? (wanted - equal_share) / spread : 0.0;
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (!in.gait[k].stance) continue;
    const double fz = std::max(0.0, share_z - lambda * (lever[k].x() - mean_x));
    const double cap = config_.planned_friction_coefficient * fz;
    out[k] = Vec2d(std::clamp(share_x, -cap, cap), fz);
  }
  return out;
}

void NominalController::stance_leg(int i, const ControllerInput& in, const Vec2d& leg_force, double v_ref,
                                   LegCommand& out) {
  const size_t k = static_cast<size_t>(i);
  const Leg& leg = model_.legs[k];
  LegMemory& mem = memory_[k];
  const LegMeasurement& meas = in.legs[k];
  const BodyEstimate& b = in.body;
  // Remember where the stance began (for logs and strategies).
  // The chain at the measured q, evaluated once for everything below.
  const SagittalState<double>& chain = chain_[k];
  const LegKinematics kin = kinematics_of(leg, chain);
  const Vec2d foot_world = torso_to_world(b, toe_torso_[k]);
  if (!mem.was_stance) mem.touchdown_m = foot_world;

  // Target: the toe where it is now (along the ground), on the ground, with
  // the torso at the commanded height, moving back relative to the torso at
  // the reference speed. Taking x from the measured toe, not from a stored
  // touchdown point, means the stance PD never fights the ground: a stored
  // point that the toe did not land on (late touchdown, a slip) would make
  // the joints push the toe toward it and the ground push the torso the
  // other way, with nothing in the velocity-only law to stop the drift.
  const double toe_z = model_.ground_height_m + leg.params().foot_radius_m;
  const Vec2d target_world(foot_world.x(), toe_z);
  const Vec2d body_ref(b.position_m.x(), model_.ground_height_m + body_height_m());
  out.foot_target_m = target_world;
  out.foothold_m = target_world;
  const IkResult ik = leg_inverse_kinematics(leg, target_world - body_ref);
  out.ik = ik.status;
  if (ik.status == IkStatus::kOk) mem.q_des = ik.q;
  Vec2d qd_des = Vec2d::Zero();
  if (foot_velocity_to_joint(leg, mem.q_des, Vec2d(-v_ref, 0.0), qd_des) != IkStatus::kOk) qd_des.setZero();

  // Feed-forward: the joint torques that make the ground push on the foot
  // with leg_force in statics, G(q) - J^T f (G is the leg's own weight, which
  // the stance legs carry too: f includes it through m_total).
  Leg::Dynamics dyn;
  leg.dynamics_from(chain, meas.qd, dyn);
  const Vec2d force_torso = world_to_torso(leg_force);
  Vec2d ff = dyn.gravity - kin.jacobian(1, leg.params().foot_m).transpose() * force_torso;
  // The stance joints turn at the body speed; their friction would act as a
  // drag on the body (about 1.6 N, 0.05 m/s of speed error through the
  // velocity law). Cancel the identified friction at the planned joint speed
  // (qd_des, smooth: the measured speed would chatter the Coulomb term).
  if (config_.stance_friction_compensation) ff -= leg.friction(qd_des);
  for (int j = 0; j < kLegJoints; ++j) {
    JointCommand& c = out.joints[static_cast<size_t>(j)];
    c.mode = ActuatorMode::kImpedance;
    c.q_des_rad = mem.q_des(j);
    c.qd_des_radps = qd_des(j);
    c.kp_Nmprad = config_.kp_stance_Nmprad;
    c.kd_Nmsprad = config_.kd_stance_Nmsprad;
    c.tau_ff_Nm = ff(j);
  }
}

void NominalController::swing_leg(int i, const ControllerInput& in, LegCommand& out) {
  const size_t k = static_cast<size_t>(i);
  const Leg& leg = model_.legs[k];
  LegMemory& mem = memory_[k];
  const LegMeasurement& meas = in.legs[k];
  const BodyEstimate& b = in.body;
  const GaitPhase& g = in.gait[k];
  const double dt = in.control_period_s;
  // Swing starts at the planned lift-off, from wherever the toe is.
  if (mem.was_stance) mem.liftoff_m = torso_to_world(b, toe_torso_[k]);

  // Foothold (Raibert): under the hip at mid-stance of the coming stance,
  // predicted from the current torso speed; re-planned every tick.
  const double swing_s = static_cast<double>(g.mode_ticks) * dt;
  const double stance_s = config_.gait.duty * config_.gait.period_s;
  const double remaining_s = static_cast<double>(g.mode_ticks - g.ticks_into_mode) * dt;
  const double hip_x =
      torso_to_world(b, Vec2d(leg.params().joints[0].origin_m.x(), leg.params().joints[0].origin_m.z())).x();
  const double half = config_.stride_limit_enabled ? half_stride_now_m() : std::numeric_limits<double>::infinity();
  const double foothold_x =
      hip_x + b.velocity_mps.x() * remaining_s + std::clamp(b.velocity_mps.x() * 0.5 * stance_s, -half, half);

  const double toe_z = model_.ground_height_m + leg.params().foot_radius_m;
  const double clearance_m = level3_active() ? config_.level3_clearance_m : config_.gait.ground_clearance_m;
  const SwingSample s = swing_foot(mem.liftoff_m.x(), foothold_x, mem.liftoff_m.y(), toe_z + clearance_m,
                                   toe_z, g.progress, swing_s);
  const Vec2d p_world(s.x.p, s.z.p);
  out.foot_target_m = p_world;
  out.foothold_m = Vec2d(foothold_x, toe_z);
  out.clearance_m = clearance_m;
  // Relative to the torso (its acceleration is not known to the planner; taken as zero).
  // In the torso frame: the toe target relative to the torso, and its velocity as the torso sees it.
  const Vec2d p_rel = world_to_torso(p_world - b.position_m);
  const Vec2d v_rel = world_to_torso(Vec2d(s.x.v, s.z.v) - b.velocity_mps) -
                      b.pitch_rate_radps * SagittalGeometry<double>::perp(p_rel);
  const Vec2d a_rel = world_to_torso(Vec2d(s.x.a, s.z.a));
  const IkResult ik = leg_inverse_kinematics(leg, p_rel);
  out.ik = ik.status;
  if (ik.status == IkStatus::kOk) mem.q_des = ik.q;
  Vec2d qd_des = Vec2d::Zero();
  Vec2d qdd_des = Vec2d::Zero();
  // The target pose's kinematics, evaluated once for J and Jdot qd.
  const LegKinematics target(leg, mem.q_des);
  const Mat2d jacobian = target.jacobian(1, leg.params().foot_m);
  if (foot_velocity_to_joint(jacobian, v_rel, qd_des) == IkStatus::kOk) {
    // qdd = J^-1 (a - Jdot qd), Jdot qd being the foot's centripetal term.
    const Vec2d centripetal = target.centripetal(1, leg.params().foot_m, qd_des);
    if (foot_velocity_to_joint(jacobian, a_rel - centripetal, qdd_des) != IkStatus::kOk) qdd_des.setZero();
  } else {
    qd_des.setZero();
  }
  // Inverse-dynamics feed-forward of the swing: M qdd_des + C qd + G.
  Leg::Dynamics dyn;
  leg.dynamics_from(chain_[k], meas.qd, dyn);
  const Vec2d ff = dyn.mass * qdd_des + dyn.coriolis + dyn.gravity;
  for (int j = 0; j < kLegJoints; ++j) {
    JointCommand& c = out.joints[static_cast<size_t>(j)];
    c.mode = ActuatorMode::kImpedance;
    c.q_des_rad = mem.q_des(j);
    c.qd_des_radps = qd_des(j);
    c.kp_Nmprad = config_.kp_swing_Nmprad;
    c.kd_Nmsprad = config_.kd_swing_Nmsprad;
    c.tau_ff_Nm = ff(j);
  }
}

}  // namespace sim
}  // namespace untangle
