// Quantisation, in two bit-identical implementations:
//   float_ops::  the float code, for targets with an FPU (the host, the
//                Cortex-M4F): a few instructions;
//   integer_ops:: the same steps emulated on the IEEE-754 bit pattern
//                (hal/link/float_bits_math.hpp) with the same roundings, for
//                the FPU-less Cortex-M3, whose control loop may not call
//                soft-float helpers (2.4 KB of code, which the M4F's text
//                budget has no room for).
// quantise() and dequantise() are the one the target needs. tests/hal/test_quantise.cpp checks the two against each other over
// some 139 million values.
#include "hal/link/quantise.hpp"

#include "hal/link/float_bits_math.hpp"

namespace untangle {
namespace link {

namespace {

int32_t nearest_to_zero(const FieldSpec& spec) {
  if (spec.raw_min > 0) return spec.raw_min;
  if (spec.raw_max < 0) return spec.raw_max;
  return 0;
}

}  // namespace

namespace float_ops {

int32_t round_half_away(float x) {
  // Truncation toward zero is exact and so is x - trunc(x) (both share x's
  // exponent grid), so the fraction test sees the true fraction.
  const int32_t whole = static_cast<int32_t>(x);
  const float fraction = x - static_cast<float>(whole);
  if (fraction >= 0.5f) return whole + 1;
  if (fraction <= -0.5f) return whole - 1;
  return whole;
}

Quantised quantise(float value, const FieldSpec& spec) {
  // Scale first; an overflow goes to +-infinity, which still compares correctly.
  const float scaled = value * spec.counts_per_unit;
  const float lo = static_cast<float>(spec.raw_min);
  const float hi = static_cast<float>(spec.raw_max);
  if (scaled >= lo && scaled <= hi) {
    // float(raw_max) may round up for limits that are not exact floats: clamp again.
    const int32_t r = round_half_away(scaled);
    if (r > spec.raw_max) return Quantised{spec.raw_max, QuantStatus::kExact};
    if (r < spec.raw_min) return Quantised{spec.raw_min, QuantStatus::kExact};
    return Quantised{r, QuantStatus::kExact};
  }
  if (scaled > hi) return Quantised{spec.raw_max, QuantStatus::kClamped};
  if (scaled < lo) return Quantised{spec.raw_min, QuantStatus::kClamped};
  return Quantised{nearest_to_zero(spec), QuantStatus::kNotANumber};  // every comparison failed: NaN
}

float dequantise(int32_t raw, const FieldSpec& spec) { return static_cast<float>(raw) / spec.counts_per_unit; }

}  // namespace float_ops

namespace integer_ops {

int32_t round_half_away(float x) { return fbits::round_half_away(fbits::to_bits(x)); }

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

}  // namespace integer_ops

Quantised clamp_raw(int64_t value, const FieldSpec& spec) {
  if (value > spec.raw_max) return Quantised{spec.raw_max, QuantStatus::kClamped};
  if (value < spec.raw_min) return Quantised{spec.raw_min, QuantStatus::kClamped};
  return Quantised{static_cast<int32_t>(value), QuantStatus::kExact};
}

namespace integer_ops {

float dequantise(int32_t raw, const FieldSpec& spec) {
  // Two roundings, as in static_cast<float>(raw) / counts_per_unit: the count
  // to the nearest float first (|raw| > 2^24 does not fit 24 bits), then the
  // quotient of the two floats.
  const uint32_t raw_as_float = fbits::from_int32(raw);
  return fbits::from_bits(fbits::div(raw_as_float, fbits::to_bits(spec.counts_per_unit)));
}

}  // namespace integer_ops

#if UNTANGLE_LINK_INTEGER_FLOAT_OPS
namespace ops = integer_ops;
#else
namespace ops = float_ops;
#endif

// Defined for every float in both implementations' domain; the integer one
// also saturates outside it, so it is the public one everywhere.
int32_t round_half_away(float x) { return integer_ops::round_half_away(x); }
Quantised quantise(float value, const FieldSpec& spec) { return ops::quantise(value, spec); }
float dequantise(int32_t raw, const FieldSpec& spec) { return ops::dequantise(raw, spec); }

}  // namespace link
}  // namespace untangle
