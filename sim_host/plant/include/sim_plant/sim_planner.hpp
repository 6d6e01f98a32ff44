// The robot's planner on the other end of the link: what runs on the main
// computer of a real robot (gait, footholds, stance force control and the
// nominal swing, in Quad-SDK's split). It sees the joints only as the board's
// status frames report them (decoded by its own LinkReceiver), takes the body
// state from its estimator (here the plant's truth), runs the controller, and
// sends one PlannerCommand frame per tick: each leg's mode, timing, foothold
// and per-joint impedance commands, the strategy and direction, the
// escalation acknowledgement and any parameter updates.
//
// Parameter updates are repeated in every frame until the board's status
// echoes the sequence of a frame that carried them (the board re-checks them
// and applies them at each leg's next lift-off, or refuses the set with
// PARAM_REJECTED, which the planner counts).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "hal/link/link_codec.hpp"
#include "hal/link/link_receiver.hpp"
#include "reaction/swing_reaction.hpp"
#include "sim_plant/controller.hpp"
#include "sim_plant/gait.hpp"

namespace untangle {
namespace sim {

struct PlannerSettings {
  SwingStrategy strategy = SwingStrategy::kDefault;  ///< sent to the board in every frame
  TravelDirection travel = TravelDirection::kForward;
};

class SimPlanner {
 public:
  SimPlanner(const PlannerSettings& settings, std::unique_ptr<Controller> controller);

  /// One tick: takes the status bytes that reached the planner, runs the
  /// controller on the latest status, `body` and the planner's own IMU
  /// sample, and returns this tick's command frame as wire bytes. Before the
  /// first status it sends nothing.
  std::vector<uint8_t> step(int64_t tick, const std::vector<uint8_t>& status_bytes, const BodyEstimate& body,
                            const GaitScheduler& gait, const std::array<Vec2d, kLegCount>& hip_world_m,
                            const SinCos<double>& body_pitch, const BodyImuSample<double>& imu = {});

  /// Queue a parameter change for the board (sent until acknowledged).
  /// False when the slots are full.
  bool request_param(link::ParamId id, int32_t value_micro);
  bool params_pending() const { return !pending_.empty(); }
  /// Update sets the board answered with PARAM_REJECTED.
  int params_refused() const { return params_refused_; }

  bool has_status() const { return status_rx_.has_message(); }
  const link::BoardStatus& status() const { return status_rx_.last_good(); }
  const link::LinkStats& status_link_stats() const { return status_rx_.stats(); }
  const ControllerOutput& output() const { return output_; }
  const Controller& controller() const { return *controller_; }
  /// The joints as the planner last saw them (from the status frame).
  const std::array<LegMeasurement, kLegCount>& measured() const { return measured_; }

 private:
  link::PlannerCommand command_for(int64_t tick, const ControllerInput& in, const GaitScheduler& gait,
                                   const std::array<Vec2d, kLegCount>& hip_world_m, const SinCos<double>& pitch);
  void note_acknowledged();

  PlannerSettings settings_;
  std::unique_ptr<Controller> controller_;
  link::LinkReceiver<link::BoardStatus> status_rx_;
  link::LinkTransmitter tx_{};
  std::array<LegMeasurement, kLegCount> measured_{};
  ControllerOutput output_{};
  std::vector<link::ParamUpdate> pending_;
  bool pending_in_flight_ = false;
  uint16_t first_seq_with_pending_ = 0;
  int params_refused_ = 0;
};

}  // namespace sim
}  // namespace untangle
