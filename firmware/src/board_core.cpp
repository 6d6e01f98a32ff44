// Explicit instantiations of the board core for the boards we build: four
// planar legs (what sim_host simulates and replays) and four spirit3 legs
// (a quadruped's main board), in float as on the Cortex-M4F.
#include "firmware/board_core.hpp"

#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"

namespace untangle {

const char* to_string(BoardConfigStatus s) {
  switch (s) {
    case BoardConfigStatus::kOk: return "ok";
    case BoardConfigStatus::kBadLegParams: return "leg parameters refused";
    case BoardConfigStatus::kBadObserverConfig: return "observer configuration refused";
    case BoardConfigStatus::kBadDetectorConfig: return "detector configuration refused";
    case BoardConfigStatus::kBadSensorConfig: return "joint sensor configuration refused";
    case BoardConfigStatus::kBadReactionConfig: return "reaction parameters refused";
    case BoardConfigStatus::kSoftStopOutsideJointRange: return "a reaction soft stop lies outside a leg's joint limits";
  }
  return "unknown status";
}

template class BoardCore<PlanarLeg<float>, 4>;
template class BoardCore<Spirit3Leg<float>, 4>;

}  // namespace untangle
