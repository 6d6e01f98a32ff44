#include "sim_plant/invariants.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace untangle {
namespace sim {

namespace {

std::string format(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

SimFault trip(const Plant& plant, int64_t tick, const char* invariant, std::string values) {
  SimFault f;
  f.tick = tick;
  f.plant_step = plant.steps() - 1;
  f.invariant = invariant;
  f.values = std::move(values);
  if (const ExternalLoads* source = plant.external_load_source()) f.contact = source->largest_contact();
  return f;
}

bool finite_state(const Plant& plant) {
  double sum = plant.body_position().sum() + plant.body_velocity().sum() + plant.body_pitch_rad() +
               plant.body_pitch_rate_radps();
  for (int i = 0; i < kLegCount; ++i) sum += plant.leg_state(i).q.sum() + plant.leg_state(i).qd.sum();
  const Plant::EnergyLedger& e = plant.energy_ledger();
  sum += e.current_J + e.actuator_J + e.friction_J + e.end_stop_J + e.ground_J + e.external_J + e.ground_stored_J;
  return std::isfinite(sum);  // any NaN or infinity makes the sum one
}

}  // namespace

double body_speed_limit_mps(double commanded_speed_mps, double body_height_m, double gravity_mps2) {
  return 2.0 * std::fabs(commanded_speed_mps) + 0.5 + std::sqrt(2.0 * gravity_mps2 * std::fabs(body_height_m));
}

std::optional<SimFault> InvariantMonitor::check(const Plant& plant, int64_t tick) const {
  if (!limits_.enabled) return std::nullopt;
  if (!finite_state(plant)) return trip(plant, tick, "finite_state", "a coordinate, speed or energy is not finite");
  for (int i = 0; i < kLegCount; ++i)
    for (int j = 0; j < kLegJoints; ++j) {
      const double qd = plant.leg_state(i).qd(j);
      const double limit = limits_.joint_speed_factor * plant.leg(i).params().joints[j].qd_max_radps;
      if (std::fabs(qd) > limit)
        return trip(plant, tick, "joint_speed",
                    std::string(leg_name(i)) + (j == 0 ? " hip" : " knee") + format(": |qd| %.3g rad/s > %.3g", qd, limit));
    }
  const double speed = plant.body_velocity().norm();
  if (speed > limits_.body_speed_mps)
    return trip(plant, tick, "body_speed", format("|v_body| %.4g m/s > %.3g m/s", speed, limits_.body_speed_mps));
  const Plant::EnergyLedger& e = plant.energy_ledger();
  const double allowed = limits_.energy_tolerance_J + limits_.energy_tolerance_fraction * e.throughput_J;
  if (std::fabs(e.residual_J()) > allowed)
    return trip(plant, tick, "energy_balance",
                format("|E - E0 - W| %.4g J > %.4g J", e.residual_J(), allowed) +
                    format(" (motors %.4g J, obstacles %.4g J", e.actuator_J, e.external_J) +
                    format(", ground %.4g J, friction %.4g J)", e.ground_J, e.friction_J));
  const double ground = e.ground_given_J();
  if (ground > limits_.ground_passivity_tolerance_J)
    return trip(plant, tick, "ground_passivity",
                format("ground work + stored energy change %.4g J > %.3g J", ground, limits_.ground_passivity_tolerance_J));
  if (const ExternalLoads* source = plant.external_load_source()) {
    if (const std::optional<double> stored = source->passive_stored_energy_J()) {
      // What the obstacles have done on the robot, net: <= 0 for springs and
      // dampers (-(stored + dissipated)). The stored energy is not added: the
      // step's explicit spring force makes W + stored oscillate by about
      // omega dt / 2 of the stored energy (a bounded, first-order error of
      // the symplectic step), which W alone leaves out.
      if (e.external_J > limits_.passivity_tolerance_J)
        return trip(plant, tick, "obstacle_passivity",
                    format("obstacles' net work on the robot %.4g J > %.3g J", e.external_J, limits_.passivity_tolerance_J) +
                        format(" (they hold %.4g J now)", *stored, 0.0));
    }
    const std::string violation = source->law_violation();
    if (!violation.empty()) return trip(plant, tick, "contact_force", violation);
  }
  return std::nullopt;
}

}  // namespace sim
}  // namespace untangle
