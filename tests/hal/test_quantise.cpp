// Fixed-point quantisation: clamp, then round to nearest; NaN defined and
// flagged. Checked against double-precision arithmetic and, for whole
// fields, exhaustively (every raw count survives dequantise -> quantise).
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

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
  const FieldSpec specs[] = {kGaitPhaseSpec, kFootholdSpec, kClearanceSpec, kJointTorqueSpec, kParamValueSpec};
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

TEST(Quantisation, EveryRawCountSurvivesDequantiseThenQuantise) {
  const FieldSpec specs[] = {kGaitPhaseSpec, kFootholdSpec, kClearanceSpec, kJointTorqueSpec};
  for (const FieldSpec& s : specs) {
    for (int32_t raw = s.raw_min; raw <= s.raw_max; ++raw) {
      const Quantised q = quantise(dequantise(raw, s), s);
      if (q.raw != raw || q.status != QuantStatus::kExact) FAIL("raw count did not survive a round trip");
    }
  }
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
  c.params[0].value = -kInf;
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
  CHECK(d.params[0].value == -1000.0f);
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
