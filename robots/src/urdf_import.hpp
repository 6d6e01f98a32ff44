// A URDF (through urdfdom) -> the geometry, inertia and limits of each leg and
// the body: what the URDF knows. The sidecar (robot_file.cpp) adds the rest.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "leg_model/leg_params.hpp"

namespace untangle {
namespace robots {
namespace detail {

/// A refusal from the URDF import: `key` is the sidecar key it belongs to
/// ("urdf.file", "urdf.base", "urdf.joints[1]", "urdf.foot"), for its line.
struct UrdfImportError {
  std::string key;
  std::string rule;
};

/// The names of one corner's chain in the URDF.
struct UrdfLegNames {
  std::array<std::string, 3> joints;  ///< ab/ad, hip, knee
  std::string foot;                   ///< the link holding the toe sphere, fixed below the knee's link
  std::string corner;                 ///< "FL", ... for messages
};

struct UrdfJointLimits {
  double lower_rad;
  double upper_rad;
  double effort_Nm;
  double velocity_radps;
};

/// One leg as the URDF gives it: joint axes and origins, the links with
/// every fixed child folded in (parallel-axis theorem), the limits, the foot.
struct UrdfLeg {
  std::array<Eigen::Vector3d, 3> axis;
  std::array<Eigen::Vector3d, 3> origin_m;
  std::array<LinkParams<double>, 3> links;
  std::array<UrdfJointLimits, 3> limits;
  Eigen::Vector3d foot_m;
  double foot_radius_m;
  std::optional<double> abad_cylinder_radius_m;  ///< the ab/ad link's cylinder collision, if any
};

/// The base link with everything fixed to it.
struct UrdfBody {
  double mass_kg;
  double pitch_inertia_kgm2;                  ///< about the combined COM, about y
  std::optional<Eigen::Vector3d> box_size_m;  ///< the base link's box collision, if any
};

struct UrdfRobot {
  std::array<UrdfLeg, 4> legs;  ///< Corner order
  UrdfBody body;
};

/// Reads `urdf_path` and walks each corner's chain from `base`. Throws UrdfImportError.
UrdfRobot import_urdf(const std::string& urdf_path, const std::string& base, const std::array<UrdfLegNames, 4>& legs);

}  // namespace detail
}  // namespace robots
}  // namespace untangle
