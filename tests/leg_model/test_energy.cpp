// EnergyConservation: an unactuated, frictionless leg conserves T + V. The
// simulation uses the model's own C qd and G, while the energy is measured
// with kinetic_energy (from M) and potential_energy (from the kinematics), so
// a C qd or G that is not the one the Lagrangian implies shows up as drift.
#include "leg_test_support.hpp"

#include <CppUTest/TestHarness.h>

using namespace legtest;

namespace {

struct EnergyRun {
  double max_drift = 0.0;  ///< max |E(t) - E(0)|
  double swing = 0.0;      ///< max - min of the kinetic energy over the run
};

/// Fixed-step RK4 of qdd = M^-1 (-C qd - G) (optionally with C qd dropped, to
/// show the test's sensitivity), dt = 1e-4 s for `duration` s.
template <typename Model>
EnergyRun simulate(const Model& m, typename Model::Vector q, typename Model::Vector qd, double duration,
                   bool drop_coriolis = false) {
  using Vec = typename Model::Vector;
  const double dt = 1e-4;
  const int steps = static_cast<int>(duration / dt + 0.5);
  auto accel = [&](const Vec& qq, const Vec& vv) {
    typename Model::Dynamics d;
    m.dynamics(qq, vv, d);
    const Vec rhs = -(drop_coriolis ? Vec::Zero() : d.coriolis) - d.gravity;
    return Vec(d.mass.llt().solve(rhs));
  };
  const double e0 = m.kinetic_energy(q, qd) + m.potential_energy(q);
  double ke_min = 1e300;
  double ke_max = -1e300;
  EnergyRun r;
  for (int i = 0; i < steps; ++i) {
    const Vec k1q = qd;
    const Vec k1v = accel(q, qd);
    const Vec k2q = qd + 0.5 * dt * k1v;
    const Vec k2v = accel(Vec(q + 0.5 * dt * k1q), k2q);
    const Vec k3q = qd + 0.5 * dt * k2v;
    const Vec k3v = accel(Vec(q + 0.5 * dt * k2q), k3q);
    const Vec k4q = qd + dt * k3v;
    const Vec k4v = accel(Vec(q + dt * k3q), k4q);
    q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    qd += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    const double ke = m.kinetic_energy(q, qd);
    ke_min = std::fmin(ke_min, ke);
    ke_max = std::fmax(ke_max, ke);
    r.max_drift = std::fmax(r.max_drift, std::fabs(ke + m.potential_energy(q) - e0));
  }
  r.swing = ke_max - ke_min;
  return r;
}

// RK4's local energy error at dt = 1e-4 s is O(dt^5) x (derivatives): over
// 1e4 steps rounding dominates. Measured max |E(t) - E(0)| / (KE swing):
// planar 1.9e-14 (swing 0.52 J), spirit3 1.6e-14 (FL, BL; swing 0.97 J) and
// 2.9e-14 (FR, BR; swing 0.47 J). Bound 1e-11: a ~350x margin, and eleven
// orders of magnitude below what a wrong C produces (dropping C qd entirely
// drifts by 1.6 x the swing within 0.2 s, see CoriolisMatters).
constexpr double kRelDrift = 1e-11;

}  // namespace

TEST_GROUP(EnergyConservation){};

TEST(EnergyConservation, Planar) {
  for (Corner c : {Corner::kFrontLeft, Corner::kBackRight}) {
    const Planar m = make_planar(c);
    const EnergyRun r = simulate(m, Eigen::Vector2d(0.3, 1.0), Eigen::Vector2d(8.0, -10.0), 1.0);
    CHECK_TRUE(r.swing > 0.1);  // a real swing, not a leg at rest (J)
    report("planar energy swing J", r.swing);
    report("planar energy drift / swing", r.max_drift / r.swing);
    DOUBLES_EQUAL(0.0, r.max_drift / r.swing, kRelDrift);
  }
}

TEST(EnergyConservation, Spirit3) {
  for (Corner c : kCorners) {
    const Spirit m = make_spirit(c);
    const EnergyRun r =
        simulate(m, Eigen::Vector3d(0.3, 0.8, 1.2), Eigen::Vector3d(6.0, -8.0, 10.0), 1.0);
    CHECK_TRUE(r.swing > 0.1);
    report("spirit3 energy swing J", r.swing);
    report("spirit3 energy drift / swing", r.max_drift / r.swing);
    DOUBLES_EQUAL(0.0, r.max_drift / r.swing, kRelDrift);
  }
}

// Sensitivity of the two tests above: the same run without the C qd term
// drifts by far more than the bound, so the bound does catch a wrong C.
TEST(EnergyConservation, CoriolisMatters) {
  const Spirit m = make_spirit(Corner::kFrontLeft);
  const EnergyRun r =
      simulate(m, Eigen::Vector3d(0.3, 0.8, 1.2), Eigen::Vector3d(6.0, -8.0, 10.0), 0.2, true);
  report("spirit3 drift / swing without C qd", r.max_drift / r.swing);
  CHECK_TRUE(r.max_drift / r.swing > 1e3 * kRelDrift);
}
