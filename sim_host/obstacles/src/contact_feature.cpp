#include "sim_obstacles/contact_feature.hpp"

namespace untangle {
namespace sim {

const char* contact_feature_name(ContactFeature feature) {
  switch (feature) {
    case ContactFeature::kTorso: return "torso";
    case ContactFeature::kHipPod: return "hip_pod";
    case ContactFeature::kUpperLink: return "upper_link";
    case ContactFeature::kKnee: return "knee";
    case ContactFeature::kLowerLink: return "lower_link";
    case ContactFeature::kToe: return "toe";
  }
  return "?";
}

}  // namespace sim
}  // namespace untangle
