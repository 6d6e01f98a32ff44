// Explicit instantiations (float for the board, double for reference), so
// the cross build compiles the reaction and the no-heap check sees it.
#include "reaction/swing_reaction.hpp"

namespace untangle {

const char* to_string(ReactionConfigStatus s) {
  switch (s) {
    case ReactionConfigStatus::kOk: return "ok";
    case ReactionConfigStatus::kBadParam: return "a reaction parameter is out of range";
    case ReactionConfigStatus::kModelNotConfigured: return "the leg model has no parameters";
    case ReactionConfigStatus::kSoftStopOutsideJointRange: return "a soft stop lies outside its joint's limits";
  }
  return "unknown";
}

template class SwingReaction<float>;
template class SwingReaction<double>;

}  // namespace untangle
