#include "sim_plant/sim_planner.hpp"

#include <cmath>
#include <stdexcept>

#include "leg_model/planar_leg.hpp"

namespace untangle {
namespace sim {

namespace {

/// The wire carries abad, hip, knee; the planar legs are the last two.
constexpr int kWireFirst = link::kJointsPerLeg - kLegJoints;

uint16_t ms_of_ticks(int64_t ticks, double period_s) {
  const long ms = std::lround(static_cast<double>(ticks) * period_s * 1e3);
  return static_cast<uint16_t>(ms < 0 ? 0 : (ms > 60000 ? 60000 : ms));
}

link::JointCommandWire wire_of(const JointCommand& c) {
  return link::JointCommandWire{static_cast<float>(c.q_des_rad), static_cast<float>(c.qd_des_radps),
                                static_cast<float>(c.kp_Nmprad), static_cast<float>(c.kd_Nmsprad),
                                static_cast<float>(c.tau_ff_Nm)};
}

}  // namespace

SimPlanner::SimPlanner(const PlannerSettings& settings, std::unique_ptr<Controller> controller)
    : settings_(settings), controller_(std::move(controller)), status_rx_(1000) {
  if (!controller_) throw std::invalid_argument("planner: no controller");
}

bool SimPlanner::request_param(link::ParamId id, int32_t value_micro) {
  if (pending_.size() >= static_cast<size_t>(link::kMaxParamUpdates) || pending_in_flight_) return false;
  pending_.push_back(link::ParamUpdate{id, value_micro});
  return true;
}

void SimPlanner::note_acknowledged() {
  if (!pending_in_flight_ || !status_rx_.has_message()) return;
  // The board's last accepted frame is at or after the first that carried the updates.
  const uint16_t ahead = static_cast<uint16_t>(status().last_command_seq - first_seq_with_pending_);
  if (ahead < 0x8000u) {
    // Taken or refused: a refused set is not resent (it would be refused
    // again); the status said so and the caller can see it.
    if ((status().faults & link::kFaultParamRejected) != 0) ++params_refused_;
    pending_.clear();
    pending_in_flight_ = false;
  }
}

std::vector<uint8_t> SimPlanner::step(int64_t tick, const std::vector<uint8_t>& status_bytes, const BodyEstimate& body,
                                      const GaitScheduler& gait, const std::array<Vec2d, kLegCount>& hip_world_m,
                                      const SinCos<double>& body_pitch, const BodyImuSample<double>& imu) {
  status_rx_.feed(status_bytes.data(), status_bytes.size());
  status_rx_.tick();
  if (!status_rx_.has_message()) return {};
  note_acknowledged();
  const link::BoardStatus& st = status();
  ControllerInput in;
  in.tick = tick;
  in.control_period_s = gait.control_period_s();
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    for (int j = 0; j < kLegJoints; ++j) {
      const link::JointState& js = st.joints[i][kWireFirst + j];
      measured_[k].q(j) = static_cast<double>(js.q_rad);
      measured_[k].qd(j) = static_cast<double>(js.qd_radps);
      measured_[k].tau(j) = static_cast<double>(js.tau_Nm);
      in.residual_Nm[k](j) = static_cast<double>(st.joint_torque_est_Nm[i][kWireFirst + j]);
    }
    in.legs[k] = measured_[k];
    in.entrapped[k] = st.legs[i].entrapped;
    in.leg_busy[k] = st.legs[i].stuck || st.legs[i].reaction != static_cast<uint8_t>(ReactionState::kNominal);
    in.gait[k] = gait.phase(i, tick);
  }
  in.body = body;
  in.residuals_valid = (st.faults & (link::kFaultEncoder | link::kFaultCurrentSensor)) == 0;
  in.imu = imu;
  output_ = controller_->compute(in);
  const link::PlannerCommand cmd = command_for(tick, in, gait, hip_world_m, body_pitch);
  if (!pending_.empty() && !pending_in_flight_) {
    pending_in_flight_ = true;
    first_seq_with_pending_ = tx_.next_sequence();
  }
  std::vector<uint8_t> bytes(link::kMaxWireFrameSize);
  const link::EncodeResult r = tx_.send(cmd, bytes.data(), bytes.size());
  if (r.length == 0) throw std::logic_error("planner frame does not fit its buffer");
  bytes.resize(r.length);
  return bytes;
}

link::PlannerCommand SimPlanner::command_for(int64_t tick, const ControllerInput& in, const GaitScheduler& gait,
                                             const std::array<Vec2d, kLegCount>& hip_world_m,
                                             const SinCos<double>& pitch) {
  link::PlannerCommand cmd{};
  cmd.mode = link::BoardMode::kWalk;
  cmd.strategy = static_cast<uint8_t>(settings_.strategy);
  // Level 4's back-up walks against the scenario's travel: the board then
  // takes the other direction's detector signs and reaction (at each leg's
  // next lift-off), as for any walk that way.
  cmd.walk_backward = (settings_.travel == TravelDirection::kBackward) != controller_->travel_reversed();
  cmd.level3_accepted = controller_->escalation_accepted();
  const double period_s = gait.control_period_s();
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const GaitPhase& p = in.gait[k];
    const LegCommand& out = output_.legs[k];
    link::LegCommand& leg = cmd.legs[i];
    leg.mode = p.stance ? link::LegMode::kStance : link::LegMode::kSwing;
    leg.gait_phase = static_cast<float>(p.phase);
    const int64_t left = p.mode_ticks - p.ticks_into_mode;
    leg.time_to_liftoff_ms = p.stance ? ms_of_ticks(left, period_s) : 0;
    leg.time_to_touchdown_ms = p.stance ? 0 : ms_of_ticks(left, period_s);
    leg.swing_duration_ms = ms_of_ticks(gait.swing_ticks(), period_s);
    // The foothold relative to the hip, in the torso frame (the board's
    // kinematics are the leg's): the world offset rotated by -pitch.
    const Vec2d world = out.foothold_m - hip_world_m[k];
    const Vec2d torso = SagittalGeometry<double>::rotate(SinCos<double>{-pitch.sin, pitch.cos}, world);
    leg.foothold_x_m = static_cast<float>(torso.x());
    leg.foothold_z_m = static_cast<float>(torso.y());
    leg.clearance_m = static_cast<float>(out.clearance_m);
    leg.joints[0] = link::JointCommandWire{0.0f, 0.0f, 0.0f, 0.0f, 0.0f};  // no ab/ad on a planar leg
    for (int j = 0; j < kLegJoints; ++j) leg.joints[kWireFirst + j] = wire_of(out.joints[static_cast<size_t>(j)]);
  }
  cmd.param_count = static_cast<uint8_t>(pending_.size());
  for (size_t n = 0; n < pending_.size(); ++n) cmd.params[n] = pending_[n];
  (void)tick;
  return cmd;
}

}  // namespace sim
}  // namespace untangle
