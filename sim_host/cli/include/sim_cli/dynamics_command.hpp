// `sim_host dynamics`: the dynamics terms of one leg at (q, qd), as one JSON
// object, for checking the model from outside. The leg is Spirit-40's unless
// --robot names a robot file (docs/ROBOT_FILE.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "leg_model/leg_params.hpp"
#include "robots/robot_description.hpp"
#include "robots/robot_file.hpp"

namespace sim_cli {

enum class LegKind { kPlanar, kSpirit3 };

/// A checked request: q and qd have the leg's number of joints, every value is
/// finite, q is within the joint limits and |qd| within the speed limits.
struct DynamicsRequest {
  LegKind leg = LegKind::kPlanar;
  untangle::Corner corner = untangle::Corner::kFrontLeft;
  std::vector<double> q;
  std::vector<double> qd;
  /// The robot whose legs are used: the built-in Spirit-40, or --robot's file.
  untangle::robots::RobotDescription robot = untangle::robots::spirit40_robot();
};

struct DynamicsArgs {
  bool help = false;  ///< --help was given; `request` is then empty
  DynamicsRequest request;
};

/// Parses and checks the words after "dynamics"; throws UsageError.
DynamicsArgs parse_dynamics_args(const std::vector<std::string>& args);

/// The JSON document for a checked request. Throws (not UsageError) only on a
/// bug: a parameter set the model refuses, or a non-finite result.
std::string dynamics_json(const DynamicsRequest& request);

const char* dynamics_usage();

/// The subcommand: parse, compute, print the JSON (or the usage) to `out`.
/// Throws UsageError for a bad command line; prints nothing to `out` then.
int run_dynamics(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

const char* to_string(LegKind leg);

}  // namespace sim_cli
