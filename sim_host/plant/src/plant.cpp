#include "sim_plant/plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace untangle {
namespace sim {

const char* leg_name(int leg) {
  static const char* const names[kLegCount] = {"FL", "BL", "FR", "BR"};
  return (leg >= 0 && leg < kLegCount) ? names[leg] : "?";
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

/// Everything one leg contributes to a step.
struct Plant::LegTerms {
  Leg::Dynamics dyn;
  Mat2d coupling;      ///< A_i = sum m_l J_l
  Vec2d centripetal;   ///< h_i = sum m_l Jdot_l qd
  Vec2d generalised;   ///< b_i = tau_m + tau_f + tau_stop + J^T F - C qd - G
  Mat2d mass_inverse;
  Mat2d foot_jacobian;
  Vec2d foot_m;        ///< toe centre in the torso frame
};

Plant::Plant(const PlantConfig& config) : config_(config) {
  if (!(config.step_s > 0.0) || config.step_s > 1e-3)
    throw std::invalid_argument("plant step must be in (0, 1 ms]");
  const ContactParams& c = config.contact;
  if (!(c.normal_stiffness_Npm > 0.0) || c.normal_damping_Nspm < 0.0 || !(c.tangential_stiffness_Npm > 0.0) ||
      c.tangential_damping_Nspm < 0.0 || c.friction_coefficient < 0.0)
    throw std::invalid_argument("contact stiffness must be > 0, damping and friction >= 0");
  gravity_ = Vec2d(0.0, -config.gravity_mps2);
  body_mass_kg_ = kSpiritTorsoMass_kg;
  for (int i = 0; i < kLegCount; ++i) {
    LegParams<double, 2> p = config.posture == LegPosture::kKneeForward
                                 ? spirit40_knee_forward_params<double>(kCorners[i])
                                 : spirit40_planar_params<double>(kCorners[i]);
    p.gravity_mps2 = Vec3<double>(0.0, 0.0, -config.gravity_mps2);
    const ParamStatus s = legs_[static_cast<size_t>(i)].set_params(p);
    if (s != ParamStatus::kOk) throw std::invalid_argument(std::string("leg params refused: ") + to_string(s));
    body_mass_kg_ += kSpiritHipPodMass_kg;
  }
  total_mass_kg_ = body_mass_kg_;
  for (int i = 0; i < kLegCount; ++i) total_mass_kg_ += leg_mass_kg(i);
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
}

Vec2d Plant::body_to_world(const Vec2d& body_point_m) const {
  return body_pos_ + SagittalGeometry<double>::rotate(body_rot_, body_point_m);
}

Vec2d Plant::world_to_body_direction(const Vec2d& v) const {
  // The inverse rotation: rotate by -pitch.
  return SagittalGeometry<double>::rotate(SinCos<double>{-body_rot_.sin, body_rot_.cos}, v);
}

Vec2d Plant::body_point_velocity(const Vec2d& body_point_m) const {
  using G = SagittalGeometry<double>;
  return body_vel_ + pitch_rate_ * G::perp(G::rotate(body_rot_, body_point_m));
}

void Plant::set_leg(int i, const Vec2d& q, const Vec2d& qd) {
  joints_[static_cast<size_t>(i)].q = q;
  joints_[static_cast<size_t>(i)].qd = qd;
  contact_[static_cast<size_t>(i)] = FootContact{};
  refresh_kinematics(i);
}

void Plant::refresh_kinematics(int i) {
  const size_t k = static_cast<size_t>(i);
  const Leg& model = leg(i);
  model.chain_state(joints_[k].q, chain_[k]);
  kin_[k] = LegKinematics(model, SinCos<double>{chain_[k].body[0].sin_theta, chain_[k].body[0].cos_theta},
                          SinCos<double>{chain_[k].body[1].sin_theta, chain_[k].body[1].cos_theta});
}

Vec2d Plant::foot_world(int i) const { return body_pos_ + leg(i).foot_position(leg_state(i).q); }

Vec2d Plant::foot_world_velocity(int i) const {
  const LegJointState& s = leg_state(i);
  return body_vel_ + leg(i).foot_jacobian(s.q) * s.qd;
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
  return std::clamp(command_Nm, -limit, limit);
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
    // Slide the anchor so the spring alone carries the capped force.
    const double new_anchor = foot.x() + tangential / p.tangential_stiffness_Npm;
    c.slip_m += std::fabs(new_anchor - c.anchor_x_m);
    c.anchor_x_m = new_anchor;
  }
  c.force_N = Vec2d(tangential, normal);
  return c.force_N;
}

void Plant::leg_terms(int i, LegTerms& t) const {
  const Leg& model = leg(i);
  const LegJointState& s = leg_state(i);
  const auto& p = model.params();
  // The chain and its rotations at this q were evaluated when q last changed.
  model.dynamics_from(chain_[static_cast<size_t>(i)], s.qd, t.dyn);
  const LegKinematics& kin = kin_[static_cast<size_t>(i)];
  // A = sum m J_com and h = sum m Jdot_com qd straight from the chain state,
  // which already holds each COM's Jacobian and second derivatives.
  const SagittalState<double>& chain = chain_[static_cast<size_t>(i)];
  const BodyMotion<double, 0> upper(chain.body[0], s.qd(0), s.qd(1));
  const BodyMotion<double, 1> lower(chain.body[1], s.qd(0), s.qd(1));
  const double m_upper = p.links[0].mass_kg;
  const double m_lower = p.links[1].mass_kg;
  for (int j = 0; j < 2; ++j)
    t.coupling.col(j) = m_upper * chain.body[0].dp[j] + m_lower * chain.body[1].dp[j];
  t.centripetal = m_upper * upper.a_vel + m_lower * lower.a_vel;
  t.mass_inverse = t.dyn.mass.inverse();
  t.foot_jacobian = kin.jacobian(1, p.foot_m);
  t.foot_m = kin.point(1, p.foot_m);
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

void Plant::step(const std::array<Vec2d, kLegCount>& tau_command_Nm) {
  const double dt = config_.step_s;
  std::array<LegTerms, kLegCount> terms;
  loads_.clear();
  if (load_source_ != nullptr) load_source_->apply(*this, steps_, loads_);
  // External force on the whole robot: gravity, obstacles; the ground's is added per foot.
  Vec2d body_force = total_mass_kg_ * gravity_ + loads_.total_force_N();
  Mat2d schur = total_mass_kg_ * Mat2d::Identity();
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    LegTerms& t = terms[k];
    leg_terms(i, t);
    const Leg& model = leg(i);
    const LegJointState& s = joints_[k];
    const Vec2d ground =
        contact_force(i, body_pos_ + t.foot_m, body_vel_ + t.foot_jacobian * s.qd, contact_[k]);
    Vec2d tau = Vec2d::Zero();
    for (int j = 0; j < kLegJoints; ++j) {
      applied_[k](j) = motor_torque(i, j, tau_command_Nm[k](j), s.qd(j));
      const JointParams<double>& jp = model.params().joints[j];
      double stop = 0.0;
      if (config_.end_stops.enabled) {
        // Mechanical stops: push back outside the limits, damp only while pressing in.
        const EndStopParams& e = config_.end_stops;
        if (s.q(j) < jp.q_min_rad) stop = e.stiffness_Nmprad * (jp.q_min_rad - s.q(j)) - e.damping_Nmsprad * std::min(0.0, s.qd(j));
        if (s.q(j) > jp.q_max_rad) stop = e.stiffness_Nmprad * (jp.q_max_rad - s.q(j)) - e.damping_Nmsprad * std::max(0.0, s.qd(j));
      }
      tau(j) = applied_[k](j) + stop;
    }
    if (config_.joint_friction) tau += model.friction(s.qd);
    ground_tau_[k] = t.foot_jacobian.transpose() * ground;
    t.generalised = tau + ground_tau_[k] + loads_.leg_torque_Nm[k] - t.dyn.coriolis - t.dyn.gravity;
    body_force += ground - t.coupling * (t.mass_inverse * t.generalised) - t.centripetal;
    schur -= t.coupling * t.mass_inverse * t.coupling.transpose();
  }
  body_acc_ = config_.body_fixed ? Vec2d::Zero() : Vec2d(schur.inverse() * body_force);

  // Semi-implicit Euler: velocities first, positions from the new velocities.
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const LegTerms& t = terms[k];
    const Vec2d qdd = t.mass_inverse * (t.generalised - t.coupling.transpose() * body_acc_);
    joints_[k].qd += dt * qdd;
    joints_[k].q += dt * joints_[k].qd;
    refresh_kinematics(i);
  }
  body_vel_ += dt * body_acc_;
  body_pos_ += dt * body_vel_;
  ++steps_;
}

double Plant::kinetic_energy_J() const {
  double e = 0.5 * total_mass_kg_ * body_vel_.squaredNorm();
  for (int i = 0; i < kLegCount; ++i) {
    const Leg& model = leg(i);
    const LegJointState& s = leg_state(i);
    const auto& p = model.params();
    Mat2d coupling = Mat2d::Zero();
    for (int l = 0; l < 2; ++l) coupling += p.links[l].mass_kg * model.point_jacobian(s.q, l, p.links[l].com_m);
    e += body_vel_.dot(coupling * s.qd) + model.kinetic_energy(s.q, s.qd);
  }
  return e;
}

double Plant::potential_energy_J() const {
  double e = -total_mass_kg_ * gravity_.dot(body_pos_);
  for (int i = 0; i < kLegCount; ++i) e += leg(i).potential_energy(leg_state(i).q);
  return e;
}

Vec2d Plant::total_momentum_Nspm() const {
  Vec2d p = total_mass_kg_ * body_vel_;
  for (int i = 0; i < kLegCount; ++i) {
    const Leg& model = leg(i);
    const LegJointState& s = leg_state(i);
    const auto& lp = model.params();
    for (int l = 0; l < 2; ++l) p += lp.links[l].mass_kg * (model.point_jacobian(s.q, l, lp.links[l].com_m) * s.qd);
  }
  return p;
}

}  // namespace sim
}  // namespace untangle
