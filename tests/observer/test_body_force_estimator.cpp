// The body-force estimator against closed forms: the momentum balance of a
// robot whose foot forces and body force are given (the residuals formed as
// J^T F, the accelerometer as the balance's specific force), the step
// response of its two first-order filters, the pitch rotation, the held
// decision's dwell and release, and the held estimate on a bad input.
#include <cmath>

#include "observer/body_force_estimator.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;

namespace {

constexpr int kLegs = 4;
constexpr double kMass_kg = 13.3;
constexpr double kG = 9.81;
using Estimator = BodyForceEstimator<double, kLegs>;
using Legs = BodyForceLegInput<double>[kLegs];

/// Four foot Jacobians of a bent planar leg (|det| well above the floor), each different.
Mat2<double> jacobian(int i) {
  const double a = 0.3 + 0.2 * i, b = 1.2 + 0.1 * i, l = 0.206;
  Mat2<double> J;
  J << l * std::cos(a) + l * std::cos(a + b), l * std::cos(a + b), -l * std::sin(a) - l * std::sin(a + b),
      -l * std::sin(a + b);
  return J;
}

/// A robot at rest-or-accelerating with ground forces `feet` on its four feet
/// and `body_N` on its torso (both in the body frame): the residuals J^T F,
/// and the accelerometer's specific force (sum of forces other than gravity) / m.
struct Balance {
  Vec2<double> feet[kLegs];
  Vec2<double> body_N;
  void fill(Legs& legs, BodyImuSample<double>& imu) const {
    Vec2<double> sum = body_N;
    for (int i = 0; i < kLegs; ++i) {
      legs[i].foot_jacobian_m = jacobian(i);
      legs[i].residual_Nm = jacobian(i).transpose() * feet[i];
      legs[i].valid = true;
      sum += feet[i];
    }
    imu = BodyImuSample<double>{};
    imu.specific_force_x_mps2 = sum.x() / kMass_kg;
    imu.specific_force_z_mps2 = sum.y() / kMass_kg;
    imu.valid = true;
  }
};

Balance standing_with(const Vec2<double>& body_N, double accel_x_mps2) {
  Balance b;
  // The feet carry the weight unevenly and push the body forward at accel_x.
  const double shares[kLegs] = {0.2, 0.3, 0.24, 0.26};
  for (int i = 0; i < kLegs; ++i)
    b.feet[i] = Vec2<double>(kMass_kg * accel_x_mps2 * shares[i], kMass_kg * kG * shares[i] - body_N.y() * shares[i]);
  b.body_N = body_N;
  return b;
}

BodyForceConfig<double> config() {
  BodyForceConfig<double> c;
  c.total_mass_kg = kMass_kg;
  return c;
}

}  // namespace

TEST_GROUP(BodyForce){};

// Constant loads: the estimate converges to the body force of the balance,
// whatever the feet carry and however the body accelerates.
TEST(BodyForce, ConvergesToTheBalancesBodyForce) {
  Estimator e;
  CHECK(e.configure(config()) == BodyForceConfigStatus::kOk);
  const Vec2<double> body(-23.0, 6.5);
  const Balance b = standing_with(body, 0.8);
  Legs legs;
  BodyImuSample<double> imu;
  b.fill(legs, imu);
  for (int k = 0; k < 3000; ++k) e.step(imu, legs, 1.0);
  DOUBLES_EQUAL(body.x(), e.output().force_body_N.x(), 1e-9);
  DOUBLES_EQUAL(body.y(), e.output().force_body_N.y(), 1e-9);
  DOUBLES_EQUAL(23.0, e.output().against_travel_N, 1e-9);
  CHECK_TRUE(e.output().held);
}

// A body force appearing at t = 0 shows through the two first-order filters:
// 1 - (t1 e^-t/t1 - t2 e^-t/t2) / (t1 - t2), within the discretisations' error.
TEST(BodyForce, StepResponseIsTheTwoFiltersInSeries) {
  Estimator e;
  const BodyForceConfig<double> c = config();
  CHECK(e.configure(c) == BodyForceConfigStatus::kOk);
  Legs legs;
  BodyImuSample<double> imu;
  standing_with(Vec2<double>::Zero(), 0.0).fill(legs, imu);
  e.step(imu, legs, 1.0);
  // The force arrives on the torso; the feet are unchanged this instant, so
  // the body accelerates: only the IMU term moves (as in a real push).
  Balance pushed = standing_with(Vec2<double>::Zero(), 0.0);
  pushed.body_N = Vec2<double>(-30.0, 0.0);
  pushed.fill(legs, imu);
  const double t1 = c.input_time_constant_s, t2 = c.output_time_constant_s;
  for (int k = 1; k <= 600; ++k) {
    e.step(imu, legs, 1.0);
    const double t = k * c.period_s;
    const double expected = -30.0 * (1.0 - (t1 * std::exp(-t / t1) - t2 * std::exp(-t / t2)) / (t1 - t2));
    DOUBLES_EQUAL(expected, e.output().force_body_N.x(), 0.01 * 30.0);
  }
}

// With the IMU's pitch, the world force is the body force rotated by it.
TEST(BodyForce, WorldForceIsRotatedByThePitch) {
  Estimator e;
  CHECK(e.configure(config()) == BodyForceConfigStatus::kOk);
  const double pitch = 0.2;
  const Vec2<double> world(-18.0, 4.0);
  // The body frame sees the world force rotated by -pitch (x c - z s, x s + z c).
  const Vec2<double> body(world.x() * std::cos(pitch) - world.y() * std::sin(pitch),
                          world.x() * std::sin(pitch) + world.y() * std::cos(pitch));
  Legs legs;
  BodyImuSample<double> imu;
  standing_with(body, 0.0).fill(legs, imu);
  imu.has_pitch = true;
  imu.pitch_rad = pitch;
  for (int k = 0; k < 3000; ++k) e.step(imu, legs, 1.0);
  DOUBLES_EQUAL(world.x(), e.output().force_world_N.x(), 1e-4);  // the core's sin/cos: ~1e-7 relative
  DOUBLES_EQUAL(world.y(), e.output().force_world_N.y(), 1e-4);
}

// Held after the dwell above the threshold, not before; against travel means
// the other sign walking backward; released below the release threshold.
TEST(BodyForce, HeldAfterTheDwellAndReleasedBelowTheReleaseThreshold) {
  for (double travel : {1.0, -1.0}) {
    Estimator e;
    const BodyForceConfig<double> c = config();
    CHECK(e.configure(c) == BodyForceConfigStatus::kOk);
    Legs legs;
    BodyImuSample<double> imu;
    standing_with(Vec2<double>::Zero(), 0.0).fill(legs, imu);
    e.step(imu, legs, travel);
    standing_with(Vec2<double>(-travel * 25.0, 0.0), 0.0).fill(legs, imu);
    const int dwell = static_cast<int>(std::lround(c.held_dwell_s / c.period_s));
    int first_above = -1, first_held = -1;
    for (int k = 1; k < 3000; ++k) {
      const BodyForceOutput<double>& o = e.step(imu, legs, travel);
      if (first_above < 0 && o.against_travel_N > c.held_threshold_N) first_above = k;
      if (first_held < 0 && o.held) first_held = k;
    }
    CHECK_TRUE(first_above > 0);
    LONGS_EQUAL(first_above + dwell, first_held);
    // The same force along travel never holds the robot.
    Estimator along;
    CHECK(along.configure(c) == BodyForceConfigStatus::kOk);
    standing_with(Vec2<double>(travel * 25.0, 0.0), 0.0).fill(legs, imu);
    for (int k = 0; k < 3000; ++k) CHECK_FALSE(along.step(imu, legs, travel).held);
    // Released: 10 N (between the thresholds) keeps it held, 5 N lets go.
    standing_with(Vec2<double>(-travel * 10.0, 0.0), 0.0).fill(legs, imu);
    for (int k = 0; k < 3000; ++k) e.step(imu, legs, travel);
    CHECK_TRUE(e.output().held);
    standing_with(Vec2<double>(-travel * 5.0, 0.0), 0.0).fill(legs, imu);
    for (int k = 0; k < 3000; ++k) e.step(imu, legs, travel);
    CHECK_FALSE(e.output().held);
  }
}

// A bad input holds the estimate (and says why); a good one resumes.
TEST(BodyForce, BadInputsHoldTheEstimate) {
  Estimator e;
  CHECK(e.configure(config()) == BodyForceConfigStatus::kOk);
  Legs legs;
  BodyImuSample<double> imu;
  standing_with(Vec2<double>(-20.0, 0.0), 0.0).fill(legs, imu);
  for (int k = 0; k < 2000; ++k) e.step(imu, legs, 1.0);
  const Vec2<double> before = e.output().force_body_N;
  BodyImuSample<double> bad = imu;
  bad.valid = false;
  LONGS_EQUAL(kBodyForceImuUnusable, e.step(bad, legs, 1.0).faults);
  bad = imu;
  bad.specific_force_x_mps2 = std::nan("");
  LONGS_EQUAL(kBodyForceImuUnusable, e.step(bad, legs, 1.0).faults);
  Legs faulty;
  standing_with(Vec2<double>(-20.0, 0.0), 0.0).fill(faulty, imu);
  faulty[2].valid = false;
  LONGS_EQUAL(kBodyForceLegUnusable, e.step(imu, faulty, 1.0).faults);
  standing_with(Vec2<double>(-20.0, 0.0), 0.0).fill(faulty, imu);
  faulty[1].foot_jacobian_m << 0.2, 0.1, 0.4, 0.2;  // straight leg: det 0
  LONGS_EQUAL(kBodyForceLegSingular, e.step(imu, faulty, 1.0).faults);
  CHECK(before == e.output().force_body_N);
  LONGS_EQUAL(kBodyForceOk, e.step(imu, legs, 1.0).faults);
}

TEST(BodyForce, RefusesConfigurationsItCannotRun) {
  BodyForceConfig<double> c = config();
  c.total_mass_kg = 0.0;
  CHECK(Estimator::check(c) == BodyForceConfigStatus::kBadMass);
  c = config();
  c.output_time_constant_s = 1e-4;  // below the period
  CHECK(Estimator::check(c) == BodyForceConfigStatus::kBadFilter);
  c = config();
  c.release_threshold_N = 20.0;  // above the held threshold
  CHECK(Estimator::check(c) == BodyForceConfigStatus::kBadThreshold);
  c = config();
  c.held_dwell_s = -1.0;
  CHECK(Estimator::check(c) == BodyForceConfigStatus::kBadDwell);
  Estimator e;
  CHECK(e.configure(c) == BodyForceConfigStatus::kBadDwell);
  BodyImuSample<double> imu;
  Legs legs;
  CHECK_FALSE(e.step(imu, legs, 1.0).held);  // unconfigured: nothing
}

// Float compiles and agrees (the scalar of the boards).
TEST(BodyForce, FloatAgreesWithDouble) {
  BodyForceEstimator<float, kLegs> f;
  BodyForceConfig<float> c;
  c.total_mass_kg = static_cast<float>(kMass_kg);
  CHECK(f.configure(c) == BodyForceConfigStatus::kOk);
  Legs legs;
  BodyImuSample<double> imu;
  standing_with(Vec2<double>(-23.0, 6.5), 0.3).fill(legs, imu);
  BodyForceLegInput<float> fl[kLegs];
  for (int i = 0; i < kLegs; ++i) {
    fl[i].residual_Nm = legs[i].residual_Nm.cast<float>();
    fl[i].foot_jacobian_m = legs[i].foot_jacobian_m.cast<float>();
    fl[i].valid = true;
  }
  BodyImuSample<float> fi;
  fi.specific_force_x_mps2 = static_cast<float>(imu.specific_force_x_mps2);
  fi.specific_force_z_mps2 = static_cast<float>(imu.specific_force_z_mps2);
  fi.valid = true;
  for (int k = 0; k < 3000; ++k) f.step(fi, fl, 1.0f);
  DOUBLES_EQUAL(-23.0, static_cast<double>(f.output().force_body_N.x()), 1e-3);
  DOUBLES_EQUAL(6.5, static_cast<double>(f.output().force_body_N.y()), 1e-3);
}
