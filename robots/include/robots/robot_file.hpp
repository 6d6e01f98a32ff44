// Robot files: a robot as data instead of hand-written C++ LegParams.
//   - A YAML leg description (docs/ROBOT_FILE.md): the front-left leg's joints,
//     links, foot and motors, how the other corners mirror it, the body.
//   - Or a URDF (read with urdfdom) with that same YAML as its sidecar, for what a
//     URDF lacks: rotor inertia, gear ratio, friction, torque constant, winding
//     resistance, tighter hardware limits, the soft stops, the shin radius.
// Every value is checked; a refusal is one line, "<file>:<line>: <key>: <rule>".
#pragma once

#include <stdexcept>
#include <string>

#include "robots/robot_description.hpp"

namespace untangle {
namespace robots {

/// A robot file that cannot be used; what() is "<file>:<line>: <key>: <rule>".
struct RobotFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The built-in Spirit-40 (leg_model/spirit40_params.hpp and the paper's soft stops).
RobotDescription spirit40_robot();

/// Reads a robot file (YAML; a `urdf:` key in it names the URDF, relative to
/// the YAML file's directory). Throws RobotFileError.
RobotDescription load_robot_file(const std::string& path);

/// The checks across fields (docs/ROBOT_FILE.md, "Checks across fields"):
/// ab/ad axis +-x, hip and knee axes +-y; every leg passes set_params for the
/// spirit3 model and its sagittal part for the planar model; reach (thigh +
/// shin) > 0.1 m; masses positive; soft stops inside every corner's hip / knee
/// limits. Throws RobotFileError naming `d.file` and the line of the key
/// concerned (from `d.key_lines`; 0 when built in).
void check_robot(const RobotDescription& d);

}  // namespace robots
}  // namespace untangle
