// Kinematics: point positions against an independent Eigen::AngleAxis chain,
// Jacobians against finite differences of the positions, and the Spirit-40
// standing pose from the numbers of docs/METHOD.md section 1.
#include "leg_test_support.hpp"

#include <CppUTest/TestHarness.h>

using namespace legtest;

namespace {

Eigen::Vector3d random_offset(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-0.25, 0.25);
  return Eigen::Vector3d(d(rng), d(rng), d(rng));
}

}  // namespace

TEST_GROUP(Kinematics){};

// Positions to rounding (1e-15 m on 0.5 m reach; bound 1e-14), every link, all
// four corners, random offsets in the link frame (all three components).
TEST(Kinematics, Spirit3PointPositionMatchesAngleAxisChain) {
  std::mt19937 rng(kSeed + 20);
  for (Corner c : kCorners) {
    const Spirit m = make_spirit(c);
    for (int s = 0; s < 200; ++s) {
      const Eigen::Vector3d q = random_q(m, rng, 1.0);
      for (int link = 0; link < 3; ++link) {
        const Eigen::Vector3d off = random_offset(rng);
        LEGTEST_NEAR(fk_point<3>(m.params(), q, link, off), m.point_position(q, link, off), 1e-14);
      }
      LEGTEST_NEAR(fk_point<3>(m.params(), q, 2, m.params().foot_m), m.foot_position(q), 1e-14);
      LEGTEST_NEAR(fk_point<3>(m.params(), q, 2, Eigen::Vector3d::Zero()), m.knee_position(q), 1e-14);
    }
  }
}

// The planar model: (x, z) of the same chain; the offset's y is ignored
// (rotations about y never move y into x or z).
TEST(Kinematics, PlanarPointPositionMatchesAngleAxisChain) {
  std::mt19937 rng(kSeed + 21);
  for (Corner c : kCorners) {
    const Planar m = make_planar(c);
    for (int s = 0; s < 200; ++s) {
      const Eigen::Vector2d q = random_q(m, rng, 1.0);
      for (int link = 0; link < 2; ++link) {
        const Eigen::Vector3d off = random_offset(rng);
        LEGTEST_NEAR(xz(fk_point<2>(m.params(), q, link, off)), m.point_position(q, link, off), 1e-14);
      }
      LEGTEST_NEAR(xz(fk_point<2>(m.params(), q, 1, m.params().foot_m)), m.foot_position(q), 1e-14);
    }
  }
}

// J = d(point)/dq by central differences of point_position (bound 1e-11:
// |d2p/dq2| ~ 0.4 m, stencil error ~1e-13 of it), for points on every link.
TEST(Kinematics, Spirit3JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(kSeed + 22);
  for (Corner c : kCorners) {
    const Spirit m = make_spirit(c);
    for (int s = 0; s < 100; ++s) {
      const Eigen::Vector3d q = random_q(m, rng, 1.0);
      for (int link = 0; link < 3; ++link) {
        const Eigen::Vector3d off = random_offset(rng);
        Eigen::Matrix3d fd;
        for (int k = 0; k < 3; ++k) {
          fd.col(k) = central_diff([&](double h) {
            Eigen::Vector3d qh = q;
            qh(k) += h;
            return Eigen::Vector3d(m.point_position(qh, link, off));
          });
        }
        LEGTEST_NEAR(fd, m.point_jacobian(q, link, off), 1e-11);
        // A point on link i cannot move with joints beyond i.
        for (int k = link + 1; k < 3; ++k) LEGTEST_NEAR(Eigen::Vector3d::Zero(), m.point_jacobian(q, link, off).col(k), 0.0);
      }
      Eigen::Matrix3d fd;
      for (int k = 0; k < 3; ++k) {
        fd.col(k) = central_diff([&](double h) {
          Eigen::Vector3d qh = q;
          qh(k) += h;
          return Eigen::Vector3d(m.foot_position(qh));
        });
      }
      LEGTEST_NEAR(fd, m.foot_jacobian(q), 1e-11);
    }
  }
}

TEST(Kinematics, PlanarJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(kSeed + 23);
  for (Corner c : kCorners) {
    const Planar m = make_planar(c);
    for (int s = 0; s < 100; ++s) {
      const Eigen::Vector2d q = random_q(m, rng, 1.0);
      for (int link = 0; link < 2; ++link) {
        const Eigen::Vector3d off = random_offset(rng);
        Eigen::Matrix2d fd;
        for (int k = 0; k < 2; ++k) {
          fd.col(k) = central_diff([&](double h) {
            Eigen::Vector2d qh = q;
            qh(k) += h;
            return Eigen::Vector2d(m.point_position(qh, link, off));
          });
        }
        LEGTEST_NEAR(fd, m.point_jacobian(q, link, off), 1e-11);
      }
      Eigen::Matrix2d fd;
      for (int k = 0; k < 2; ++k) {
        fd.col(k) = central_diff([&](double h) {
          Eigen::Vector2d qh = q;
          qh(k) += h;
          return Eigen::Vector2d(m.foot_position(qh));
        });
      }
      LEGTEST_NEAR(fd, m.foot_jacobian(q), 1e-11);
    }
  }
}

// Virtual work: a force f at the foot maps to joint torques tau = J^T f, and
// J^T f must equal the derivative of the work f . p(q) (an independent check
// of the transpose convention that the observer's contact model relies on).
TEST(Kinematics, JacobianTransposeIsVirtualWork) {
  std::mt19937 rng(kSeed + 24);
  std::uniform_real_distribution<double> d(-20.0, 20.0);
  const Spirit m = make_spirit(Corner::kFrontRight);
  for (int s = 0; s < 50; ++s) {
    const Eigen::Vector3d q = random_q(m, rng);
    const Eigen::Vector3d f(d(rng), d(rng), d(rng));
    Eigen::Vector3d tau;
    for (int k = 0; k < 3; ++k) {
      tau(k) = central_diff([&](double h) {
        Eigen::Vector3d qh = q;
        qh(k) += h;
        return f.dot(m.foot_position(qh));
      });
    }
    LEGTEST_NEAR(tau, Eigen::Vector3d(m.foot_jacobian(q).transpose() * f), 1e-10);
  }
}

// docs/METHOD.md section 1: stand angles (0, 0.76, 1.52) give ~0.30 m stand height. With the
// hip axis -y and the knee +y, the upper link points down-back at 0.76 rad and
// the lower link down-forward at 0.76 rad: the toe centre sits straight below
// the hip at 2 * 0.206 * sin(0.76) = 0.2838 m, i.e. 0.3038 m to the toe's
// bottom with its 0.02 m radius.
TEST(Kinematics, Spirit40StandingPose) {
  const double drop = 2.0 * 0.206 * std::sin(0.76);
  DOUBLES_EQUAL(0.2838, drop, 1e-4);  // the number above, as stated
  for (Corner c : kCorners) {
    const Spirit m = make_spirit(c);
    const Eigen::Vector3d q(0.0, 0.76, 1.52);
    const Eigen::Vector3d hip = m.params().joints[0].origin_m + m.params().joints[1].origin_m;
    const Eigen::Vector3d foot = m.foot_position(q);
    DOUBLES_EQUAL(hip.x(), foot.x(), 1e-15);
    DOUBLES_EQUAL(hip.y(), foot.y(), 1e-15);
    DOUBLES_EQUAL(-drop, foot.z() - hip.z(), 1e-15);
    DOUBLES_EQUAL(0.30, -(foot.z() - hip.z()) + m.params().foot_radius_m, 0.01);
    // The knee is behind the hip for both front and back legs (knee axis +y,
    // knee bent positive): x = -0.206 cos(0.76).
    DOUBLES_EQUAL(-0.206 * std::cos(0.76), m.knee_position(q).x() - hip.x(), 1e-15);
    const Planar pl = make_planar(c);
    DOUBLES_EQUAL(-drop, pl.foot_position(Eigen::Vector2d(0.76, 1.52)).y() - hip.z(), 1e-15);
  }
}

// At q = 0 both links lie along x: the knee at -0.206 m behind the hip and
// the toe 0.206 m ahead of the knee, so the toe lands back on the hip point.
// At q_abad = a alone, that point swings about the ab/ad joint by Rx(a).
TEST(Kinematics, Spirit40ZeroPoseAndAbad) {
  for (Corner c : kCorners) {
    const Spirit m = make_spirit(c);
    const auto& p = m.params();
    const Eigen::Vector3d hip = p.joints[0].origin_m + p.joints[1].origin_m;
    LEGTEST_NEAR(hip, m.foot_position(Eigen::Vector3d::Zero()), 1e-15);
    const double a = 0.5;
    const Eigen::Vector3d r = p.joints[1].origin_m;  // ab/ad -> hip
    const Eigen::Vector3d expected =
        p.joints[0].origin_m + Eigen::Vector3d(r.x(), std::cos(a) * r.y() - std::sin(a) * r.z(),
                                               std::sin(a) * r.y() + std::cos(a) * r.z());
    LEGTEST_NEAR(expected, m.foot_position(Eigen::Vector3d(a, 0.0, 0.0)), 1e-15);
  }
}
