// Host-only: replays a recorded run (firmware/REPLAY_FORMAT.md) through the
// double-precision build of the board core (the reference) and the
// fixed-point build (Q20), on the recorded HAL inputs, and compares them by
// the rule of firmware/include/firmware/decision_compare.hpp. Also measures
// how far the recorded float outputs are from double, which is what makes
// the float recording a valid reference for the FPU-less image's own check.
#pragma once

#include <cstdint>
#include <string>

#include "firmware/decision_compare.hpp"
#include "firmware/replay.hpp"

namespace untangle {
namespace replay {

struct FixedCheckResult {
  bool ok = false;             ///< the file was read and replayed (not: the comparison passed)
  std::string error;           ///< why not, naming the file and what is wrong
  DecisionSummary<double> fixed_vs_double;  ///< Q20 against the double reference
  double max_float_vs_double_residual_Nm = 0.0;  ///< the recording's r against double
  uint32_t float_decision_differing_ticks = 0;   ///< the recording's decisions against double
  /// Records where this host's float supervisor, fed the recorded inputs,
  /// differs from the recording in any bit of any field (0: bit-identical).
  uint32_t float_mismatching_ticks = 0;
  OutputDiff first_float_mismatch{0, OutputField::kNone, -1, -1};
  uint32_t first_float_mismatch_tick = 0;
};

/// Runs the check over one replay file (planar or spirit3, 4 legs). The
/// detector thresholds of `limits` are replaced by the recording's own
/// (its header's detector configuration) unless `override_thresholds`.
FixedCheckResult check_fixed_against_double(const std::string& path, DecisionLimits<double> limits,
                                            bool override_thresholds = false);

}  // namespace replay
}  // namespace untangle
