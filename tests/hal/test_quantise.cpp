// Fixed-point quantisation: clamp, then round to nearest; NaN defined and
// flagged. Checked against double-precision arithmetic and, for whole
// fields, exhaustively (every raw count survives dequantise -> quantise).
//
// The codec computes in integer arithmetic on IEEE-754 bit patterns (no FPU on
// the Cortex-M3 build). The second half of this file checks it bit for bit
// against the float code it replaced (reference::*, run on the host FPU), and
// the bit-pattern helpers against the host's own float operations.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "hal/link/float_bits_math.hpp"
#include "hal/link/link_codec.hpp"
#include "hal/link/quantise.hpp"
#include "link_test_support.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle::link;

namespace {

constexpr FieldSpec kUnitSpec{1.0f, -100, 100};
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

void check_quantised(const Quantised& q, int32_t raw, QuantStatus status) {
  LONGS_EQUAL(raw, q.raw);
  LONGS_EQUAL(static_cast<int>(status), static_cast<int>(q.status));
}

}  // namespace

TEST_GROUP(Quantisation){};

TEST(Quantisation, ClampsAtBothEnds) {
  check_quantised(quantise(1.0f, kFootholdSpec), 10000, QuantStatus::kExact);
  check_quantised(quantise(-1.0f, kFootholdSpec), -10000, QuantStatus::kExact);
  check_quantised(quantise(1.00051f, kFootholdSpec), 10000, QuantStatus::kClamped);
  check_quantised(quantise(-7.0f, kFootholdSpec), -10000, QuantStatus::kClamped);
  check_quantised(quantise(kInf, kFootholdSpec), 10000, QuantStatus::kClamped);
  check_quantised(quantise(-kInf, kFootholdSpec), -10000, QuantStatus::kClamped);
  check_quantised(quantise(-0.001f, kClearanceSpec), 0, QuantStatus::kClamped);
  check_quantised(quantise(3.0e38f, kParamValueSpec), 1000000000, QuantStatus::kClamped);  // overflows to inf when scaled
  check_quantised(quantise(-40.0f, kJointTorqueSpec), -32000, QuantStatus::kClamped);
  check_quantised(clamp_raw(70000, kTimeMsSpec), 60000, QuantStatus::kClamped);
  check_quantised(clamp_raw(-1, kTimeMsSpec), 0, QuantStatus::kClamped);
  check_quantised(clamp_raw(60000, kTimeMsSpec), 60000, QuantStatus::kExact);
}

TEST(Quantisation, RoundsToNearestHalvesAwayFromZero) {
  check_quantised(quantise(2.5f, kUnitSpec), 3, QuantStatus::kExact);
  check_quantised(quantise(-2.5f, kUnitSpec), -3, QuantStatus::kExact);
  check_quantised(quantise(2.4999f, kUnitSpec), 2, QuantStatus::kExact);
  check_quantised(quantise(-2.5001f, kUnitSpec), -3, QuantStatus::kExact);
  check_quantised(quantise(0.5f, kUnitSpec), 1, QuantStatus::kExact);
  // The largest float below 0.5: adding 0.5 and truncating would give 1.
  check_quantised(quantise(0.49999997f, kUnitSpec), 0, QuantStatus::kExact);
  check_quantised(quantise(-0.49999997f, kUnitSpec), 0, QuantStatus::kExact);
  check_quantised(quantise(99.5f, kUnitSpec), 100, QuantStatus::kExact);
  LONGS_EQUAL(8388609, round_half_away(8388609.0f));  // above 2^23 every float is whole
  LONGS_EQUAL(-4, round_half_away(-3.5f));
  LONGS_EQUAL(2, round_half_away(1.5f));
  LONGS_EQUAL(-1000000000, round_half_away(-1.0e9f));
}

TEST(Quantisation, MatchesDoubleOracleWithinHalfCount) {
  std::mt19937 rng(5);
  const FieldSpec specs[] = {kGaitPhaseSpec,  kFootholdSpec,  kClearanceSpec, kJointTorqueSpec, kParamValueSpec,
                             kJointQDesSpec,  kJointQdDesSpec, kJointKpSpec,  kJointKdSpec,     kJointTauFfSpec,
                             kJointQSpec,     kJointQdSpec,   kJointTauSpec};
  for (const FieldSpec& s : specs) {
    const double lo = s.raw_min / static_cast<double>(s.counts_per_unit);
    const double hi = s.raw_max / static_cast<double>(s.counts_per_unit);
    std::uniform_real_distribution<double> value(lo, hi);
    for (int i = 0; i < 5000; ++i) {
      const float v = static_cast<float>(value(rng));
      const Quantised q = quantise(v, s);
      const double exact_counts = static_cast<double>(v) * static_cast<double>(s.counts_per_unit);
      // Half a count, plus the float product's own rounding (relative 2^-24).
      const double tolerance = 0.5 + 1.2e-7 * (exact_counts < 0 ? -exact_counts : exact_counts) + 1e-9;
      const double err = q.raw - exact_counts;
      CHECK(err <= tolerance && err >= -tolerance);
      CHECK(q.raw >= s.raw_min && q.raw <= s.raw_max);
    }
  }
}

// Every fixed-point field the decoder turns into a float: every in-range count,
// through both implementations (the FPU's and the integer one) and the public
// functions, comes back as the same count, reported exact. (The top kd count
// is the one whose float lies past the range end: 65535 / 1000 gives
// 65.5350037f, whose product with 1000 rounds to 65535.0039.)
TEST(Quantisation, EveryRawCountSurvivesDequantiseThenQuantise) {
  struct Named {
    const char* name;
    FieldSpec spec;
  };
  const Named specs[] = {{"gait phase", kGaitPhaseSpec}, {"foothold", kFootholdSpec}, {"clearance", kClearanceSpec},
                         {"torque estimate", kJointTorqueSpec}, {"q_des", kJointQDesSpec}, {"qd_des", kJointQdDesSpec},
                         {"kp", kJointKpSpec}, {"kd", kJointKdSpec}, {"tau_ff", kJointTauFfSpec}, {"q", kJointQSpec},
                         {"qd", kJointQdSpec}, {"tau", kJointTauSpec}};
  uint32_t counts = 0;
  for (const Named& n : specs) {
    const FieldSpec& s = n.spec;
    for (int32_t raw = s.raw_min; raw <= s.raw_max; ++raw) {
      const Quantised q[] = {quantise(dequantise(raw, s), s),
                             float_ops::quantise(float_ops::dequantise(raw, s), s),
                             integer_ops::quantise(integer_ops::dequantise(raw, s), s)};
      for (const Quantised& k : q) {
        if (k.raw != raw || k.status != QuantStatus::kExact) {
          FAIL(StringFromFormat("%s: raw %ld came back as %ld, status %d", n.name, static_cast<long>(raw),
                                static_cast<long>(k.raw), static_cast<int>(k.status))
                   .asCharString());
        }
      }
      ++counts;
    }
  }
  LONGS_EQUAL(10001 + 20001 + 5001 + 64001 + 6 * 65535 + 2 * 65536, counts);
}

// kClamped means "the nearest count is outside the range": a value less than
// half a count past an end is rounded onto it and reported exact; from half a
// count on it is saturated and reported. The count is the same either way.
TEST(Quantisation, ClampedMeansTheNearestCountIsOutsideTheRange) {
  check_quantised(quantise(65.535f, kJointKdSpec), 65535, QuantStatus::kExact);   // 65535.0039 counts
  check_quantised(quantise(65.5354f, kJointKdSpec), 65535, QuantStatus::kExact);  // 65535.4 counts
  check_quantised(quantise(65.5356f, kJointKdSpec), 65535, QuantStatus::kClamped);
  check_quantised(quantise(1.00004f, kFootholdSpec), 10000, QuantStatus::kExact);
  check_quantised(quantise(1.00006f, kFootholdSpec), 10000, QuantStatus::kClamped);
  check_quantised(quantise(-1.00004f, kFootholdSpec), -10000, QuantStatus::kExact);
  check_quantised(quantise(-1.00006f, kFootholdSpec), -10000, QuantStatus::kClamped);
  check_quantised(quantise(-0.00004f, kClearanceSpec), 0, QuantStatus::kExact);     // -0.4 counts rounds to 0
  check_quantised(quantise(-0.00006f, kClearanceSpec), 0, QuantStatus::kClamped);
  check_quantised(quantise(-0.49999997f, FieldSpec{1.0f, 0, 100}), 0, QuantStatus::kExact);
  check_quantised(quantise(-0.5f, FieldSpec{1.0f, 0, 100}), 0, QuantStatus::kClamped);  // rounds away, to -1
  check_quantised(quantise(99.5f, kUnitSpec), 100, QuantStatus::kExact);
  check_quantised(quantise(100.4f, kUnitSpec), 100, QuantStatus::kExact);
  check_quantised(quantise(100.5f, kUnitSpec), 100, QuantStatus::kClamped);
  check_quantised(quantise(-100.5f, kUnitSpec), -100, QuantStatus::kClamped);
  check_quantised(quantise(4.5f, FieldSpec{1.0f, 5, 10}), 5, QuantStatus::kExact);    // 4.5 rounds away from zero, to 5
  check_quantised(quantise(-4.5f, FieldSpec{1.0f, -10, -5}), -5, QuantStatus::kExact);
  check_quantised(quantise(4.4999995f, FieldSpec{1.0f, 5, 10}), 5, QuantStatus::kClamped);
  // Beyond the int32 range of the conversion: saturated without converting.
  check_quantised(quantise(2147483648.0f, kUnitSpec), 100, QuantStatus::kClamped);
  check_quantised(quantise(-2147483648.0f, kUnitSpec), -100, QuantStatus::kClamped);
  check_quantised(quantise(2147483520.0f, kUnitSpec), 100, QuantStatus::kClamped);  // the largest float below 2^31
}

TEST(Quantisation, NaNMapsToDefinedValueAndIsFlagged) {
  check_quantised(quantise(kNaN, kFootholdSpec), 0, QuantStatus::kNotANumber);
  check_quantised(quantise(kNaN, kClearanceSpec), 0, QuantStatus::kNotANumber);
  check_quantised(quantise(kNaN, FieldSpec{1.0f, 5, 10}), 5, QuantStatus::kNotANumber);
  check_quantised(quantise(kNaN, FieldSpec{1.0f, -10, -5}), -5, QuantStatus::kNotANumber);
}

TEST(Quantisation, EncoderReportsNaNAndClampedFieldsAndStillSendsAValidFrame) {
  PlannerCommand c = link_test::sample_command();
  c.legs[0].foothold_x_m = kNaN;
  c.legs[1].clearance_m = 9.0f;
  c.legs[2].time_to_liftoff_ms = 65535;
  c.params[0].value_micro = -2147483647 - 1;  // INT32_MIN counts: below -1e9, clamped as an integer
  uint8_t out[kMaxWireFrameSize];
  const EncodeResult r = encode_frame(c, TxHeader{1, false}, out, sizeof out);
  CHECK(r.length > 0);
  LONGS_EQUAL(1, r.nan_fields);
  LONGS_EQUAL(3, r.clamped_fields);
  LONGS_EQUAL(0, r.invalid_fields);

  LinkDecoder<PlannerCommand> decoder;
  CHECK(decoder.decode(out, r.length - 1) == RxStatus::kAccepted);
  const PlannerCommand& d = decoder.last_good();
  CHECK(d.legs[0].foothold_x_m == 0.0f);
  CHECK(d.legs[1].clearance_m == 0.5f);
  LONGS_EQUAL(60000, d.legs[2].time_to_liftoff_ms);
  LONGS_EQUAL(-1000000000, d.params[0].value_micro);
}

TEST(Quantisation, StatusTorqueNaNAndWorstTickSaturate) {
  BoardStatus s = link_test::sample_status();
  s.joint_torque_est_Nm[3][2] = kNaN;
  s.joint_torque_est_Nm[0][0] = 100.0f;
  s.loop.worst_tick_us = 1000000u;
  uint8_t out[kMaxWireFrameSize];
  const EncodeResult r = encode_frame(s, TxHeader{7, false}, out, sizeof out);
  LONGS_EQUAL(1, r.nan_fields);
  LONGS_EQUAL(2, r.clamped_fields);
  LinkDecoder<BoardStatus> decoder;
  CHECK(decoder.decode(out, r.length - 1) == RxStatus::kAccepted);
  CHECK(decoder.last_good().joint_torque_est_Nm[3][2] == 0.0f);
  CHECK(decoder.last_good().joint_torque_est_Nm[0][0] == 32.0f);
  LONGS_EQUAL(65535, decoder.last_good().loop.worst_tick_us);
}

// ===========================================================================
// Bit-exactness of the integer implementation
// ===========================================================================

namespace {

// The float implementation the integer code replaced, verbatim, computed by
// the host FPU (SSE: single precision, round to nearest even, no flush to
// zero). The integer code must agree with it bit for bit.
// The oracle: the float implementation, i.e. the host FPU's IEEE-754 single
// arithmetic (what the code was before the integer version existed).
namespace reference = untangle::link::float_ops;

using fbits::from_bits;
using fbits::to_bits;

// Deterministic pseudo-random bits (Marsaglia xorshift64, fixed seeds).
struct XorShift64 {
  uint64_t state;
  uint64_t next64() {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  }
  uint32_t next() { return static_cast<uint32_t>(next64() >> 32); }
  uint32_t below(uint32_t n) { return static_cast<uint32_t>((static_cast<uint64_t>(next()) * n) >> 32); }
};

struct NamedSpec {
  const char* name;
  FieldSpec spec;
};

// Every spec of the codec, then specs that reach the corner cases: limits that
// are not exact floats (float(raw_max) rounds up past raw_max), a scale
// that is not a power of ten or not exact, products that underflow or
// overflow, ranges that exclude zero (NaN maps to the end nearest zero), a
// subnormal scale.
const NamedSpec kCodecSpecs[] = {
    {"kGaitPhaseSpec", kGaitPhaseSpec},     {"kFootholdSpec", kFootholdSpec},
    {"kClearanceSpec", kClearanceSpec},     {"kParamValueSpec", kParamValueSpec},
    {"kJointTorqueSpec", kJointTorqueSpec}, {"kTimeMsSpec", kTimeMsSpec},
    {"kWorstTickSpec", kWorstTickSpec},     {"kJointQDesSpec", kJointQDesSpec},
    {"kJointQdDesSpec", kJointQdDesSpec},   {"kJointKpSpec", kJointKpSpec},
    {"kJointKdSpec", kJointKdSpec},         {"kJointTauFfSpec", kJointTauFfSpec},
    {"kJointQSpec", kJointQSpec},           {"kJointQdSpec", kJointQdSpec},
    {"kJointTauSpec", kJointTauSpec},
};
const NamedSpec kCornerSpecs[] = {
    {"unit", FieldSpec{1.0f, -100, 100}},
    {"inexact limits", FieldSpec{3.0f, -16777219, 16777219}},
    {"limits 2^30-1", FieldSpec{7.0f, -1073741823, 1073741823}},
    {"tenth", FieldSpec{0.1f, -1000, 1000}},
    {"odd scale", FieldSpec{1234.567f, -2000000, 3000000}},
    {"tiny scale", FieldSpec{1e-30f, -1000, 1000}},
    {"huge scale", FieldSpec{1e30f, -1000000000, 1000000000}},
    {"positive range", FieldSpec{1.0f, 5, 10}},
    {"negative range", FieldSpec{1.0f, -10, -5}},
    {"subnormal scale", FieldSpec{1e-40f, -1000, 1000}},
    {"max scale", FieldSpec{std::numeric_limits<float>::max(), -1073741824, 1073741824}},
};

void fail_quantise(float value, const NamedSpec& s, const Quantised& got, const Quantised& want) {
  FAIL(StringFromFormat("quantise(0x%08x, %s): raw %ld status %d, reference raw %ld status %d",
                        static_cast<unsigned>(to_bits(value)), s.name, static_cast<long>(got.raw),
                        static_cast<int>(got.status), static_cast<long>(want.raw), static_cast<int>(want.status))
           .asCharString());
}

// Quantises with both implementations and requires the same raw and status.
// Returns the reference result.
Quantised expect_quantise_matches(float value, const NamedSpec& s) {
  const Quantised got = integer_ops::quantise(value, s.spec);
  const Quantised want = reference::quantise(value, s.spec);
  if (got.raw != want.raw || got.status != want.status) fail_quantise(value, s, got, want);
  return want;
}

void expect_dequantise_matches(int32_t raw, const NamedSpec& s) {
  const uint32_t got = to_bits(integer_ops::dequantise(raw, s.spec));
  const uint32_t want = to_bits(reference::dequantise(raw, s.spec));
  // Bits, not values: -0 and +0 must not pass for each other. (No NaN can
  // arise: raw is finite and every scale here is finite and nonzero.)
  if (got != want) {
    FAIL(StringFromFormat("dequantise(%ld, %s): 0x%08x, reference 0x%08x", static_cast<long>(raw), s.name,
                          static_cast<unsigned>(got), static_cast<unsigned>(want))
             .asCharString());
  }
}

void expect_round_matches(float x) {
  const int32_t got = integer_ops::round_half_away(x);
  const int32_t want = reference::round_half_away(x);
  if (got != want) {
    FAIL(StringFromFormat("round_half_away(0x%08x): %ld, reference %ld", static_cast<unsigned>(to_bits(x)),
                          static_cast<long>(got), static_cast<long>(want))
             .asCharString());
  }
}

// Host results of the helpers' operations, as bit patterns.
uint32_t host_mul(uint32_t a, uint32_t b) { return to_bits(from_bits(a) * from_bits(b)); }
uint32_t host_div(uint32_t a, uint32_t b) { return to_bits(from_bits(a) / from_bits(b)); }

// Equal bits, or both NaN (the payload of an FPU's NaN is not specified).
bool same_float(uint32_t a, uint32_t b) { return a == b || (fbits::is_nan(a) && fbits::is_nan(b)); }

void expect_same_float(const char* what, uint32_t a, uint32_t b, uint32_t got, uint32_t want) {
  if (!same_float(got, want)) {
    FAIL(StringFromFormat("%s(0x%08x, 0x%08x): 0x%08x, host 0x%08x", what, static_cast<unsigned>(a),
                          static_cast<unsigned>(b), static_cast<unsigned>(got), static_cast<unsigned>(want))
             .asCharString());
  }
}

void expect_mul_matches(uint32_t a, uint32_t b) { expect_same_float("mul", a, b, fbits::mul(a, b), host_mul(a, b)); }
void expect_div_matches(uint32_t a, uint32_t b) { expect_same_float("div", a, b, fbits::div(a, b), host_div(a, b)); }

uint32_t with_biased_exponent(uint32_t b, int32_t biased) {
  const int32_t e = biased < 0 ? 0 : (biased > 254 ? 254 : biased);
  return (b & ~0x7F800000u) | (static_cast<uint32_t>(e) << 23);
}
int32_t biased_exponent(uint32_t b) { return static_cast<int32_t>((b >> 23) & 0xFFu); }

float next_up(float f) { return std::nextafter(f, std::numeric_limits<float>::infinity()); }
float next_down(float f) { return std::nextafter(f, -std::numeric_limits<float>::infinity()); }

// Special and boundary patterns of binary32, both signs.
std::vector<uint32_t> special_patterns() {
  const uint32_t magnitudes[] = {
      0x00000000u, 0x00000001u, 0x00000002u, 0x00000003u, 0x003FFFFFu, 0x00400000u, 0x007FFFFEu, 0x007FFFFFu,
      0x00800000u, 0x00800001u, 0x00FFFFFFu, 0x01000000u, 0x0C000000u, 0x33800000u, 0x34000000u, 0x3EFFFFFFu,
      0x3F000000u, 0x3F000001u, 0x3F7FFFFFu, 0x3F800000u, 0x3F800001u, 0x3FBFFFFFu, 0x3FC00000u, 0x3FC00001u,
      0x40200000u, 0x4B000000u, 0x4AFFFFFFu, 0x4B7FFFFFu, 0x4B800000u, 0x4E7FFFFFu, 0x4E800000u, 0x4EFFFFFFu,
      0x4F000000u, 0x5F000000u, 0x7E800000u, 0x7F000000u, 0x7F7FFFFEu, 0x7F7FFFFFu, 0x7F800000u, 0x7F800001u,
      0x7FBFFFFFu, 0x7FC00000u, 0x7FC00001u, 0x7FFFFFFFu};
  std::vector<uint32_t> out;
  for (uint32_t m : magnitudes) {
    out.push_back(m);
    out.push_back(m | 0x80000000u);
  }
  return out;
}

}  // namespace

// ---- The bit-pattern helpers against the host FPU ---------------------------------

// Evaluated by the compiler: the helpers are usable in constant expressions.
static_assert(fbits::mul(0x3FC00000u, 0x40000000u) == 0x40400000u, "1.5 * 2 == 3");
static_assert(fbits::div(0x3F800000u, 0x40400000u) == 0x3EAAAAABu, "1 / 3 rounds up");
static_assert(fbits::from_int32(16777217) == 0x4B800000u, "2^24 + 1 ties to the even 2^24");
static_assert(fbits::from_int32(-2147483647 - 1) == 0xCF000000u, "INT32_MIN is -2^31");
static_assert(fbits::round_half_away(0xC0200000u) == -3, "-2.5 rounds away from zero");
static_assert(fbits::less(0x80000000u, 0x00000001u) && !fbits::less(0x80000000u, 0x00000000u), "-0 == +0");

TEST_GROUP(FloatBitsMath){};

TEST(FloatBitsMath, MultiplyMatchesHostOnSpecialsAndRandomPatterns) {
  const std::vector<uint32_t> specials = special_patterns();
  for (uint32_t a : specials) {
    for (uint32_t b : specials) expect_mul_matches(a, b);
  }
  XorShift64 rng{0x9E3779B97F4A7C15ull};
  for (int i = 0; i < 400000; ++i) {
    const uint32_t a = rng.next();
    const uint32_t b = rng.next();
    expect_mul_matches(a, b);  // mostly overflow or underflow: the exponents are uniform
    // Exponents chosen so that the product lands near 1, in or near the
    // subnormal range, or next to the overflow threshold.
    const int32_t ea = biased_exponent(a);
    expect_mul_matches(a, with_biased_exponent(b, 127 - ea + static_cast<int32_t>(rng.below(8)) - 4));
    expect_mul_matches(a, with_biased_exponent(b, 127 - ea - 100 + static_cast<int32_t>(rng.below(30))));
    expect_mul_matches(a, with_biased_exponent(b, 127 - ea + 126 + static_cast<int32_t>(rng.below(4))));
  }
}

TEST(FloatBitsMath, MultiplyRoundsExactTiesToEvenAlsoWhenSubnormal) {
  // Products of 12- to 14-bit integers have 24 to 27 significant bits: many
  // are exactly halfway between two floats. Scaled by 2^-140 or 2^-160 they
  // are subnormal and the halfway cases sit at other bit positions; scaled by
  // 2^102 some of them round up to infinity.
  for (uint32_t i = 4095; i < 4095 + 160; ++i) {
    for (uint32_t j = 8191 - 80; j < 8191 + 80; ++j) {
      const uint32_t a = to_bits(static_cast<float>(i));
      const uint32_t b = to_bits(static_cast<float>(j));
      expect_mul_matches(a, b);
      expect_mul_matches(to_bits(std::ldexp(static_cast<float>(i), -140)), b);
      expect_mul_matches(to_bits(std::ldexp(static_cast<float>(i), -150)), to_bits(std::ldexp(static_cast<float>(j), -10)));
      expect_mul_matches(to_bits(std::ldexp(static_cast<float>(i), 100)), to_bits(std::ldexp(static_cast<float>(j), 2)));
    }
  }
}

TEST(FloatBitsMath, DivideMatchesHostOnSpecialsAndRandomPatterns) {
  const std::vector<uint32_t> specials = special_patterns();
  for (uint32_t a : specials) {
    for (uint32_t b : specials) expect_div_matches(a, b);
  }
  XorShift64 rng{0xD1B54A32D192ED03ull};
  for (int i = 0; i < 300000; ++i) {
    const uint32_t a = rng.next();
    const uint32_t b = rng.next();
    expect_div_matches(a, b);
    const int32_t ea = biased_exponent(a);
    expect_div_matches(a, with_biased_exponent(b, ea + static_cast<int32_t>(rng.below(8)) - 4));        // near 1
    expect_div_matches(a, with_biased_exponent(b, ea + 100 + static_cast<int32_t>(rng.below(30))));     // underflow
    expect_div_matches(a, with_biased_exponent(b, ea - 128 + static_cast<int32_t>(rng.below(4))));      // overflow
    expect_div_matches(to_bits(static_cast<float>(static_cast<int32_t>(rng.next()))), b);  // as in dequantise
  }
}

TEST(FloatBitsMath, IntToFloatMatchesHost) {
  const auto check = [](int32_t v) {
    const uint32_t got = fbits::from_int32(v);
    const uint32_t want = to_bits(static_cast<float>(v));
    if (got != want) {
      FAIL(StringFromFormat("from_int32(%ld): 0x%08x, host 0x%08x", static_cast<long>(v), static_cast<unsigned>(got),
                            static_cast<unsigned>(want))
               .asCharString());
    }
  };
  for (int32_t v = -70000; v <= 70000; ++v) check(v);
  // Around every power of two: where the spacing of floats doubles and ties appear.
  for (int k = 17; k <= 31; ++k) {
    const int64_t p = int64_t{1} << k;
    for (int64_t d = -600; d <= 600; ++d) {
      for (int64_t v : {p + d, -p + d}) {
        if (v >= std::numeric_limits<int32_t>::min() && v <= std::numeric_limits<int32_t>::max()) {
          check(static_cast<int32_t>(v));
        }
      }
    }
  }
  XorShift64 rng{12345u};
  for (int i = 0; i < 500000; ++i) check(static_cast<int32_t>(rng.next()));
}

TEST(FloatBitsMath, ComparisonsMatchHost) {
  const auto check = [](uint32_t a, uint32_t b) {
    const float x = from_bits(a);
    const float y = from_bits(b);
    if (fbits::less(a, b) != (x < y) || fbits::less_equal(a, b) != (x <= y) || fbits::greater(a, b) != (x > y) ||
        fbits::greater_equal(a, b) != (x >= y)) {
      FAIL(StringFromFormat("compare(0x%08x, 0x%08x)", static_cast<unsigned>(a), static_cast<unsigned>(b)).asCharString());
    }
  };
  const std::vector<uint32_t> specials = special_patterns();
  for (uint32_t a : specials) {
    for (uint32_t b : specials) check(a, b);
  }
  XorShift64 rng{777u};
  for (int i = 0; i < 200000; ++i) {
    const uint32_t a = rng.next();
    check(a, rng.next());
    check(a, a ^ (1u << rng.below(32)));  // neighbours differing in one bit, sign flips included
  }
}

// ---- round_half_away, quantise, dequantise against the float code ---------------------

TEST_GROUP(QuantiseBitExact){};

TEST(QuantiseBitExact, RoundHalfAwayMatchesReferenceOnEdgeCases) {
  // Inside the documented domain |x| < 2^31 (the reference's float-to-int
  // conversion is undefined outside it), plus -2^31 itself.
  const float edges[] = {0.0f, 0.49999997f, 0.5f, 0.50000006f, 1.0f, 1.4999999f, 1.5f, 2.5f, 3.5f,
                         8388607.5f, 8388608.0f, 8388609.0f, 16777216.0f, 1.0e9f, 2147483520.0f,
                         std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min()};
  for (float e : edges) {
    expect_round_matches(e);
    expect_round_matches(-e);
  }
  expect_round_matches(-2147483648.0f);
  // Every power of two in the domain and its neighbours, both signs.
  for (int k = -149; k <= 30; ++k) {
    const float p = std::ldexp(1.0f, k);
    for (float f : {p, next_up(p), next_down(p), next_up(p) + p * 0.5f}) {
      expect_round_matches(f);
      expect_round_matches(-f);
    }
  }
  // Every half integer below 2^16 and its two neighbours.
  for (int k = 0; k < 65536; ++k) {
    const float h = static_cast<float>(k) + 0.5f;
    for (float f : {h, next_up(h), next_down(h)}) {
      expect_round_matches(f);
      expect_round_matches(-f);
    }
  }
}

TEST(QuantiseBitExact, RoundHalfAwayMatchesReferenceExhaustivelyNearOneAndNear2To23AndInEveryBinade) {
  // Exhaustive, both signs, on [1/4, 4) (24, 23 and 22 fraction bits, and
  // below one half) and on [2^21, 2^24) (2, 1 and no fraction bits).
  const uint32_t ranges[][2] = {{0x3E800000u, 0x40800000u}, {0x4A000000u, 0x4B800000u}};
  for (const auto& range : ranges) {
    for (uint32_t b = range[0]; b < range[1]; ++b) {
      const float f = from_bits(b);
      if (reference::round_half_away(f) != integer_ops::round_half_away(f) ||
          reference::round_half_away(-f) != integer_ops::round_half_away(-f)) {
        expect_round_matches(f);
        expect_round_matches(-f);
      }
    }
  }
  // Every binade of the domain: random fractions plus the extreme ones.
  XorShift64 rng{2024u};
  for (uint32_t biased = 0; biased < 158; ++biased) {
    for (uint32_t sign : {0u, 0x80000000u}) {
      for (uint32_t i = 0; i < 8192; ++i) {
        const uint32_t fraction = i < 64 ? i : (i < 128 ? 0x7FFFFFu - (i - 64) : rng.next() & 0x7FFFFFu);
        expect_round_matches(from_bits(sign | (biased << 23) | fraction));
      }
    }
  }
}

TEST(QuantiseBitExact, QuantiseMatchesReferenceOnEdgeCases) {
  const std::vector<uint32_t> specials = special_patterns();
  const float kMax = std::numeric_limits<float>::max();
  const auto check_spec = [&](const NamedSpec& s) {
    for (uint32_t b : specials) expect_quantise_matches(from_bits(b), s);
    // Signalling and negative NaNs, the default NaN of x86 and of ARM.
    for (uint32_t nan : {0x7F800001u, 0x7FA00000u, 0xFF800001u, 0xFFC00000u, 0x7FC00000u, 0xFFFFFFFFu}) {
      const Quantised q = expect_quantise_matches(from_bits(nan), s);
      CHECK(q.status == QuantStatus::kNotANumber);
    }
    const double cpu = static_cast<double>(s.spec.counts_per_unit);
    // Around the range ends, zero and one count inside them, at whole and
    // half counts, a few floats either side.
    const int64_t anchors[] = {s.spec.raw_min, s.spec.raw_max, 0, int64_t{s.spec.raw_min} + 1, int64_t{s.spec.raw_max} - 1};
    for (int64_t raw : anchors) {
      for (double offset : {-0.5, 0.0, 0.5}) {
        float f = static_cast<float>((static_cast<double>(raw) + offset) / cpu);
        for (int i = 0; i < 4; ++i) f = next_down(f);
        for (int i = 0; i < 9; ++i, f = next_up(f)) {
          expect_quantise_matches(f, s);
          expect_quantise_matches(-f, s);
        }
      }
    }
    // Where the product overflows to infinity, and where it underflows.
    float f = static_cast<float>(static_cast<double>(kMax) / cpu);
    for (int i = 0; i < 4; ++i) f = next_down(f);
    for (int i = 0; i < 9; ++i, f = next_up(f)) {
      expect_quantise_matches(f, s);
      expect_quantise_matches(-f, s);
    }
    f = static_cast<float>(static_cast<double>(std::numeric_limits<float>::min()) / cpu);
    for (int i = 0; i < 9; ++i, f = next_up(f)) {
      expect_quantise_matches(f, s);
      expect_quantise_matches(-f, s);
    }
  };
  for (const NamedSpec& s : kCodecSpecs) check_spec(s);
  for (const NamedSpec& s : kCornerSpecs) check_spec(s);
  // float(2^30 - 1) rounds up to 2^30: a value whose product is 2^30 counts
  // has its nearest count one past raw_max, so it is saturated and reported.
  check_quantised(quantise(1073741824.0f / 7.0f, kCornerSpecs[2].spec), 1073741823, QuantStatus::kClamped);
  check_quantised(quantise(-0.0f, kFootholdSpec), 0, QuantStatus::kExact);
  check_quantised(quantise(-0.0f, kClearanceSpec), 0, QuantStatus::kExact);  // -0 >= 0
}

TEST(QuantiseBitExact, QuantiseMatchesReferenceOnRandomBitPatterns) {
  XorShift64 rng{0x0123456789ABCDEFull};
  const auto run = [&](const NamedSpec& s, int n) {
    // The exponent band in which the scaled value is between 2^-8 counts and
    // beyond the range end: where rounding and the range test decide.
    const double top = static_cast<double>(std::max(std::abs(int64_t{s.spec.raw_min}), std::abs(int64_t{s.spec.raw_max}))) /
                       static_cast<double>(s.spec.counts_per_unit);
    const int32_t hi_exp = biased_exponent(to_bits(static_cast<float>(top))) + 2;
    const int32_t lo_exp = biased_exponent(to_bits(static_cast<float>(1.0 / 256.0 / static_cast<double>(s.spec.counts_per_unit))));
    const uint32_t band = static_cast<uint32_t>(hi_exp - lo_exp + 1);
    for (int i = 0; i < n; ++i) {
      const uint32_t b = rng.next();
      expect_quantise_matches(from_bits(b), s);  // any pattern: mostly clamped, NaN or zero
      expect_quantise_matches(from_bits(with_biased_exponent(b, lo_exp + static_cast<int32_t>(rng.below(band)))), s);
    }
  };
  for (const NamedSpec& s : kCodecSpecs) run(s, 250000);
  for (const NamedSpec& s : kCornerSpecs) run(s, 40000);
}

namespace {

// The version-1 quantiser, verbatim in its float form: range test on the
// scaled float against float(raw_min) and float(raw_max), "exact" inside
// (with a second clamp), "clamped" outside. The current one must give the
// same count for every input; only the status may differ, and only where the
// nearest count and the float range test disagree.
Quantised v1_quantise(float value, const FieldSpec& spec) {
  const float scaled = value * spec.counts_per_unit;
  const float lo = static_cast<float>(spec.raw_min);
  const float hi = static_cast<float>(spec.raw_max);
  if (scaled >= lo && scaled <= hi) {
    const int32_t r = reference::round_half_away(scaled);
    if (r > spec.raw_max) return Quantised{spec.raw_max, QuantStatus::kExact};
    if (r < spec.raw_min) return Quantised{spec.raw_min, QuantStatus::kExact};
    return Quantised{r, QuantStatus::kExact};
  }
  if (scaled > hi) return Quantised{spec.raw_max, QuantStatus::kClamped};
  if (scaled < lo) return Quantised{spec.raw_min, QuantStatus::kClamped};
  const int32_t zero = spec.raw_min > 0 ? spec.raw_min : (spec.raw_max < 0 ? spec.raw_max : 0);
  return Quantised{zero, QuantStatus::kNotANumber};
}

// Same count as version 1; a status change only in the two places it may:
// version 1 "clamped" but the scaled value less than half a count past the
// end (now exact), or version 1 "exact" through its second clamp (float(limit)
// rounded past the limit; now clamped). Counts the changes of each kind.
struct V1Comparison {
  uint64_t now_exact = 0;
  uint64_t now_clamped = 0;
  void check(float value, const NamedSpec& s) {
    const Quantised now = expect_quantise_matches(value, s);
    const Quantised old = v1_quantise(value, s.spec);
    if (now.raw != old.raw) {
      FAIL(StringFromFormat("quantise(0x%08x, %s): count %ld, version 1 %ld", static_cast<unsigned>(to_bits(value)),
                            s.name, static_cast<long>(now.raw), static_cast<long>(old.raw))
               .asCharString());
    }
    if (now.status == old.status) return;
    const double scaled = static_cast<double>(from_bits(fbits::mul(to_bits(value), to_bits(s.spec.counts_per_unit))));
    const bool within_half_past_end = (scaled > s.spec.raw_max && scaled < s.spec.raw_max + 0.5) ||
                                      (scaled < s.spec.raw_min && scaled > s.spec.raw_min - 0.5) ||
                                      (s.spec.raw_min > 0 && scaled == s.spec.raw_min - 0.5) ||
                                      (s.spec.raw_max < 0 && scaled == s.spec.raw_max + 0.5);
    if (old.status == QuantStatus::kClamped && now.status == QuantStatus::kExact && within_half_past_end) {
      ++now_exact;
      return;
    }
    const bool past_end = scaled > s.spec.raw_max || scaled < s.spec.raw_min;
    if (old.status == QuantStatus::kExact && now.status == QuantStatus::kClamped && past_end) {
      ++now_clamped;
      return;
    }
    FAIL(StringFromFormat("quantise(0x%08x, %s): status %d, version 1 %d", static_cast<unsigned>(to_bits(value)),
                          s.name, static_cast<int>(now.status), static_cast<int>(old.status))
             .asCharString());
  }
};

}  // namespace

TEST(QuantiseBitExact, CountIsVersion1sForEveryInputAndOnlyTheStatusNearTheEndsChanged) {
  V1Comparison cmp;
  XorShift64 rng{0xC0FFEE11u};
  const std::vector<uint32_t> specials = special_patterns();
  const auto run = [&](const NamedSpec& s) {
    for (uint32_t b : specials) cmp.check(from_bits(b), s);
    // Within a few counts of each end, densely: every float in a window of a
    // hundredth of a count around each quarter count.
    const double cpu = static_cast<double>(s.spec.counts_per_unit);
    for (int64_t end : {int64_t{s.spec.raw_min}, int64_t{s.spec.raw_max}}) {
      for (int q = -12; q <= 12; ++q) {
        float f = static_cast<float>((static_cast<double>(end) + 0.25 * q) / cpu);
        for (int i = 0; i < 40; ++i) f = next_down(f);
        for (int i = 0; i < 81; ++i, f = next_up(f)) {
          cmp.check(f, s);
          cmp.check(-f, s);
        }
      }
    }
    // Random patterns, and random values around the range.
    const double top = static_cast<double>(std::max(std::abs(int64_t{s.spec.raw_min}), std::abs(int64_t{s.spec.raw_max})));
    for (int i = 0; i < 100000; ++i) {
      cmp.check(from_bits(rng.next()), s);
      const double u = (static_cast<double>(rng.next()) / 4294967296.0 * 2.4 - 1.2) * top / cpu;
      cmp.check(static_cast<float>(u), s);
    }
  };
  for (const NamedSpec& s : kCodecSpecs) run(s);
  for (const NamedSpec& s : kCornerSpecs) run(s);
  CHECK(cmp.now_exact > 0);    // reached: e.g. the top kd count's own float
  CHECK(cmp.now_clamped > 0);  // reached: the corner specs with inexact limits
}

TEST(QuantiseBitExact, QuantiseMatchesReferenceNearEveryHalfCount) {
  // Values whose product with counts_per_unit is at or next to k + 1/2: the
  // rounding decision. The float product may round onto k + 1/2 from below
  // (then the count is k + 1, not the k the exact product would give); count
  // those cases to show the test reaches them.
  uint64_t double_roundings = 0;
  const auto near_half = [&](const NamedSpec& s, int64_t k) {
    const double cpu = static_cast<double>(s.spec.counts_per_unit);
    float f = static_cast<float>((static_cast<double>(k) + 0.5) / cpu);
    for (int i = 0; i < 3; ++i) f = next_down(f);
    for (int i = 0; i < 7; ++i, f = next_up(f)) {
      const Quantised q = expect_quantise_matches(f, s);
      const double exact = static_cast<double>(f) * cpu;  // exact: 24 + 24 bits
      const double whole = std::trunc(exact);
      const double frac = exact - whole;
      const double direct = whole + (frac >= 0.5 ? 1.0 : 0.0) - (frac <= -0.5 ? 1.0 : 0.0);
      if (q.status == QuantStatus::kExact && direct >= s.spec.raw_min && direct <= s.spec.raw_max &&
          direct != static_cast<double>(q.raw)) {
        ++double_roundings;
      }
    }
  };
  XorShift64 rng{31337u};
  const auto run = [&](const NamedSpec& s) {
    const int64_t lo = int64_t{s.spec.raw_min} - 1;
    const int64_t hi = s.spec.raw_max;
    if (hi - lo <= 70000) {
      for (int64_t k = lo; k <= hi; ++k) near_half(s, k);
      return;
    }
    for (int i = 0; i < 30000; ++i) near_half(s, lo + static_cast<int64_t>(rng.next64() % static_cast<uint64_t>(hi - lo + 1)));
    // Ends, zero, and where half counts stop being representable (2^22..2^24).
    for (int64_t c : {lo, hi, int64_t{0}, int64_t{1} << 22, int64_t{1} << 23, int64_t{1} << 24, -(int64_t{1} << 22),
                      -(int64_t{1} << 23), -(int64_t{1} << 24)}) {
      for (int64_t d = -300; d <= 300; ++d) {
        if (c + d >= lo && c + d <= hi) near_half(s, c + d);
      }
    }
  };
  for (const NamedSpec& s : kCodecSpecs) run(s);
  for (const NamedSpec& s : kCornerSpecs) run(s);
  CHECK(double_roundings > 0);
}

TEST(QuantiseBitExact, DequantiseMatchesReferenceOnEveryWireCountOfTheSmallFields) {
  // Every count the 16-bit wire fields can carry, in range or not (parsing
  // dequantises before it rejects a frame).
  for (const NamedSpec& s : kCodecSpecs) {
    if (s.spec.raw_max - s.spec.raw_min > 70000) continue;
    const int32_t lo = s.spec.raw_min < 0 ? -32768 : 0;
    const int32_t hi = s.spec.raw_min < 0 ? 32767 : 65535;
    for (int32_t raw = lo; raw <= hi; ++raw) expect_dequantise_matches(raw, s);
  }
}

TEST(QuantiseBitExact, DequantiseMatchesReferenceOnSampledParamCounts) {
  const NamedSpec s{"kParamValueSpec", kParamValueSpec};
  // Every count up to 2^20 in magnitude; windows at each power of two (where
  // int -> float starts to round, and the spacing of floats doubles) and at
  // the range ends; the int32 extremes; random counts over the whole int32 range.
  for (int32_t raw = -(1 << 20); raw <= (1 << 20); ++raw) expect_dequantise_matches(raw, s);
  for (int k = 20; k <= 31; ++k) {
    const int64_t p = int64_t{1} << k;
    for (int64_t d = -2048; d <= 2048; ++d) {
      for (int64_t v : {p + d, -p + d}) {
        if (v >= std::numeric_limits<int32_t>::min() && v <= std::numeric_limits<int32_t>::max()) {
          expect_dequantise_matches(static_cast<int32_t>(v), s);
        }
      }
    }
  }
  for (int32_t d = -2048; d <= 2048; ++d) {
    expect_dequantise_matches(s.spec.raw_max + d, s);
    expect_dequantise_matches(s.spec.raw_min + d, s);
  }
  XorShift64 rng{0xFEEDFACECAFEBEEFull};
  for (int i = 0; i < 1000000; ++i) expect_dequantise_matches(static_cast<int32_t>(rng.next()), s);
  for (int i = 0; i < 500000; ++i) {
    expect_dequantise_matches(s.spec.raw_min + static_cast<int32_t>(rng.below(2000000001u)), s);
  }
}

TEST(QuantiseBitExact, DequantiseMatchesReferenceForOtherScales) {
  // Scales whose quotients are inexact, overflow (tiny scale), are subnormal
  // or flush to zero (huge scale), or come from a subnormal scale.
  XorShift64 rng{99u};
  for (const NamedSpec& s : kCornerSpecs) {
    for (int32_t raw = -5000; raw <= 5000; ++raw) expect_dequantise_matches(raw, s);
    expect_dequantise_matches(std::numeric_limits<int32_t>::min(), s);
    expect_dequantise_matches(std::numeric_limits<int32_t>::max(), s);
    for (int i = 0; i < 100000; ++i) expect_dequantise_matches(static_cast<int32_t>(rng.next()), s);
  }
  for (float cpu : {1e38f, 3e38f, 1.5e-38f, 1e-45f, 0.3f, 65536.0f, 1e6f, 999999.94f}) {
    const NamedSpec s{"scale", FieldSpec{cpu, -1000, 1000}};
    for (int i = 0; i < 100000; ++i) expect_dequantise_matches(static_cast<int32_t>(rng.next()), s);
  }
}
