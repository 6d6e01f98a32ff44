// Contact geometry: a link pushed into a cord, by moving the held torso by
// hand. Facts checked: the force is normal to the link with the law's
// magnitude; J^T F is the virtual work of the cord's potential energy
// (finite differences of E(q), the envelope of a frictionless contact);
// the cord never tunnels; it slides off past the foot; the toe and the torso
// front meet cords too.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "obstacle_rig.hpp"
#include "sim_obstacles/cord_contact.hpp"
#include "sim_obstacles/obstacle_field.hpp"
#include "sim_obstacles/scripted_force.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;
using rig::Rig;

namespace {

constexpr double kShinRadius_m = 0.013;   // Spirit-40 URDF lower link cylinder
constexpr double kUpperRadius_m = 0.0275;  // half the URDF upper link box's 0.055 m
constexpr double kBungee_Npm = 250.0;

/// A bungee in front of the FL shin's middle, `gap` clear of its surface.
struct ShinSetup {
  Rig r;
  Vec2d along, front, rest;
  double length_m = 0.0;
  explicit ShinSetup(double gap_m) {
    rig::frame(r.knee(), r.foot(), along, front);
    length_m = (r.foot() - r.knee()).norm();
    rest = r.knee() + 0.5 * length_m * along + (kShinRadius_m + gap_m) * front;
  }
};

/// Moves the torso (and so the legs) by `by` in `steps` equal plant steps, asking the field each step.
ExternalLoadSet push(Rig& r, ExternalLoads& field, const Vec2d& by, int steps) {
  const Vec2d start = r.plant.body_position();
  ExternalLoadSet last;
  for (int k = 1; k <= steps; ++k) {
    r.move_body(start + (static_cast<double>(k) / steps) * by);
    last = r.ask(field);
  }
  return last;
}

/// Energy stored in a linear cord (bungee below 8 cm), from the force on a leg.
double linear_energy_J(const Vec2d& force_N) { return force_N.squaredNorm() / (2.0 * kBungee_Npm); }

/// Finite-difference generalised force -dE/dq on leg 0, from copies of the field.
Vec2d virtual_work_torque(Rig& r, const ObstacleField& field) {
  const Vec2d q0 = r.plant.leg_state(0).q;
  const double h = 1e-6;
  Vec2d tau;
  for (int j = 0; j < 2; ++j) {
    double e[2];
    for (int s = 0; s < 2; ++s) {
      ObstacleField copy = field;
      Vec2d q = q0;
      q(j) += s == 0 ? h : -h;
      r.plant.set_leg(0, q, Vec2d::Zero());
      const ExternalLoadSet out = r.ask(copy);
      e[s] = linear_energy_J(out.leg_force_N[0]);
    }
    tau(j) = -(e[0] - e[1]) / (2.0 * h);
  }
  r.plant.set_leg(0, q0, Vec2d::Zero());
  return tau;
}

}  // namespace

TEST_GROUP(CordContact){};

TEST(CordContact, ShinPushedIntoACordGetsTheLawsForceNormalToIt) {
  ShinSetup s(0.005);
  ObstacleField field({rig::cord_at(ObstacleType::kBungee, s.rest)}, ObstacleFieldConfig{});
  // Free until the surface reaches the cord.
  ExternalLoadSet out = push(s.r, field, 0.004 * s.front, 8);
  CHECK(out.leg_force_N[0].norm() == 0.0);
  // 3 cm of deflection: 7.5 N against the push, normal to the shin.
  out = push(s.r, field, 0.031 * s.front, 62);
  const Vec2d f = out.leg_force_N[0];
  DOUBLES_EQUAL(kBungee_Npm * 0.030, f.norm(), 1e-9);
  DOUBLES_EQUAL(-1.0, f.normalized().dot(s.front), 1e-12);
  DOUBLES_EQUAL(0.0, f.dot(s.along), 1e-9);
  LONGS_EQUAL(2, out.links_touched[0]);  // lower link only
  // Each leg meets its own copy: FR (same x, same angles) feels the same; the rear legs nothing.
  CHECK((out.leg_force_N[2] - f).norm() < 1e-12);
  CHECK(out.leg_force_N[1].norm() == 0.0 && out.leg_force_N[3].norm() == 0.0);
  std::printf("\n  shin 3 cm into a bungee: force (%.4f, %.4f) N, |F| %.4f N, tau (%.4f, %.4f) N m\n", f.x(), f.y(),
              f.norm(), out.leg_torque_Nm[0].x(), out.leg_torque_Nm[0].y());
}

TEST(CordContact, JointTorqueIsTheVirtualWorkOfTheCord) {
  // Lower link.
  {
    ShinSetup s(0.002);
    ObstacleField field({rig::cord_at(ObstacleType::kBungee, s.rest)}, ObstacleFieldConfig{});
    const ExternalLoadSet out = push(s.r, field, 0.025 * s.front, 50);
    const Vec2d fd = virtual_work_torque(s.r, field);
    CHECK(out.leg_torque_Nm[0].norm() > 0.5);
    CHECK((out.leg_torque_Nm[0] - fd).norm() < 1e-5 * out.leg_torque_Nm[0].norm() + 1e-7);
    std::printf("\n  lower link: J^T F (%.6f, %.6f), -dE/dq (%.6f, %.6f) N m", out.leg_torque_Nm[0].x(),
                out.leg_torque_Nm[0].y(), fd.x(), fd.y());
  }
  // Upper link: the knee torque is zero (the force acts above the knee).
  {
    Rig r;
    Vec2d along, front;
    rig::frame(r.hip(), r.knee(), along, front);
    const Vec2d rest = r.hip() + 0.6 * 0.206 * along + (kUpperRadius_m + 0.002) * front;
    ObstacleField field({rig::cord_at(ObstacleType::kBungee, rest)}, ObstacleFieldConfig{});
    const ExternalLoadSet out = push(r, field, 0.02 * front, 40);
    const Vec2d fd = virtual_work_torque(r, field);
    LONGS_EQUAL(1, out.links_touched[0]);
    DOUBLES_EQUAL(0.0, out.leg_torque_Nm[0].y(), 1e-12);
    CHECK((out.leg_torque_Nm[0] - fd).norm() < 1e-5 * out.leg_torque_Nm[0].norm() + 1e-7);
    std::printf("\n  upper link: J^T F (%.6f, %.6f), -dE/dq (%.6f, %.6f) N m\n", out.leg_torque_Nm[0].x(),
                out.leg_torque_Nm[0].y(), fd.x(), fd.y());
  }
}

// A cord in the crook of the knee: both links hold it at the corner of their
// surfaces (the upper link 0.0275 m thick each side, the lower 0.013 m); each
// gets its share, and J^T F is still the virtual work.
TEST(CordContact, CordInTheCrookOfTheKneeIsHeldByBothLinks) {
  Rig r;
  const Vec2d to_hip = (r.hip() - r.knee()).normalized();
  const Vec2d to_foot = (r.foot() - r.knee()).normalized();
  const Vec2d bisector = (to_hip + to_foot).normalized();  // into the concave side
  const Vec2d rest = r.knee() + 0.06 * bisector;           // 43 mm from either centreline: free
  ObstacleField field({rig::cord_at(ObstacleType::kBungee, rest)}, ObstacleFieldConfig{});
  CHECK(r.ask(field).leg_force_N[0].norm() == 0.0);
  const ExternalLoadSet out = push(r, field, 0.05 * bisector, 100);  // the upper link meets it first, then the lower
  LONGS_EQUAL(3, out.links_touched[0]);
  // The corner: the point kUpperRadius_m off the upper centreline and
  // kShinRadius_m off the lower one, on the concave side.
  const Vec2d knee_now = r.knee();
  Vec2d n_upper(-to_hip.y(), to_hip.x());
  Vec2d n_lower(-to_foot.y(), to_foot.x());
  if (n_upper.dot(bisector) < 0.0) n_upper = -n_upper;
  if (n_lower.dot(bisector) < 0.0) n_lower = -n_lower;
  Mat2d lines;
  lines.row(0) = n_upper.transpose();
  lines.row(1) = n_lower.transpose();
  const Vec2d corner =
      lines.inverse() * Vec2d(n_upper.dot(knee_now) + kUpperRadius_m, n_lower.dot(knee_now) + kShinRadius_m);
  DOUBLES_EQUAL(kBungee_Npm * (corner - rest).norm(), out.leg_force_N[0].norm(), 1e-9);
  DOUBLES_EQUAL(1.0, out.leg_force_N[0].normalized().dot((rest - corner).normalized()), 1e-9);
  const Vec2d fd = virtual_work_torque(r, field);
  CHECK((out.leg_torque_Nm[0] - fd).norm() < 1e-5 * out.leg_torque_Nm[0].norm() + 1e-7);
  std::printf("\n  crook: |F| %.4f N, J^T F (%.6f, %.6f), -dE/dq (%.6f, %.6f) N m\n", out.leg_force_N[0].norm(),
              out.leg_torque_Nm[0].x(), out.leg_torque_Nm[0].y(), fd.x(), fd.y());
}

// Pushed 6 cm past the rest point (the centreline far beyond it): the force
// keeps its direction and grows with the deflection at every step.
TEST(CordContact, CordDoesNotTunnelThroughTheLink) {
  ShinSetup s(0.002);
  ObstacleField field({rig::cord_at(ObstacleType::kBungee, s.rest)}, ObstacleFieldConfig{});
  push(s.r, field, 0.002 * s.front, 4);
  double previous_N = 0.0;
  bool direction_kept = true;
  bool grows = true;
  const int steps = 300;  // 0.5 mm per step: 0.15 m
  const Vec2d start = s.r.plant.body_position();
  Vec2d f;
  for (int k = 1; k <= steps; ++k) {
    s.r.move_body(start + k * 0.0005 * s.front);
    f = s.r.ask(field).leg_force_N[0];
    direction_kept = direction_kept && f.normalized().dot(s.front) < -1.0 + 1e-12;
    grows = grows && f.norm() > previous_N;
    previous_N = f.norm();
  }
  CHECK(direction_kept);
  CHECK(grows);
  // Deflection 0.15 m: 20 + 70 x 0.07 = 24.9 N.
  DOUBLES_EQUAL(24.9, f.norm(), 1e-6);
}

// With the cord 5 cm deflected, the leg retracts along its own axis: the cord
// slides down the shin (same force, still normal), then comes off past the
// foot and is free; going back, the leg passes it without catching it again
// (it is now behind the shin, 3.7 cm clear).
TEST(CordContact, SlidingOffPastTheFootReleasesIt) {
  ShinSetup s(0.002);
  ObstacleField field({rig::cord_at(ObstacleType::kBungee, s.rest)}, ObstacleFieldConfig{});
  push(s.r, field, 0.052 * s.front, 104);
  const Vec2d loaded = s.r.plant.body_position();
  bool normal_while_on_shin = true;
  double released_after_m = -1.0;
  for (int k = 1; k <= 400; ++k) {  // 0.5 mm per step along -along: 0.2 m
    const double moved = 0.0005 * k;
    s.r.move_body(loaded - moved * s.along);
    const Vec2d f = s.r.ask(field).leg_force_N[0];
    if (f.norm() == 0.0) {
      if (released_after_m < 0.0) released_after_m = moved;
      continue;
    }
    CHECK(released_after_m < 0.0);  // once off, it stays off
    // On the shin proper (contact point more than 2 cm above the foot): unchanged force, normal.
    if (moved < 0.5 * s.length_m - 0.02) {
      normal_while_on_shin = normal_while_on_shin && std::fabs(f.dot(s.along)) < 1e-9 &&
                             std::fabs(f.norm() - kBungee_Npm * 0.05) < 1e-9;
    }
  }
  CHECK(normal_while_on_shin);
  std::printf("\n  slide-off: released after the leg moved %.4f m along itself (foot end at %.4f m)\n",
              released_after_m, 0.5 * s.length_m);
  CHECK(released_after_m > 0.5 * s.length_m - 0.02);
  CHECK(released_after_m < 0.5 * s.length_m + 0.03);
  // Back down the same way: the cord is behind the shin now, and not caught.
  const Vec2d end = s.r.plant.body_position();
  for (int k = 1; k <= 400; ++k) {
    s.r.move_body(end + (0.0005 * k) * s.along);
    CHECK(s.r.ask(field).leg_force_N[0].norm() == 0.0);
  }
}

// The toe sphere (0.02 m) met head-on: force along the approach, at the foot.
TEST(CordContact, ToeMeetsACordHeadOn) {
  Rig r;
  const Vec2d rest = r.foot() + Vec2d(0.025, 0.0);
  ObstacleField field({rig::cord_at(ObstacleType::kBungee, rest)}, ObstacleFieldConfig{});
  const ExternalLoadSet out = push(r, field, Vec2d(0.015, 0.0), 30);  // 1 cm into the toe
  const Vec2d f = out.leg_force_N[0];
  DOUBLES_EQUAL(-kBungee_Npm * 0.010, f.x(), 1e-9);
  DOUBLES_EQUAL(0.0, f.y(), 1e-9);
  const Vec2d expected = r.plant.leg(0).foot_jacobian(r.plant.leg_state(0).q).transpose() * f;
  CHECK((out.leg_torque_Nm[0] - expected).norm() < 1e-12);
}

// The torso's front face (URDF box 0.335 x 0.104 m) meets a cord at its height,
// and lets it go when the torso rises above it. The hip pods stand out in
// front of the face (0.2263 + 0.055 m against 0.1675 m) and would take the cord
// first: they are left out here (the pods have their own test).
TEST(CordContact, TorsoFrontMeetsACordAndItSlidesOffUnder) {
  Rig r(Vec2d(-1.5, 2.5));  // legs folded up above the hips, out of the way
  const Vec2d rest = r.body0 + Vec2d(0.1675 + 0.01, 0.0);
  ObstacleFieldConfig config;
  config.geometry.hip_pods = false;
  ObstacleField field({rig::cord_at(ObstacleType::kBungee, rest)}, config);
  ExternalLoadSet out = push(r, field, Vec2d(0.03, 0.0), 60);  // 2 cm into the front face
  DOUBLES_EQUAL(-kBungee_Npm * 0.02, out.torso_force_N.x(), 1e-9);
  DOUBLES_EQUAL(0.0, out.torso_force_N.y(), 0.0);
  for (int i = 0; i < kLegCount; ++i) CHECK(out.leg_force_N[static_cast<size_t>(i)].norm() == 0.0);
  out = push(r, field, Vec2d(0.0, 0.06), 120);  // the bottom edge (0.052 m below the centre) passes above the cord
  DOUBLES_EQUAL(0.0, out.torso_force_N.norm(), 0.0);
}

TEST_GROUP(HalfPlanes){};

// The corner of two surfaces: p on both, and p - c = w1 n1 + w2 n2 with w >= 0.
TEST(HalfPlanes, ProjectionOntoACorner) {
  HalfPlane planes[2];
  planes[0].normal = Vec2d(1.0, 0.0);
  planes[0].offset = 1.0;  // x >= 1
  planes[1].normal = Vec2d(0.0, 1.0);
  planes[1].offset = 2.0;  // z >= 2
  Vec2d p;
  double w[2];
  CHECK(project_onto_half_planes(Vec2d(0.0, 0.0), planes, 2, p, w));
  DOUBLES_EQUAL(1.0, p.x(), 1e-12);
  DOUBLES_EQUAL(2.0, p.y(), 1e-12);
  DOUBLES_EQUAL(1.0, w[0], 1e-12);
  DOUBLES_EQUAL(2.0, w[1], 1e-12);
  CHECK(project_onto_half_planes(Vec2d(5.0, 0.0), planes, 2, p, w));  // one plane only
  DOUBLES_EQUAL(5.0, p.x(), 1e-12);
  DOUBLES_EQUAL(0.0, w[0], 0.0);
  CHECK_FALSE(project_onto_half_planes(Vec2d(5.0, 5.0), planes, 2, p, w));
}

TEST_GROUP(ScriptedForces){};

TEST(ScriptedForces, TimeTableIsPiecewiseLinearAndGivesJTransposeF) {
  Rig r;
  const Vec3<double> mid(0.103, 0.0, 0.0);
  ScriptedForce force(0, 1, mid, {{0.0, Vec2d(0.0, 0.0)}, {0.01, Vec2d(-10.0, 4.0)}, {0.02, Vec2d(-10.0, 4.0)}});
  r.step = static_cast<int64_t>(std::llround(0.005 / r.plant.config().step_s));  // 5 ms: half way up the ramp
  ExternalLoadSet out = r.ask(force);
  CHECK((out.leg_force_N[0] - Vec2d(-5.0, 2.0)).norm() < 1e-12);
  const Mat2d jac = r.plant.leg(0).point_jacobian(r.plant.leg_state(0).q, 1, mid);
  CHECK((out.leg_torque_Nm[0] - jac.transpose() * Vec2d(-5.0, 2.0)).norm() < 1e-12);
  LONGS_EQUAL(2, out.links_touched[0]);
  r.step = 1000;  // past the end: held
  out = r.ask(force);
  CHECK((out.leg_force_N[0] - Vec2d(-10.0, 4.0)).norm() < 1e-12);
  CHECK_THROWS(std::invalid_argument, ScriptedForce(4, 0, mid, {}));
  CHECK_THROWS(std::invalid_argument, ScriptedForce(0, 1, mid, {{1.0, Vec2d::Zero()}, {0.5, Vec2d::Zero()}}));
}

TEST(ScriptedForces, PositionTableFollowsThePoint) {
  Rig r;
  const Vec3<double> foot(0.206, 0.0, 0.0);
  const double x0 = r.foot().x();
  ScriptedForce force(0, 1, foot, {{x0, Vec2d(0.0, 0.0)}, {x0 + 0.1, Vec2d(-20.0, 0.0)}},
                      ScriptedForce::Key::kPointWorldX);
  r.move_body(r.body0 + Vec2d(0.025, 0.0));
  const ExternalLoadSet out = r.ask(force);
  DOUBLES_EQUAL(-5.0, out.leg_force_N[0].x(), 1e-9);
}
