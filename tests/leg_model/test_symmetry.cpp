// PlanarVsSpirit3 and Symmetry: relations between legs that follow from
// geometry alone.
#include "leg_test_support.hpp"

#include <CppUTest/TestHarness.h>

using namespace legtest;

namespace {

struct Terms3 {
  Eigen::Matrix3d mass;
  Eigen::Vector3d gravity, coriolis, coriolis_transpose, foot;
};

Terms3 terms(const Spirit& m, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  Spirit::Dynamics d;
  m.dynamics(q, qd, d);
  return {d.mass, d.gravity, d.coriolis, d.coriolis_transpose, m.foot_position(q)};
}

}  // namespace

// The planar leg built from the sagittal part of a spirit3 parameter set is
// that spirit3 leg with ab/ad locked at zero: with q_abad = qd_abad = 0 the
// ab/ad frame is the base frame, the lateral offsets only move COMs along y
// (the hip and knee axes), and the hip/knee rows of the equations are the
// planar ones. Values are rounding-equal (bound 1e-14 on entries <= ~2).
TEST_GROUP(PlanarVsSpirit3){};

TEST(PlanarVsSpirit3, SagittalBlockEqualsPlanar) {
  std::mt19937 rng(kSeed + 30);
  for (Corner c : kCorners) {
    const Spirit s = make_spirit(c);
    Planar p;
    CHECK_TRUE(p.set_params(untangle::sagittal_leg_params(untangle::spirit40_leg_params<double>(c))) ==
               untangle::ParamStatus::kOk);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d q2 = random_q(p, rng, 1.0);
      const Eigen::Vector2d qd2 = random_qd<Planar>(rng, 15.0);
      const Eigen::Vector3d q3(0.0, q2(0), q2(1));
      const Eigen::Vector3d qd3(0.0, qd2(0), qd2(1));
      const Terms3 t = terms(s, q3, qd3);
      Planar::Dynamics d;
      p.dynamics(q2, qd2, d);
      LEGTEST_NEAR(d.mass, Eigen::Matrix2d(t.mass.block<2, 2>(1, 1)), 1e-14);
      LEGTEST_NEAR(d.gravity, Eigen::Vector2d(t.gravity.tail<2>()), 1e-14);
      LEGTEST_NEAR(d.coriolis, Eigen::Vector2d(t.coriolis.tail<2>()), 1e-13);
      LEGTEST_NEAR(d.coriolis_transpose, Eigen::Vector2d(t.coriolis_transpose.tail<2>()), 1e-13);
      // Positions ~0.5 m, a few roundings of 5.6e-17 each: 1e-14.
      LEGTEST_NEAR(Eigen::Vector2d(t.foot.x(), t.foot.z()), p.foot_position(q2), 1e-14);
      LEGTEST_NEAR(Eigen::Vector2d(s.knee_position(q3).x(), s.knee_position(q3).z()), p.knee_position(q2), 1e-14);
      // Potential energies differ only by the constant pod term (its COM does
      // not move when ab/ad is locked): compare differences between two poses.
      const Eigen::Vector2d q2b = random_q(p, rng);
      const double dv_planar = p.potential_energy(q2) - p.potential_energy(q2b);
      const double dv_spirit = s.potential_energy(q3) - s.potential_energy(Eigen::Vector3d(0.0, q2b(0), q2b(1)));
      DOUBLES_EQUAL(dv_spirit, dv_planar, 1e-13);
    }
  }
}

TEST_GROUP(Symmetry){};

// Left/right mirror. Let P = diag(1, -1, 1) (reflection y -> -y, the robot's
// sagittal plane). The right leg's parameters are the left's reflected:
// every origin and COM has y negated, axes (pseudovectors) and diagonal
// inertias are unchanged. A reflection conjugates rotations: P Rx(a) P =
// Rx(-a) and P Ry(b) P = Ry(b). So the right leg at q_R = S q with
// S = diag(-1, 1, 1) is exactly the mirror image of the left leg at q:
//   p_R(S q) = P p_L(q) for every body point.
// Kinetic energy is invariant under reflection, T_R(S q, S qd) = T_L(q, qd),
// hence M_R(S q) = S M_L(q) S, C_R(Sq,Sqd) S qd = S C_L(q,qd) qd, and the same
// for C^T qd. Potential: V_R(S q; g) = -sum m g . P p_L = V_L(q; P g), so
// G_R(S q; g) = S G_L(q; P g): for the nominal g = (0, 0, -9.81) = P g
// G_R = S G_L, and with a lateral gravity component the left leg must see
// gravity with y mirrored.
TEST(Symmetry, LeftRightMirror) {
  std::mt19937 rng(kSeed + 31);
  const Eigen::Matrix3d S = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  const Eigen::Matrix3d P = Eigen::Vector3d(1, -1, 1).asDiagonal();
  const std::pair<Corner, Corner> pairs[2] = {{Corner::kFrontLeft, Corner::kFrontRight},
                                              {Corner::kBackLeft, Corner::kBackRight}};
  std::normal_distribution<double> nd(0.0, 1.0);
  for (const auto& pr : pairs) {
    Spirit left = make_spirit(pr.first);
    Spirit right = make_spirit(pr.second);
    for (int i = 0; i < 200; ++i) {
      if (i >= 100) {  // arbitrary IMU gravity: right sees g, left sees P g
        const Eigen::Vector3d g = Eigen::Vector3d(nd(rng), nd(rng), nd(rng)).normalized() * 9.81;
        right.set_gravity(g);
        left.set_gravity(P * g);
      }
      const Eigen::Vector3d q = random_q(left, rng);
      const Eigen::Vector3d qd = random_qd<Spirit>(rng, 15.0);
      const Terms3 l = terms(left, q, qd);
      const Terms3 r = terms(right, S * q, S * qd);
      LEGTEST_NEAR(Eigen::Matrix3d(S * l.mass * S), r.mass, 1e-15);
      LEGTEST_NEAR(Eigen::Vector3d(S * l.gravity), r.gravity, 1e-14);
      LEGTEST_NEAR(Eigen::Vector3d(S * l.coriolis), r.coriolis, 1e-13);
      LEGTEST_NEAR(Eigen::Vector3d(S * l.coriolis_transpose), r.coriolis_transpose, 1e-13);
      LEGTEST_NEAR(Eigen::Vector3d(P * l.foot), r.foot, 1e-15);
      // Jacobians: J_R(S q) = P J_L(q) S.
      LEGTEST_NEAR(Eigen::Matrix3d(P * left.foot_jacobian(q) * S), right.foot_jacobian(S * q), 1e-15);
    }
  }
}

// Sanity of the mirror relation itself: without the S (same q for both legs,
// ab/ad not negated) the legs differ, so the test above is not vacuous.
TEST(Symmetry, MirrorNeedsAbadNegated) {
  const Spirit left = make_spirit(Corner::kFrontLeft);
  const Spirit right = make_spirit(Corner::kFrontRight);
  const Eigen::Vector3d q(0.4, 0.8, 1.3);
  CHECK_TRUE(max_abs_diff(left.gravity(q), right.gravity(q)) > 0.1);
  CHECK_TRUE(max_abs_diff(left.mass_matrix(q), right.mass_matrix(q)) > 1e-3);
}

// Front/back: FL and BL (and FR and BR) are mounted at body x +-0.2263 and
// are otherwise identical; a translation of a fixed base changes nothing in
// M, G (uniform gravity) or C, so they agree for the same q (taken inside both
// legs' hip limits). The feet differ by exactly the mount offset.
TEST(Symmetry, FrontBackIdentical) {
  std::mt19937 rng(kSeed + 32);
  std::uniform_real_distribution<double> abad(-0.707, 0.707);
  std::uniform_real_distribution<double> hip(-1.57, 1.57);
  std::uniform_real_distribution<double> knee(0.0, 3.14);
  const std::pair<Corner, Corner> pairs[2] = {{Corner::kFrontLeft, Corner::kBackLeft},
                                              {Corner::kFrontRight, Corner::kBackRight}};
  for (const auto& pr : pairs) {
    const Spirit front = make_spirit(pr.first);
    const Spirit back = make_spirit(pr.second);
    const Planar pfront = make_planar(pr.first);
    const Planar pback = make_planar(pr.second);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d q(abad(rng), hip(rng), knee(rng));
      const Eigen::Vector3d qd = random_qd<Spirit>(rng, 15.0);
      const Terms3 f = terms(front, q, qd);
      const Terms3 b = terms(back, q, qd);
      LEGTEST_NEAR(f.mass, b.mass, 1e-15);
      LEGTEST_NEAR(f.gravity, b.gravity, 1e-15);
      LEGTEST_NEAR(f.coriolis, b.coriolis, 1e-14);
      LEGTEST_NEAR(f.coriolis_transpose, b.coriolis_transpose, 1e-14);
      LEGTEST_NEAR(Eigen::Vector3d(2.0 * 0.2263, 0.0, 0.0), Eigen::Vector3d(f.foot - b.foot), 1e-14);
      const Eigen::Vector2d q2 = q.tail<2>();
      LEGTEST_NEAR(pfront.mass_matrix(q2), pback.mass_matrix(q2), 1e-15);
      LEGTEST_NEAR(pfront.gravity(q2), pback.gravity(q2), 1e-15);
    }
  }
}
