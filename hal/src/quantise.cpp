#include "hal/link/quantise.hpp"

namespace untangle {
namespace link {

int32_t round_half_away(float x) {
  // Truncation toward zero is exact and so is x - trunc(x) (both share x's
  // exponent grid), so the fraction test sees the true fraction.
  const int32_t whole = static_cast<int32_t>(x);
  const float fraction = x - static_cast<float>(whole);
  if (fraction >= 0.5f) return whole + 1;
  if (fraction <= -0.5f) return whole - 1;
  return whole;
}

namespace {

int32_t nearest_to_zero(const FieldSpec& spec) {
  if (spec.raw_min > 0) return spec.raw_min;
  if (spec.raw_max < 0) return spec.raw_max;
  return 0;
}

}  // namespace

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

Quantised clamp_raw(int64_t value, const FieldSpec& spec) {
  if (value > spec.raw_max) return Quantised{spec.raw_max, QuantStatus::kClamped};
  if (value < spec.raw_min) return Quantised{spec.raw_min, QuantStatus::kClamped};
  return Quantised{static_cast<int32_t>(value), QuantStatus::kExact};
}

float dequantise(int32_t raw, const FieldSpec& spec) {
  return static_cast<float>(raw) / spec.counts_per_unit;
}

}  // namespace link
}  // namespace untangle
