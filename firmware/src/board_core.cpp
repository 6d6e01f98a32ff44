// Explicit instantiations of the board core for the boards we build: four
// planar legs (what sim_host simulates and replays) and four spirit3 legs
// (a quadruped's main board), in float as on the Cortex-M4F.
#include "firmware/board_core.hpp"

#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"

namespace untangle {

template class BoardCore<PlanarLeg<float>, 4>;
template class BoardCore<Spirit3Leg<float>, 4>;

}  // namespace untangle
