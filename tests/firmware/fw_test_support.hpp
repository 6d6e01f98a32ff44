// Shared helpers for the firmware suites: a good stance-hold input for the
// default board, planner frames, and checks every output must pass.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "firmware/board_defaults.hpp"
#include "firmware/board_supervisor.hpp"
#include "hal/link/link_codec.hpp"

namespace fw_test {

using namespace untangle;
using Model = PlanarLeg<float>;
using Board = BoardSupervisor<Model, 4>;
using Input = Board::Input;

/// Encoder counts of a mid-range pose (hip 0.7 rad front / -0.6 back, knee 1.4 rad).
inline int32_t pose_counts(int leg, int joint) {
  const double q = joint == 0 ? (leg == 1 || leg == 3 ? -0.6 : 0.7) : 1.4;
  return static_cast<int32_t>(std::lround(q * 65536.0 / (2.0 * M_PI)));
}

inline link::PlannerCommand walk_command(int swing_leg) {
  link::PlannerCommand cmd = link::damped_hold_command();
  cmd.mode = link::BoardMode::kWalk;
  for (int i = 0; i < link::kNumLegs; ++i) {
    cmd.legs[i].mode = i == swing_leg ? link::LegMode::kSwing : link::LegMode::kStance;
    cmd.legs[i].swing_duration_ms = 270;
  }
  return cmd;
}

/// A still board at tick t (small holding currents), no planner bytes.
inline Input still_input(uint32_t t) {
  Input in{};
  in.tick = t;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) in.joints[i][j] = RawJointSample{pose_counts(i, j), int16_t(j == 0 ? 40 : -30), t};
  return in;
}

inline void add_frame(Input& in, link::LinkTransmitter& tx, const link::PlannerCommand& cmd) {
  const link::EncodeResult r = tx.send(cmd, in.planner_bytes + in.planner_byte_count,
                                       static_cast<std::size_t>(kMaxPlannerBytesPerTick - in.planner_byte_count));
  in.planner_byte_count = static_cast<uint16_t>(in.planner_byte_count + r.length);
}

inline bool finite(float x) { return std::isfinite(x); }

/// Every float output finite, every command within its limit.
inline bool output_sane(const Board& board, const Board::Output& out) {
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      const float vals[] = {out.core.q_rad[i][j], out.core.qd_radps[i][j], out.core.tau_measured_Nm[i][j],
                            out.core.residual_Nm[i][j], out.core.opposing_Nm[i][j], out.tau_command_Nm[i][j]};
      for (float v : vals)
        if (!finite(v)) return false;
      if (std::fabs(out.tau_command_Nm[i][j]) > board.limits(i, j).tau_max_Nm) return false;
    }
  }
  return true;
}

}  // namespace fw_test
