#include "sim_plant/leg_ik.hpp"

#include "leg_model/planar_ik.hpp"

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


IkResult leg_inverse_kinematics(const Leg& leg, const Vec2d& foot_m) {
  // The core's IK (the one the board's reaction runs), in double.
  const PlanarIkResult<double> core = planar_inverse_kinematics(leg, foot_m);
  IkResult out;
  out.q = core.q;
  switch (core.status) {
    case PlanarIkStatus::kOk: out.status = IkStatus::kOk; break;
    case PlanarIkStatus::kUnreachable: out.status = IkStatus::kUnreachable; break;
    case PlanarIkStatus::kOutsideJointLimits: out.status = IkStatus::kOutsideJointLimits; break;
  }
  return out;
}

IkStatus foot_velocity_to_joint(const Leg& leg, const Vec2d& q, const Vec2d& foot_velocity, Vec2d& qd) {
  return foot_velocity_to_joint(leg.foot_jacobian(q), foot_velocity, qd);
}

IkStatus foot_velocity_to_joint(const Mat2d& j, const Vec2d& foot_velocity, Vec2d& qd) {
  const double det = j.determinant();
  // |det J| = l1 l2 |sin(knee)|: 1e-4 m^2 is a Spirit knee within 0.14 deg of straight.
  if (std::fabs(det) < 1e-4) return IkStatus::kSingular;
  qd = j.inverse() * foot_velocity;
  return IkStatus::kOk;
}

}  // namespace sim
}  // namespace untangle
