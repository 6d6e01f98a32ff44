// The parts of the robot an obstacle can touch, as the contact timeline names
// them, and one contact of one tick.
#pragma once

#include <cstdint>

namespace untangle {
namespace sim {

/// Where on the robot a strand presses. kTorso and kHipPod are rigid with the
/// body (a force there makes no hip or knee torque); the rest are leg surfaces.
enum class ContactFeature : uint8_t { kTorso = 0, kHipPod = 1, kUpperLink = 2, kKnee = 3, kLowerLink = 4, kToe = 5 };
constexpr int kContactFeatureCount = 6;

/// "torso", "hip_pod", "upper_link", "knee", "lower_link", "toe".
const char* contact_feature_name(ContactFeature feature);

/// One (obstacle, leg, feature) contact during a control tick.
struct ContactRecord {
  int obstacle = 0;                 ///< index in the scenario's obstacle list
  int leg = -1;                     ///< 0..3 (FL BL FR BR); -1 for the torso
  ContactFeature feature = ContactFeature::kTorso;
  double peak_force_N = 0.0;        ///< largest force of this contact over the tick's plant steps
};

}  // namespace sim
}  // namespace untangle
