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
// Each stop is formed in the direction the reaction drives the joint (its
// hip_back_sign and knee_forward_sign), then moved inside the joint limits by a
// margin where it lies outside them. For Spirit-40 walking forward this gives
// -0.5 and 0.3 rad to rounding (test ReactionSoftStops).
//
// Set-up code: no heap, no libm (the core's own atan2), any scalar.
#pragma once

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

/// Of q + 2 pi k, the angle nearest to [lo, hi] (inside it if one is), then
/// moved inside it by `margin` if it lies outside.
template <typename T> UNTANGLE_SETUP T into_joint_range(T q, T lo, T hi, T margin) {
  const T two_pi = T(6.28318530717958647692);
  while (q > hi) q -= two_pi;
  while (q < lo) q += two_pi;
  // q is now the first representative at or above lo; q - 2 pi is the one below.
  if (q > hi) {
    const T below = q - two_pi;
    q = (q - hi) < (lo - below) ? q : below;
  }
  const T inner_lo = lo + margin;
  const T inner_hi = hi - margin;
  if (q < lo) return inner_lo;
  if (q > hi) return inner_hi;
  return q;
}

/// Direction of (x, z) in the sagittal plane, atan2(z, x).
template <typename T> T direction_of(const Vec3<T>& v) { return atan2_value(v.z(), v.x()); }

}  // namespace detail

/// The soft stops of `leg` (hip, knee about +-y) for travel `travel`, by `rule`.
/// A joint turning by q about s e_y (s = +-1) turns a vector's direction in
/// the x-z plane, atan2(z, x), by -s q.
template <typename T>
UNTANGLE_SETUP SoftStops<T> derived_soft_stops(const PlanarLeg<T>& leg, TravelDirection travel,
                                               const SoftStopRule<T>& rule = SoftStopRule<T>{}) {
  const T pi = T(3.14159265358979323846);
  const auto& j = leg.params().joints;
  const T d = travel == TravelDirection::kForward ? T(1) : T(-1);
  const T s_hip = j[0].axis.y() < T(0) ? T(-1) : T(1);
  const T s_knee = j[1].axis.y() < T(0) ? T(-1) : T(1);
  // Hip: the thigh (hip to knee) at q = 0 points at direction psi0; wanted is
  // (-d cos e, sin e), against travel and up.
  const T psi0 = detail::direction_of(j[1].origin_m);
  const T wanted = d > T(0) ? pi - rule.thigh_elevation_rad : rule.thigh_elevation_rad;
  const T hip = (psi0 - wanted) / s_hip;
  // Knee: straight where the shin (knee to foot) continues the thigh; the push
  // folds it in the reaction's knee direction (-d a_y) by pi - interior.
  const T straight = (detail::direction_of(leg.params().foot_m) - psi0) / s_knee;
  const T knee_forward = -(d * s_knee);
  const T knee = straight + knee_forward * (pi - rule.knee_interior_rad);
  SoftStops<T> out;
  out.hip_rad = detail::into_joint_range(hip, j[0].q_min_rad, j[0].q_max_rad, rule.limit_margin_rad);
  out.knee_rad = detail::into_joint_range(knee, j[1].q_min_rad, j[1].q_max_rad, rule.limit_margin_rad);
  return out;
}

}  // namespace untangle
