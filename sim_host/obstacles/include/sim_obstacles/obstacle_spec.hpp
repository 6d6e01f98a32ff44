// What a scenario file says about one obstacle (docs/SCENARIO.md, "obstacles:"). Values
// left unset take the defaults of force_law.hpp when the obstacle is
// built (obstacle_defaults()), so the scenario parser and the obstacle models
// agree on one list of names and one set of defaults.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace untangle {
namespace sim {

enum class ObstacleType { kBungee, kSoftBungee, kRope, kRigid, kWire, kNet, kVines };

/// "bungee", "soft_bungee", ... ; nullptr-free: every type has a name.
const char* obstacle_type_name(ObstacleType type);
/// Parses a type name; false if unknown.
bool parse_obstacle_type(const std::string& name, ObstacleType& type);

struct ObstacleSpec {
  ObstacleType type = ObstacleType::kBungee;
  double x_m = 0.0;                        ///< along the aisle from the body centre's start (negative when walking backward)
  std::optional<double> height_m;          ///< cord height above the ground (net: average height)
  std::optional<double> length_m;          ///< net, vines: extent along the aisle
  std::optional<double> depth_m;           ///< vines: tangle depth above the ground
  std::optional<double> density_per_m;     ///< vines: strands per metre of aisle
  std::optional<double> mesh_m;            ///< net: opening size
  std::optional<double> slack_m;           ///< rope: slack before it goes taut
  std::optional<double> break_force_N;     ///< wire: breaks above this force
  std::optional<double> stiffness_Npm;     ///< bungee small-deflection / rope taut / net strand stiffness override
  std::optional<double> force_scale;       ///< bungee, soft_bungee: the whole force law times this (the paper's: 1)
  int source_line = 0;                     ///< line in the scenario file (for messages), 0 if built in code
};

/// The spec with every unset value filled from the defaults (paper values,
/// and the assumed ones marked in obstacle_assumptions()).
ObstacleSpec obstacle_defaults(const ObstacleSpec& spec);

/// One line per assumed (not from the paper) value that `spec` uses, for
/// printing beside results ("rope taut stiffness 5000 N/m (assumed)").
std::vector<std::string> obstacle_assumptions(const ObstacleSpec& spec);

}  // namespace sim
}  // namespace untangle
