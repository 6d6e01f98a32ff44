// Force laws and the obstacle spec: values at chosen deflections, against the
// numbers of docs/METHOD.md section 7 worked by hand.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim_obstacles/force_law.hpp"
#include "sim_obstacles/obstacle_spec.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle::sim;

namespace {

ForceLaw law_of(ObstacleType type) {
  ObstacleSpec s;
  s.type = type;
  return cord_force_law(obstacle_defaults(s));
}

bool mentions(const std::vector<std::string>& lines, const std::string& word) {
  for (const std::string& l : lines)
    if (l.find(word) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_GROUP(ForceLaws){};

// Bungee: 250 N/m below 8 cm, 70 N/m beyond (paper): 12.5 N at 5 cm, 20 N at
// 8 cm, 20 + 70 x 0.04 = 22.8 N at 12 cm.
TEST(ForceLaws, BungeeIsPiecewiseLinearAndContinuousAtEightCentimetres) {
  const ForceLaw b = law_of(ObstacleType::kBungee);
  DOUBLES_EQUAL(0.0, law_force_N(b, 0.0), 1e-12);
  DOUBLES_EQUAL(12.5, law_force_N(b, 0.05), 1e-9);
  DOUBLES_EQUAL(20.0, law_force_N(b, 0.08), 1e-9);
  DOUBLES_EQUAL(22.8, law_force_N(b, 0.12), 1e-9);
  // Continuous at the knee, with the slope changing from 250 to 70 N/m.
  const double h = 1e-7;
  DOUBLES_EQUAL(law_force_N(b, 0.08 - h), law_force_N(b, 0.08 + h), 1e-4);
  DOUBLES_EQUAL(250.0, (law_force_N(b, 0.08 - h) - law_force_N(b, 0.08 - 2 * h)) / h, 1e-3);
  DOUBLES_EQUAL(70.0, (law_force_N(b, 0.08 + 2 * h) - law_force_N(b, 0.08 + h)) / h, 1e-3);
}

// force_scale scales the whole law: at 4 x, 50 N at 5 cm and 4 x 22.8 N at
// 12 cm; its stored energy scales with it (the law stays conservative).
TEST(ForceLaws, BungeeForceScaleScalesTheWholeLaw) {
  ObstacleSpec spec;
  spec.type = ObstacleType::kBungee;
  spec.force_scale = 4.0;
  const ForceLaw b4 = cord_force_law(obstacle_defaults(spec));
  DOUBLES_EQUAL(50.0, law_force_N(b4, 0.05), 1e-9);
  DOUBLES_EQUAL(4.0 * 22.8, law_force_N(b4, 0.12), 1e-9);
  spec.force_scale = 0.5;
  const ForceLaw half = cord_force_law(obstacle_defaults(spec));
  DOUBLES_EQUAL(0.5 * 22.8, law_force_N(half, 0.12), 1e-9);
  // Energy: the integral of the force, 4 x the paper's law's.
  const ForceLaw b1 = law_of(ObstacleType::kBungee);
  DOUBLES_EQUAL(4.0 * law_energy_J(b1, 0.15), law_energy_J(b4, 0.15), 1e-12);
  double integral_J = 0.0;
  const int n = 15000;
  for (int i = 0; i < n; ++i) integral_J += law_force_N(b4, (i + 0.5) * 0.15 / n) * 0.15 / n;
  DOUBLES_EQUAL(integral_J, law_energy_J(b4, 0.15), 1e-6);
  // The default is the paper's law.
  ObstacleSpec plain;
  plain.type = ObstacleType::kBungee;
  DOUBLES_EQUAL(1.0, *obstacle_defaults(plain).force_scale, 0.0);
}

// Three bungees in series: each takes a third of the deflection, so the
// stiffness is 250 / 3 N/m up to 24 cm and 70 / 3 beyond.
TEST(ForceLaws, SoftBungeeIsThreeInSeries) {
  const ForceLaw b = law_of(ObstacleType::kBungee);
  const ForceLaw s = law_of(ObstacleType::kSoftBungee);
  DOUBLES_EQUAL(250.0 / 3.0 * 0.06, law_force_N(s, 0.06), 1e-9);
  DOUBLES_EQUAL(20.0, law_force_N(s, 0.24), 1e-9);
  DOUBLES_EQUAL(20.0 + 70.0 / 3.0 * 0.06, law_force_N(s, 0.30), 1e-9);
  for (double d = 0.0; d < 0.5; d += 0.01) DOUBLES_EQUAL(law_force_N(b, d / 3.0), law_force_N(s, d), 1e-12);
}

// Rope: nothing while slack (0.05 m, assumed), then 5000 N/m (assumed).
TEST(ForceLaws, RopeIsZeroWhileSlackThenStiff) {
  const ForceLaw r = law_of(ObstacleType::kRope);
  DOUBLES_EQUAL(0.0, law_force_N(r, 0.03), 0.0);
  DOUBLES_EQUAL(0.0, law_force_N(r, 0.05), 0.0);
  DOUBLES_EQUAL(50.0, law_force_N(r, 0.06), 1e-9);
  DOUBLES_EQUAL(250.0, law_force_N(r, 0.10), 1e-9);
  ObstacleSpec spec;
  spec.type = ObstacleType::kRope;
  spec.slack_m = 0.1;
  spec.stiffness_Npm = 1000.0;
  const ForceLaw custom = cord_force_law(obstacle_defaults(spec));
  DOUBLES_EQUAL(0.0, law_force_N(custom, 0.09), 0.0);
  DOUBLES_EQUAL(20.0, law_force_N(custom, 0.12), 1e-9);
}

// Rigid bar: stiff, damped, never pulls (a bar cannot hold a leg that leaves it).
TEST(ForceLaws, RigidBarIsStiffAndNeverPulls) {
  const ForceLaw r = law_of(ObstacleType::kRigid);
  DOUBLES_EQUAL(kRigidStiffness_Npm * 1e-4, law_force_N(r, 1e-4, 0.0), 1e-9);
  DOUBLES_EQUAL(kRigidStiffness_Npm * 1e-4 + kRigidDamping_Nspm * 0.01, law_force_N(r, 1e-4, 0.01), 1e-9);
  DOUBLES_EQUAL(0.0, law_force_N(r, 1e-4, -1.0), 0.0);
  CHECK(law_force_N(r, 1e-3) > 100.0);  // 1 mm holds 200 N: effectively unyielding
}

TEST(ForceLaws, WireDefaultsAndBreakForce) {
  const ForceLaw w = law_of(ObstacleType::kWire);
  DOUBLES_EQUAL(5.0, w.break_force_N, 0.0);
  DOUBLES_EQUAL(5.0, law_force_N(w, 0.005), 1e-9);  // 1000 N/m (assumed): breaks at 5 mm
}

TEST(ForceLaws, StiffnessOverridesTheBungeeSmallDeflectionStiffnessOnly) {
  ObstacleSpec spec;
  spec.type = ObstacleType::kBungee;
  spec.stiffness_Npm = 500.0;
  const ForceLaw b = cord_force_law(obstacle_defaults(spec));
  DOUBLES_EQUAL(25.0, law_force_N(b, 0.05), 1e-9);
  DOUBLES_EQUAL(40.0 + 70.0 * 0.02, law_force_N(b, 0.10), 1e-9);
}

TEST_GROUP(ObstacleSpecs){};

TEST(ObstacleSpecs, NamesRoundTrip) {
  const ObstacleType all[] = {ObstacleType::kBungee, ObstacleType::kSoftBungee, ObstacleType::kRope,
                              ObstacleType::kRigid,  ObstacleType::kWire,       ObstacleType::kNet,
                              ObstacleType::kVines};
  for (ObstacleType t : all) {
    ObstacleType back = ObstacleType::kBungee;
    CHECK(parse_obstacle_type(obstacle_type_name(t), back));
    CHECK(back == t);
  }
  STRCMP_EQUAL("soft_bungee", obstacle_type_name(ObstacleType::kSoftBungee));
  ObstacleType t = ObstacleType::kRope;
  CHECK_FALSE(parse_obstacle_type("Bungee", t));
  CHECK_FALSE(parse_obstacle_type("softbungee", t));
  CHECK(t == ObstacleType::kRope);  // untouched on failure
}

TEST(ObstacleSpecs, DefaultsFillOnlyWhatIsUnset) {
  ObstacleSpec net;
  net.type = ObstacleType::kNet;
  net.x_m = 1.0;
  const ObstacleSpec n = obstacle_defaults(net);
  DOUBLES_EQUAL(0.076, *n.height_m, 0.0);
  DOUBLES_EQUAL(0.14, *n.mesh_m, 0.0);
  DOUBLES_EQUAL(1.0, n.x_m, 0.0);
  ObstacleSpec vines;
  vines.type = ObstacleType::kVines;
  vines.depth_m = 0.1;
  const ObstacleSpec v = obstacle_defaults(vines);
  DOUBLES_EQUAL(0.1, *v.depth_m, 0.0);
  DOUBLES_EQUAL(20.0, *v.density_per_m, 0.0);
  ObstacleSpec cord;
  cord.type = ObstacleType::kWire;
  const ObstacleSpec c = obstacle_defaults(cord);
  DOUBLES_EQUAL(kDefaultCordHeight_m, *c.height_m, 0.0);
  DOUBLES_EQUAL(5.0, *c.break_force_N, 0.0);
}

TEST(ObstacleSpecs, AssumptionsNameTheAssumedValuesInUse) {
  ObstacleSpec rope;
  rope.type = ObstacleType::kRope;
  const std::vector<std::string> a = obstacle_assumptions(rope);
  CHECK(mentions(a, "rope slack 0.05 m (assumed)"));
  CHECK(mentions(a, "rope taut stiffness 5000 N/m (assumed)"));
  CHECK(mentions(a, "cord height 0.15 m (assumed)"));
  rope.slack_m = 0.02;
  rope.height_m = 0.1;
  const std::vector<std::string> b = obstacle_assumptions(rope);
  CHECK_FALSE(mentions(b, "slack"));
  CHECK_FALSE(mentions(b, "height"));
  CHECK(mentions(b, "taut stiffness"));
  ObstacleSpec bungee;
  bungee.type = ObstacleType::kBungee;
  bungee.height_m = 0.2;
  const std::vector<std::string> c = obstacle_assumptions(bungee);
  LONGS_EQUAL(1, static_cast<long>(c.size()));  // the sideways reading; 250/70 N/m are the paper's
  CHECK(mentions(c, "sideways"));
  for (const std::string& l : a) CHECK(l.find("(assumed)") != std::string::npos);
}

namespace {

/// Composite Simpson's rule of law_force_N (rate 0) over [0, d]: an
/// integration independent of the closed form. Even interval count; the
/// law's kinks (slack, knee) cost at most O(h^2) each.
double integrated_energy_J(const ForceLaw& law, double d_m) {
  const int n = 200000;
  const double h = d_m / n;
  double sum = law_force_N(law, 0.0) + law_force_N(law, d_m);
  for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * law_force_N(law, i * h);
  return sum * h / 3.0;
}

}  // namespace

// law_energy_J against numerical integration of the force, and its derivative
// against the force, for every shape of the law: linear, knee, series, slack.
TEST(ForceLaws, EnergyIsTheIntegralOfTheSpringForce) {
  ForceLaw rope_in_series = law_of(ObstacleType::kRope);
  rope_in_series.series_count = 2;
  ForceLaw damped = law_of(ObstacleType::kRigid);  // the damping is not stored
  const struct {
    const char* name;
    ForceLaw law;
  } laws[] = {{"bungee", law_of(ObstacleType::kBungee)}, {"soft bungee", law_of(ObstacleType::kSoftBungee)},
              {"rope", law_of(ObstacleType::kRope)},     {"rope x2", rope_in_series},
              {"rigid", damped},                          {"wire", law_of(ObstacleType::kWire)}};
  for (const auto& l : laws) {
    for (double d : {0.0, 0.01, 0.04, 0.08, 0.13, 0.3}) {
      const double e = law_energy_J(l.law, d);
      const double numeric = integrated_energy_J(l.law, d);
      DOUBLES_EQUAL(numeric, e, 1e-9 * (1.0 + numeric));
      const double h = 1e-7;
      if (d > h) {
        const double slope = (law_energy_J(l.law, d + h) - law_energy_J(l.law, d - h)) / (2.0 * h);
        DOUBLES_EQUAL(law_force_N(l.law, d), slope, 1e-5 * (1.0 + law_force_N(l.law, d)));
      }
    }
  }
  // By hand: bungee 12 cm, 1/2 250 0.08^2 + 20 x 0.04 + 1/2 70 0.04^2 = 0.8 + 0.8 + 0.056 = 1.656 J.
  DOUBLES_EQUAL(1.656, law_energy_J(law_of(ObstacleType::kBungee), 0.12), 1e-12);
}
