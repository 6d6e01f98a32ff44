// The retraction's soft stops for any leg, from its geometry and joint limits.
//
// ReactionParams' hip_soft_stop_rad and knee_soft_stop_rad are joint angles,
// and the published values (-0.5, 0.3 rad) are Spirit-40's: on another leg the
// same numbers mean another pose, or lie outside the joint's range (a Go1
// knee folds to 0.42 rad between thigh and shin at most, not to 0.3). What the
// published values mean geometrically carries over to any hip-knee leg:
//   - hip: the retraction stops when the thigh points against travel, 0.5 rad
//     above the horizontal (Spirit at -0.5 rad, walking forward);
//   - knee: the push stops when 0.3 rad are left between thigh and shin (Spirit
//     at 0.3 rad, its knee angle being that interior angle).
// Each stop is the first such angle the joint reaches from the standing pose
// in the direction the reaction drives it (its hip_back_sign and
// knee_forward_sign); where the joint limit comes first, a margin inside it. For Spirit-40 walking forward this gives
// -0.5 and 0.3 rad to rounding (test ReactionSoftStops).
//
// Set-up code: no heap, no libm (the core's own atan2), any scalar.
#pragma once

#include "leg_model/planar_ik.hpp"
#include "leg_model/planar_leg.hpp"
#include "observer/entanglement_detector.hpp"

namespace untangle {

/// The geometric meaning of the soft stops (defaults: the published Spirit-40 values).
template <typename T> struct SoftStopRule {
  T thigh_elevation_rad = T(0.5);  ///< thigh above the horizontal, against travel, at the hip stop
  T knee_interior_rad = T(0.3);    ///< angle left between thigh and shin at the knee stop
  T limit_margin_rad = T(0.05);    ///< a stop outside the joint range is moved this far inside it
};

template <typename T> struct SoftStops {
  T hip_rad;
  T knee_rad;
};

namespace detail {

/// Of target + 2 pi k, the first angle the joint reaches turning from `from`
/// in direction `sign` (+1 or -1); moved `margin` inside the limit on that
/// side if it lies beyond it (the joint then stops as far as it can go).
template <typename T> UNTANGLE_SETUP T first_reached(T target, T from, T sign, T lo, T hi, T margin) {
  const T two_pi = T(6.28318530717958647692);
  T q = target;
  while (sign * (q - from) < T(0)) q += sign * two_pi;
  while (sign * (q - from) >= two_pi) q -= sign * two_pi;
  if (sign > T(0) && q > hi) return hi - margin;
  if (sign < T(0) && q < lo) return lo + margin;
  return q;
}

/// Direction of (x, z) in the sagittal plane, atan2(z, x).
template <typename T> T direction_of(const Vec3<T>& v) { return atan2_value(v.z(), v.x()); }

/// Where the retraction starts from: the leg standing with its toe below the
/// hip at 0.8 of its reach (inside the joint limits), or the middle of each
/// joint's range if no such pose exists.
template <typename T> UNTANGLE_SETUP Vec2<T> standing_reference(const PlanarLeg<T>& leg) {
  T nearest_m = T(0);
  T farthest_m = T(0);
  planar_reach_limits(leg, nearest_m, farthest_m);
  const Vec3<T>& hip = leg.params().joints[0].origin_m;
  const PlanarIkResult<T> ik = planar_inverse_kinematics(leg, Vec2<T>(hip.x(), hip.z() - T(0.8) * farthest_m));
  if (ik.status == PlanarIkStatus::kOk) return ik.q;
  const auto& j = leg.params().joints;
  return Vec2<T>(T(0.5) * (j[0].q_min_rad + j[0].q_max_rad), T(0.5) * (j[1].q_min_rad + j[1].q_max_rad));
}

}  // namespace detail

/// The soft stops of `leg` (hip, knee about +-y) for travel `travel`, by `rule`.
/// A joint turning by q about s e_y (s = +-1) turns a vector's direction in
/// the x-z plane, atan2(z, x), by -s q. Each stop is the first angle with the
/// wanted geometry that the joint reaches from the standing pose in the
/// direction the reaction drives it (SwingReaction's hip_back_sign, d a_y, and
/// knee_forward_sign, -d a_y), so the reaction never holds a joint short of
/// where it stands; where the joint limit comes first, just inside the limit.
template <typename T>
UNTANGLE_SETUP SoftStops<T> derived_soft_stops(const PlanarLeg<T>& leg, TravelDirection travel,
                                               const SoftStopRule<T>& rule = SoftStopRule<T>{}) {
  const T pi = T(3.14159265358979323846);
  const auto& j = leg.params().joints;
  const T d = travel == TravelDirection::kForward ? T(1) : T(-1);
  const T s_hip = j[0].axis.y() < T(0) ? T(-1) : T(1);
  const T s_knee = j[1].axis.y() < T(0) ? T(-1) : T(1);
  const Vec2<T> stand = detail::standing_reference(leg);
  // Hip: the thigh (hip to knee) at q = 0 points at direction psi0; wanted is
  // (-d cos e, sin e), against travel and up.
  const T psi0 = detail::direction_of(j[1].origin_m);
  const T wanted = d > T(0) ? pi - rule.thigh_elevation_rad : rule.thigh_elevation_rad;
  const T hip = (psi0 - wanted) / s_hip;
  // Knee: straight where the shin (knee to foot) continues the thigh; the push
  // turns it in the reaction's knee direction by pi - interior from there.
  const T straight = (detail::direction_of(leg.params().foot_m) - psi0) / s_knee;
  const T knee_forward = -(d * s_knee);
  const T knee = straight + knee_forward * (pi - rule.knee_interior_rad);
  const T m = rule.limit_margin_rad;
  SoftStops<T> out;
  out.hip_rad = detail::first_reached(hip, stand(0), d * s_hip, j[0].q_min_rad, j[0].q_max_rad, m);
  out.knee_rad = detail::first_reached(knee, stand(1), knee_forward, j[1].q_min_rad, j[1].q_max_rad, m);
  return out;
}

}  // namespace untangle
