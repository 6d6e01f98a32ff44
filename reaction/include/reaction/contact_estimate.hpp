// Where a swing leg is touched, from the observer's residual over hip and knee
// (ours_plus's `localise` part, docs/METHOD.md section 9).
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
// Core code: no heap, no libm, three divisions, any scalar. Q20: each divisor
// is kept away from zero (2 cm, 2 N); a quotient beyond the format's +-2048
// saturates (Fixed), which places the contact at the knee, never elsewhere.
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
  T force_N = T(0);         ///< |F_x|, against travel
  T share_of_lower = T(0);  ///< where on the lower link: 0 at the knee (or above), 1 at the toe
  T height_m = T(0);        ///< the point's z, base frame (the hip's frame, z up)
};

/// Smallest force placed: below it the torques are the observer's noise and
/// model error (0.1 N m over a 0.2 m link is 0.5 N).
template <typename T> constexpr T kContactMinForceN = T(2);
/// Heights closer than this cannot tell points apart: a knee level with the
/// hip, a shin level with the knee, a point this close below the knee.
template <typename T> constexpr T kContactHeightResolutionM = T(0.02);

/// The contact of the horizontal force against travel `travel_sign` (+1
/// forward, -1 backward) that turns the residual r (hip, knee) at q.
///
/// The heights come from the toe's Jacobian, one evaluation of the chain: its
/// knee column is k_s S a and its hip column h_s S (k + a), with a the
/// knee-to-toe vector, k the hip-to-knee vector and S v = (v_z, -v_x), so the
/// columns' x parts are the two vectors' heights. (The point along the lower
/// link is knee + share_of_lower a.)
template <typename T>
ContactEstimate<T> locate_contact(const PlanarLeg<T>& leg, const Vec2<T>& q, const Vec2<T>& r_Nm, T travel_sign) {
  ContactEstimate<T> e;
  const T hip_sign = leg.axis_sign(0);
  const T knee_sign = leg.axis_sign(1);
  const typename PlanarLeg<T>::Jacobian jac = leg.foot_jacobian(q);
  const T shin_drop_m = knee_sign * jac(0, 1);               // z_toe - z_knee
  const T knee_drop_m = hip_sign * jac(0, 0) - shin_drop_m;  // z_knee - z_hip
  const T u_hip = r_Nm(0) * hip_sign;
  const T u_knee = r_Nm(1) * knee_sign;
  // A knee level with the hip cannot separate force and lever.
  if (abs_value(knee_drop_m) < kContactHeightResolutionM<T>) return e;
  const T force_x = (u_hip - u_knee) / knee_drop_m;
  if (!(travel_sign * force_x < -kContactMinForceN<T>)) return e;  // not a push against travel
  e.force_N = abs_value(force_x);
  const T lever_m = u_knee / force_x;  // p_z - z_knee
  // A shin near horizontal is placed at the knee: no height separates its points.
  if (abs_value(shin_drop_m) >= kContactHeightResolutionM<T>)
    e.share_of_lower = clamp_value(lever_m / shin_drop_m, T(0), T(1));
  const T below_knee_m = e.share_of_lower * shin_drop_m;
  e.height_m = leg.params().joints[0].origin_m.z() + knee_drop_m + below_knee_m;
  // Just below the knee the two readings are one place.
  e.site =
      abs_value(below_knee_m) > kContactHeightResolutionM<T> ? ContactSite::kLowerLink : ContactSite::kAtKneeOrAbove;
  return e;
}

}  // namespace untangle
