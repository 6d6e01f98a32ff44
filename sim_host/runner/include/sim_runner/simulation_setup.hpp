// From a checked Scenario and a trial seed to a ready Simulation: the seed
// rule, the seeded initial gait phase, the obstacle wiring, and the check that
// the scenario can run with what is built today.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim_obstacles/contact_feature.hpp"
#include "sim_obstacles/obstacle_spec.hpp"
#include "sim_plant/simulation.hpp"
#include "sim_runner/scenario.hpp"

namespace untangle {
namespace sim {
class ObstacleField;
}  // namespace sim
}  // namespace untangle

namespace sim_runner {

/// The control tick every scenario runs at (the plant's default substeps under it).
constexpr double kControlPeriod_s = 1e-3;

/// Trial k of a run uses base + k; unsigned, so it wraps
/// instead of overflowing at the top of the range.
uint64_t trial_seed(uint64_t base_seed, int trial);

/// A well-mixed 64-bit value from a seed and a stream id (splitmix64). Used
/// instead of <random> distributions, whose output the standard leaves to the
/// library: the same seed must give the same trial on every host.
uint64_t seeded_value(uint64_t seed, uint64_t stream);

/// The seeded start of the gait: every leg's phase offset moves by this many
/// ticks (the trot pairing is kept). Up to a tenth of the period, so the legs
/// that start in swing start early in it (a smooth first step).
int64_t initial_phase_shift_ticks(uint64_t seed, int64_t period_ticks);

/// The phase-current ADC's resolution for the robot's motors: 2 mA (Spirit-40's
/// joints saturate at 38.5 A, inside the ADC's +-65.5 A), coarser where a
/// motor's saturation current needs it (SimPort's rule, sim_port.hpp), in
/// whole half-milliamps, a value a reader can write back.
double current_lsb_A_for(const std::array<untangle::LegParams<double, 2>, untangle::sim::kLegCount>& legs);

/// The simulator's configuration for one trial of the scenario.
untangle::sim::SimulationConfig simulation_config(const Scenario& s, uint64_t seed);

/// Throws ScenarioError if the scenario cannot run with what is built today:
/// obstacles while the obstacle models are not built, a configuration the
/// simulator refuses (validate_simulation_config), a pose it cannot stand in,
/// a board refusal (named by the key it is about), or an obstacle that starts
/// inside the standing robot (obstacles_inside_standing_robot).
void check_runnable(const Scenario& s);

/// An obstacle that starts inside the standing robot, and the rule it breaks
/// (the text after "obstacles[i]: " in check_runnable's message).
struct ObstacleStartConflict {
  std::size_t obstacle = 0;
  std::string rule;
};

/// Every obstacle of `s` with a strand inside a contact surface of the robot
/// standing as a trial starts (torso box, hip pods, upper links, knees, lower
/// links, toes, each grown by kStartClearance_m): a cord, bar, wire or net by
/// its strands; a tangle of vines by the whole region its random strands are
/// drawn from (x to x + length, kVinesLowestFraction x depth to depth), since
/// each trial's seed draws them anew. Empty without the obstacle models.
std::vector<ObstacleStartConflict> obstacles_inside_standing_robot(const Scenario& s);

/// True once sim_host/obstacles provides the models (ObstacleField).
bool obstacle_models_available();

/// A Simulation with its obstacle field attached (the field is owned here,
/// next to the plant that holds a pointer to it).
struct TrialSimulation {
  std::unique_ptr<untangle::sim::ExternalLoads> obstacles;  ///< null without obstacles
  /// The field's own count of obstacles behind every leg and the torso; empty
  /// without a field (the runner then uses the geometric rule of metrics.hpp).
  std::function<int()> obstacles_cleared;
  /// The field's contact records of the tick just run (TickTruth::contacts);
  /// empty without a field.
  std::function<const std::vector<untangle::sim::ContactRecord>&()> contacts;
  /// The field itself (the same object as `obstacles`), for logs that draw
  /// it: strands, held cords, breaks. Null without obstacles or without the models.
  const untangle::sim::ObstacleField* field = nullptr;
  std::unique_ptr<untangle::sim::Simulation> sim;
};

/// The robot's contact surfaces the obstacles meet (Spirit-40 URDF: torso box,
/// hip pods, upper link, knee, lower link, toe), one line each, for printing
/// beside results; empty without the obstacle models.
std::vector<std::string> contact_geometry_lines(const Scenario& s);

/// The one place the obstacle models are wired in: builds the field of the
/// scenario's obstacles for a trial and attaches it to t.sim's plant.
void attach_obstacle_field(const Scenario& s, uint64_t seed, TrialSimulation& t);
TrialSimulation make_trial_simulation(const Scenario& s, uint64_t seed);

}  // namespace sim_runner
