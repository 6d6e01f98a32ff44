// Plain parameter structs for one leg, filled from a URDF by hand or by the
// Spirit-40 defaults in spirit40_params.hpp.
//
// Frames: every joint frame is parallel to the base (body) frame at q = 0, as in
// a URDF with rpy = 0 everywhere. x forward, y left, z up. Units are SI.
#pragma once

#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "leg_model/scalar_math.hpp"
#include "leg_model/setup_code.hpp"

namespace untangle {

template <typename T> using Vec2 = Eigen::Matrix<T, 2, 1>;
template <typename T> using Vec3 = Eigen::Matrix<T, 3, 1>;

/// One revolute joint and the motor that drives it.
template <typename T> struct JointParams {
  Vec3<T> axis;              ///< unit rotation axis in the joint frame
  Vec3<T> origin_m;          ///< joint position in the previous joint's frame (base for the first)
  T rotor_inertia_kgm2;      ///< rotor inertia reflected to the joint (N^2 J), added to M's diagonal
  T coulomb_friction_Nm;     ///< dry friction c in tau_f = -c sign(qd) - d qd
  T viscous_friction_Nms;    ///< viscous friction d, N m s / rad
  T q_min_rad;               ///< lower position limit
  T q_max_rad;               ///< upper position limit
  T qd_max_radps;            ///< speed limit
  T tau_max_Nm;              ///< torque limit (saturation of every command)
  T gear_ratio;              ///< motor turns per joint turn
  T torque_constant_NmpA;    ///< joint torque per motor phase ampere (after the gearbox)
  T winding_resistance_ohm;  ///< for the copper-loss part of electrical power
};

/// One rigid link: the body that moves with the joint of the same index.
template <typename T> struct LinkParams {
  T mass_kg;
  Vec3<T> com_m;              ///< centre of mass in the link's joint frame
  Vec3<T> inertia_diag_kgm2;  ///< principal inertia about the COM, axes parallel to the joint frame
};

// clang-tidy reports '__i0', clang's own loop index in the implicit copy of the arrays.
/// A serial leg of N revolute joints. N = 2 (planar) or 3 (spirit3).
template <typename T, int N> struct LegParams {  // NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp)
  JointParams<T> joints[std::size_t{N}];
  LinkParams<T> links[std::size_t{N}];
  Vec3<T> foot_m;              ///< foot (toe centre) in the last link's frame
  T foot_radius_m;             ///< toe sphere radius
  T shin_radius_m;             ///< radius of the lower link, for contact
  Vec3<T> gravity_mps2;        ///< gravity in the base frame
  T friction_smoothing_radps;  ///< below this speed the Coulomb term ramps smoothly through zero
};

/// Which corner of the robot a leg is mounted at (Spirit order FL, BL, FR, BR).
enum class Corner : uint8_t { kFrontLeft = 0, kBackLeft = 1, kFrontRight = 2, kBackRight = 3 };

constexpr bool is_left(Corner c) { return c == Corner::kFrontLeft || c == Corner::kBackLeft; }
constexpr bool is_front(Corner c) { return c == Corner::kFrontLeft || c == Corner::kFrontRight; }

/// "FL", "BL", "FR", "BR": the name every message, log and file uses.
constexpr const char* corner_name(Corner c) {
  return c == Corner::kFrontLeft ? "FL" : c == Corner::kBackLeft ? "BL" : c == Corner::kFrontRight ? "FR" : "BR";
}

/// Result of checking a parameter set. kOk or the first rule it breaks.
enum class ParamStatus : uint8_t {
  kOk = 0,
  kAxisNotSupported,  ///< the model's topology needs x then y axes (spirit3) or y axes (planar)
  kNonPositiveMass,
  kNegativeInertia,
  kNegativeRotorInertia,
  kNegativeFriction,
  kBadLimits,     ///< q_min >= q_max, or a non-positive speed or torque limit
  kBadSmoothing,  ///< friction smoothing speed must be > 0
  kOutOfRange,    ///< a value outside the bounds the fixed-point build can hold
};

const char* to_string(ParamStatus s);

/// The same parameter set in another scalar type (double -> float for the board).
template <typename U, typename T, int N> LegParams<U, N> cast_leg_params(const LegParams<T, N>& p) {
  LegParams<U, N> out{};
  for (int i = 0; i < N; ++i) {
    const JointParams<T>& j = p.joints[i];
    out.joints[i] = {j.axis.template cast<U>(),
                     j.origin_m.template cast<U>(),
                     static_cast<U>(j.rotor_inertia_kgm2),
                     static_cast<U>(j.coulomb_friction_Nm),
                     static_cast<U>(j.viscous_friction_Nms),
                     static_cast<U>(j.q_min_rad),
                     static_cast<U>(j.q_max_rad),
                     static_cast<U>(j.qd_max_radps),
                     static_cast<U>(j.tau_max_Nm),
                     static_cast<U>(j.gear_ratio),
                     static_cast<U>(j.torque_constant_NmpA),
                     static_cast<U>(j.winding_resistance_ohm)};
    out.links[i] = {static_cast<U>(p.links[i].mass_kg), p.links[i].com_m.template cast<U>(),
                    p.links[i].inertia_diag_kgm2.template cast<U>()};
  }
  out.foot_m = p.foot_m.template cast<U>();
  out.foot_radius_m = static_cast<U>(p.foot_radius_m);
  out.shin_radius_m = static_cast<U>(p.shin_radius_m);
  out.gravity_mps2 = p.gravity_mps2.template cast<U>();
  out.friction_smoothing_radps = static_cast<U>(p.friction_smoothing_radps);
  return out;
}

namespace detail {

/// +1 or -1 when `axis` is +-e_k exactly, 0 otherwise.
template <typename T> T axis_sign(const Vec3<T>& axis, int k) {
  for (int i = 0; i < 3; ++i) {
    if (i != k && !exactly_equal(axis(i), T(0))) return T(0);
  }
  if (exactly_equal(axis(k), T(1))) return T(1);
  if (exactly_equal(axis(k), T(-1))) return T(-1);
  return T(0);
}

// Generous bounds on a physical leg's numbers: they keep every product the
// model forms inside a fixed-point type's range and reject garbage early.
template <typename T> bool plausible_length(T v) { return in_range(v, T(-4), T(4)); }

template <typename T> bool plausible_gravity(const Vec3<T>& g) {
  return in_range(g.x(), T(-100), T(100)) && in_range(g.y(), T(-100), T(100)) && in_range(g.z(), T(-100), T(100));
}

template <typename T, int N> UNTANGLE_SETUP ParamStatus check_common(const LegParams<T, N>& p) {
  for (int i = 0; i < N; ++i) {
    const JointParams<T>& j = p.joints[i];
    const LinkParams<T>& l = p.links[i];
    if (!(l.mass_kg > T(0)) || !(l.mass_kg < T(1000))) return ParamStatus::kNonPositiveMass;
    for (int k = 0; k < 3; ++k) {
      if (!in_range(l.inertia_diag_kgm2(k), T(0), T(100))) return ParamStatus::kNegativeInertia;
      if (!plausible_length(l.com_m(k)) || !plausible_length(j.origin_m(k))) return ParamStatus::kOutOfRange;
    }
    if (!in_range(j.rotor_inertia_kgm2, T(0), T(100))) return ParamStatus::kNegativeRotorInertia;
    if (!in_range(j.coulomb_friction_Nm, T(0), T(100)) || !in_range(j.viscous_friction_Nms, T(0), T(100)))
      return ParamStatus::kNegativeFriction;
    if (!(j.q_min_rad < j.q_max_rad) || !in_range(j.q_min_rad, T(-8), T(8)) || !in_range(j.q_max_rad, T(-8), T(8)) ||
        !in_range(j.qd_max_radps, T(0.01), T(1000)) || !in_range(j.tau_max_Nm, T(0.01), T(1000)))
      return ParamStatus::kBadLimits;
  }
  for (int k = 0; k < 3; ++k) {
    if (!plausible_length(p.foot_m(k))) return ParamStatus::kOutOfRange;
  }
  if (!plausible_gravity(p.gravity_mps2)) return ParamStatus::kOutOfRange;
  if (!in_range(p.friction_smoothing_radps, T(1e-4), T(100)) || !reciprocal_representable(p.friction_smoothing_radps))
    return ParamStatus::kBadSmoothing;
  if (!in_range(p.foot_radius_m, T(0), T(1)) || !in_range(p.shin_radius_m, T(0), T(1))) return ParamStatus::kOutOfRange;
  return ParamStatus::kOk;
}

}  // namespace detail

/// Joint friction, tau_f = -c s(qd / v_s) - d qd, where s is a smooth sign
/// (the caller passes 1 / v_s, computed once with the parameters):
/// s(x) = x (3 - x^2) / 2 for |x| <= 1 (C1-continuous at |x| = 1), sign(x) beyond.
/// A hard sign() would flip the compensation by 2c (0.87 N m at the knee) on
/// every velocity-noise zero crossing.
template <typename T> T friction_torque_Nm(T qd_radps, T coulomb_Nm, T viscous_Nms, T inverse_smoothing_spr) {
  const T x = qd_radps * inverse_smoothing_spr;
  T s;
  if (x >= T(1)) {
    s = T(1);
  } else if (x <= T(-1)) {
    s = T(-1);
  } else {
    s = x * (T(3) - x * x) * T(0.5);
  }
  return -coulomb_Nm * s - viscous_Nms * qd_radps;
}

}  // namespace untangle
