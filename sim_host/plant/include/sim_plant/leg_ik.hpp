// Inverse kinematics of the planar hip-knee leg, and the foot-space to
// joint-space maps the swing controller needs.
//
// The solution is the core's (leg_model/planar_ik.hpp, the one the board runs).
// The chain (leg_model/sagittal_chain.hpp): foot - hip = R(t_u) k0 + R(t_l) f0,
// with t_u = s_hip q_hip, t_l = t_u + s_knee q_knee, k0 the knee in the upper
// link's frame, f0 the foot in the lower link's, R(phi) (x, z) = (x c + z s,
// -x s + z c). The knee angle follows from the distance |foot - hip| alone;
// of its two solutions the one inside the knee's limits is taken (for Spirit,
// knee in [0, pi], that is the knee pointing backward, as Spirit stands:
// (0.76, 1.52) puts the foot 0.284 m under the hip). The hip angle then turns
// the triangle onto the target.
#pragma once

#include <cstdint>

#include "sim_plant/plant.hpp"

namespace untangle {
namespace sim {

enum class IkStatus : uint8_t {
  kOk = 0,
  kUnreachable,          ///< target farther than the stretched leg (or nearer than the folded one)
  kOutsideJointLimits,   ///< the knee-backward solution breaks a joint limit
  kSingular,             ///< leg (nearly) straight: the Jacobian cannot be inverted
};
const char* to_string(IkStatus s);

struct IkResult {
  IkStatus status = IkStatus::kUnreachable;
  Vec2d q = Vec2d::Zero();
};

/// Joint angles that put the toe centre at `foot_m`, given in the leg's base
/// (torso) frame like foot_position(); a status instead of a guess when the
/// target is out of reach or needs a joint beyond its limits.
IkResult leg_inverse_kinematics(const Leg& leg, const Vec2d& foot_m);

/// qd for a foot velocity (relative to the torso): J^{-1} v. kSingular when
/// |det J| is tiny.
IkStatus foot_velocity_to_joint(const Leg& leg, const Vec2d& q, const Vec2d& foot_velocity, Vec2d& qd);
/// The same with the foot Jacobian already at hand.
IkStatus foot_velocity_to_joint(const Mat2d& foot_jacobian, const Vec2d& foot_velocity, Vec2d& qd);

}  // namespace sim
}  // namespace untangle
