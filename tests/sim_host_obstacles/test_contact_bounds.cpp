// Contact that cannot explode: a strand pinched between nearly opposed
// surfaces of one leg, the knee crook as a true corner, the sphere's turn per
// step, and random poses and histories. Facts checked: each feature's force
// against the bound of cord_contact.hpp (2 x the law's force, from the
// 30 deg pinch limit), the equilibrium of the massless cord point (the
// features' forces sum to the law's force along p - c), the contact point on
// the surface it is given to (distances computed here), closed forms for the
// corner and its sine-rule split.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <Eigen/Core>
#include <Eigen/LU>

#include "sim_obstacles/cord_contact.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStiffness_Npm = 250.0;
constexpr double kStep_s = 1e-3 / 3.0;
constexpr double kLink_m = 0.206;

ForceLaw linear_law() {
  ForceLaw law;
  law.stiffness_Npm = kStiffness_Npm;
  return law;
}

Vec2d rotated(const Vec2d& v, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return Vec2d(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

double angle_between(const Vec2d& a, const Vec2d& b) {
  return std::fabs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)));
}

/// Distance from p to the segment a-b, and where along it p projects (m from a).
double segment_distance(const Vec2d& p, const Vec2d& a, const Vec2d& b, double& along_m) {
  const Vec2d u = (b - a).normalized();
  along_m = (p - a).dot(u);
  const Vec2d foot = a + std::clamp(along_m, 0.0, (b - a).norm()) * u;
  return (p - foot).norm();
}

/// The point lies on the surface of feature f (within the stated tolerance), computed from the shapes here.
bool on_feature_surface(const LegSurfaces& s, int f, const Vec2d& p) {
  const double tol = kOnSurfaceTolerance_m + 1e-12;
  double along = 0.0;
  switch (f) {
    case kHipPodSurface: return std::fabs((p - s.hip).norm() - s.pod_radius_m) <= tol;
    case kKneeSurface: return std::fabs((p - s.knee).norm() - s.upper_radius_m) <= tol;
    case kToeSurface: return std::fabs((p - s.foot).norm() - s.toe_radius_m) <= tol;
    case kUpperLinkSurface: {
      const double d = segment_distance(p, s.hip, s.knee, along);
      return along >= -tol && along <= (s.knee - s.hip).norm() + tol && std::fabs(d - s.upper_radius_m) <= tol;
    }
    default: {
      const double d = segment_distance(p, s.knee, s.foot, along);
      return along >= -tol && along <= (s.foot - s.knee).norm() + tol && std::fabs(d - s.lower_radius_m) <= tol;
    }
  }
}

/// What every step must satisfy, whatever the geometry and history.
struct StepCheck {
  bool finite = true;
  bool bounded = true;
  bool balanced = true;
  bool on_surface = true;
  bool never_capped = true;
  double worst_ratio = 0.0;  ///< largest feature force / law force
  int active = 0;            ///< features pushing
};

StepCheck check_step(const Vec2d& rest, const LegSurfaces& s, const CordContact& c) {
  StepCheck k;
  if (!c.touching) return k;
  const Vec2d p = c.contact_point;
  const double d = (p - rest).norm();
  const double law_N = kStiffness_Npm * d;  // the linear law, independently
  k.finite = std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(c.force_N);
  k.balanced = std::fabs(c.deflection_m - d) <= 1e-12 && std::fabs(c.force_N - law_N) <= 1e-9 * (1.0 + law_N);
  Vec2d sum = Vec2d::Zero();
  for (int f = 0; f < kLegFeatureCount; ++f) {
    const FeatureForce& ff = c.features[static_cast<size_t>(f)];
    if (!ff.active) continue;
    ++k.active;
    const double n = ff.force_N.norm();
    k.finite = k.finite && std::isfinite(n);
    k.bounded = k.bounded && n <= 2.0 * law_N * (1.0 + 1e-12) + 1e-12;
    k.never_capped = k.never_capped && !ff.capped;
    k.on_surface = k.on_surface && on_feature_surface(s, f, p);
    if (law_N > 0.0) k.worst_ratio = std::max(k.worst_ratio, n / law_N);
    sum += ff.force_N;
  }
  // The cord point's equilibrium: the surfaces' pushes (minus the forces on the leg) balance the law's pull.
  k.balanced = k.balanced && (sum + kStiffness_Npm * (p - rest)).norm() <= 1e-9 * (1.0 + law_N);
  return k;
}

/// A leg hanging straight down: knee (0, 0.2), foot at the origin; the lower
/// link's +1 side normal is +x. The hip pod is left out (far above anyway).
LegSurfaces vertical_shin() {
  LegSurfaces s;
  s.hip = Vec2d(0.0, 0.2 + kLink_m);
  s.knee = Vec2d(0.0, 0.2);
  s.foot = Vec2d(0.0, 0.0);
  s.pod_radius_m = 0.0;
  return s;
}

/// splitmix64: the same sequence on every platform.
struct Random {
  uint64_t state;
  double uniform() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
  }
  double in(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

}  // namespace

TEST_GROUP(ContactBounds){};

// The regression geometry: the strand on the shin's front (engaged first) and
// the toe sphere engaged with a contact direction turned round toward the
// shin's normal, the two making a wedge of opening beta. Swept from 90 deg
// down to 0: never a force above 2 x the law's, never a NaN; below 30 deg one
// contact (the shin), and the toe lets go.
TEST(ContactBounds, PinchBetweenShinAndToeNeverExceedsTheBound) {
  const LegSurfaces s = vertical_shin();
  const Vec2d shin_normal(1.0, 0.0);
  double unguarded_N_at_1deg = 0.0;
  int pinches = 0, corners = 0;
  for (int tenth_deg = 900; tenth_deg >= 0; tenth_deg -= 5) {
    const double beta = tenth_deg * 0.1 * kPi / 180.0;
    const Vec2d toe_direction = rotated(shin_normal, kPi - beta);  // normals pi - beta apart
    // Inside the shin capsule and 8 mm deep in the toe along its direction:
    // either surface alone would hold it on itself.
    const Vec2d rest = s.foot + 0.012 * toe_direction;
    for (int shin_first = 0; shin_first < 2; ++shin_first) {
      CordLegMemory m;
      m.engaged[kLowerLinkSurface] = true;
      m.side[kLowerLinkSurface] = 1.0;
      m.engaged[kToeSurface] = true;
      m.direction[kToeSurface] = toe_direction;
      m.centre[kToeSurface] = s.foot;                                // not moved: no turn this step
      m.engaged_order[kLowerLinkSurface] = shin_first ? 1u : 2u;
      m.engaged_order[kToeSurface] = shin_first ? 2u : 1u;
      m.engagements = 2;
      m.contact_point = Vec2d(0.013, 0.01);  // held on the shin's surface
      const CordContact c = cord_leg_contact(rest, s, linear_law(), kStep_s, m);
      const StepCheck k = check_step(rest, s, c);
      CHECK(c.touching);
      CHECK(k.finite);
      CHECK(k.bounded);
      CHECK(k.balanced);
      CHECK(k.on_surface);
      CHECK(k.never_capped);
      if (beta < kPinchOpeningMin_rad - 1e-12) {
        ++pinches;
        LONGS_EQUAL(1, k.active);
        // The one engaged first holds it; the other has let go.
        const int first = shin_first ? kLowerLinkSurface : kToeSurface;
        const int second = shin_first ? kToeSurface : kLowerLinkSurface;
        CHECK(c.features[static_cast<size_t>(first)].active);
        CHECK_FALSE(m.engaged[static_cast<size_t>(second)]);
      } else if (k.active == 2) {
        ++corners;
      }
    }
    if (tenth_deg == 10) {
      // What the bare corner of the two planes would have asked of them.
      HalfPlane planes[2];
      planes[0].normal = shin_normal;
      planes[0].offset = s.lower_radius_m;
      planes[1].normal = toe_direction;
      planes[1].offset = s.toe_radius_m;
      Vec2d p;
      double w[2];
      if (project_onto_half_planes(rest, planes, 2, p, w)) unguarded_N_at_1deg = kStiffness_Npm * std::max(w[0], w[1]);
    }
  }
  std::printf("\n  pinch sweep 90 -> 0 deg: %d pinches resolved as one contact, %d corners; the bare corner at 1 deg "
              "would put %.3g N on one surface (law force there %.3g N)\n",
              pinches, corners, unguarded_N_at_1deg, kStiffness_Npm * 0.008);
  CHECK(pinches > 0);
}

// A genuine knee crook (links at 100 and 45 deg, both above the pinch limit):
// held at the corner of the two surfaces, the point the closed form gives,
// each link pushing along its own normal with its sine-rule share, the sum the
// law's force along p - c.
TEST(ContactBounds, KneeCrookIsACornerWithTheSineRuleSplit) {
  for (double interior_deg : {100.0, 45.0}) {
    const double alpha = interior_deg * kPi / 180.0;
    LegSurfaces s;
    s.knee = Vec2d(0.0, 0.2);
    s.foot = s.knee + kLink_m * Vec2d(0.0, -1.0);
    const Vec2d to_hip = rotated(Vec2d(0.0, -1.0), -alpha);  // the upper link alpha from the lower
    s.hip = s.knee + kLink_m * to_hip;
    s.pod_radius_m = 0.0;
    const Vec2d bisector = (to_hip + Vec2d(0.0, -1.0)).normalized();
    Vec2d n_upper(-to_hip.y(), to_hip.x());
    Vec2d n_lower(1.0, 0.0);
    if (n_upper.dot(bisector) < 0.0) n_upper = -n_upper;
    if (n_lower.dot(bisector) < 0.0) n_lower = -n_lower;
    Eigen::Matrix2d lines;
    lines.row(0) = n_upper.transpose();
    lines.row(1) = n_lower.transpose();
    const Vec2d corner =
        lines.inverse() * Vec2d(n_upper.dot(s.knee) + s.upper_radius_m, n_lower.dot(s.knee) + s.lower_radius_m);
    // Both engaged toward the crook, the cord held at the corner, its rest 1 cm from the knee on the bisector.
    const Vec2d rest = s.knee + 0.01 * bisector;
    CordLegMemory m;
    const Vec2d upper_axis_normal = Vec2d(-(s.knee - s.hip).normalized().y(), (s.knee - s.hip).normalized().x());
    const Vec2d lower_axis_normal = Vec2d(-(s.foot - s.knee).normalized().y(), (s.foot - s.knee).normalized().x());
    m.engaged[kUpperLinkSurface] = m.engaged[kLowerLinkSurface] = true;
    m.side[kUpperLinkSurface] = upper_axis_normal.dot(n_upper) > 0.0 ? 1.0 : -1.0;
    m.side[kLowerLinkSurface] = lower_axis_normal.dot(n_lower) > 0.0 ? 1.0 : -1.0;
    m.engaged_order[kUpperLinkSurface] = 1;
    m.engaged_order[kLowerLinkSurface] = 2;
    m.engagements = 2;
    m.contact_point = corner;
    const CordContact c = cord_leg_contact(rest, s, linear_law(), kStep_s, m);
    const StepCheck k = check_step(rest, s, c);
    CHECK(k.finite && k.bounded && k.balanced && k.on_surface && k.never_capped);
    LONGS_EQUAL(2, k.active);
    CHECK((c.contact_point - corner).norm() < 1e-12);
    const double law_N = kStiffness_Npm * (corner - rest).norm();
    const Vec2d u = (corner - rest).normalized();  // the surfaces' total push on the cord
    const double phi = angle_between(n_upper, n_lower);
    const double upper_N = law_N * std::sin(angle_between(u, n_lower)) / std::sin(phi);
    const double lower_N = law_N * std::sin(angle_between(u, n_upper)) / std::sin(phi);
    CHECK((c.features[kUpperLinkSurface].force_N + upper_N * n_upper).norm() < 1e-9);
    CHECK((c.features[kLowerLinkSurface].force_N + lower_N * n_lower).norm() < 1e-9);
    CHECK(std::max(upper_N, lower_N) <= law_N / std::sin(alpha) + 1e-12);
    std::printf("\n  crook %.0f deg: law %.4f N, upper %.4f N, lower %.4f N (bound %.4f N)", interior_deg, law_N, upper_N,
                lower_N, 2.0 * law_N);
  }
  std::printf("\n");
}

// The toe's contact direction turns per step by at most how far the toe moved
// divided by its radius, even when the cord's rest asks for a 37 deg turn.
TEST(ContactBounds, SphereDirectionTurnsAtMostBySlideOverRadius) {
  for (double moved_m : {0.0, 1e-4, 1e-3, 4e-3}) {
    LegSurfaces s = vertical_shin();
    const Vec2d shift(0.0, moved_m);
    s.hip += shift;
    s.knee += shift;
    s.foot += shift;
    CordLegMemory m;
    m.engaged[kToeSurface] = true;
    m.direction[kToeSurface] = Vec2d(0.0, -1.0);  // under the toe
    m.centre[kToeSurface] = Vec2d::Zero();        // where the toe was at the last step
    m.engaged_order[kToeSurface] = m.engagements = 1;
    m.contact_point = Vec2d(0.0, -s.toe_radius_m);
    const Vec2d rest(0.015, -0.005);  // beside the toe: a frictionless cord would slide 37 deg and more round
    const Vec2d before = m.direction[kToeSurface];
    const CordContact c = cord_leg_contact(rest, s, linear_law(), kStep_s, m);
    const double turned = angle_between(before, m.direction[kToeSurface]);
    DOUBLES_EQUAL(moved_m / s.toe_radius_m, turned, 1e-12);  // the full allowance, never more
    CHECK(check_step(rest, s, c).finite);
  }
}

// Random leg poses (knee interior 5..180 deg), cord points round the leg, 60
// steps of random motion each, and now and then a corrupted memory (a surface
// engaged on a random side, a sphere with a random direction) to provoke
// pinches: finite forces, the bound, the equilibrium, the point on its surface,
// the sphere turn bound, at every step.
TEST(ContactBounds, RandomPosesAndHistoriesKeepEveryBound) {
  Random rng{20240611};
  int steps = 0, touching = 0, corners = 0, corrupted = 0;
  double worst_ratio = 0.0;
  bool finite = true, bounded = true, balanced = true, on_surface = true, never_capped = true, turn_ok = true;
  for (int trial = 0; trial < 400; ++trial) {
    double upper_angle = rng.in(-kPi, kPi);
    double interior = rng.in(5.0, 180.0) * kPi / 180.0;
    Vec2d hip(rng.in(-0.05, 0.05), rng.in(-0.05, 0.05));
    auto surfaces = [&]() {
      LegSurfaces s;
      s.hip = hip;
      const Vec2d a(std::cos(upper_angle), std::sin(upper_angle));
      s.knee = hip + kLink_m * a;
      s.foot = s.knee + kLink_m * rotated(-a, interior);
      return s;
    };
    LegSurfaces s = surfaces();
    const double t = rng.uniform();
    const Vec2d on_leg = t < 0.5 ? Vec2d(s.hip + 2.0 * t * (s.knee - s.hip)) : Vec2d(s.knee + (2.0 * t - 1.0) * (s.foot - s.knee));
    const Vec2d rest = on_leg + Vec2d(rng.in(-0.08, 0.08), rng.in(-0.08, 0.08));
    CordLegMemory m;
    for (int k = 0; k < 60; ++k) {
      hip += Vec2d(rng.in(-0.002, 0.002), rng.in(-0.002, 0.002));
      upper_angle += rng.in(-0.02, 0.02);
      interior = std::clamp(interior + rng.in(-0.02, 0.02), 0.05, kPi);
      s = surfaces();
      bool corrupt = rng.uniform() < 0.05;
      if (corrupt) {
        const int f = static_cast<int>(rng.uniform() * kLegFeatureCount) % kLegFeatureCount;
        const size_t i = static_cast<size_t>(f);
        m.engaged[i] = true;
        m.engaged_order[i] = ++m.engagements;
        m.side[i] = rng.uniform() < 0.5 ? -1.0 : 1.0;
        m.direction[i] = rotated(Vec2d::UnitX(), rng.in(-kPi, kPi));
        m.centre[i] = f == kHipPodSurface ? s.hip : (f == kKneeSurface ? s.knee : s.foot);
        if (!m.any_engaged()) m.contact_point = rest;
        ++corrupted;
      }
      const std::array<Vec2d, kLegFeatureCount> before = m.direction;
      const std::array<uint32_t, kLegFeatureCount> order = m.engaged_order;
      const std::array<bool, kLegFeatureCount> was = m.engaged;
      const Vec2d centres[kLegFeatureCount] = {s.hip, s.hip, s.knee, s.knee, s.foot};
      const std::array<Vec2d, kLegFeatureCount> last_centre = m.centre;
      const CordContact c = cord_leg_contact(rest, s, linear_law(), kStep_s, m);
      const StepCheck chk = check_step(rest, s, c);
      ++steps;
      touching += c.touching ? 1 : 0;
      corners += chk.active >= 2 ? 1 : 0;
      finite = finite && chk.finite;
      bounded = bounded && chk.bounded;
      balanced = balanced && chk.balanced;
      on_surface = on_surface && chk.on_surface;
      never_capped = never_capped && chk.never_capped;
      worst_ratio = std::max(worst_ratio, chk.worst_ratio);
      for (int f : {kHipPodSurface, kKneeSurface, kToeSurface}) {
        const size_t i = static_cast<size_t>(f);
        if (!was[i] || !m.engaged[i] || order[i] != m.engaged_order[i]) continue;  // not one continuing engagement
        const double radius = f == kHipPodSurface ? s.pod_radius_m : (f == kKneeSurface ? s.upper_radius_m : s.toe_radius_m);
        const double allowed = (centres[i] - last_centre[i]).norm() / radius;
        turn_ok = turn_ok && angle_between(before[i], m.direction[i]) <= allowed + 1e-9;
      }
    }
  }
  std::printf("\n  random: %d steps, %d touching, %d corners, %d corrupted memories; largest feature force %.4f x the "
              "law's (bound %.1f)\n",
              steps, touching, corners, corrupted, worst_ratio, kFeatureForceFactor);
  CHECK(finite);
  CHECK(bounded);
  CHECK(balanced);
  CHECK(on_surface);
  CHECK(never_capped);
  CHECK(turn_ok);
  CHECK(touching > 1000);
  CHECK(corners > 10);
}
