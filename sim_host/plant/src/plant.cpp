#include "sim_plant/plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace untangle {
namespace sim {

const char* leg_name(int leg) { return (leg >= 0 && leg < kLegCount) ? corner_name(kCorners[leg]) : "?"; }

std::array<LegParams<double, 2>, kLegCount> spirit40_planar_legs() {
  std::array<LegParams<double, 2>, kLegCount> legs{};
  for (int i = 0; i < kLegCount; ++i) legs[static_cast<size_t>(i)] = spirit40_planar_params<double>(kCorners[i]);
  return legs;
}

std::array<LegParams<double, 2>, kLegCount> knee_forward_legs(const std::array<LegParams<double, 2>, kLegCount>& legs) {
  std::array<LegParams<double, 2>, kLegCount> out{};
  for (int i = 0; i < kLegCount; ++i) {
    const size_t other = static_cast<size_t>(other_end(kCorners[i]));
    out[static_cast<size_t>(i)] = knee_forward_leg(legs[other], legs[static_cast<size_t>(i)]);
  }
  return out;
}

LegParams<double, 2> mismatched_leg(const LegParams<double, 2>& model, const PlantMismatch& mismatch) {
  LegParams<double, 2> p = model;
  const double mass = 1.0 + mismatch.leg_mass;
  const double friction = 1.0 + mismatch.joint_friction;
  const double torque = 1.0 + mismatch.torque_constant;
  for (LinkParams<double>& link : p.links) {
    link.mass_kg *= mass;
    link.inertia_diag_kgm2 *= mass;
  }
  for (JointParams<double>& joint : p.joints) {
    joint.coulomb_friction_Nm *= friction;
    joint.viscous_friction_Nms *= friction;
    joint.torque_constant_NmpA *= torque;
  }
  return p;
}

namespace {

Vec2d xz(const Vec3<double>& v) { return Vec2d(v.x(), v.z()); }

}  // namespace

Vec2d centripetal_acceleration(const Leg& leg, const Vec2d& q, const Vec2d& qd, int link,
                               const Vec3<double>& offset) {
  const Vec2d hip = xz(leg.params().joints[0].origin_m);
  const double w_upper = leg.axis_sign(0) * qd(0);
  const Vec2d point = leg.point_position(q, link, offset);
  if (link <= 0) return -(point - hip) * (w_upper * w_upper);
  const double w_lower = w_upper + leg.axis_sign(1) * qd(1);
  const Vec2d knee = leg.knee_position(q);
  return -(knee - hip) * (w_upper * w_upper) - (point - knee) * (w_lower * w_lower);
}

LegKinematics::LegKinematics(const Leg& leg, const Vec2d& q)
    : hip(xz(leg.params().joints[0].origin_m)), hip_sign(leg.axis_sign(0)), knee_sign(leg.axis_sign(1)) {
  upper = sin_cos(hip_sign * q(0));
  lower = sin_cos(hip_sign * q(0) + knee_sign * q(1));
  knee_rel = SagittalGeometry<double>::rotate(upper, xz(leg.params().joints[1].origin_m));
}

LegKinematics::LegKinematics(const Leg& leg, const SinCos<double>& upper_link, const SinCos<double>& lower_link)
    : hip(xz(leg.params().joints[0].origin_m)),
      knee_rel(SagittalGeometry<double>::rotate(upper_link, xz(leg.params().joints[1].origin_m))),
      upper(upper_link),
      lower(lower_link),
      hip_sign(leg.axis_sign(0)),
      knee_sign(leg.axis_sign(1)) {}

Vec2d LegKinematics::point(int link, const Vec3<double>& offset) const {
  if (link <= 0) return hip + SagittalGeometry<double>::rotate(upper, xz(offset));
  return hip + knee_rel + SagittalGeometry<double>::rotate(lower, xz(offset));
}

Mat2d LegKinematics::jacobian(int link, const Vec3<double>& offset) const {
  using G = SagittalGeometry<double>;
  Mat2d j;
  if (link <= 0) {
    j.col(0) = hip_sign * G::perp(G::rotate(upper, xz(offset)));
    j.col(1).setZero();
    return j;
  }
  const Vec2d a = G::rotate(lower, xz(offset));
  j.col(0) = hip_sign * G::perp(knee_rel + a);
  j.col(1) = knee_sign * G::perp(a);
  return j;
}

Vec2d LegKinematics::centripetal(int link, const Vec3<double>& offset, const Vec2d& qd) const {
  using G = SagittalGeometry<double>;
  const double w_upper = hip_sign * qd(0);
  if (link <= 0) return -G::rotate(upper, xz(offset)) * (w_upper * w_upper);
  const double w_lower = w_upper + knee_sign * qd(1);
  return -knee_rel * (w_upper * w_upper) - G::rotate(lower, xz(offset)) * (w_lower * w_lower);
}

/// Everything one leg contributes to a step, in the torso frame (plant.hpp's equations).
struct Plant::LegTerms {
  Mat2d mass;             ///< M_i, rotors on the diagonal
  Mat2d mass_inverse;
  Mat2d coupling;         ///< A_i = sum m J
  Vec2d pitch_coupling;   ///< b_i = sum (m J^T S p + Iyy dphi/dq)
  Vec2d first_moment;     ///< sum m S p
  double pitch_inertia;   ///< sum (m |p|^2 + Iyy) about the torso centre
  Vec2d mass_moment;      ///< sum m p (potential energy, gravity moment)
  Vec2d bias_force;       ///< sum m bias
  double bias_moment;     ///< sum m S p . bias
  Vec2d joint_bias;       ///< sum m J^T bias
  Mat2d foot_jacobian;
  Vec2d foot_m;           ///< toe centre in the torso frame
  Vec2d foot_world_m;     ///< ... in the world (set by step())
  Vec2d generalised;      ///< leg row's right-hand side
  Vec2d motor, stop, friction;
};

namespace {

/// One link's share of its leg's terms, link B (0 upper, 1 lower) at joint
/// speeds qd and torso pitch rate w.
template <int B>
void accumulate_link(const SagittalBody<double>& body, double mass_kg, double iyy_kgm2, const Vec2d& qd, double w,
                     Mat2d& mass, Mat2d& coupling, Vec2d& pitch_coupling, Vec2d& first_moment, double& pitch_inertia,
                     Vec2d& mass_moment, Vec2d& bias_force, double& bias_moment, Vec2d& joint_bias) {
  using G = SagittalGeometry<double>;
  // The upper link (B = 0) moves with the hip alone: its knee column is
  // structurally zero and is skipped (x * 0 is not dropped without fast-math).
  constexpr int kJoints = B + 1;
  const BodyMotion<double, B> motion(body, qd(0), qd(1));
  const Vec2d sp = G::perp(body.p);
  const Vec2d bias = motion.a_vel - (w * w) * body.p + (2.0 * w) * G::perp(motion.v);
  for (int j = 0; j < kJoints; ++j) {
    for (int l = j; l < kJoints; ++l)
      mass(j, l) += mass_kg * body.dp[j].dot(body.dp[l]) + iyy_kgm2 * body.dtheta[j] * body.dtheta[l];
    coupling.col(j) += mass_kg * body.dp[j];
    pitch_coupling(j) += mass_kg * body.dp[j].dot(sp) + iyy_kgm2 * body.dtheta[j];
    joint_bias(j) += mass_kg * body.dp[j].dot(bias);
  }
  first_moment += mass_kg * sp;
  pitch_inertia += mass_kg * body.p.squaredNorm() + iyy_kgm2;
  mass_moment += mass_kg * body.p;
  bias_force += mass_kg * bias;
  bias_moment += mass_kg * sp.dot(bias);
}

}  // namespace

Plant::Plant(const PlantConfig& config) : config_(config) {
  if (!(config.step_s > 0.0) || config.step_s > 1e-3)
    throw std::invalid_argument("plant step must be in (0, 1 ms]");
  const ContactParams& c = config.contact;
  if (!(c.normal_stiffness_Npm > 0.0) || c.normal_damping_Nspm < 0.0 || !(c.tangential_stiffness_Npm > 0.0) ||
      c.tangential_damping_Nspm < 0.0 || c.friction_coefficient < 0.0)
    throw std::invalid_argument("contact stiffness must be > 0, damping and friction >= 0");
  const BodyParams& b = config.body;
  if (!(b.torso_mass_kg > 0.0) || !(b.torso_pitch_inertia_kgm2 > 0.0) || !(b.hip_pod_mass_kg >= 0.0) ||
      !(b.hip_pod_pitch_inertia_kgm2 >= 0.0) || !(b.torso_length_m > 0.0) || !(b.torso_height_m > 0.0))
    throw std::invalid_argument("body: masses and inertias must be >= 0 (torso > 0), torso size > 0");
  const PlantMismatch& e = config.mismatch;
  if (!(std::fabs(e.leg_mass) < 1.0) || !(std::fabs(e.joint_friction) < 1.0) || !(std::fabs(e.torque_constant) < 1.0))
    throw std::invalid_argument("mismatch: every relative error must be in (-1, 1)");
  gravity_ = Vec2d(0.0, -config.gravity_mps2);
  body_mass_kg_ = b.torso_mass_kg;
  body_pitch_inertia_kgm2_ = b.torso_pitch_inertia_kgm2;
  const std::array<LegParams<double, 2>, kLegCount> legs =
      config.posture == LegPosture::kKneeForward ? knee_forward_legs(config.legs) : config.legs;
  for (int i = 0; i < kLegCount; ++i) {
    LegParams<double, 2> p = legs[static_cast<size_t>(i)];
    p.gravity_mps2 = Vec3<double>(0.0, 0.0, -config.gravity_mps2);
    const ParamStatus model_status = model_legs_[static_cast<size_t>(i)].set_params(p);
    if (model_status != ParamStatus::kOk)
      throw std::invalid_argument(std::string("leg params refused: ") + to_string(model_status));
    const ParamStatus s = legs_[static_cast<size_t>(i)].set_params(mismatched_leg(p, config.mismatch));
    if (s != ParamStatus::kOk) throw std::invalid_argument(std::string("mismatched leg params refused: ") + to_string(s));
    // The pod sits on the hip, rigid with the torso.
    const Vec2d hip = hip_offset_m(i);
    body_mass_kg_ += b.hip_pod_mass_kg;
    body_first_moment_ += b.hip_pod_mass_kg * SagittalGeometry<double>::perp(hip);
    body_mass_moment_ += b.hip_pod_mass_kg * hip;
    body_pitch_inertia_kgm2_ += b.hip_pod_mass_kg * hip.squaredNorm() + b.hip_pod_pitch_inertia_kgm2;
  }
  torque_factor_ = 1.0 + e.torque_constant;
  total_mass_kg_ = body_mass_kg_;
  model_total_mass_kg_ = body_mass_kg_;
  for (int i = 0; i < kLegCount; ++i) {
    total_mass_kg_ += leg_mass_kg(i);
    const auto& m = model_leg(i).params();
    model_total_mass_kg_ += m.links[0].mass_kg + m.links[1].mass_kg;
  }
  for (int i = 0; i < kLegCount; ++i) refresh_kinematics(i);
  // Eigen's fixed-size members are not zeroed by {}: the first board sample
  // (before any step) reads the applied torque.
  for (Vec2d& v : applied_) v.setZero();
  for (Vec2d& v : ground_tau_) v.setZero();
}

double Plant::leg_mass_kg(int i) const {
  const auto& p = leg(i).params();
  return p.links[0].mass_kg + p.links[1].mass_kg;
}

Vec2d Plant::hip_offset_m(int i) const { return xz(leg(i).params().joints[0].origin_m); }

void Plant::set_body(const Vec2d& position_m, const Vec2d& velocity_mps, double pitch_rad, double pitch_rate_radps) {
  body_pos_ = position_m;
  body_vel_ = velocity_mps;
  pitch_ = pitch_rad;
  pitch_rate_ = pitch_rate_radps;
  body_rot_ = sin_cos(pitch_);
  ledger_ = EnergyLedger{};  // a new state: the balance starts again
  pending_ = StepWork{};
}

void Plant::set_leg(int i, const Vec2d& q, const Vec2d& qd) {
  joints_[static_cast<size_t>(i)].q = q;
  joints_[static_cast<size_t>(i)].qd = qd;
  contact_[static_cast<size_t>(i)] = FootContact{};
  refresh_kinematics(i);
  ledger_ = EnergyLedger{};
  pending_ = StepWork{};
}

void Plant::refresh_kinematics(int i) {
  const size_t k = static_cast<size_t>(i);
  const Leg& model = leg(i);
  model.chain_state(joints_[k].q, chain_[k]);
  kin_[k] = LegKinematics(model, SinCos<double>{chain_[k].body[0].sin_theta, chain_[k].body[0].cos_theta},
                          SinCos<double>{chain_[k].body[1].sin_theta, chain_[k].body[1].cos_theta});
}

Vec2d Plant::foot_world(int i) const { return body_to_world(kin_[static_cast<size_t>(i)].point(1, leg(i).params().foot_m)); }

Vec2d Plant::foot_world_velocity(int i) const {
  const LegJointState& s = leg_state(i);
  const Vec2d foot = kin_[static_cast<size_t>(i)].point(1, leg(i).params().foot_m);
  const Vec2d relative = kin_[static_cast<size_t>(i)].jacobian(1, leg(i).params().foot_m) * s.qd;
  return body_point_velocity(foot) + SagittalGeometry<double>::rotate(body_rot_, relative);
}

double Plant::motor_torque(int i, int joint, double command_Nm, double qd_radps) const {
  const JointParams<double>& j = leg(i).params().joints[joint];
  double limit = j.tau_max_Nm;
  const bool motoring = command_Nm * qd_radps > 0.0;
  if (config_.motor.enabled && motoring) {
    // Voltage-limited region: the back-EMF leaves less torque as speed rises,
    // none at the speed limit. Braking (torque against motion) is unlimited here.
    const double corner = config_.motor.corner_speed_fraction * j.qd_max_radps;
    const double speed = std::fabs(qd_radps);
    if (speed > corner) limit *= std::max(0.0, (j.qd_max_radps - speed) / (j.qd_max_radps - corner));
  }
  return torque_factor_ * std::clamp(command_Nm, -limit, limit);
}

Vec2d Plant::contact_force(int i, const Vec2d& foot, const Vec2d& vel, FootContact& c) const {
  const ContactParams& p = config_.contact;
  const double radius = leg(i).params().foot_radius_m;
  const double penetration = radius - (foot.y() - p.ground_height_m);
  if (!config_.ground_contact || penetration <= 0.0) {
    c.active = false;
    c.slipping = false;
    c.force_N.setZero();
    c.penetration_m = std::max(0.0, penetration);
    return Vec2d::Zero();
  }
  if (!c.active) {  // touchdown: lay the tangential anchor where the toe landed
    c.active = true;
    c.anchor_x_m = foot.x();
    c.slip_m = 0.0;
  }
  c.penetration_m = penetration;
  // Normal: spring-damper on penetration, never pulling the foot down.
  const double normal = std::max(0.0, p.normal_stiffness_Npm * penetration - p.normal_damping_Nspm * vel.y());
  // Tangential: spring-damper to the anchor, capped by Coulomb friction.
  double tangential = -p.tangential_stiffness_Npm * (foot.x() - c.anchor_x_m) - p.tangential_damping_Nspm * vel.x();
  const double cap = p.friction_coefficient * normal;
  c.slipping = std::fabs(tangential) > cap;
  if (c.slipping) {
    tangential = std::copysign(cap, tangential);
    // Slide the anchor only as far as the spring alone would exceed the cap:
    // moving it further (to make the spring carry a force the damper was
    // carrying) would store energy no force did work for.
    const double stretch = foot.x() - c.anchor_x_m;
    const double cap_stretch = cap / p.tangential_stiffness_Npm;
    if (std::fabs(stretch) > cap_stretch) {
      const double new_anchor = foot.x() - std::copysign(cap_stretch, stretch);
      c.slip_m += std::fabs(new_anchor - c.anchor_x_m);
      c.anchor_x_m = new_anchor;
    }
  }
  c.force_N = Vec2d(tangential, normal);
  return c.force_N;
}

void Plant::leg_terms(int i, LegTerms& t) const {
  const size_t k = static_cast<size_t>(i);
  const Leg& model = leg(i);
  const LegJointState& s = joints_[k];
  const auto& p = model.params();
  const SagittalState<double>& chain = chain_[k];
  t.mass = Mat2d::Zero();
  t.mass(0, 0) = p.joints[0].rotor_inertia_kgm2;
  t.mass(1, 1) = p.joints[1].rotor_inertia_kgm2;
  t.coupling.setZero();
  t.pitch_coupling.setZero();
  t.first_moment.setZero();
  t.pitch_inertia = 0.0;
  t.mass_moment.setZero();
  t.bias_force.setZero();
  t.bias_moment = 0.0;
  t.joint_bias.setZero();
  const double w = pitch_rate_;
  accumulate_link<0>(chain.body[0], p.links[0].mass_kg, p.links[0].inertia_diag_kgm2.y(), s.qd, w, t.mass, t.coupling,
                     t.pitch_coupling, t.first_moment, t.pitch_inertia, t.mass_moment, t.bias_force, t.bias_moment,
                     t.joint_bias);
  accumulate_link<1>(chain.body[1], p.links[1].mass_kg, p.links[1].inertia_diag_kgm2.y(), s.qd, w, t.mass, t.coupling,
                     t.pitch_coupling, t.first_moment, t.pitch_inertia, t.mass_moment, t.bias_force, t.bias_moment,
                     t.joint_bias);
  t.mass(1, 0) = t.mass(0, 1);  // symmetric: the links filled the upper triangle
  // Each motor sits in the hip pod, its rotor spinning at theta' + N q' (N the
  // gear ratio): besides the reflected N^2 J on the diagonal, it couples the
  // pitch with its joint by N J and adds J to the pitch inertia.
  for (int j = 0; j < kLegJoints; ++j) {
    const double n = p.joints[j].gear_ratio;
    if (!(n > 0.0)) continue;
    const double rotor_kgm2 = p.joints[j].rotor_inertia_kgm2 / (n * n);
    t.pitch_coupling(j) += n * rotor_kgm2;
    t.pitch_inertia += rotor_kgm2;
  }
  t.mass_inverse = t.mass.inverse();
  const LegKinematics& kin = kin_[k];
  t.foot_jacobian = kin.jacobian(1, p.foot_m);
  t.foot_m = kin.point(1, p.foot_m);
}

double Plant::joint_stop_torque(int i, int j) const {
  if (!config_.end_stops.enabled) return 0.0;
  // Mechanical stops: push back outside the limits, damp only while pressing in.
  const JointParams<double>& jp = leg(i).params().joints[j];
  const LegJointState& s = joints_[static_cast<size_t>(i)];
  const EndStopParams& e = config_.end_stops;
  if (s.q(j) < jp.q_min_rad) return e.stiffness_Nmprad * (jp.q_min_rad - s.q(j)) - e.damping_Nmsprad * std::min(0.0, s.qd(j));
  if (s.q(j) > jp.q_max_rad) return e.stiffness_Nmprad * (jp.q_max_rad - s.q(j)) - e.damping_Nmsprad * std::max(0.0, s.qd(j));
  return 0.0;
}

void ExternalLoadSet::clear() {
  for (int i = 0; i < kLegCount; ++i) {
    leg_torque_Nm[static_cast<size_t>(i)].setZero();
    leg_force_N[static_cast<size_t>(i)].setZero();
    links_touched[static_cast<size_t>(i)] = 0;
  }
  torso_force_N.setZero();
  body_moment_Nm = 0.0;
}

void ExternalLoadSet::add_link_force(const Plant& plant, int leg, int link, const Vec3<double>& offset_m,
                                     const Vec2d& force_N) {
  const size_t k = static_cast<size_t>(leg);
  const LegKinematics& kin = plant.kinematics(leg);
  // J is in the torso frame: the force goes there first.
  leg_torque_Nm[k] += kin.jacobian(link, offset_m).transpose() * plant.world_to_body_direction(force_N);
  leg_force_N[k] += force_N;
  const Vec2d d = plant.body_to_world(kin.point(link, offset_m)) - plant.body_position();
  body_moment_Nm += d.y() * force_N.x() - d.x() * force_N.y();
  links_touched[k] = static_cast<uint8_t>(links_touched[k] | (1u << link));
}

void ExternalLoadSet::add_body_force(const Plant& plant, const Vec2d& force_N, const Vec2d& point_world_m) {
  torso_force_N += force_N;
  const Vec2d d = point_world_m - plant.body_position();
  body_moment_Nm += d.y() * force_N.x() - d.x() * force_N.y();
}

Vec2d ExternalLoadSet::total_force_N() const {
  Vec2d f = torso_force_N;
  for (const Vec2d& leg : leg_force_N) f += leg;
  return f;
}

double Plant::stored_energy_J(const std::array<LegTerms, kLegCount>& terms) const {
  // Kinetic 1/2 nu^T M nu in the torso frame (u = R^T r'), potential -m g . w.
  const Vec2d u = world_to_body_direction(body_vel_);
  const Vec2d g_b = world_to_body_direction(gravity_);
  const double w = pitch_rate_;
  Vec2d first_moment = body_first_moment_;
  Vec2d mass_moment = body_mass_moment_;
  double pitch_inertia = body_pitch_inertia_kgm2_;
  double kinetic = 0.0;
  for (int i = 0; i < kLegCount; ++i) {
    const LegTerms& t = terms[static_cast<size_t>(i)];
    const Vec2d& qd = joints_[static_cast<size_t>(i)].qd;
    first_moment += t.first_moment;
    mass_moment += t.mass_moment;
    pitch_inertia += t.pitch_inertia;
    kinetic += u.dot(t.coupling * qd) + w * t.pitch_coupling.dot(qd) + 0.5 * qd.dot(t.mass * qd);
  }
  kinetic += 0.5 * total_mass_kg_ * u.squaredNorm() + w * u.dot(first_moment) + 0.5 * pitch_inertia * w * w;
  const double potential = -total_mass_kg_ * gravity_.dot(body_pos_) - g_b.dot(mass_moment);
  return kinetic + potential;
}

void Plant::step(const std::array<Vec2d, kLegCount>& tau_command_Nm) {
  using G = SagittalGeometry<double>;
  const double dt = config_.step_s;
  std::array<LegTerms, kLegCount> terms;
  loads_.clear();
  if (load_source_ != nullptr) load_source_->apply(*this, steps_, loads_);
  const Vec2d g_b = world_to_body_direction(gravity_);
  const double w = pitch_rate_;

  // Body rows (torso frame): gravity, the loads, minus the pods' centripetal terms.
  Vec2d force_b = total_mass_kg_ * g_b + world_to_body_direction(loads_.total_force_N()) +
                  (w * w) * body_mass_moment_;
  double moment = loads_.body_moment_Nm + body_first_moment_.dot(g_b);
  Eigen::Matrix3d schur = Eigen::Matrix3d::Zero();
  schur.topLeftCorner<2, 2>() = total_mass_kg_ * Mat2d::Identity();
  Vec2d first_moment = body_first_moment_;
  double pitch_inertia = body_pitch_inertia_kgm2_;
  std::array<Vec2d, kLegCount> ground_b{};  // ground force on each foot, torso frame
  const Vec2d body_vel_b = world_to_body_direction(body_vel_);
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    LegTerms& t = terms[k];
    leg_terms(i, t);
    const Leg& model = leg(i);
    const LegJointState& s = joints_[k];
    const Vec2d foot_velocity_b = body_vel_b + w * G::perp(t.foot_m) + t.foot_jacobian * s.qd;
    t.foot_world_m = body_to_world(t.foot_m);
    const Vec2d ground = contact_force(i, t.foot_world_m, G::rotate(body_rot_, foot_velocity_b), contact_[k]);
    ground_b[k] = world_to_body_direction(ground);
    for (int j = 0; j < kLegJoints; ++j) {
      applied_[k](j) = motor_torque(i, j, tau_command_Nm[k](j), s.qd(j));
      t.stop(j) = joint_stop_torque(i, j);
    }
    t.motor = applied_[k];
    t.friction = config_.joint_friction ? Vec2d(model.friction(s.qd)) : Vec2d(Vec2d::Zero());
    const Vec2d joint_torque = t.motor + t.stop + t.friction;
    ground_tau_[k] = t.foot_jacobian.transpose() * ground_b[k];
    t.generalised = joint_torque + ground_tau_[k] + loads_.leg_torque_Nm[k] + t.coupling.transpose() * g_b -
                    t.joint_bias;
    force_b += ground_b[k] - t.bias_force;
    moment += G::perp(t.foot_m).dot(ground_b[k]) + t.first_moment.dot(g_b) - t.bias_moment;
    first_moment += t.first_moment;
    pitch_inertia += t.pitch_inertia;
    // Eliminate q_i'': K_i = [A_i; b_i^T], S -= K M^-1 K^T, rhs -= K M^-1 g_i.
    Eigen::Matrix<double, 3, 2> coupling_rows;
    coupling_rows.topRows<2>() = t.coupling;
    coupling_rows.row(2) = t.pitch_coupling.transpose();
    const Eigen::Matrix<double, 3, 2> km = coupling_rows * t.mass_inverse;
    schur.noalias() -= km * coupling_rows.transpose();
    const Eigen::Vector3d reduced = km * t.generalised;
    force_b -= reduced.head<2>();
    moment -= reduced(2);
  }
  schur.block<2, 1>(0, 2) += first_moment;
  schur.block<1, 2>(2, 0) += first_moment.transpose();
  schur(2, 2) += pitch_inertia;

  // Ledger: the state at this step's start, before it moves, with the work
  // of every step up to it.
  ledger_.actuator_J += pending_.actuator_J;
  ledger_.friction_J += pending_.friction_J;
  ledger_.end_stop_J += pending_.end_stop_J;
  ledger_.ground_J += pending_.ground_J;
  ledger_.external_J += pending_.external_J;
  ledger_.throughput_J += pending_.throughput_J;
  pending_ = StepWork{};
  if (ledger_.steps == 0) ledger_.initial_J = stored_energy_J(terms);
  ledger_.current_J = ledger_.steps == 0 ? ledger_.initial_J : stored_energy_J(terms);
  ledger_.ground_stored_J = 0.0;
  for (int i = 0; i < kLegCount; ++i) {
    const FootContact& c = contact_[static_cast<size_t>(i)];
    if (!c.active) continue;
    const double dx = terms[static_cast<size_t>(i)].foot_world_m.x() - c.anchor_x_m;
    ledger_.ground_stored_J += 0.5 * config_.contact.normal_stiffness_Npm * c.penetration_m * c.penetration_m +
                               0.5 * config_.contact.tangential_stiffness_Npm * dx * dx;
  }
  if (ledger_.steps == 0) ledger_.ground_stored_initial_J = ledger_.ground_stored_J;
  ++ledger_.steps;

  // Body accelerations x = (R^T r'', theta'').
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  if (!config_.body_fixed) {
    if (config_.pitch_locked) {
      x.head<2>() = schur.topLeftCorner<2, 2>().inverse() * force_b;
    } else {
      x = schur.inverse() * Eigen::Vector3d(force_b.x(), force_b.y(), moment);
    }
  }
  body_acc_ = G::rotate(body_rot_, Vec2d(x.head<2>()));
  pitch_acc_ = x(2);

  // Semi-implicit Euler: velocities first, positions from the new velocities.
  // Work of each held force over the step: force . (v_start + v_end) / 2.
  const Vec2d body_vel_start = body_vel_;
  const double pitch_rate_start = pitch_rate_;
  body_vel_ += dt * body_acc_;
  pitch_rate_ += dt * pitch_acc_;
  const Vec2d body_vel_mean = 0.5 * (body_vel_start + body_vel_);
  const double pitch_rate_mean = 0.5 * (pitch_rate_start + pitch_rate_);
  const Vec2d body_vel_mean_b = world_to_body_direction(body_vel_mean);
  const double body_load_J = dt * (loads_.total_force_N().dot(body_vel_mean) + loads_.body_moment_Nm * pitch_rate_mean);
  pending_.external_J += body_load_J;
  double throughput_J = std::fabs(body_load_J);
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const LegTerms& t = terms[k];
    const Vec2d qd_start = joints_[k].qd;
    const Vec2d qdd = t.mass_inverse * (t.generalised - t.coupling.transpose() * x.head<2>() - t.pitch_coupling * x(2));
    joints_[k].qd += dt * qdd;
    const Vec2d qd_mean = 0.5 * (qd_start + joints_[k].qd);
    const double motor_J = dt * t.motor.dot(qd_mean);
    const double friction_J = dt * t.friction.dot(qd_mean);
    const double stop_J = dt * t.stop.dot(qd_mean);
    const double load_J = dt * loads_.leg_torque_Nm[k].dot(qd_mean);
    const double ground_J = dt * (ground_b[k].dot(body_vel_mean_b + pitch_rate_mean * G::perp(t.foot_m)) +
                                  ground_tau_[k].dot(qd_mean));
    pending_.actuator_J += motor_J;
    pending_.friction_J += friction_J;
    pending_.end_stop_J += stop_J;
    pending_.external_J += load_J;
    pending_.ground_J += ground_J;
    throughput_J += std::fabs(motor_J) + std::fabs(friction_J) + std::fabs(stop_J) + std::fabs(load_J) +
                    std::fabs(ground_J);
    joints_[k].q += dt * joints_[k].qd;
    refresh_kinematics(i);
  }
  pending_.throughput_J += throughput_J;
  body_pos_ += dt * body_vel_;
  pitch_ += dt * pitch_rate_;
  body_rot_ = sin_cos(pitch_);
  ++steps_;
}

bool has_fallen(const Plant& plant) {
  if (std::fabs(plant.body_pitch_rad()) > kFallPitch_rad) return true;
  const BodyParams& b = plant.config().body;
  const double ground = plant.config().contact.ground_height_m;
  for (double sx : {-0.5, 0.5})
    for (double sz : {-0.5, 0.5})
      if (plant.body_to_world(Vec2d(sx * b.torso_length_m, sz * b.torso_height_m)).y() < ground) return true;
  return false;
}

double Plant::kinetic_energy_J() const {
  std::array<LegTerms, kLegCount> terms;
  for (int i = 0; i < kLegCount; ++i) leg_terms(i, terms[static_cast<size_t>(i)]);
  return stored_energy_J(terms) - potential_energy_J();
}

double Plant::potential_energy_J() const {
  Vec2d mass_moment = body_mass_moment_;
  for (int i = 0; i < kLegCount; ++i) {
    const auto& p = leg(i).params();
    const SagittalState<double>& chain = chain_[static_cast<size_t>(i)];
    for (int l = 0; l < 2; ++l) mass_moment += p.links[l].mass_kg * chain.body[l].p;
  }
  return -total_mass_kg_ * gravity_.dot(body_pos_) - world_to_body_direction(gravity_).dot(mass_moment);
}

Vec2d Plant::total_momentum_Nspm() const {
  // sum m w' = m r' + R (theta' c + sum A_i q_i').
  using G = SagittalGeometry<double>;
  Vec2d relative = pitch_rate_ * body_first_moment_;
  for (int i = 0; i < kLegCount; ++i) {
    const auto& p = leg(i).params();
    const SagittalState<double>& chain = chain_[static_cast<size_t>(i)];
    const Vec2d& qd = joints_[static_cast<size_t>(i)].qd;
    for (int l = 0; l < 2; ++l) {
      const SagittalBody<double>& b = chain.body[l];
      relative += p.links[l].mass_kg * (pitch_rate_ * G::perp(b.p) + b.dp[0] * qd(0) + b.dp[1] * qd(1));
    }
  }
  return total_mass_kg_ * body_vel_ + G::rotate(body_rot_, relative);
}

}  // namespace sim
}  // namespace untangle
