// The Spirit-40 leg, from Quad-SDK's spirit_description URDF and the paper's
// identification (docs/METHOD.md section 1). The default parameter set of the library.
#pragma once

#include "leg_model/leg_params.hpp"

namespace untangle {

/// Folds a point mass (with the small inertia of a solid sphere of radius r)
/// into a link, by the parallel-axis theorem. Used for Spirit's toe, which
/// the URDF gives as its own 0.015 kg link fixed to the lower leg.
template <typename T>
UNTANGLE_SETUP LinkParams<T> with_point_mass(const LinkParams<T>& link, T mass_kg, const Vec3<T>& at_m,
                                             T sphere_radius_m) {
  LinkParams<T> out;
  out.mass_kg = link.mass_kg + mass_kg;
  out.com_m = (link.mass_kg * link.com_m + mass_kg * at_m) / out.mass_kg;
  const Vec3<T> d_link = link.com_m - out.com_m;
  const Vec3<T> d_point = at_m - out.com_m;
  const T sphere = T(0.4) * mass_kg * sphere_radius_m * sphere_radius_m;
  for (int k = 0; k < 3; ++k) {
    // Inertia about axis k from a point at distance d: m (|d|^2 - d_k^2).
    const T link_shift = link.mass_kg * (d_link.squaredNorm() - d_link(k) * d_link(k));
    const T point_shift = mass_kg * (d_point.squaredNorm() - d_point(k) * d_point(k));
    out.inertia_diag_kgm2(k) = link.inertia_diag_kgm2(k) + link_shift + point_shift + sphere;
  }
  return out;
}

/// Spirit-40 parameters for the leg at `corner` (ab/ad, hip, knee).
template <typename T> UNTANGLE_SETUP LegParams<T, 3> spirit40_leg_params(Corner corner) {
  const T side = is_left(corner) ? T(1) : T(-1);  // + left
  const T end = is_front(corner) ? T(1) : T(-1);  // + front
  LegParams<T, 3> p{};

  // Joints: body -> ab/ad -> hip -> knee. Axes as in the URDF.
  const T gear[3] = {T(6), T(6), T(12)};
  const T rotor[3] = {T(8.57e-5), T(8.57e-5), T(1.24e-4)};  // motor-side axial inertia
  const T kt[3] = {T(0.546), T(0.546), T(1.092)};
  const T tau_max[3] = {T(21), T(21), T(32)};
  const T qd_max[3] = {T(37.7), T(37.7), T(25.1)};
  const T coulomb[3] = {T(0.198), T(0.224), T(0.436)};
  const T viscous[3] = {T(0.035), T(0.045), T(0.027)};
  p.joints[0].axis = Vec3<T>(T(1), T(0), T(0));
  p.joints[1].axis = Vec3<T>(T(0), T(-1), T(0));
  p.joints[2].axis = Vec3<T>(T(0), T(1), T(0));
  p.joints[0].origin_m = Vec3<T>(end * T(0.2263), side * T(0.07), T(0));
  p.joints[1].origin_m = Vec3<T>(T(0), side * T(0.10098), T(0));
  p.joints[2].origin_m = Vec3<T>(T(-0.206), T(0), T(0));
  p.joints[0].q_min_rad = T(-0.707);
  p.joints[0].q_max_rad = T(0.707);
  p.joints[1].q_min_rad = is_front(corner) ? T(-1.57) : T(-3.14);
  p.joints[1].q_max_rad = is_front(corner) ? T(3.14) : T(1.57);
  p.joints[2].q_min_rad = T(0);
  p.joints[2].q_max_rad = T(3.14159265358979);
  for (int i = 0; i < 3; ++i) {
    JointParams<T>& j = p.joints[i];
    j.gear_ratio = gear[i];
    j.rotor_inertia_kgm2 = gear[i] * gear[i] * rotor[i];
    j.torque_constant_NmpA = kt[i];
    j.tau_max_Nm = tau_max[i];
    j.qd_max_radps = qd_max[i];
    j.coulomb_friction_Nm = coulomb[i];
    j.viscous_friction_Nms = viscous[i];
    j.winding_resistance_ohm = T(0.18);  // assumed
  }

  // Links: hip pod (COM assumed at the ab/ad joint), upper, lower + toe.
  p.links[0] = {T(0.575), Vec3<T>::Zero(), Vec3<T>(T(6.70e-4), T(6.70e-4), T(8.70e-4))};
  p.links[1] = {T(0.792), Vec3<T>(T(-0.040), -side * T(0.041), T(0)), Vec3<T>(T(5e-3), T(7e-3), T(7e-3))};
  const LinkParams<T> shin = {T(0.096), Vec3<T>(T(0.092), T(0), T(0)), Vec3<T>(T(1.3e-5), T(4.7e-4), T(4.7e-4))};
  p.foot_m = Vec3<T>(T(0.206), T(0), T(0));
  p.foot_radius_m = T(0.02);
  p.shin_radius_m = T(0.013);
  p.links[2] = with_point_mass(shin, T(0.015), p.foot_m, p.foot_radius_m);

  p.gravity_mps2 = Vec3<T>(T(0), T(0), T(-9.81));
  p.friction_smoothing_radps = T(0.1);
  return p;
}

/// The sagittal (hip, knee) part of a spirit3 parameter set: the planar leg
/// that equals it with ab/ad held at zero. The hip is placed at the ab/ad
/// origin plus the ab/ad-to-hip offset.
template <typename T> UNTANGLE_SETUP LegParams<T, 2> sagittal_leg_params(const LegParams<T, 3>& s) {
  LegParams<T, 2> p{};
  for (int i = 0; i < 2; ++i) {
    p.joints[i] = s.joints[i + 1];
    p.links[i] = s.links[i + 1];
  }
  p.joints[0].origin_m = s.joints[0].origin_m + s.joints[1].origin_m;
  p.foot_m = s.foot_m;
  p.foot_radius_m = s.foot_radius_m;
  p.shin_radius_m = s.shin_radius_m;
  p.gravity_mps2 = s.gravity_mps2;
  p.friction_smoothing_radps = s.friction_smoothing_radps;
  return p;
}

/// The planar Spirit-40 leg at `corner`.
template <typename T> UNTANGLE_SETUP LegParams<T, 2> spirit40_planar_params(Corner corner) {
  return sagittal_leg_params(spirit40_leg_params<T>(corner));
}

/// A planar leg reflected front to back (x -> -x) about its own hip, which
/// stays where it is. Under a reflection an axis (a pseudo-vector) turns into
/// (a_x, -a_y, -a_z), positions into (-x, y, z); the same joint angles then
/// give the mirror image of the pose, so the joint limits carry over.
template <typename T> LegParams<T, 2> mirrored_front_to_back(const LegParams<T, 2>& p) {
  LegParams<T, 2> m = p;
  for (int i = 0; i < 2; ++i) {
    m.joints[i].axis = Vec3<T>(p.joints[i].axis.x(), -p.joints[i].axis.y(), -p.joints[i].axis.z());
    if (i > 0) m.joints[i].origin_m.x() = -p.joints[i].origin_m.x();
    m.links[i].com_m.x() = -p.links[i].com_m.x();
  }
  m.foot_m.x() = -p.foot_m.x();
  return m;
}

/// The corner at the other end of the same side (FL <-> BL, FR <-> BR).
constexpr Corner other_end(Corner corner) {
  return corner == Corner::kFrontLeft    ? Corner::kBackLeft
         : corner == Corner::kBackLeft   ? Corner::kFrontLeft
         : corner == Corner::kFrontRight ? Corner::kBackRight
                                         : Corner::kFrontRight;
}

/// A leg in the mirrored posture, knees pointing forward, at a corner whose
/// leg is `here`: the mirror image of the leg at the other end
/// (`at_other_end`), whose joint limits are the ones a turned-around robot has
/// there, hung from this corner's hip.
template <typename T>
LegParams<T, 2> knee_forward_leg(const LegParams<T, 2>& at_other_end, const LegParams<T, 2>& here) {
  LegParams<T, 2> p = mirrored_front_to_back(at_other_end);
  p.joints[0].origin_m = here.joints[0].origin_m;
  return p;
}

/// Spirit-40 in the mirrored posture (the paper's "knee forward" baseline; for
/// Spirit's symmetric legs it is the robot walking backward).
template <typename T> LegParams<T, 2> spirit40_knee_forward_params(Corner corner) {
  return knee_forward_leg(spirit40_planar_params<T>(other_end(corner)), spirit40_planar_params<T>(corner));
}

}  // namespace untangle
