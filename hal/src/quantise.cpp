// Quantisation in integer arithmetic only: the Cortex-M3 build has no FPU and
// the control loop may not call soft-float helpers, so every float operation
// of the original float code is emulated on the IEEE-754 bit pattern
// (hal/link/float_bits_math.hpp), step by step and with the same roundings.
// The results are bit-identical to the float code they replace, which
// tests/hal/test_quantise.cpp keeps as its reference.
#include "hal/link/quantise.hpp"

#include "hal/link/float_bits_math.hpp"

namespace untangle {
namespace link {

int32_t round_half_away(float x) { return fbits::round_half_away(fbits::to_bits(x)); }

namespace {

int32_t nearest_to_zero(const FieldSpec& spec) {
  if (spec.raw_min > 0) return spec.raw_min;
  if (spec.raw_max < 0) return spec.raw_max;
  return 0;
}

}  // namespace

Quantised quantise(float value, const FieldSpec& spec) {
  // Scale first, rounded to single precision like a float multiply: an
  // overflow goes to +-infinity, which still compares correctly. The range
  // test and the rounding below see this rounded product, not the exact one
  // (they differ when the product rounds onto or off a half count).
  const uint32_t scaled = fbits::mul(fbits::to_bits(value), fbits::to_bits(spec.counts_per_unit));
  // The limits as floats, rounded like static_cast<float>(int32_t).
  const uint32_t lo = fbits::from_int32(spec.raw_min);
  const uint32_t hi = fbits::from_int32(spec.raw_max);
  if (fbits::greater_equal(scaled, lo) && fbits::less_equal(scaled, hi)) {
    // float(raw_max) may round up for limits that are not exact floats: clamp again.
    const int32_t r = fbits::round_half_away(scaled);
    if (r > spec.raw_max) return Quantised{spec.raw_max, QuantStatus::kExact};
    if (r < spec.raw_min) return Quantised{spec.raw_min, QuantStatus::kExact};
    return Quantised{r, QuantStatus::kExact};
  }
  if (fbits::greater(scaled, hi)) return Quantised{spec.raw_max, QuantStatus::kClamped};
  if (fbits::less(scaled, lo)) return Quantised{spec.raw_min, QuantStatus::kClamped};
  return Quantised{nearest_to_zero(spec), QuantStatus::kNotANumber};  // every comparison failed: NaN
}

Quantised clamp_raw(int64_t value, const FieldSpec& spec) {
  if (value > spec.raw_max) return Quantised{spec.raw_max, QuantStatus::kClamped};
  if (value < spec.raw_min) return Quantised{spec.raw_min, QuantStatus::kClamped};
  return Quantised{static_cast<int32_t>(value), QuantStatus::kExact};
}

float dequantise(int32_t raw, const FieldSpec& spec) {
  // Two roundings, as in static_cast<float>(raw) / counts_per_unit: the count
  // to the nearest float first (|raw| > 2^24 does not fit 24 bits), then the
  // quotient of the two floats.
  const uint32_t raw_as_float = fbits::from_int32(raw);
  return fbits::from_bits(fbits::div(raw_as_float, fbits::to_bits(spec.counts_per_unit)));
}

}  // namespace link
}  // namespace untangle
