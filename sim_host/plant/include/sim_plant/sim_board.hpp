// The motor board inside the simulator: the host port of the HAL.
//
// Each control tick the simulated sensors turn the plant's true state into
// what the board's drivers would deliver (raw encoder counts, phase-current
// ADC counts with seeded noise), the simulated planner encodes the gait's
// leg modes into a link frame, and the very BoardCore that the firmware image
// runs (float, as on the Cortex-M4F) turns them into estimates and decisions.
// The inputs and outputs of every tick are kept so a replay file can record
// them byte for byte. The board may instead be the fixed-point build (Q20,
// the FPU-less motor board's): the same inputs go to a BoardCore<PlanarLeg<Q20>>,
// whose outputs, as float, drive the simulation, so the whole closed loop
// runs on fixed-point decisions.
//
// Sensor model (stated assumptions):
//   - encoder: absolute joint-side count, 2^encoder_bits per joint turn,
//     rounded to the nearest count;
//   - planner: a frame whenever a leg changes mode, else a keep-alive every
//     10 ticks (the board's link timeout is 100), carrying the footholds;
//   - current: the torque the motors held over the last tick divided by the
//     torque constant, plus zero-mean Gaussian noise of current_noise_A RMS
//     (seeded), quantised at current_lsb_A per count.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include "firmware/board_core.hpp"
#include "hal/link/link_codec.hpp"
#include "leg_model/fixed_point.hpp"
#include "leg_model/planar_leg.hpp"
#include "sim_plant/gait.hpp"
#include "sim_plant/plant.hpp"

namespace untangle {
namespace sim {

using SimBoardCore = BoardCore<PlanarLeg<float>, kLegCount>;
using SimBoardInput = SimBoardCore::Input;
using SimBoardOutput = SimBoardCore::Output;
using SimFixedBoardCore = BoardCore<PlanarLeg<Q20>, kLegCount>;

/// Which build of the board core runs in the loop.
enum class BoardScalar : uint8_t {
  kFloat = 0,  ///< as on the Cortex-M4F (the default)
  kQ20 = 1,    ///< fixed point, as on the FPU-less Cortex-M3
};

struct SensorSettings {
  int encoder_bits = 16;          ///< counts per joint revolution = 2^bits
  double current_noise_A = 0.05;  ///< RMS phase-current noise
  double current_lsb_A = 0.001;   ///< ADC resolution
  uint64_t seed = 1;
};

struct BoardSettings {
  ObserverConfig<float, kLegJoints> observer{};
  DetectorConfig<float> detector{};
  ReactionParams<float> reaction{};
  SwingStrategy strategy = SwingStrategy::kDefault;  ///< the runner sets it from the scenario
  TravelDirection travel = TravelDirection::kForward;
  SensorSettings sensors{};
  uint32_t link_timeout_ticks = 100;
  BoardScalar scalar = BoardScalar::kFloat;
};

class SimBoard {
 public:
  /// Throws ConfigError-like std::invalid_argument naming what the board refused.
  SimBoard(const BoardSettings& settings, const Plant& plant, double control_period_s);
  SimBoard(const SimBoard&) = delete;
  SimBoard& operator=(const SimBoard&) = delete;

  /// One tick: sample the plant (state now, torque held over the last tick),
  /// send the planner frame for `tick` (with each leg's planned foothold
  /// relative to its hip), run the board core.
  void tick(const Plant& plant, const GaitScheduler& gait, int64_t tick,
            const std::array<Vec2d, kLegCount>& foothold_from_hip_m);

  const SimBoardInput& last_input() const { return input_; }
  const SimBoardOutput& last_output() const { return output_; }
  const SimBoardCore::Config& core_config() const { return core_config_; }
  const BoardSettings& settings() const { return settings_; }

 private:
  void sample_joints(const Plant& plant, uint32_t tick);
  void send_planner_frame(const GaitScheduler& gait, int64_t tick,
                          const std::array<Vec2d, kLegCount>& foothold_from_hip_m);

  BoardSettings settings_;
  SimBoardCore::Config core_config_{};
  SimBoardCore core_;
  std::unique_ptr<SimFixedBoardCore> fixed_core_;  ///< BoardScalar::kQ20 only
  std::unique_ptr<SimFixedBoardCore::Output> fixed_output_;
  std::array<std::array<JointSensor<float>, kLegJoints>, kLegCount> encoders_{};
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  static constexpr int64_t kKeepAliveTicks = 10;
  link::LinkTransmitter transmitter_{};
  std::array<bool, kLegCount> last_sent_stance_{};
  int64_t last_sent_tick_ = 0;
  SimBoardInput input_{};
  SimBoardOutput output_{};
};

}  // namespace sim
}  // namespace untangle
