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

/// "torso", "hip_pod", "upper_link", "knee", "lower_link", "toe" (the names
/// summary.json and every message use). Inline: the runner's metrics name
/// features without linking the obstacle models.
inline const char* contact_feature_name(ContactFeature feature) {
  switch (feature) {
    case ContactFeature::kTorso: return "torso";
    case ContactFeature::kHipPod: return "hip_pod";
    case ContactFeature::kUpperLink: return "upper_link";
    case ContactFeature::kKnee: return "knee";
    case ContactFeature::kLowerLink: return "lower_link";
    case ContactFeature::kToe: return "toe";
  }
  return "unknown";
}

/// One (obstacle, leg, feature) contact during a control tick.
struct ContactRecord {
  int obstacle = 0;                 ///< index in the scenario's obstacle list
  int leg = -1;                     ///< 0..3 (FL BL FR BR); -1 for the torso
  ContactFeature feature = ContactFeature::kTorso;
  double peak_force_N = 0.0;        ///< largest force of this contact over the tick's plant steps
};

}  // namespace sim
}  // namespace untangle
