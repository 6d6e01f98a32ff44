// A robot as data: the four legs the board and the simulator use, and the
// body the simulator's planar plant carries. Built in (Spirit-40) or read from
// a robot file (robots/robot_file.hpp: a YAML leg description, or a URDF with a
// YAML sidecar for what a URDF lacks). Host code: std::string, exceptions.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>

#include "leg_model/leg_params.hpp"

namespace untangle {
namespace robots {

/// The torso's side view and inertia and the hip pods rigid with it (the
/// links the planar plant has no joint for: ab/ad held at zero).
struct RobotBody {
  double torso_mass_kg = 7.388;  ///< Spirit-40 URDF `body`
  double torso_pitch_inertia_kgm2 = 0.1285;
  double torso_length_m = 0.335;   ///< along x
  double torso_height_m = 0.104;   ///< along z
  double hip_pod_mass_kg = 0.575;  ///< each of four, COM on the hip
  double hip_pod_pitch_inertia_kgm2 = 6.7e-4;
  double hip_pod_radius_m = 0.055;  ///< the pod's cylinder about the hip, for contact
};

/// Where the retraction holds the hip and the knee (ReactionParams'
/// hip_soft_stop_rad, knee_soft_stop_rad), walking forward. Unset: derived from
/// the leg's geometry and joint limits (reaction/soft_stops.hpp).
struct RobotSoftStops {
  std::optional<double> hip_rad;
  std::optional<double> knee_rad;
};

struct RobotDescription {
  std::string name = "spirit40";  ///< the file's `name`, for messages and logs
  std::string file;               ///< the file it came from, empty when built in
  /// ab/ad, hip, knee per corner (Corner order FL, BL, FR, BR); the planar
  /// models take the sagittal part (sagittal_leg_params).
  std::array<LegParams<double, 3>, 4> legs{};
  RobotBody body{};
  /// The upper link's half thickness in the side view, for contact (a capsule
  /// from hip to knee, the knee a sphere of the same radius): Spirit-40's URDF
  /// box is 0.055 m thick. The lower link's is LegParams::shin_radius_m.
  double thigh_radius_m = 0.0275;
  RobotSoftStops soft_stops{};
  /// The 1-based line of each key read from `file` ("soft_stops.knee_rad" ->
  /// 12), so the checks across fields (check_robot) can point at the line.
  /// Empty when built in.
  std::map<std::string, int> key_lines;
};

}  // namespace robots
}  // namespace untangle
