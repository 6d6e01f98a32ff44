#include "sim_plant/sim_board.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "firmware/board_config_cast.hpp"
#include "leg_model/spirit40_params.hpp"

namespace untangle {
namespace sim {


SimBoard::SimBoard(const BoardSettings& settings, const Plant& plant, double control_period_s)
    : settings_(settings), rng_(settings.sensors.seed) {
  if (settings.sensors.encoder_bits < 8 || settings.sensors.encoder_bits > 24)
    throw std::invalid_argument("sensors.encoder_bits must be in [8, 24]");
  if (!(settings.sensors.current_noise_A >= 0.0 && settings.sensors.current_noise_A <= 10.0))
    throw std::invalid_argument("sensors.current_noise must be in [0, 10] A");
  core_config_.observer = settings.observer;
  core_config_.observer.period_s = static_cast<float>(control_period_s);
  core_config_.detector = settings.detector;
  core_config_.detector.period_s = static_cast<float>(control_period_s);
  core_config_.travel = settings.travel;
  core_config_.reaction = settings.reaction;
  core_config_.strategy = settings.strategy;
  core_config_.link_timeout_ticks = settings.link_timeout_ticks;
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    // The board knows the robot's legs as the plant has them (in float).
    core_config_.legs[i] = cast_leg_params<float>(plant.leg(i).params());
    for (int j = 0; j < kLegJoints; ++j) {
      JointSensorConfig<float>& s = core_config_.sensors[i][j];
      s.counts_per_rev = 1 << settings.sensors.encoder_bits;
      s.current_lsb_A = static_cast<float>(settings.sensors.current_lsb_A);
      s.torque_constant_NmpA = static_cast<float>(plant.leg(i).params().joints[j].torque_constant_NmpA);
      s.period_s = static_cast<float>(control_period_s);
      s.max_speed_radps = 2.0f * static_cast<float>(plant.leg(i).params().joints[j].qd_max_radps);
      encoders_[k][static_cast<size_t>(j)].configure(s);
    }
  }
  const BoardConfigStatus status = core_.configure(core_config_);
  if (status != BoardConfigStatus::kOk) throw std::invalid_argument(std::string("board: ") + to_string(status));
  if (settings.scalar == BoardScalar::kQ20) {
    // The same configuration, through the fixed-point build's own conversion
    // (what the FPU-less image does with a replay header).
    fixed_core_ = std::make_unique<SimFixedBoardCore>();
    fixed_output_ = std::make_unique<SimFixedBoardCore::Output>();
    const BoardConfigStatus q = fixed_core_->configure(cast_board_config<PlanarLeg<Q20>>(core_config_));
    if (q != BoardConfigStatus::kOk) throw std::invalid_argument(std::string("board (q20): ") + to_string(q));
  }
}

void SimBoard::sample_joints(const Plant& plant, uint32_t tick) {
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const Leg& leg = plant.leg(i);
    for (int j = 0; j < kLegJoints; ++j) {
      RawJointSample& raw = input_.joints[i][j];
      raw.encoder_counts = encoders_[k][static_cast<size_t>(j)].counts_at(static_cast<float>(plant.leg_state(i).q(j)));
      const double current_A = plant.applied_torque(i)(j) / leg.params().joints[j].torque_constant_NmpA +
                               settings_.sensors.current_noise_A * noise_(rng_);
      const double counts = std::round(current_A / settings_.sensors.current_lsb_A);
      raw.current_counts = static_cast<int16_t>(std::fmax(-32767.0, std::fmin(32767.0, counts)));
      raw.sample_tick = tick;
    }
  }
}

void SimBoard::send_planner_frame(const GaitScheduler& gait, int64_t tick,
                                  const std::array<Vec2d, kLegCount>& foothold_from_hip_m) {
  // The planner sends a frame when a leg changes mode (the board takes the
  // tick a swing starts from it) and otherwise a keep-alive every
  // kKeepAliveTicks, well inside the board's link timeout.
  bool changed = false;
  for (int i = 0; i < kLegCount; ++i) {
    const bool stance = gait.phase(i, tick).stance;
    if (tick == 0 || stance != last_sent_stance_[static_cast<size_t>(i)]) changed = true;
    last_sent_stance_[static_cast<size_t>(i)] = stance;
  }
  input_.planner_byte_count = 0;
  if (!changed && tick - last_sent_tick_ < kKeepAliveTicks) return;
  last_sent_tick_ = tick;
  link::PlannerCommand cmd{};
  cmd.mode = link::BoardMode::kWalk;
  cmd.strategy = link::Strategy::kDefault;
  cmd.walk_backward = settings_.travel == TravelDirection::kBackward;
  for (int i = 0; i < kLegCount; ++i) {
    const GaitPhase p = gait.phase(i, tick);
    link::LegCommand& leg = cmd.legs[i];
    leg.mode = p.stance ? link::LegMode::kStance : link::LegMode::kSwing;
    leg.gait_phase = static_cast<float>(p.phase);
    const double period_ms = 1e3 * gait.control_period_s();
    const int64_t left = p.mode_ticks - p.ticks_into_mode;
    leg.time_to_liftoff_ms = static_cast<uint16_t>(p.stance ? std::lround(left * period_ms) : 0);
    leg.time_to_touchdown_ms = static_cast<uint16_t>(p.stance ? 0 : std::lround(left * period_ms));
    leg.swing_duration_ms = static_cast<uint16_t>(std::lround(gait.swing_ticks() * period_ms));
    leg.foothold_x_m = static_cast<float>(foothold_from_hip_m[static_cast<size_t>(i)].x());
    leg.foothold_z_m = static_cast<float>(foothold_from_hip_m[static_cast<size_t>(i)].y());
  }
  const link::EncodeResult r = transmitter_.send(cmd, input_.planner_bytes, kMaxPlannerBytesPerTick);
  if (r.length == 0) throw std::logic_error("planner frame does not fit the tick buffer");
  input_.planner_byte_count = static_cast<uint16_t>(r.length);
}

void SimBoard::tick(const Plant& plant, const GaitScheduler& gait, int64_t tick,
                    const std::array<Vec2d, kLegCount>& foothold_from_hip_m) {
  const uint32_t board_tick = static_cast<uint32_t>(tick);
  input_.tick = board_tick;
  sample_joints(plant, board_tick);
  send_planner_frame(gait, tick, foothold_from_hip_m);
  if (fixed_core_) {
    fixed_core_->tick(input_, *fixed_output_);
    cast_tick_output(*fixed_output_, output_);
  } else {
    core_.tick(input_, output_);
  }
}

}  // namespace sim
}  // namespace untangle
