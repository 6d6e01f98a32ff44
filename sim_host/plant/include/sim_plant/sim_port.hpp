// The motor board inside the simulator: the simulator's HAL port.
//
// The board that runs here is the image's: a BoardSupervisor (core +
// actuator policy) driven through BoardLoop, the firmware's one per-tick
// entry, with drivers that read the plant instead of hardware. Float, as on
// the Cortex-M4F, or Q20, as on the FPU-less Cortex-M3 (BoardScalar). The
// plant receives the supervisor's saturated torque commands and nothing else;
// the planner reaches the board only through link frames, as bytes, and reads
// its status frames back (sim_planner.hpp).
//
// Drivers (stated assumptions):
//   - encoder: absolute joint-side count, 2^encoder_bits per joint turn,
//     rounded to the nearest count;
//   - current: the torque the motors held over the last tick divided by the
//     motors' true torque constant (Plant::leg, mismatch included), plus a
//     constant bias current_bias_A and zero-mean Gaussian noise of
//     current_noise_A RMS (seeded), quantised at current_lsb_A per count; the
//     board converts it back with the model's torque constant
//     (Plant::model_leg), and knows the model's legs; the ADC's range must
//     cover 1.1 x each joint's saturation current (refused otherwise);
//   - link: a frame the planner sends in tick k arrives before the board's
//     tick k + 1; the board's status of tick k reaches the planner in tick k.
// Faults from the scenario's `faults:` section act on these drivers and the
// board's clock (fault_injection.hpp); the port counts what it injected and
// what the board flagged.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "firmware/board_core.hpp"
#include "leg_model/planar_leg.hpp"
#include "sim_plant/fault_injection.hpp"
#include "sim_plant/gait.hpp"
#include "sim_plant/plant.hpp"

namespace untangle {
namespace sim {

using SimBoardCore = BoardCore<PlanarLeg<float>, kLegCount>;
using SimBoardInput = SimBoardCore::Input;
using SimBoardOutput = SimBoardCore::Output;

/// Which build of the board runs in the loop.
enum class BoardScalar : uint8_t {
  kFloat = 0,  ///< as on the Cortex-M4F (the default)
  kQ20 = 1,    ///< fixed point, as on the FPU-less Cortex-M3
};

/// The phase-current ADC (int16): the counts its range spans either side of
/// zero, and the share of a saturated joint's current it must span (below it
/// every saturated command reads as the rail, a sensor fault).
constexpr double kCurrentAdcFullScaleCounts = 32766.0;
constexpr double kCurrentAdcHeadroom = 1.1;

struct SensorSettings {
  int encoder_bits = 16;          ///< counts per joint revolution = 2^bits
  double current_noise_A = 0.05;  ///< RMS phase-current noise
  /// ADC resolution. 2 mA: the int16 ADC then spans +-65.5 A, past the
  /// saturation current of every Spirit-40 joint (hip 21 N m / 0.546 N m/A =
  /// 38.5 A). A range below it would put every saturated command at the rail,
  /// a sensor fault, and the board zeroes a faulted leg's torque.
  double current_lsb_A = 0.002;
  /// A constant offset on every phase-current reading (A), same sign on all
  /// eight joints: a mis-zeroed current sensor (scenario `mismatch.current_bias`).
  double current_bias_A = 0.0;
  uint64_t seed = 1;
};

struct BoardSettings {
  ObserverConfig<float, kLegJoints> observer{};
  DetectorConfig<float> detector{};
  ReactionParams<float> reaction{};
  SwingStrategy strategy = SwingStrategy::kDefault;  ///< the board's boot setting; the planner's frames say the same
  TravelDirection travel = TravelDirection::kForward;
  SensorSettings sensors{};
  uint32_t link_timeout_ticks = 100;
  BoardScalar scalar = BoardScalar::kFloat;
  float hold_kd_Nmsprad = 0.5f;   ///< the safe mode's damping
};

/// What the supervisor did this tick, in float whichever scalar the board runs.
struct SimBoardTick {
  SimBoardOutput core{};
  std::array<Vec2d, kLegCount> tau_command_Nm{};  ///< what went to the motors
  std::array<Vec2d, kLegCount> damping_speed_radps{};  ///< the speed the actuator law damped with
  std::array<uint8_t, kLegCount> actuator_faults{};
  uint8_t tick_faults = 0;       ///< TickFault bits
  uint32_t board_faults = 0;     ///< link::FaultBit of this tick
  uint32_t rejected_frames = 0;  ///< the receiver's rejections since boot
  bool ran = false;              ///< false: the board missed this tick (late-tick fault)
};

/// One call of the board's loop: its exact input and the supervisor's whole
/// output in float (for replay files). `core_ran` is false for a repeated
/// tick (the supervisor held its outputs and did not run the core).
struct BoardCall {
  SimBoardInput input{};
  SimBoardOutput core{};
  float tau_command_Nm[kLegCount][kLegJoints] = {};  ///< the supervisor's, as it computed them
  uint8_t actuator_faults[kLegCount] = {};
  uint8_t tick_faults = 0;
  uint32_t board_faults = 0;
  bool core_ran = true;
};

class SimPort {
 public:
  /// Throws std::invalid_argument naming what the board refused.
  SimPort(const BoardSettings& settings, const Plant& plant, double control_period_s, const FaultSchedule& faults);
  ~SimPort();
  SimPort(const SimPort&) = delete;
  SimPort& operator=(const SimPort&) = delete;

  /// The board's control tick `tick`: sample the plant (state now, torque
  /// held over the last tick), hand over the planner's bytes that arrived,
  /// run the board's loop; its status frame goes to the planner's queue.
  void tick(const Plant& plant, int64_t tick);

  /// The planner's side: a frame sent in `tick` (arrives before tick + 1).
  void send_to_board(const uint8_t* bytes, std::size_t length, int64_t tick);
  /// The planner's side: the status bytes that reached it since the last call.
  std::vector<uint8_t> take_status_bytes();

  const SimBoardTick& last() const { return last_; }
  /// The board's loop calls of the last tick (none when it missed the tick, two on a repeated one).
  const std::vector<BoardCall>& calls() const { return calls_; }
  const SimBoardInput& last_input() const;
  const SimBoardCore::Config& core_config() const { return core_config_; }
  const BoardSettings& settings() const { return settings_; }
  const FaultCounts& fault_counts() const { return counts_; }
  const FaultSchedule& faults() const { return faults_; }

  /// The per-scalar board (float or Q20) behind the port; defined in the source.
  class Board;

 private:
  void run_board(uint32_t board_tick);
  void sample_joints(const Plant& plant, uint32_t tick);
  void inject_sensor_faults(int64_t tick);
  void deliver_frames(int64_t tick);
  void account(int64_t tick, uint32_t rejected_before);
  /// The first tick in which the board can know of the event (where `flagged` is judged).
  int64_t first_visible_tick(const FaultEvent& e) const;

  BoardSettings settings_;
  FaultSchedule faults_;
  SimBoardCore::Config core_config_{};
  std::unique_ptr<Board> board_;
  std::array<std::array<JointSensor<float>, kLegJoints>, kLegCount> encoders_{};
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  RawJointSample raw_[kLegCount][kLegJoints] = {};
  RawJointSample previous_raw_[kLegCount][kLegJoints] = {};
  std::vector<uint8_t> to_board_;        ///< sent this tick: arrives before the board's next tick
  std::vector<uint8_t> rx_fifo_;         ///< the board's UART receive FIFO: read up to a tick's capacity
  std::vector<uint8_t> held_frame_;      ///< a reordered frame, delivered after the next one
  std::vector<uint8_t> to_planner_;
  SimBoardTick last_{};
  std::vector<BoardCall> calls_;
  FaultCounts counts_{};
};

}  // namespace sim
}  // namespace untangle
