// KdlReference: Orocos KDL (Debian liborocos-kdl-dev 1.5.1) as an independent
// rigid-body oracle. KDL's ChainDynParam computes M by the composite rigid
// body algorithm and G, C qd by recursive Newton-Euler, in 6D spatial algebra
// with libm trigonometry: it shares no code and no formulation with our
// closed-form Lagrangian models.
//
// The chain is built in two different ways, and both must agree with us, so
// a frame-convention slip in the test itself cannot hide a bug or fake one:
//  * "urdf": as kdl_parser builds a URDF joint: Joint(origin, axis, RotAxis)
//    placed at the joint's origin in the previous frame and f_tip = Frame(origin),
//    so each segment's tip frame IS our joint frame (parallel to the base at
//    q = 0) and the inertia (given in the tip frame) takes COM and inertia as is.
//  * "root": a fixed mount segment, then Joint(RotX/RotY) at each segment's
//    root with KDL's scale = our axis sign, and f_tip = the next joint's origin;
//    the tip frame is then at the NEXT joint, so COMs are shifted by -origin.
// KDL's RigidBodyInertia(m, c, Ic) takes Ic about the COM, which is what our
// inertia_diag is. Rotor inertia goes in through Joint's `inertia` argument:
// ChainDynParam::JntToMass adds it to H(i, i) in KDL 1.5 (checked by
// RotorInertiaViaKdlJointInertia below, with a chain whose links are massless).
#include "leg_test_support.hpp"

#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

#include <CppUTest/TestHarness.h>

using namespace legtest;

namespace {

KDL::Vector kv(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

KDL::RigidBodyInertia kdl_inertia(const untangle::LinkParams<double>& l, const Eigen::Vector3d& com) {
  const Eigen::Vector3d& i = l.inertia_diag_kgm2;
  return KDL::RigidBodyInertia(l.mass_kg, kv(com), KDL::RotationalInertia(i.x(), i.y(), i.z(), 0.0, 0.0, 0.0));
}

template <int N> KDL::Chain urdf_chain(const untangle::LegParams<double, N>& p, bool rotors) {
  KDL::Chain ch;
  for (int i = 0; i < N; ++i) {
    const auto& j = p.joints[i];
    const KDL::Joint joint("j" + std::to_string(i), kv(j.origin_m), kv(j.axis), KDL::Joint::RotAxis, 1.0, 0.0,
                           rotors ? j.rotor_inertia_kgm2 : 0.0);
    ch.addSegment(KDL::Segment("l" + std::to_string(i), joint, KDL::Frame(kv(j.origin_m)),
                               kdl_inertia(p.links[i], p.links[i].com_m)));
  }
  ch.addSegment(KDL::Segment("foot", KDL::Joint(KDL::Joint::Fixed), KDL::Frame(kv(p.foot_m))));
  return ch;
}

/// Joint type and scale for an axis +-x or +-y (the only ones the models accept).
KDL::Joint root_joint(const untangle::JointParams<double>& j, int i, bool rotors) {
  const bool about_x = j.axis.x() != 0.0;
  const double scale = about_x ? j.axis.x() : j.axis.y();
  return KDL::Joint("j" + std::to_string(i), about_x ? KDL::Joint::RotX : KDL::Joint::RotY, scale, 0.0,
                    rotors ? j.rotor_inertia_kgm2 : 0.0);
}

template <int N> KDL::Chain root_chain(const untangle::LegParams<double, N>& p, bool rotors) {
  KDL::Chain ch;
  ch.addSegment(KDL::Segment("mount", KDL::Joint(KDL::Joint::Fixed), KDL::Frame(kv(p.joints[0].origin_m))));
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d tip = i + 1 < N ? p.joints[i + 1].origin_m : p.foot_m;
    ch.addSegment(KDL::Segment("l" + std::to_string(i), root_joint(p.joints[i], i, rotors), KDL::Frame(kv(tip)),
                               kdl_inertia(p.links[i], Eigen::Vector3d(p.links[i].com_m - tip))));
  }
  return ch;
}

template <int N> struct KdlTerms {
  Eigen::Matrix<double, N, N> mass;
  Eigen::Matrix<double, N, 1> gravity, coriolis;
  Eigen::Vector3d foot;
  Eigen::Matrix<double, 3, N> foot_jacobian;
};

template <int N> class KdlLeg {
 public:
  KdlLeg(const KDL::Chain& chain, const Eigen::Vector3d& g)
      : chain_(chain), dyn_(chain_, kv(g)), fk_(chain_), jac_(chain_) {}

  KdlTerms<N> eval(const Eigen::Matrix<double, N, 1>& q, const Eigen::Matrix<double, N, 1>& qd) {
    KDL::JntArray kq(N), kqd(N), g(N), c(N);
    kq.data = q;
    kqd.data = qd;
    KDL::JntSpaceInertiaMatrix h(N);
    KdlTerms<N> t;
    CHECK_TRUE(dyn_.JntToMass(kq, h) >= 0);
    CHECK_TRUE(dyn_.JntToGravity(kq, g) >= 0);
    CHECK_TRUE(dyn_.JntToCoriolis(kq, kqd, c) >= 0);
    KDL::Frame f;
    CHECK_TRUE(fk_.JntToCart(kq, f) >= 0);
    KDL::Jacobian j(N);
    CHECK_TRUE(jac_.JntToJac(kq, j) >= 0);
    t.mass = h.data;
    t.gravity = g.data;
    t.coriolis = c.data;
    t.foot = Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
    t.foot_jacobian = j.data.topRows<3>();
    return t;
  }

 private:
  KDL::Chain chain_;
  KDL::ChainDynParam dyn_;
  KDL::ChainFkSolverPos_recursive fk_;
  KDL::ChainJntToJacSolver jac_;
};

struct MaxDiff {
  double mass = 0, gravity = 0, coriolis = 0, foot = 0, jac = 0;
  void update(double& slot, double v) { slot = std::fmax(slot, v); }
};

// Double build against KDL. M entries are <= ~0.1 kg m^2, G <= ~2.5 N m, C qd
// <= ~5 N m at 15 rad/s; both sides round at ~1e-16 relative through a few
// dozen operations. Measured worst cases over all tests below: |dM| 2.1e-17,
// |dG| 7.8e-16, |dCqd| 3.1e-15, foot 1.7e-16 m, Jacobian 1.7e-16 m. Bounds:
// 1e-13 (M), 1e-12 (G, C qd), 1e-14 (positions): >= 60x margin, and far
// below the smallest physical term a modelling error would touch (the lower
// leg's Ixx, 1.3e-5 kg m^2; the pod's, 6.7e-4).
constexpr double kTolMass = 1e-13;
constexpr double kTolForce = 1e-12;
constexpr double kTolPos = 1e-14;

MaxDiff compare_spirit(const Spirit& m, KDL::Chain chain, std::uint32_t seed, int samples) {
  KdlLeg<3> kdl(chain, m.params().gravity_mps2);
  std::mt19937 rng(seed);
  MaxDiff md;
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector3d q = random_q(m, rng, 1.0);
    const Eigen::Vector3d qd = random_qd<Spirit>(rng, 15.0);
    const KdlTerms<3> k = kdl.eval(q, qd);
    Spirit::Dynamics d;
    m.dynamics(q, qd, d);
    md.update(md.mass, max_abs_diff(k.mass, d.mass));
    md.update(md.gravity, max_abs_diff(k.gravity, d.gravity));
    md.update(md.coriolis, max_abs_diff(k.coriolis, d.coriolis));
    md.update(md.foot, max_abs_diff(k.foot, m.foot_position(q)));
    md.update(md.jac, max_abs_diff(k.foot_jacobian, m.foot_jacobian(q)));
  }
  return md;
}

void check_diff(const MaxDiff& md) {
  report("KDL max |dM|", md.mass);
  report("KDL max |dG|", md.gravity);
  report("KDL max |dCqd|", md.coriolis);
  report("KDL max |dfoot|", md.foot);
  report("KDL max |dJ|", md.jac);
  DOUBLES_EQUAL(0.0, md.mass, kTolMass);
  DOUBLES_EQUAL(0.0, md.gravity, kTolForce);
  DOUBLES_EQUAL(0.0, md.coriolis, kTolForce);
  DOUBLES_EQUAL(0.0, md.foot, kTolPos);
  DOUBLES_EQUAL(0.0, md.jac, kTolPos);
}

}  // namespace

TEST_GROUP(KdlReference){};

// The Spirit-40 FL leg, rotors included, both chain constructions.
TEST(KdlReference, Spirit3FrontLeft) {
  const Spirit m = make_spirit(Corner::kFrontLeft);
  check_diff(compare_spirit(m, urdf_chain<3>(m.params(), true), kSeed + 40, 300));
  check_diff(compare_spirit(m, root_chain<3>(m.params(), true), kSeed + 41, 300));
}

// Without rotor inertia: the link dynamics alone (what the brief's "ours
// without rotors" comparison means), so rotor inertia cannot mask a link term.
TEST(KdlReference, Spirit3FrontLeftWithoutRotors) {
  const Spirit m = without_rotors(make_spirit(Corner::kFrontLeft));
  check_diff(compare_spirit(m, urdf_chain<3>(m.params(), false), kSeed + 42, 300));
}

TEST(KdlReference, Spirit3AllCorners) {
  for (Corner c : kCorners) {
    const Spirit m = make_spirit(c);
    check_diff(compare_spirit(m, urdf_chain<3>(m.params(), true), kSeed + 43, 100));
  }
}

// Arbitrary gravity direction (IMU) and the odd axis signs / off-axis COMs,
// so every term of the closed form is non-zero somewhere.
TEST(KdlReference, Spirit3GeneralParameters) {
  untangle::LegParams<double, 3> p = untangle::spirit40_leg_params<double>(Corner::kBackRight);
  p.joints[0].axis = Eigen::Vector3d(-1, 0, 0);
  p.joints[1].axis = Eigen::Vector3d(0, 1, 0);
  p.joints[2].axis = Eigen::Vector3d(0, -1, 0);
  p.joints[1].origin_m = Eigen::Vector3d(0.03, -0.1, -0.02);
  p.joints[2].origin_m = Eigen::Vector3d(-0.2, 0.01, 0.015);
  p.links[0].com_m = Eigen::Vector3d(0.02, 0.03, -0.01);
  p.links[1].com_m = Eigen::Vector3d(-0.04, 0.041, 0.01);
  p.links[2].com_m = Eigen::Vector3d(0.1, 0.005, -0.008);
  p.links[2].inertia_diag_kgm2 = Eigen::Vector3d(2e-4, 6e-4, 5e-4);
  p.gravity_mps2 = Eigen::Vector3d(1.5, -2.0, -9.5);
  Spirit m;
  CHECK_TRUE(m.set_params(p) == untangle::ParamStatus::kOk);
  check_diff(compare_spirit(m, urdf_chain<3>(p, true), kSeed + 44, 300));
  check_diff(compare_spirit(m, root_chain<3>(p, true), kSeed + 45, 300));
}

// The planar leg is a 2-joint KDL chain (its parameters keep the lateral
// offsets, which cannot matter for joints about y: KDL sees them in 3D).
TEST(KdlReference, PlanarAllCorners) {
  for (Corner c : kCorners) {
    const Planar m = make_planar(c);
    KdlLeg<2> kdl(urdf_chain<2>(m.params(), true), m.params().gravity_mps2);
    std::mt19937 rng(kSeed + 46);
    for (int s = 0; s < 100; ++s) {
      const Eigen::Vector2d q = random_q(m, rng, 1.0);
      const Eigen::Vector2d qd = random_qd<Planar>(rng, 15.0);
      const KdlTerms<2> k = kdl.eval(q, qd);
      Planar::Dynamics d;
      m.dynamics(q, qd, d);
      LEGTEST_NEAR(k.mass, d.mass, kTolMass);
      LEGTEST_NEAR(k.gravity, d.gravity, kTolForce);
      LEGTEST_NEAR(k.coriolis, d.coriolis, kTolForce);
      LEGTEST_NEAR(xz(k.foot), m.foot_position(q), kTolPos);
      const Eigen::Matrix2d jxz = (Eigen::Matrix2d() << k.foot_jacobian.row(0), k.foot_jacobian.row(2)).finished();
      LEGTEST_NEAR(jxz, m.foot_jacobian(q), kTolPos);
    }
  }
}

// The float build (motor board) against the same double oracle. M, G, C qd
// are sums of products of O(1) floats: ~1e-7 relative of the largest term.
// Measured: |dM| 3.8e-9, |dG| 1.1e-7, |dCqd| 4.8e-7 .. 6.0e-7, foot 7.2e-8 m. Bounds
// 2e-7 kg m^2, 1e-5 N m, 1e-5 N m, 1e-6 m (>= 14x margin; a wrong float
// constant or a double-only code path would be off by >= 1e-4).
TEST(KdlReference, Spirit3FloatBuild) {
  const untangle::LegParams<float, 3> pf = untangle::spirit40_leg_params<float>(Corner::kFrontLeft);
  SpiritF mf;
  CHECK_TRUE(mf.set_params(pf) == untangle::ParamStatus::kOk);
  // The oracle from the float parameters widened to double, so only the
  // float arithmetic is being measured, not the rounding of the inputs.
  const Spirit md = make_spirit(Corner::kFrontLeft);
  untangle::LegParams<double, 3> pd = md.params();
  for (int i = 0; i < 3; ++i) {
    pd.joints[i].origin_m = pf.joints[i].origin_m.cast<double>();
    pd.joints[i].rotor_inertia_kgm2 = static_cast<double>(pf.joints[i].rotor_inertia_kgm2);
    pd.links[i].mass_kg = static_cast<double>(pf.links[i].mass_kg);
    pd.links[i].com_m = pf.links[i].com_m.cast<double>();
    pd.links[i].inertia_diag_kgm2 = pf.links[i].inertia_diag_kgm2.cast<double>();
  }
  pd.gravity_mps2 = pf.gravity_mps2.cast<double>();
  KdlLeg<3> kdl(urdf_chain<3>(pd, true), pd.gravity_mps2);
  std::mt19937 rng(kSeed + 47);
  for (int s = 0; s < 200; ++s) {
    const Eigen::Vector3d q = random_q(md, rng, 0.5);
    const Eigen::Vector3d qd = random_qd<Spirit>(rng, 15.0);
    const Eigen::Vector3f qf = q.cast<float>();
    const Eigen::Vector3f qdf = qd.cast<float>();
    const KdlTerms<3> k = kdl.eval(qf.cast<double>(), qdf.cast<double>());
    SpiritF::Dynamics d;
    mf.dynamics(qf, qdf, d);
    LEGTEST_NEAR(k.mass, d.mass.cast<double>(), 2e-7);
    LEGTEST_NEAR(k.gravity, d.gravity.cast<double>(), 1e-5);
    LEGTEST_NEAR(k.coriolis, d.coriolis.cast<double>(), 1e-5);
    LEGTEST_NEAR(k.foot, mf.foot_position(qf).cast<double>(), 1e-6);
  }
}

// KDL 1.5's JntToMass honours Joint's inertia argument: a chain of massless
// links with joint inertias J gives H = diag(J) exactly. (If a KDL update
// dropped that, the rotor comparisons above would be meaningless.)
TEST(KdlReference, RotorInertiaViaKdlJointInertia) {
  untangle::LegParams<double, 3> p = untangle::spirit40_leg_params<double>(Corner::kFrontLeft);
  for (auto& l : p.links) {
    l.mass_kg = 0.0;
    l.inertia_diag_kgm2.setZero();
  }
  KdlLeg<3> kdl(urdf_chain<3>(p, true), p.gravity_mps2);
  const KdlTerms<3> k = kdl.eval(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d::Zero());
  const Eigen::Vector3d rotor(p.joints[0].rotor_inertia_kgm2, p.joints[1].rotor_inertia_kgm2,
                              p.joints[2].rotor_inertia_kgm2);
  LEGTEST_NEAR(Eigen::Matrix3d(rotor.asDiagonal()), k.mass, 0.0);
}

// Sensitivity of the comparison: our model with the lower link's Ixx off by
// 1e-7 kg m^2 (0.8 % of the shin's own 1.3e-5, the smallest inertia in the
// leg) against the nominal KDL chain must exceed the tolerances, so they are
// tight enough to see any real modelling slip.
TEST(KdlReference, DetectsSmallInertiaError) {
  const Spirit nominal = make_spirit(Corner::kFrontLeft);
  untangle::LegParams<double, 3> p = nominal.params();
  p.links[2].inertia_diag_kgm2.x() += 1e-7;
  Spirit off;
  CHECK_TRUE(off.set_params(p) == untangle::ParamStatus::kOk);
  const MaxDiff md = compare_spirit(off, urdf_chain<3>(nominal.params(), true), kSeed + 48, 50);
  CHECK_TRUE(md.mass > 100.0 * kTolMass);
  CHECK_TRUE(md.coriolis > 100.0 * kTolForce);
}
