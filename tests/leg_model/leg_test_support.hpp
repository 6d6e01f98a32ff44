// Shared helpers for the leg_model suite: model factories, seeded random
// states, finite differences and an independent forward-kinematics chain.
//
// Everything that allocates or uses placement new (Eigen, <random>, std
// containers) is included HERE, and every test source includes this header
// before any CppUTest header: CppUTest's leak detector `#define new` would
// otherwise break placement new inside those headers.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <random>
#include <utility>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "leg_model/leg_dynamics.hpp"
#include "leg_model/leg_params.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/scalar_math.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"

namespace legtest {

using untangle::Corner;
using Planar = untangle::PlanarLeg<double>;
using Spirit = untangle::Spirit3Leg<double>;
using PlanarF = untangle::PlanarLeg<float>;
using SpiritF = untangle::Spirit3Leg<float>;

constexpr Corner kCorners[4] = {Corner::kFrontLeft, Corner::kBackLeft, Corner::kFrontRight, Corner::kBackRight};
constexpr double kPi = 3.14159265358979323846;

// Fixed seed: the suite must be reproducible run to run.
constexpr std::uint32_t kSeed = 20240611u;

inline Spirit make_spirit(Corner c) {
  Spirit m;
  (void)m.set_params(untangle::spirit40_leg_params<double>(c));
  return m;
}

inline Planar make_planar(Corner c) {
  Planar m;
  (void)m.set_params(untangle::spirit40_planar_params<double>(c));
  return m;
}

/// Same model with every rotor inertia set to zero.
template <typename Model> Model without_rotors(const Model& in) {
  typename Model::Params p = in.params();
  for (int i = 0; i < Model::kDof; ++i) p.joints[i].rotor_inertia_kgm2 = 0.0;
  Model out;
  (void)out.set_params(p);
  return out;
}

/// Uniform q inside the model's joint limits (plus a margin outside them for
/// the hip and knee: the dynamics must hold everywhere, not only inside the limits).
template <typename Model> typename Model::Vector random_q(const Model& m, std::mt19937& rng, double margin = 0.0) {
  typename Model::Vector q;
  for (int i = 0; i < Model::kDof; ++i) {
    const auto& j = m.params().joints[i];
    std::uniform_real_distribution<double> d(j.q_min_rad - margin, j.q_max_rad + margin);
    q(i) = d(rng);
  }
  return q;
}

template <typename Model> typename Model::Vector random_qd(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> d(-scale, scale);
  typename Model::Vector qd;
  for (int i = 0; i < Model::kDof; ++i) qd(i) = d(rng);
  return qd;
}

/// Fourth-order central difference d/ds f(s) at s = 0: truncation O(h^4 f^(5)),
/// rounding O(eps |f| / h). With h = 1e-3 both are ~1e-13 relative for these
/// smooth trigonometric functions, far below what any modelling error produces.
template <typename F> auto central_diff(F f, double h = 1e-3) -> decltype(f(0.0)) {
  return (f(-2.0 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2.0 * h)) / (12.0 * h);
}

/// Measured figures for the report: printed only with LEGTEST_VERBOSE set, so
/// a normal run stays quiet.
inline bool verbose() {
  static const bool on = std::getenv("LEGTEST_VERBOSE") != nullptr;
  return on;
}
inline void report(const char* what, double value) {
  if (verbose()) std::printf("\n  [figure] %s: %.3g", what, value);
}
/// Every LEGTEST_NEAR comparison, for measuring the margins (LEGTEST_VERBOSE).
inline double traced(double diff, double tol, const char* file, int line) {
  if (verbose()) std::printf("\n  [near] %s:%d %.3g (tol %.3g)", file, line, diff, tol);
  return diff;
}

/// Directional derivative d/ds f(q + s v) at s = 0, for a velocity v: the
/// difference is taken along the unit direction with step h in q (radians)
/// and scaled by |v|, so a fast qd does not inflate the stencil's step.
template <typename F, typename Vec> auto directional_diff(F f, const Vec& q, const Vec& v, double h = 1e-3)
    -> decltype(f(q)) {
  const double n = v.norm();
  using R = decltype(f(q));
  if (n == 0.0) return R(f(q) - f(q));
  const Vec u = v / n;
  return R(n * central_diff([&](double s) { return R(f(Vec(q + s * u))); }, h));
}

template <typename A, typename B> double max_abs_diff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// ------------------------------------------------------------------------
// Independent forward kinematics: homogeneous transforms built from
// Eigen::AngleAxis about each joint's own axis, straight from the parameter
// set (the frame convention of docs/METHOD.md section 1: joint frames parallel to the base at
// q = 0, joint origins in the previous joint's frame). It shares nothing with
// sagittal_chain.hpp, so a sign or frame slip there shows up against it.
// ------------------------------------------------------------------------
template <int N>
Eigen::Isometry3d joint_frame(const untangle::LegParams<double, N>& p, const Eigen::Matrix<double, N, 1>& q,
                              int link) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i <= link; ++i) {
    t.translate(p.joints[i].origin_m);
    t.rotate(Eigen::AngleAxisd(q(i), p.joints[i].axis.normalized()));
  }
  return t;
}

template <int N>
Eigen::Vector3d fk_point(const untangle::LegParams<double, N>& p, const Eigen::Matrix<double, N, 1>& q, int link,
                         const Eigen::Vector3d& offset) {
  return joint_frame<N>(p, q, link) * offset;
}

/// The planar model's params put the hip at the ab/ad origin plus offset;
/// their y parts are ignored by the planar model, so drop y for comparisons.
inline Eigen::Vector2d xz(const Eigen::Vector3d& v) { return Eigen::Vector2d(v.x(), v.z()); }

}  // namespace legtest

// Matrix/vector closeness, reported through CppUTest with the max difference.
#define LEGTEST_NEAR(expected, actual, tol) \
  DOUBLES_EQUAL(0.0, ::legtest::traced(::legtest::max_abs_diff((expected), (actual)), (tol), __FILE__, __LINE__), (tol))
