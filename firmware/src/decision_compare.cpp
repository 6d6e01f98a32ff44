#include "firmware/decision_compare.hpp"

namespace untangle {

const char* to_string(DecisionSignal s) {
  switch (s) {
    case DecisionSignal::kStuck: return "stuck";
    case DecisionSignal::kReactionState: return "reaction_state";
    case DecisionSignal::kOverridesNominal: return "overrides_nominal";
    case DecisionSignal::kEntrapped: return "entrapped";
    case DecisionSignal::kCount: break;
  }
  return "-";
}

const char* to_string(DecisionViolation v) {
  switch (v) {
    case DecisionViolation::kNone: return "none";
    case DecisionViolation::kResidual: return "residual beyond epsilon";
    case DecisionViolation::kExactInput: return "swing phase, link or sensor faults differ";
    case DecisionViolation::kInitialState: return "the first tick's decisions differ";
    case DecisionViolation::kOutsideBand: return "stuck differs where the reference is clear of every threshold";
    case DecisionViolation::kTransitionOrder: return "transitions to different values";
    case DecisionViolation::kUnpaired: return "transition in one build only";
    case DecisionViolation::kShiftTooLarge: return "transition moved more than epsilon/|rdot| + 1 ticks";
    case DecisionViolation::kShiftNotInherited: return "transition moved unlike the stuck transition that drove it";
    case DecisionViolation::kCommand: return "joint targets beyond tolerance";
  }
  return "?";
}

}  // namespace untangle
