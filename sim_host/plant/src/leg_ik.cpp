#include "sim_plant/leg_ik.hpp"

#include <cmath>

#include <Eigen/LU>

namespace untangle {
namespace sim {

const char* to_string(IkStatus s) {
  switch (s) {
    case IkStatus::kOk: return "ok";
    case IkStatus::kUnreachable: return "target out of the leg's reach";
    case IkStatus::kOutsideJointLimits: return "solution outside the joint limits";
    case IkStatus::kSingular: return "leg singular (straight)";
  }
  return "?";
}

namespace {

Vec2d xz(const Vec3<double>& v) { return Vec2d(v.x(), v.z()); }

/// R(phi) v in the chain's convention.
Vec2d rotate(double phi, const Vec2d& v) {
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  return Vec2d(v.x() * c + v.y() * s, -v.x() * s + v.y() * c);
}

/// The angle phi with R(phi) a parallel to b (a, b non-zero).
double rotation_between(const Vec2d& a, const Vec2d& b) {
  // R(phi) turns a vector by -phi in atan2(z, x).
  return std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x());
}

double wrap_pi(double a) {
  const double two_pi = 2.0 * M_PI;
  while (a > M_PI) a -= two_pi;
  while (a < -M_PI) a += two_pi;
  return a;
}

}  // namespace

IkResult leg_inverse_kinematics(const Leg& leg, const Vec2d& foot_m) {
  const auto& p = leg.params();
  const Vec2d hip = xz(p.joints[0].origin_m);
  const Vec2d k0 = xz(p.joints[1].origin_m);
  const Vec2d f0 = xz(p.foot_m);
  const double s_hip = leg.axis_sign(0);
  const double s_knee = leg.axis_sign(1);
  const Vec2d target = foot_m - hip;
  const double d2 = target.squaredNorm();
  // |k0 + R(t) f0|^2 = |k0|^2 + |f0|^2 + 2 rho cos(t - alpha), with
  // k0 . R(t) f0 = a cos t + b sin t.
  const double a = k0.x() * f0.x() + k0.y() * f0.y();
  const double b = k0.x() * f0.y() - k0.y() * f0.x();
  const double rho = std::sqrt(a * a + b * b);
  const double alpha = std::atan2(b, a);
  IkResult out;
  if (!(rho > 0.0)) return out;
  const double c = (d2 - k0.squaredNorm() - f0.squaredNorm()) / (2.0 * rho);
  if (!(c >= -1.0 && c <= 1.0) || d2 <= 0.0) return out;  // kUnreachable
  const double spread = std::acos(c);
  const double candidates[2] = {alpha + spread, alpha - spread};  // relative angle t = t_l - t_u
  bool any = false;
  for (double t_rel : candidates) {
    const double q_knee = wrap_pi(t_rel) * s_knee;
    const Vec2d w = k0 + rotate(t_rel, f0);  // foot - hip at t_u = 0
    const double t_upper = rotation_between(w, target);
    const double q_hip = wrap_pi(t_upper * s_hip);
    const bool inside = q_knee >= p.joints[1].q_min_rad && q_knee <= p.joints[1].q_max_rad &&
                        q_hip >= p.joints[0].q_min_rad && q_hip <= p.joints[0].q_max_rad;
    if (inside) {
      out.status = IkStatus::kOk;
      out.q = Vec2d(q_hip, q_knee);
      return out;
    }
    any = true;
  }
  if (any) out.status = IkStatus::kOutsideJointLimits;
  return out;
}

IkStatus foot_velocity_to_joint(const Leg& leg, const Vec2d& q, const Vec2d& foot_velocity, Vec2d& qd) {
  const Leg::Jacobian j = leg.foot_jacobian(q);
  const double det = j.determinant();
  // |det J| = l1 l2 |sin(knee)|: 1e-4 m^2 is a Spirit knee within 0.14 deg of straight.
  if (std::fabs(det) < 1e-4) return IkStatus::kSingular;
  qd = j.inverse() * foot_velocity;
  return IkStatus::kOk;
}

}  // namespace sim
}  // namespace untangle
