// Where a swing leg is touched, from the observer's residual over hip and knee
// (ours_plus's `localise` part, docs/METHOD.md section 6).
//
// A cord, a rope or a branch across the path pushes the leg against travel.
// Taking that force as horizontal, F = (F_x, 0) at a point p of the leg, the
// external torque about a joint j with axis a_j e_y (a_j = +-1) at o_j is
//
//   tau_j = a_j ((p_z - o_jz) F_x - (p_x - o_jx) F_z) = a_j (p_z - o_jz) F_x,
//
// so with u_j = tau_j / a_j, a point on the lower link gives two equations in
// the two unknowns, and
//
//   F_x = (u_hip - u_knee) / (z_knee - z_hip),   p_z = z_knee + u_knee / F_x.
//
// The point is then where the lower link (knee to toe) crosses the height p_z.
// A force on the thigh turns no knee torque: the same equations put it at the
// knee, with the smallest force that turns u_hip there, so a contact at or
// above the knee reads as kAtKneeOrAbove (its height along the thigh is not
// observable from two torques). A force with a vertical part (a rope pulling
// down as the leg lifts into it) biases the height: test
// ContactEstimate.HeightErrorGrowsWithTheForceAngle reports by how much.
//
// Core code: no heap, no libm, two divisions, any scalar (Q20: every quotient
// is guarded so its magnitude stays within the leg's size or the torque range).
#pragma once

#include <cstdint>

#include "leg_model/planar_leg.hpp"

namespace untangle {

enum class ContactSite : uint8_t {
  kNone = 0,           ///< no force against travel large enough to place
  kAtKneeOrAbove = 1,  ///< the knee or the thigh (no knee torque)
  kLowerLink = 2,      ///< between the knee and the toe
};

template <typename T> struct ContactEstimate {
  ContactSite site = ContactSite::kNone;
  T force_N = T(0);           ///< |F_x|, against travel
  T height_m = T(0);          ///< p_z, base frame (the hip's frame, z up)
  T along_lower_m = T(0);     ///< distance from the knee along the lower link (0 at or above the knee)
  Vec2<T> point_m = Vec2<T>::Zero();  ///< the point, base frame (x, z)
};

/// Smallest force placed: below it the torques are the observer's noise and
/// model error (0.1 N m over a 0.2 m link is 0.5 N).
template <typename T> constexpr T kContactMinForceN = T(2);

/// The contact of the horizontal force against travel `travel_sign` (+1
/// forward, -1 backward) that turns the residual r (hip, knee) at q.
template <typename T>
ContactEstimate<T> locate_contact(const PlanarLeg<T>& leg, const Vec2<T>& q, const Vec2<T>& r_Nm, T travel_sign) {
  ContactEstimate<T> e;
  const Vec3<T>& hip3 = leg.params().joints[0].origin_m;
  const Vec2<T> hip(hip3.x(), hip3.z());
  const Vec2<T> knee = leg.knee_position(q);
  const Vec2<T> toe = leg.foot_position(q);
  const T u_hip = r_Nm(0) * leg.axis_sign(0);
  const T u_knee = r_Nm(1) * leg.axis_sign(1);
  const T knee_drop_m = knee.y() - hip.y();
  // A knee level with the hip (within 2 cm) cannot separate force and lever.
  if (abs_value(knee_drop_m) < T(0.02)) return e;
  const T force_x = (u_hip - u_knee) / knee_drop_m;
  if (!(travel_sign * force_x < -kContactMinForceN<T>)) return e;  // not a push against travel
  e.force_N = abs_value(force_x);
  const T shin_drop_m = toe.y() - knee.y();
  const T lever_m = u_knee / force_x;  // p_z - z_knee; |u_knee| <= 64 N m, |F| >= 2 N: within +-32 m
  // Along the lower link, 0 at the knee and 1 at the toe (a shin within 2 cm
  // of horizontal is placed at the knee: no height separates its points).
  T share = T(0);
  if (abs_value(shin_drop_m) >= T(0.02)) share = clamp_value(lever_m / shin_drop_m, T(0), T(1));
  e.point_m = knee + (toe - knee) * share;
  e.height_m = e.point_m.y();
  e.along_lower_m = sqrt_value((e.point_m - knee).squaredNorm());
  // Within 2 cm of the knee the two readings are one place.
  e.site = e.along_lower_m > T(0.02) ? ContactSite::kLowerLink : ContactSite::kAtKneeOrAbove;
  return e;
}

}  // namespace untangle
