// ScalarMath: the core's own sin/cos/exp (no libm in the core) against libm,
// which is a fine oracle here: the tests run on the host only.
#include "leg_test_support.hpp"

#include <CppUTest/TestHarness.h>

using untangle::exp_neg_unit;
using untangle::in_range;
using untangle::sin_cos;

namespace {

struct TrigError {
  double max_abs = 0.0;
  double at = 0.0;
};

// Dense uniform grid on [-lim, lim], both sin and cos, against std:: in double
// (for the float build the reference is the double sin of the float input, so
// only the float implementation's own error is measured).
TrigError double_trig_error(double lim, int n) {
  TrigError e;
  for (int i = 0; i <= n; ++i) {
    const double x = -lim + 2.0 * lim * static_cast<double>(i) / static_cast<double>(n);
    const untangle::SinCos<double> r = sin_cos(x);
    const double d = std::fmax(std::fabs(r.sin - std::sin(x)), std::fabs(r.cos - std::cos(x)));
    if (d > e.max_abs) e = {d, x};
  }
  return e;
}

TrigError float_trig_error(double lim, int n) {
  TrigError e;
  for (int i = 0; i <= n; ++i) {
    const float x = static_cast<float>(-lim + 2.0 * lim * static_cast<double>(i) / static_cast<double>(n));
    const untangle::SinCos<float> r = sin_cos(x);
    const double xd = static_cast<double>(x);
    const double d = std::fmax(std::fabs(static_cast<double>(r.sin) - std::sin(xd)),
                               std::fabs(static_cast<double>(r.cos) - std::cos(xd)));
    if (d > e.max_abs) e = {d, xd};
  }
  return e;
}

}  // namespace

TEST_GROUP(ScalarMath){};

// Joint angles and their sums (hip + knee reaches ~2 pi, with ab/ad more):
// |x| <= 4 pi densely (step ~6e-5 rad). Measured max error 1.11e-16 (half an
// ulp of 1: the result is correctly rounded or one ulp off). Bound 2.5e-16 =
// ~1 ulp of 1 plus margin, far below what a wrong coefficient or a bad range
// reduction (errors >= 1e-12) would give.
TEST(ScalarMath, SinCosDoubleOnJointRange) {
  const TrigError e = double_trig_error(4.0 * legtest::kPi, 400000);
  DOUBLES_EQUAL(0.0, e.max_abs, 2.5e-16);
}

// Larger arguments (up to 100 rad, and the clamp limit 1024) exercise the
// three-part Cody-Waite reduction: k up to 652. Measured max 1.11e-16.
TEST(ScalarMath, SinCosDoubleLargeArguments) {
  DOUBLES_EQUAL(0.0, double_trig_error(100.0, 200000).max_abs, 2.5e-16);
  DOUBLES_EQUAL(0.0, double_trig_error(1024.0, 200000).max_abs, 2.5e-16);
  // Points right at multiples of pi/2, where the reduction switches quadrant.
  for (int k = -64; k <= 64; ++k) {
    for (double eps : {-1e-9, 0.0, 1e-9}) {
      const double x = k * 0.5 * legtest::kPi + eps;
      const untangle::SinCos<double> r = sin_cos(x);
      DOUBLES_EQUAL(std::sin(x), r.sin, 2.5e-16);
      DOUBLES_EQUAL(std::cos(x), r.cos, 2.5e-16);
    }
  }
}

// Float build (motor board). Measured max error 8.3e-8 on |x| <= 4 pi,
// 8.2e-8 up to 100 rad, 8.0e-8 up to 1024 rad: below one float ulp of 1
// (1.19e-7). Bound 1.5e-7 ("a few 1e-7" would hide a lost bit of reduction).
TEST(ScalarMath, SinCosFloat) {
  DOUBLES_EQUAL(0.0, float_trig_error(4.0 * legtest::kPi, 400000).max_abs, 1.5e-7);
  DOUBLES_EQUAL(0.0, float_trig_error(100.0, 200000).max_abs, 1.5e-7);
  DOUBLES_EQUAL(0.0, float_trig_error(1024.0, 200000).max_abs, 1.5e-7);
}

TEST(ScalarMath, SinCosExactPointsAndWrappers) {
  const untangle::SinCos<double> z = sin_cos(0.0);
  DOUBLES_EQUAL(0.0, z.sin, 0.0);
  DOUBLES_EQUAL(1.0, z.cos, 0.0);
  // Odd/even symmetry must hold exactly: mirror-symmetric legs rely on it.
  std::mt19937 rng(legtest::kSeed);
  std::uniform_real_distribution<double> d(-20.0, 20.0);
  for (int i = 0; i < 2000; ++i) {
    const double x = d(rng);
    DOUBLES_EQUAL(-sin_cos(x).sin, sin_cos(-x).sin, 0.0);
    DOUBLES_EQUAL(sin_cos(x).cos, sin_cos(-x).cos, 0.0);
    DOUBLES_EQUAL(sin_cos(x).sin, untangle::sin_rad(x), 0.0);
    DOUBLES_EQUAL(sin_cos(x).cos, untangle::cos_rad(x), 0.0);
  }
}

// Out-of-range arguments are clamped to +-kMaxTrigArgRad = 1024: the result is
// the (finite, accurate) value at the clamp, never NaN, for huge finite values
// and for infinities alike.
TEST(ScalarMath, SinCosClampsOutOfRange) {
  const double bound = static_cast<double>(untangle::kMaxTrigArgRad);
  const untangle::SinCos<double> at_bound = sin_cos(bound);
  DOUBLES_EQUAL(std::sin(bound), at_bound.sin, 2.5e-16);
  DOUBLES_EQUAL(std::cos(bound), at_bound.cos, 2.5e-16);
  for (double x : {1025.0, 1e6, 1e30, std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity()}) {
    const untangle::SinCos<double> r = sin_cos(x);
    const untangle::SinCos<double> rn = sin_cos(-x);
    DOUBLES_EQUAL(at_bound.sin, r.sin, 0.0);
    DOUBLES_EQUAL(at_bound.cos, r.cos, 0.0);
    DOUBLES_EQUAL(-at_bound.sin, rn.sin, 0.0);
    DOUBLES_EQUAL(at_bound.cos, rn.cos, 0.0);
  }
  const untangle::SinCos<float> f = sin_cos(std::numeric_limits<float>::infinity());
  const untangle::SinCos<float> fb = sin_cos(1024.0f);
  CHECK_TRUE(std::isfinite(f.sin) && std::isfinite(f.cos));
  CHECK_TRUE(f.sin == fb.sin && f.cos == fb.cos);
}

// e^{-a} on [0, 1], the observer's discretisation. Measured: double 1.6e-15
// absolute (the four squarings multiply the series' relative error by 16),
// float 8.5e-7 absolute. Bounds 3e-15 and 1.5e-6.
TEST(ScalarMath, ExpNegUnit) {
  double ed = 0.0;
  double ef = 0.0;
  for (int i = 0; i <= 100000; ++i) {
    const double a = static_cast<double>(i) / 100000.0;
    ed = std::fmax(ed, std::fabs(exp_neg_unit(a) - std::exp(-a)));
    const float af = static_cast<float>(a);
    ef = std::fmax(ef, std::fabs(static_cast<double>(exp_neg_unit(af)) - std::exp(-static_cast<double>(af))));
  }
  DOUBLES_EQUAL(0.0, ed, 3e-15);
  DOUBLES_EQUAL(0.0, ef, 1.5e-6);
}

// Arguments outside [0, 1] are clamped: e^0 = 1 below, e^-1 above.
TEST(ScalarMath, ExpNegUnitClamps) {
  for (double a : {-1e-12, -0.5, -1e300, -std::numeric_limits<double>::infinity()}) {
    DOUBLES_EQUAL(1.0, exp_neg_unit(a), 0.0);
  }
  for (double a : {1.0 + 1e-12, 2.0, 1e300, std::numeric_limits<double>::infinity()}) {
    DOUBLES_EQUAL(exp_neg_unit(1.0), exp_neg_unit(a), 0.0);
    DOUBLES_EQUAL(std::exp(-1.0), exp_neg_unit(a), 3e-15);
  }
  CHECK_TRUE(exp_neg_unit(-3.0f) == 1.0f);
  CHECK_TRUE(exp_neg_unit(7.0f) == exp_neg_unit(1.0f));
}

// in_range is the core's input guard: NaN must be reported out of range (both
// comparisons are false for NaN), and the bounds are inclusive.
TEST(ScalarMath, InRangeAndBasics) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(in_range(nan, -1.0, 1.0));
  CHECK_FALSE(in_range(std::numeric_limits<float>::quiet_NaN(), -1.0f, 1.0f));
  CHECK_FALSE(in_range(std::numeric_limits<double>::infinity(), -1.0, 1.0));
  CHECK_TRUE(in_range(-1.0, -1.0, 1.0));
  CHECK_TRUE(in_range(1.0, -1.0, 1.0));
  CHECK_FALSE(in_range(1.0 + 1e-15, -1.0, 1.0));
  CHECK_FALSE(in_range(0.0, nan, 1.0));
  DOUBLES_EQUAL(2.0, untangle::abs_value(-2.0), 0.0);
  DOUBLES_EQUAL(-1.0, untangle::sign_of(-3.0), 0.0);
  DOUBLES_EQUAL(0.0, untangle::sign_of(0.0), 0.0);
  DOUBLES_EQUAL(1.0, untangle::sign_of(1e-300), 0.0);
  DOUBLES_EQUAL(-0.5, untangle::clamp_value(-7.0, -0.5, 0.5), 0.0);
  DOUBLES_EQUAL(0.5, untangle::clamp_value(7.0, -0.5, 0.5), 0.0);
}

// NaN arguments (regression: before commit 8555ec6 clamp_value passed a NaN
// through, so sin_cos(NaN) converted NaN to int32_t, undefined behaviour, and
// returned NaN; exp_neg_unit(NaN) returned NaN). clamp_value now maps NaN to
// its lower bound, so the results are the defined values at the lower clamp:
// sin_cos(NaN) = sin_cos(-1024), exp_neg_unit(NaN) = e^0 = 1.
TEST(ScalarMath, NaNArgumentsGiveDefinedValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const float nanf = std::numeric_limits<float>::quiet_NaN();
  DOUBLES_EQUAL(-2.0, untangle::clamp_value(nan, -2.0, 3.0), 0.0);
  const untangle::SinCos<double> r = sin_cos(nan);
  const untangle::SinCos<double> lo = sin_cos(-static_cast<double>(untangle::kMaxTrigArgRad));
  CHECK_TEXT(std::isfinite(r.sin) && std::isfinite(r.cos), "sin_cos(NaN) is not finite");
  DOUBLES_EQUAL(lo.sin, r.sin, 0.0);
  DOUBLES_EQUAL(lo.cos, r.cos, 0.0);
  const untangle::SinCos<float> rf = sin_cos(nanf);
  CHECK_TEXT(std::isfinite(rf.sin) && std::isfinite(rf.cos), "sin_cos<float>(NaN) is not finite");
  DOUBLES_EQUAL(1.0, exp_neg_unit(nan), 0.0);
  CHECK_TRUE(exp_neg_unit(nanf) == 1.0f);
}

// atan2_value for float and double against libm's atan2 (of the same inputs,
// in double): every quadrant and octant, the table's eighths and the points
// half-way between them (where the series argument is largest), the axes,
// and magnitudes from 1e-6 to 1e3.
namespace {

template <typename T> double atan2_worst_error(int n) {
  double worst = 0.0;
  const double radii[] = {1e-6, 0.013, 0.4, 1.0, 1e3};
  for (double r : radii)
    for (int i = 0; i < n; ++i) {
      const double angle = -legtest::kPi + 2.0 * legtest::kPi * static_cast<double>(i) / static_cast<double>(n);
      const T y = static_cast<T>(r * std::sin(angle));
      const T x = static_cast<T>(r * std::cos(angle));
      const double got = static_cast<double>(untangle::atan2_value(y, x));
      worst = std::fmax(worst, std::fabs(got - std::atan2(static_cast<double>(y), static_cast<double>(x))));
    }
  for (int k = 0; k <= 16; ++k) {  // t = k / 16: the eighths and the midpoints between them
    const T t = static_cast<T>(k) / T(16);
    worst = std::fmax(worst, std::fabs(static_cast<double>(untangle::atan2_value(t, T(1))) -
                                       std::atan2(static_cast<double>(t), 1.0)));
  }
  return worst;
}

}  // namespace

TEST(ScalarMath, Atan2AgainstLibm) {
  const double d = atan2_worst_error<double>(20000);
  const double f = atan2_worst_error<float>(20000);
  std::printf("\n  atan2_value: worst error %.2e rad (double), %.2e rad (float)\n", d, f);
  CHECK(d < 1e-15);  // a few ulp of pi
  CHECK(f < 5e-7);   // a few float ulp of pi
  DOUBLES_EQUAL(legtest::kPi, untangle::atan2_value(0.0, -1.0), 0.0);  // +pi on the negative axis, not -pi
  DOUBLES_EQUAL(-legtest::kPi / 2, untangle::atan2_value(-2.0, 0.0), 0.0);
  DOUBLES_EQUAL(0.0, untangle::atan2_value(0.0, 0.0), 0.0);
}
