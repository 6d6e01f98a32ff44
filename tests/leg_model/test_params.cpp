// Params: the models refuse bad parameter sets with the rule they break, and
// a refused set leaves the model exactly as it was.
#include "leg_test_support.hpp"

#include <cstring>
#include <limits>
#include <functional>
#include <string>
#include <vector>

#include <CppUTest/TestHarness.h>

using namespace legtest;
using untangle::ParamStatus;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

using P3 = untangle::LegParams<double, 3>;
using P2 = untangle::LegParams<double, 2>;

struct Case3 {
  const char* what;
  std::function<void(P3&)> mutate;
  ParamStatus expected;
};

// One fault per case, applied to the valid Spirit-40 FR set.
std::vector<Case3> spirit_cases() {
  return {
      {"zero mass", [](P3& p) { p.links[1].mass_kg = 0.0; }, ParamStatus::kNonPositiveMass},
      {"negative mass", [](P3& p) { p.links[2].mass_kg = -0.1; }, ParamStatus::kNonPositiveMass},
      {"NaN mass", [](P3& p) { p.links[0].mass_kg = kNaN; }, ParamStatus::kNonPositiveMass},
      {"absurd mass", [](P3& p) { p.links[0].mass_kg = 5000.0; }, ParamStatus::kNonPositiveMass},
      {"negative inertia", [](P3& p) { p.links[2].inertia_diag_kgm2.x() = -1e-6; }, ParamStatus::kNegativeInertia},
      {"NaN inertia", [](P3& p) { p.links[1].inertia_diag_kgm2.z() = kNaN; }, ParamStatus::kNegativeInertia},
      {"negative rotor", [](P3& p) { p.joints[2].rotor_inertia_kgm2 = -1e-3; }, ParamStatus::kNegativeRotorInertia},
      {"NaN rotor", [](P3& p) { p.joints[0].rotor_inertia_kgm2 = kNaN; }, ParamStatus::kNegativeRotorInertia},
      {"negative coulomb", [](P3& p) { p.joints[1].coulomb_friction_Nm = -0.1; }, ParamStatus::kNegativeFriction},
      {"NaN viscous", [](P3& p) { p.joints[2].viscous_friction_Nms = kNaN; }, ParamStatus::kNegativeFriction},
      {"q_min == q_max", [](P3& p) { p.joints[1].q_min_rad = p.joints[1].q_max_rad; }, ParamStatus::kBadLimits},
      {"q_min > q_max", [](P3& p) { std::swap(p.joints[2].q_min_rad, p.joints[2].q_max_rad); }, ParamStatus::kBadLimits},
      {"NaN q_min", [](P3& p) { p.joints[0].q_min_rad = kNaN; }, ParamStatus::kBadLimits},
      {"NaN q_max", [](P3& p) { p.joints[0].q_max_rad = kNaN; }, ParamStatus::kBadLimits},
      {"q_max beyond 8 rad", [](P3& p) { p.joints[1].q_max_rad = 9.0; }, ParamStatus::kBadLimits},
      {"zero speed limit", [](P3& p) { p.joints[1].qd_max_radps = 0.0; }, ParamStatus::kBadLimits},
      {"negative torque limit", [](P3& p) { p.joints[2].tau_max_Nm = -21.0; }, ParamStatus::kBadLimits},
      {"zero smoothing", [](P3& p) { p.friction_smoothing_radps = 0.0; }, ParamStatus::kBadSmoothing},
      {"NaN smoothing", [](P3& p) { p.friction_smoothing_radps = kNaN; }, ParamStatus::kBadSmoothing},
      {"NaN origin", [](P3& p) { p.joints[2].origin_m.x() = kNaN; }, ParamStatus::kOutOfRange},
      {"COM 5 m away", [](P3& p) { p.links[1].com_m.y() = 5.0; }, ParamStatus::kOutOfRange},
      {"NaN foot", [](P3& p) { p.foot_m.z() = kNaN; }, ParamStatus::kOutOfRange},
      {"NaN gravity", [](P3& p) { p.gravity_mps2.z() = kNaN; }, ParamStatus::kOutOfRange},
      {"absurd gravity", [](P3& p) { p.gravity_mps2.x() = 1000.0; }, ParamStatus::kOutOfRange},
      {"negative toe radius", [](P3& p) { p.foot_radius_m = -0.02; }, ParamStatus::kOutOfRange},
      {"ab/ad about y", [](P3& p) { p.joints[0].axis = Eigen::Vector3d(0, 1, 0); }, ParamStatus::kAxisNotSupported},
      {"hip about x", [](P3& p) { p.joints[1].axis = Eigen::Vector3d(1, 0, 0); }, ParamStatus::kAxisNotSupported},
      {"knee about z", [](P3& p) { p.joints[2].axis = Eigen::Vector3d(0, 0, 1); }, ParamStatus::kAxisNotSupported},
      {"tilted hip axis", [](P3& p) { p.joints[1].axis = Eigen::Vector3d(0, -0.6, 0.8); }, ParamStatus::kAxisNotSupported},
      {"non-unit knee axis", [](P3& p) { p.joints[2].axis = Eigen::Vector3d(0, 2, 0); }, ParamStatus::kAxisNotSupported},
      {"zero ab/ad axis", [](P3& p) { p.joints[0].axis = Eigen::Vector3d::Zero(); }, ParamStatus::kAxisNotSupported},
      {"NaN axis", [](P3& p) { p.joints[1].axis = Eigen::Vector3d(kNaN, -1, 0); }, ParamStatus::kAxisNotSupported},
  };
}

/// Bit-level snapshot of what a model computes at a few states, plus the
/// parameter fields a refused set would have overwritten.
template <typename Model> std::vector<double> snapshot(const Model& m) {
  std::vector<double> v;
  for (int i = 0; i < Model::kDof; ++i) {
    const auto& j = m.params().joints[i];
    const auto& l = m.params().links[i];
    for (double x : {l.mass_kg, l.com_m.x(), l.com_m.y(), l.com_m.z(), l.inertia_diag_kgm2.x(),
                     l.inertia_diag_kgm2.y(), l.inertia_diag_kgm2.z(), j.rotor_inertia_kgm2, j.q_min_rad,
                     j.q_max_rad, j.origin_m.x(), j.origin_m.y(), j.origin_m.z(), j.axis.x(), j.axis.y(), j.axis.z(),
                     j.coulomb_friction_Nm, j.viscous_friction_Nms, j.qd_max_radps, j.tau_max_Nm})
      v.push_back(x);
  }
  v.push_back(m.params().friction_smoothing_radps);
  v.push_back(m.params().foot_radius_m);
  v.push_back(m.params().shin_radius_m);
  for (int k = 0; k < 3; ++k) v.push_back(m.params().gravity_mps2(k));
  for (int k = 0; k < 3; ++k) v.push_back(m.params().foot_m(k));
  for (double a : {0.3, 0.9}) {
    typename Model::Vector q = Model::Vector::Constant(a);
    typename Model::Vector qd = Model::Vector::Constant(2.0 * a - 1.0);
    typename Model::Dynamics d;
    m.dynamics(q, qd, d);
    for (int i = 0; i < d.mass.size(); ++i) v.push_back(d.mass.data()[i]);
    for (int i = 0; i < Model::kDof; ++i) {
      v.push_back(d.gravity(i));
      v.push_back(d.coriolis(i));
      v.push_back(d.coriolis_transpose(i));
    }
    const auto foot = m.foot_position(q);
    for (int i = 0; i < foot.size(); ++i) v.push_back(foot(i));
    v.push_back(m.potential_energy(q));
  }
  return v;
}

bool bit_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_GROUP(Params){};

TEST(Params, Spirit40SetsAreValid) {
  for (Corner c : kCorners) {
    CHECK_TRUE(Spirit::validate(untangle::spirit40_leg_params<double>(c)) == ParamStatus::kOk);
    CHECK_TRUE(SpiritF::validate(untangle::spirit40_leg_params<float>(c)) == ParamStatus::kOk);
    CHECK_TRUE(Planar::validate(untangle::spirit40_planar_params<double>(c)) == ParamStatus::kOk);
    CHECK_TRUE(PlanarF::validate(untangle::spirit40_planar_params<float>(c)) == ParamStatus::kOk);
    const Spirit s = make_spirit(c);
    CHECK_TRUE(s.configured());
  }
  CHECK_FALSE(Spirit().configured());
  CHECK_FALSE(Planar().configured());
}

// The numbers of docs/METHOD.md section 1 reach the parameter set: reflected rotor N^2 J of 3.1e-3,
// 3.1e-3, 1.8e-2 kg m^2, and the toe (0.015 kg at the foot point) folded into
// the lower link: mass 0.111 kg, COM moved toward the toe.
TEST(Params, Spirit40Values) {
  const P3 p = untangle::spirit40_leg_params<double>(Corner::kFrontLeft);
  DOUBLES_EQUAL(3.1e-3, p.joints[0].rotor_inertia_kgm2, 0.05e-3);
  DOUBLES_EQUAL(3.1e-3, p.joints[1].rotor_inertia_kgm2, 0.05e-3);
  DOUBLES_EQUAL(1.8e-2, p.joints[2].rotor_inertia_kgm2, 0.05e-2);
  DOUBLES_EQUAL(0.111, p.links[2].mass_kg, 1e-12);
  DOUBLES_EQUAL((0.096 * 0.092 + 0.015 * 0.206) / 0.111, p.links[2].com_m.x(), 1e-15);
  // Parallel axis about y at the new COM: shin 4.7e-4 + 0.096 d1^2 + toe
  // 0.015 d2^2 + solid sphere 2/5 m r^2.
  const double cx = p.links[2].com_m.x();
  const double iyy = 4.7e-4 + 0.096 * (0.092 - cx) * (0.092 - cx) + 0.015 * (0.206 - cx) * (0.206 - cx) +
                     0.4 * 0.015 * 0.02 * 0.02;
  DOUBLES_EQUAL(iyy, p.links[2].inertia_diag_kgm2.y(), 1e-15);
  DOUBLES_EQUAL(1.3e-5 + 0.4 * 0.015 * 0.02 * 0.02, p.links[2].inertia_diag_kgm2.x(), 1e-15);
  // Left upper COM at y = -0.041 (the URDF: (-0.040, -+0.041, 0), upper sign left).
  DOUBLES_EQUAL(-0.041, p.links[1].com_m.y(), 0.0);
  DOUBLES_EQUAL(0.041, untangle::spirit40_leg_params<double>(Corner::kBackRight).links[1].com_m.y(), 0.0);
}

TEST(Params, Spirit3RejectsBadSets) {
  for (const Case3& c : spirit_cases()) {
    P3 p = untangle::spirit40_leg_params<double>(Corner::kFrontRight);
    c.mutate(p);
    const ParamStatus got = Spirit::validate(p);
    const std::string msg = std::string(c.what) + ": got " + untangle::to_string(got) + ", expected " +
                            untangle::to_string(c.expected);
    CHECK_TEXT(got == c.expected, msg.c_str());
  }
}

TEST(Params, PlanarRejectsBadSets) {
  struct Case2 {
    const char* what;
    std::function<void(P2&)> mutate;
    ParamStatus expected;
  };
  const std::vector<Case2> cases = {
      {"zero mass", [](P2& p) { p.links[0].mass_kg = 0.0; }, ParamStatus::kNonPositiveMass},
      {"NaN mass", [](P2& p) { p.links[1].mass_kg = kNaN; }, ParamStatus::kNonPositiveMass},
      {"q_min >= q_max", [](P2& p) { p.joints[0].q_max_rad = p.joints[0].q_min_rad; }, ParamStatus::kBadLimits},
      {"NaN q_max", [](P2& p) { p.joints[1].q_max_rad = kNaN; }, ParamStatus::kBadLimits},
      {"NaN com", [](P2& p) { p.links[1].com_m.z() = kNaN; }, ParamStatus::kOutOfRange},
      {"hip about x", [](P2& p) { p.joints[0].axis = Eigen::Vector3d(1, 0, 0); }, ParamStatus::kAxisNotSupported},
      {"knee about z", [](P2& p) { p.joints[1].axis = Eigen::Vector3d(0, 0, -1); }, ParamStatus::kAxisNotSupported},
      {"tilted knee", [](P2& p) { p.joints[1].axis = Eigen::Vector3d(0.6, 0.8, 0); }, ParamStatus::kAxisNotSupported},
  };
  for (const Case2& c : cases) {
    P2 p = untangle::spirit40_planar_params<double>(Corner::kBackLeft);
    c.mutate(p);
    const ParamStatus got = Planar::validate(p);
    const std::string msg = std::string(c.what) + ": got " + untangle::to_string(got);
    CHECK_TEXT(got == c.expected, msg.c_str());
  }
  // Both signs of y are valid planar axes.
  P2 p = untangle::spirit40_planar_params<double>(Corner::kBackLeft);
  p.joints[0].axis = Eigen::Vector3d(0, 1, 0);
  p.joints[1].axis = Eigen::Vector3d(0, -1, 0);
  CHECK_TRUE(Planar::validate(p) == ParamStatus::kOk);
}

// set_params returns validate's verdict, and a refused set changes nothing:
// not the stored parameters, not a single bit of what the model computes.
TEST(Params, RefusedSetLeavesModelUnchanged) {
  Spirit m = make_spirit(Corner::kFrontRight);
  const std::vector<double> before = snapshot(m);
  for (const Case3& c : spirit_cases()) {
    P3 p = untangle::spirit40_leg_params<double>(Corner::kBackLeft);  // differs from FR everywhere it can
    c.mutate(p);
    CHECK_TRUE(m.set_params(p) == c.expected);
    CHECK_TRUE(m.configured());
    CHECK_TEXT(bit_equal(before, snapshot(m)), c.what);
  }
  // A model that never had parameters stays unconfigured after a refusal.
  Spirit fresh;
  P3 bad = untangle::spirit40_leg_params<double>(Corner::kFrontLeft);
  bad.links[0].mass_kg = -1.0;
  CHECK_TRUE(fresh.set_params(bad) == ParamStatus::kNonPositiveMass);
  CHECK_FALSE(fresh.configured());

  Planar pl = make_planar(Corner::kFrontLeft);
  const std::vector<double> pbefore = snapshot(pl);
  P2 pbad = untangle::spirit40_planar_params<double>(Corner::kBackRight);
  pbad.joints[1].q_min_rad = 4.0;
  CHECK_TRUE(pl.set_params(pbad) == ParamStatus::kBadLimits);
  CHECK_TRUE(bit_equal(pbefore, snapshot(pl)));
  // And an accepted set does change it (the snapshot is sensitive).
  CHECK_TRUE(pl.set_params(untangle::spirit40_planar_params<double>(Corner::kBackRight)) == ParamStatus::kOk);
  CHECK_FALSE(bit_equal(pbefore, snapshot(pl)));
}

TEST(Params, StatusStrings) {
  const ParamStatus all[] = {ParamStatus::kOk,          ParamStatus::kAxisNotSupported,    ParamStatus::kNonPositiveMass,
                             ParamStatus::kNegativeInertia, ParamStatus::kNegativeRotorInertia, ParamStatus::kNegativeFriction,
                             ParamStatus::kBadLimits,   ParamStatus::kBadSmoothing,        ParamStatus::kOutOfRange};
  for (ParamStatus a : all) {
    CHECK_TRUE(untangle::to_string(a) != nullptr);
    CHECK_TRUE(std::string(untangle::to_string(a)) != "unknown");
    for (ParamStatus b : all)
      if (a != b) CHECK_TRUE(std::string(untangle::to_string(a)) != untangle::to_string(b));
  }
}

TEST_GROUP(Gravity){};

// An IMU reading that is not finite or not plausible is refused; the model
// keeps the gravity it had, so G stays what it was.
TEST(Gravity, ImplausibleGravityIsRefused) {
  untangle::Spirit3Leg<double> s;
  CHECK(s.set_params(untangle::spirit40_leg_params<double>(untangle::Corner::kFrontLeft)) == untangle::ParamStatus::kOk);
  untangle::PlanarLeg<double> p;
  CHECK(p.set_params(untangle::spirit40_planar_params<double>(untangle::Corner::kFrontLeft)) == untangle::ParamStatus::kOk);
  const Eigen::Vector3d q3(0.1, 0.8, 1.4);
  const Eigen::Vector2d q2(0.8, 1.4);
  const Eigen::Vector3d g3 = s.gravity(q3);
  const Eigen::Vector2d g2 = p.gravity(q2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector3d& bad : {Eigen::Vector3d(nan, 0, -9.81), Eigen::Vector3d(0, 0, -1e3),
                                     Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0)}) {
    CHECK(s.set_gravity(bad) == untangle::ParamStatus::kOutOfRange);
    CHECK(p.set_gravity(bad) == untangle::ParamStatus::kOutOfRange);
  }
  CHECK_TRUE(s.gravity(q3) == g3);
  CHECK_TRUE(p.gravity(q2) == g2);
  CHECK(s.set_gravity(Eigen::Vector3d(0.5, 0.2, -9.7)) == untangle::ParamStatus::kOk);
  CHECK_FALSE(s.gravity(q3) == g3);
}
