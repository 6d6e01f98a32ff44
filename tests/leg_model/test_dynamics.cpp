// PlanarDynamics, Spirit3Dynamics: structural facts of Lagrangian mechanics
// that any correct M, C, G must satisfy, each checked against an oracle that
// does not share code with the model (finite differences of the model's
// scalar energies, or an independent rigid-body kinetic energy from
// Eigen::AngleAxis forward kinematics).
#include "leg_test_support.hpp"

#include <CppUTest/TestHarness.h>

using namespace legtest;

namespace {

// Sample sizes: enough random states to cover the joint ranges several times
// over, small enough that the whole suite stays well under a second.
constexpr int kSamples = 200;
constexpr double kQdScale = 15.0;  // rad/s; Spirit's limits are 25-38 rad/s

template <typename Model> typename Model::Matrix mass_at(const Model& m, const typename Model::Vector& q) {
  return m.mass_matrix(q);
}

template <typename Model> typename Model::Dynamics dyn_at(const Model& m, const typename Model::Vector& q,
                                                          const typename Model::Vector& qd) {
  typename Model::Dynamics d;
  m.dynamics(q, qd, d);
  return d;
}

/// M symmetric (exactly: by construction), positive definite (Cholesky
/// succeeds), and its smallest eigenvalue at least the smallest rotor inertia:
/// M = M_links + diag(rotor) with M_links positive semidefinite (it is a sum of
/// J^T m J and J^T I J terms), so lambda_min(M) >= min(rotor) by Weyl.
template <typename Model> void check_mass_spd(const Model& m, std::mt19937& rng) {
  using Mat = typename Model::Matrix;
  double min_rotor = 1e9;
  for (int i = 0; i < Model::kDof; ++i) min_rotor = std::fmin(min_rotor, m.params().joints[i].rotor_inertia_kgm2);
  for (int s = 0; s < kSamples; ++s) {
    const auto q = random_q(m, rng, 1.0);
    const Mat mm = mass_at(m, q);
    DOUBLES_EQUAL(0.0, max_abs_diff(mm, Mat(mm.transpose())), 0.0);
    Eigen::LLT<Mat> llt(mm);
    CHECK_TRUE(llt.info() == Eigen::Success);
    Eigen::SelfAdjointEigenSolver<Mat> es(mm, Eigen::EigenvaluesOnly);
    CHECK_TRUE(es.eigenvalues().minCoeff() >= min_rotor * (1.0 - 1e-12));
  }
}

/// Rotor inertia appears on the diagonal and nowhere else.
template <typename Model> void check_rotor_diagonal(const Model& m, std::mt19937& rng) {
  using Mat = typename Model::Matrix;
  const Model bare = without_rotors(m);
  Mat rotor = Mat::Zero();
  for (int i = 0; i < Model::kDof; ++i) rotor(i, i) = m.params().joints[i].rotor_inertia_kgm2;
  CHECK_TRUE(rotor.diagonal().minCoeff() > 1e-3);  // Spirit's reflected N^2 J are 3.1e-3 .. 1.8e-2
  for (int s = 0; s < kSamples / 4; ++s) {
    const auto q = random_q(m, rng, 1.0);
    // 1e-15: M entries are <= ~0.1 kg m^2; only the final addition's rounding differs.
    LEGTEST_NEAR(rotor, Mat(mass_at(m, q) - mass_at(bare, q)), 1e-15);
  }
}

/// mass_matrix_partial (the input of coriolis_matrix) against a finite
/// difference of M itself.
template <typename Model> void check_mass_partials(const Model& m, std::mt19937& rng) {
  using Vec = typename Model::Vector;
  using Mat = typename Model::Matrix;
  for (int s = 0; s < kSamples / 4; ++s) {
    const Vec q = random_q(m, rng, 1.0);
    for (int k = 0; k < Model::kDof; ++k) {
      const Mat fd = central_diff([&](double h) {
        Vec qh = q;
        qh(k) += h;
        return Mat(mass_at(m, qh));
      });
      // dM/dq ~ 0.1 kg m^2/rad; the stencil's error is ~1e-13 of that
      // (measured max 1.4e-14).
      LEGTEST_NEAR(fd, m.mass_matrix_partial(q, k), 1e-11);
    }
  }
}

/// Passivity: Mdot - 2C is skew-symmetric, with Mdot from a central difference
/// of M along qd (d/ds M(q + s qd)) and C from the Christoffel symbols; and the
/// model's one-pass C qd and C^T qd agree with that C.
template <typename Model> void check_coriolis(const Model& m, std::mt19937& rng) {
  using Vec = typename Model::Vector;
  using Mat = typename Model::Matrix;
  for (int s = 0; s < kSamples; ++s) {
    const Vec q = random_q(m, rng, 1.0);
    const Vec qd = random_qd<Model>(rng, kQdScale);
    const Mat mdot = directional_diff([&](const Vec& qq) { return Mat(mass_at(m, qq)); }, q, qd);
    const Mat c = untangle::coriolis_matrix(m, q, qd);
    const Mat n = mdot - 2.0 * c;
    // |Mdot| <= ~0.1 * 15 * sqrt(3); the stencil's error is ~1e-13 relative.
    // Measured max 4.5e-13 (bound 1e-10); a wrong Christoffel sign is O(0.1).
    LEGTEST_NEAR(Mat::Zero(), Mat(n + n.transpose()), 1e-10);

    const auto d = dyn_at(m, q, qd);
    // Both sides are exact formulas evaluated in double: rounding only.
    LEGTEST_NEAR(Vec(c * qd), d.coriolis, 1e-12);
    LEGTEST_NEAR(Vec(c.transpose() * qd), d.coriolis_transpose, 1e-12);

    // C^T qd = 1/2 d(qd^T M(q) qd)/dq, by central differences in q.
    Vec grad_ke;
    for (int k = 0; k < Model::kDof; ++k) {
      grad_ke(k) = central_diff([&](double h) {
        Vec qh = q;
        qh(k) += h;
        return 0.5 * qd.dot(mass_at(m, qh) * qd);
      });
    }
    // Measured max 1.7e-12 (bound 1e-10).
    LEGTEST_NEAR(grad_ke, d.coriolis_transpose, 1e-10);
    // Euler-Lagrange independently of the Christoffel form: the velocity
    // terms are d/dt(M qd) - dT/dq = Mdot qd - 1/2 d(qd^T M qd)/dq.
    // Measured max 2.1e-12 (bound 1e-10).
    LEGTEST_NEAR(Vec(mdot * qd - grad_ke), d.coriolis, 1e-10);
    // Same record, same q: M and G must not depend on qd.
    LEGTEST_NEAR(mass_at(m, q), d.mass, 0.0);
    LEGTEST_NEAR(m.gravity(q), d.gravity, 0.0);
    // The observer's model term.
    LEGTEST_NEAR(Vec(d.gravity - d.coriolis_transpose), d.beta(), 0.0);
  }
}

/// G = dV/dq, with V = potential_energy(q) computed from the kinematics alone
/// (point positions of the COMs), for the nominal gravity and for arbitrary
/// IMU gravity directions (set_gravity), which exercise the x and y
/// components the nominal (0, 0, -9.81) leaves at zero.
template <typename Model> void check_gravity(Model m, std::mt19937& rng) {
  using Vec = typename Model::Vector;
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int s = 0; s < kSamples; ++s) {
    if (s >= kSamples / 2) {
      const Eigen::Vector3d g = Eigen::Vector3d(nd(rng), nd(rng), nd(rng)).normalized() * 9.81;
      m.set_gravity(g);
    }
    const Vec q = random_q(m, rng, 1.0);
    Vec fd;
    for (int k = 0; k < Model::kDof; ++k) {
      fd(k) = central_diff([&](double h) {
        Vec qh = q;
        qh(k) += h;
        return m.potential_energy(qh);
      });
    }
    // |G| <= ~2.5 N m; stencil error ~1e-13 relative. Measured max 7.3e-13.
    LEGTEST_NEAR(fd, m.gravity(q), 1e-10);
  }
}

/// Kinetic energy 1/2 qd^T M qd against the rigid-body sum
///   sum_i 1/2 m_i |v_i|^2 + 1/2 w_i^T (R_i I_i R_i^T) w_i + sum_j 1/2 J_j qd_j^2,
/// with COM velocities v_i and angular velocities w_i (from Rdot R^T) taken by
/// central differences of an Eigen::AngleAxis chain: an M built on a wrong
/// frame convention, a wrong inertia rotation or a missing cross term fails.
template <typename Model> void check_kinetic_energy(const Model& m, std::mt19937& rng) {
  using Vec = typename Model::Vector;
  constexpr int N = Model::kDof;
  const auto& p = m.params();
  for (int s = 0; s < kSamples / 2; ++s) {
    const Vec q = random_q(m, rng, 1.0);
    const Vec qd = random_qd<Model>(rng, kQdScale);
    double ke = 0.0;
    for (int i = 0; i < N; ++i) {
      ke += 0.5 * p.joints[i].rotor_inertia_kgm2 * qd(i) * qd(i);
      const auto& link = p.links[i];
      const Eigen::Vector3d v = directional_diff(
          [&](const Vec& qq) { return Eigen::Vector3d(fk_point<N>(p, qq, i, link.com_m)); }, q, qd);
      const Eigen::Matrix3d rdot = directional_diff(
          [&](const Vec& qq) { return Eigen::Matrix3d(joint_frame<N>(p, qq, i).linear()); }, q, qd);
      const Eigen::Matrix3d r = joint_frame<N>(p, q, i).linear();
      const Eigen::Matrix3d wx = rdot * r.transpose();
      const Eigen::Vector3d w(wx(2, 1), wx(0, 2), wx(1, 0));
      const Eigen::Matrix3d inertia = r * link.inertia_diag_kgm2.asDiagonal() * r.transpose();
      ke += 0.5 * link.mass_kg * v.squaredNorm() + 0.5 * w.dot(inertia * w);
    }
    // KE up to ~10 J; relative error of the differences ~1e-12.
    DOUBLES_EQUAL(ke, m.kinetic_energy(q, qd), 1e-10 * std::fmax(1.0, ke));
  }
}

template <typename Model> void check_all(const Model& m, std::uint32_t seed) {
  std::mt19937 rng(seed);
  check_mass_spd(m, rng);
  check_rotor_diagonal(m, rng);
  check_mass_partials(m, rng);
  check_coriolis(m, rng);
  check_gravity(m, rng);
  check_kinetic_energy(m, rng);
}

}  // namespace

TEST_GROUP(PlanarDynamics){};

TEST(PlanarDynamics, MassMatrixSymmetricPositiveDefinite) {
  std::mt19937 rng(kSeed);
  for (Corner c : kCorners) check_mass_spd(make_planar(c), rng);
}

TEST(PlanarDynamics, RotorInertiaOnDiagonal) {
  std::mt19937 rng(kSeed + 1);
  for (Corner c : kCorners) check_rotor_diagonal(make_planar(c), rng);
}

TEST(PlanarDynamics, MassPartialsMatchFiniteDifferences) {
  std::mt19937 rng(kSeed + 2);
  for (Corner c : kCorners) check_mass_partials(make_planar(c), rng);
}

TEST(PlanarDynamics, CoriolisSkewSymmetryAndLagrange) {
  std::mt19937 rng(kSeed + 3);
  for (Corner c : kCorners) check_coriolis(make_planar(c), rng);
}

TEST(PlanarDynamics, GravityIsPotentialGradient) {
  std::mt19937 rng(kSeed + 4);
  for (Corner c : kCorners) check_gravity(make_planar(c), rng);
}

TEST(PlanarDynamics, KineticEnergyFromRigidBodies) {
  std::mt19937 rng(kSeed + 5);
  for (Corner c : kCorners) check_kinetic_energy(make_planar(c), rng);
}

// A planar leg with +y axes (the mirror of Spirit's -y hip) and a COM off the
// link line: the sign handling and the z parts of the geometry must hold too.
TEST(PlanarDynamics, OtherAxisSignsAndOffsets) {
  untangle::LegParams<double, 2> p = untangle::spirit40_planar_params<double>(Corner::kFrontLeft);
  p.joints[0].axis = Eigen::Vector3d(0, 1, 0);
  p.joints[1].axis = Eigen::Vector3d(0, -1, 0);
  p.joints[0].origin_m = Eigen::Vector3d(0.1, 0.2, -0.03);
  p.joints[1].origin_m = Eigen::Vector3d(-0.2, 0.0, 0.015);
  p.links[0].com_m = Eigen::Vector3d(-0.05, 0.01, 0.012);
  p.links[1].com_m = Eigen::Vector3d(0.08, 0.0, -0.01);
  Planar m;
  CHECK_TRUE(m.set_params(p) == untangle::ParamStatus::kOk);
  check_all(m, kSeed + 6);
}

TEST_GROUP(Spirit3Dynamics){};

TEST(Spirit3Dynamics, MassMatrixSymmetricPositiveDefinite) {
  std::mt19937 rng(kSeed + 10);
  for (Corner c : kCorners) check_mass_spd(make_spirit(c), rng);
}

TEST(Spirit3Dynamics, RotorInertiaOnDiagonal) {
  std::mt19937 rng(kSeed + 11);
  for (Corner c : kCorners) check_rotor_diagonal(make_spirit(c), rng);
}

TEST(Spirit3Dynamics, MassPartialsMatchFiniteDifferences) {
  std::mt19937 rng(kSeed + 12);
  for (Corner c : kCorners) check_mass_partials(make_spirit(c), rng);
}

TEST(Spirit3Dynamics, CoriolisSkewSymmetryAndLagrange) {
  std::mt19937 rng(kSeed + 13);
  for (Corner c : kCorners) check_coriolis(make_spirit(c), rng);
}

TEST(Spirit3Dynamics, GravityIsPotentialGradient) {
  std::mt19937 rng(kSeed + 14);
  for (Corner c : kCorners) check_gravity(make_spirit(c), rng);
}

TEST(Spirit3Dynamics, KineticEnergyFromRigidBodies) {
  std::mt19937 rng(kSeed + 15);
  for (Corner c : kCorners) check_kinetic_energy(make_spirit(c), rng);
}

// The ab/ad rotation turns the whole chain about body x: M cannot depend on
// q_abad (the kinetic energy is invariant under that rotation of the base).
TEST(Spirit3Dynamics, MassIndependentOfAbad) {
  std::mt19937 rng(kSeed + 16);
  std::uniform_real_distribution<double> d(-0.707, 0.707);
  for (Corner c : kCorners) {
    const Spirit m = make_spirit(c);
    for (int s = 0; s < 50; ++s) {
      Eigen::Vector3d q = random_q(m, rng);
      const Eigen::Matrix3d m0 = m.mass_matrix(q);
      q(0) = d(rng);
      LEGTEST_NEAR(m0, m.mass_matrix(q), 1e-15);
    }
  }
}

// Spirit3 with the other axis signs (ab/ad -x, hip +y, knee -y), a hip pod COM
// off the axis and offsets in z: every sign path and the pod terms.
TEST(Spirit3Dynamics, OtherAxisSignsAndOffsets) {
  untangle::LegParams<double, 3> p = untangle::spirit40_leg_params<double>(Corner::kFrontLeft);
  p.joints[0].axis = Eigen::Vector3d(-1, 0, 0);
  p.joints[1].axis = Eigen::Vector3d(0, 1, 0);
  p.joints[2].axis = Eigen::Vector3d(0, -1, 0);
  p.joints[1].origin_m = Eigen::Vector3d(0.03, 0.1, -0.02);
  p.joints[2].origin_m = Eigen::Vector3d(-0.2, 0.01, 0.015);
  p.links[0].com_m = Eigen::Vector3d(0.02, 0.03, -0.01);
  p.links[1].com_m = Eigen::Vector3d(-0.04, -0.041, 0.01);
  p.links[2].com_m = Eigen::Vector3d(0.1, 0.005, -0.008);
  p.links[2].inertia_diag_kgm2 = Eigen::Vector3d(2e-4, 6e-4, 5e-4);
  Spirit m;
  CHECK_TRUE(m.set_params(p) == untangle::ParamStatus::kOk);
  check_all(m, kSeed + 17);
}
