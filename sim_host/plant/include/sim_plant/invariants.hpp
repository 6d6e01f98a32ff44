// The physics the plant must keep, checked after every plant step. A trip is
// a SimFault (sim_fault.hpp): the trial ends there and none of its figures is
// a figure.
//
//   finite_state        every coordinate, speed and ledger entry is finite.
//   joint_speed         |qd| <= 2 x the joint's speed limit: the motors cannot
//                       drive past the limit (the torque-speed envelope), so
//                       only an external push can, and not by a factor of two.
//   body_speed          |r'| <= 2 |v_cmd| + 0.5 m/s + sqrt(2 g h): twice the
//                       commanded speed with a margin, plus what a fall from
//                       the standing height h gives (2.3 m/s at 0.27 m). The
//                       legs push the body through the ground, whose friction
//                       limits the acceleration to mu g, and the obstacles
//                       push it only with what the robot stored in them.
//   energy_balance      |(E - E0) - (work of motors, friction, end stops,
//                       ground and obstacles)| <= tol_abs + tol_rel x the
//                       energy that has flowed through (the sum of every
//                       step's |work| of each source). Energy and work are
//                       taken at the same instant (the ledger folds a step's
//                       work in at the next step's start). Semi-implicit Euler
//                       keeps this residual first order in the step: on a 3 s
//                       walk 0.004 J at 1/3 ms, 0.002 J at 1/6 ms (ratio 2.0,
//                       tests/sim_host_plant); the worst of 1,000 random
//                       scenarios of the whole schema was 0.43 J. Tolerance
//                       1 J + 1 % of the throughput: above every physical
//                       trial, far below a blow-up (10^2 - 10^9 J).
//   ground_passivity    the ground's cumulative work on the robot plus the
//                       change of the energy its springs hold <= tol: a spring-damper
//                       with Coulomb slip cannot be a net source of energy.
//   obstacle_passivity  a passive load source (every obstacle) has done net
//                       work <= tol on the robot: springs and dampers give
//                       back at most what they took.
//   contact_force       the load source reports no force its law does not allow.
// The speed and finite checks see the state after each step; the energy
// checks compare a step's start with the work before it (one instant), so a
// step that makes energy is seen at the next step: a trip in a tick's last
// step ends the trial at the next tick's first step, one plant step (1/3 ms)
// later, after the board and the metrics have seen that tick.
#pragma once

#include <cstdint>
#include <optional>

#include "sim_plant/plant.hpp"
#include "sim_plant/sim_fault.hpp"

namespace untangle {
namespace sim {

struct InvariantLimits {
  bool enabled = true;
  double joint_speed_factor = 2.0;
  double body_speed_mps = 3.8;           ///< see body_speed_limit_mps()
  double energy_tolerance_J = 1.0;       ///< absolute part
  double energy_tolerance_fraction = 0.01;  ///< of the energy throughput
  /// Measured over 2,000 random scenarios: the obstacles' net work on the robot reached 2.1 J, where a
  /// cord held by the 13 mm shin passes to the 27.5 mm knee or upper link and
  /// the wider surface engages it deep, storing energy no surface gave (a
  /// known limit of the cord model). A blow-up gives 10^2 - 10^9 J.
  double passivity_tolerance_J = 5.0;
  /// The ground's own: its worst over 2,000 random scenarios was 1e-4 J.
  double ground_passivity_tolerance_J = 0.05;
};

/// The body-speed bound above for a commanded speed and standing height.
double body_speed_limit_mps(double commanded_speed_mps, double body_height_m, double gravity_mps2);

class InvariantMonitor {
 public:
  explicit InvariantMonitor(const InvariantLimits& limits) : limits_(limits) {}
  /// After a plant step of control tick `tick`: the first invariant broken, if any.
  std::optional<SimFault> check(const Plant& plant, int64_t tick) const;
  const InvariantLimits& limits() const { return limits_; }

 private:
  InvariantLimits limits_;
};

}  // namespace sim
}  // namespace untangle
