// The board's per-tick entry (BoardSupervisor, the default planar board of
// firmware/target/board_defaults.hpp) driven by fuzzer bytes as a sequence of
// ticks: raw sensor samples, tick numbers (mostly +1, sometimes repeated,
// skipped or backwards) and planner bytes (arbitrary, or a valid frame of a
// fuzzer-shaped command from a LinkTransmitter). Properties, each tick:
//   - every tau_command_Nm finite and within the joint's limit;
//   - on a tick the core ran, a sensor fault bit for every raw input out of
//     range: a count beyond one turn, a current at the rail (+-32767,
//     INT16_MIN), a stale sample tick;
// and after 20 good ticks with valid frames no leg is faulted and the link is live.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/board_defaults.hpp"
#include "firmware/board_supervisor.hpp"
#include "fuzz_util.hpp"
#include "hal/link/link_codec.hpp"

using namespace untangle;

namespace {

using Board = BoardSupervisor<PlanarLeg<float>, 4>;
using Input = Board::Input;
constexpr int kLegs = 4;
constexpr int kDof = Board::kDof;
constexpr int32_t kCountsPerRev = 65536;  // board_defaults.hpp
constexpr int kMaxTicks = 400;
constexpr int kRecoveryTicks = 20;

/// Encoder counts of a mid-range pose (hip 0.7 rad front / -0.6 back, knee 1.4 rad).
int32_t pose_counts(int leg, int joint) {
  const double q = joint == 0 ? (leg == 1 || leg == 3 ? -0.6 : 0.7) : 1.4;
  return static_cast<int32_t>(std::lround(q * kCountsPerRev / 6.283185307179586));
}

RawJointSample good_sample(int leg, int joint, uint32_t tick, int delta) {
  return RawJointSample{pose_counts(leg, joint) + delta, static_cast<int16_t>(joint == 0 ? 40 : -30), tick};
}

/// A valid command whose fields the fuzzer shapes (all within their ranges).
link::PlannerCommand shaped_command(fuzz::ByteSource& src) {
  link::PlannerCommand cmd = link::damped_hold_command();
  const uint8_t head = src.u8();
  cmd.mode = static_cast<link::BoardMode>(head % link::kBoardModeCount);
  cmd.strategy = static_cast<uint8_t>((head >> 2) % link::kStrategyCount);
  cmd.walk_backward = (head & 0x40u) != 0;
  cmd.level3_accepted = (head & 0x80u) != 0;
  const uint8_t legs = src.u8();
  for (int i = 0; i < link::kNumLegs; ++i) {
    link::LegCommand& l = cmd.legs[i];
    l.mode = static_cast<link::LegMode>(((legs >> (2 * i)) & 3u) % link::kLegModeCount);
    l.gait_phase = static_cast<float>(src.u8()) / 255.0f;
    l.swing_duration_ms = static_cast<uint16_t>(src.u8() * 4u);
    l.time_to_liftoff_ms = static_cast<uint16_t>(src.u8() * 4u);
    l.time_to_touchdown_ms = static_cast<uint16_t>(src.u8() * 4u);
    for (int j = 0; j < link::kJointsPerLeg; ++j) {
      link::JointCommandWire& w = l.joints[j];
      w.q_des_rad = (static_cast<float>(src.u8()) - 128.0f) / 40.0f;
      w.kp_Nmprad = static_cast<float>(src.u8()) * 2.5f;
      w.kd_Nmsprad = static_cast<float>(src.u8()) * 0.25f;
      w.tau_ff_Nm = (static_cast<float>(src.u8()) - 128.0f) / 4.0f;
    }
  }
  const uint8_t params = src.u8();
  cmd.param_count = static_cast<uint8_t>(params % 3u);
  for (int k = 0; k < cmd.param_count; ++k) {
    cmd.params[k].id = static_cast<link::ParamId>(src.u8() % link::kParamIdCount);
    const int32_t v = static_cast<int32_t>(src.u32());
    cmd.params[k].value_micro = v % 1000000001;
  }
  return cmd;
}

void add_frame(Input& in, link::LinkTransmitter& tx, const link::PlannerCommand& cmd) {
  const std::size_t room = static_cast<std::size_t>(kMaxPlannerBytesPerTick - in.planner_byte_count);
  const link::EncodeResult r = tx.send(cmd, in.planner_bytes + in.planner_byte_count, room);
  in.planner_byte_count = static_cast<uint16_t>(in.planner_byte_count + r.length);
}

void check_torques(const Board& board, const Board::Output& out) {
  for (int i = 0; i < kLegs; ++i) {
    for (int j = 0; j < kDof; ++j) {
      const float tau = out.tau_command_Nm[i][j];
      FUZZ_CHECK(std::isfinite(tau));
      FUZZ_CHECK(std::fabs(tau) <= board.limits(i, j).tau_max_Nm);
    }
  }
}

Board& board() {
  static Board b;  // large and not copyable: one instance, re-configured per input
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  Board& b = board();
  FUZZ_CHECK(b.configure(default_planar_board_config<4>()) == BoardConfigStatus::kOk);
  fuzz::ByteSource src(data, size);
  link::LinkTransmitter tx;
  static Input in;
  static Board::Output out;
  uint32_t tick = src.u32();
  bool first = true;
  uint32_t last_run = 0;

  for (int n = 0; n < kMaxTicks && !src.empty(); ++n) {
    in = Input{};
    // Tick number: mostly the next one.
    const uint8_t tc = src.u8();
    if (!first) {
      switch (tc % 16u) {
        case 0: break;                                   // repeated
        case 1: tick += 2u + (src.u8() % 8u); break;     // ticks skipped
        case 2: tick -= 1u + (src.u8() % 4u); break;     // backwards
        default: tick += 1u; break;
      }
    }
    in.tick = tick;
    // Sensors: one byte per joint picks a good sample or a raw one.
    bool out_of_range[kLegs] = {};
    for (int i = 0; i < kLegs; ++i) {
      for (int j = 0; j < kDof; ++j) {
        const uint8_t f = src.u8();
        RawJointSample& s = in.joints[i][j];
        if ((f & 7u) != 0u) {
          s = good_sample(i, j, tick, static_cast<int>(f >> 5) - 3);
          continue;
        }
        switch ((f >> 3) & 7u) {
          case 0: s.encoder_counts = static_cast<int32_t>(src.u32()); break;
          case 1: s.encoder_counts = kCountsPerRev + 1 + (src.u8()); break;
          case 2: s.encoder_counts = -kCountsPerRev - 1 - (src.u8()); break;
          default: s.encoder_counts = pose_counts(i, j) + static_cast<int16_t>(src.u16()); break;
        }
        switch ((f >> 6) & 3u) {
          case 0: s.current_counts = static_cast<int16_t>(src.u16()); break;
          case 1: s.current_counts = 32767; break;
          case 2: s.current_counts = INT16_MIN; break;
          default: s.current_counts = -32767; break;
        }
        const uint8_t st = src.u8();
        s.sample_tick = (st & 3u) == 0u ? tick - 1u - (st >> 2) : ((st & 3u) == 1u ? src.u32() : tick);
        if (s.encoder_counts > kCountsPerRev || s.encoder_counts < -kCountsPerRev ||
            s.current_counts >= 32767 || s.current_counts <= -32767 || s.sample_tick != tick)
          out_of_range[i] = true;
      }
    }
    // Planner bytes.
    const uint8_t pc = src.u8();
    if ((pc & 3u) == 1u) {
      add_frame(in, tx, shaped_command(src));
    } else if ((pc & 3u) == 2u) {
      in.planner_byte_count = static_cast<uint16_t>(src.take(in.planner_bytes, pc >> 2));
    } else if ((pc & 3u) == 3u) {
      in.planner_byte_count = static_cast<uint16_t>(src.take(in.planner_bytes, pc >> 3));
      add_frame(in, tx, shaped_command(src));
    }
    if ((pc & 0x80u) != 0u) in.planner_byte_count = static_cast<uint16_t>(src.u16());  // a lying count

    b.tick(in, out);
    check_torques(b, out);
    const bool ran = first || static_cast<int32_t>(tick - last_run) > 0;
    if (ran) {
      last_run = tick;
      first = false;
      FUZZ_CHECK((out.tick_faults & kTickRepeated) == 0);
      for (int i = 0; i < kLegs; ++i) {
        if (out_of_range[i]) FUZZ_CHECK(out.core.sensor_faults[i] != 0);
        // A leg with a sensor fault gets no torque.
        if (out.core.sensor_faults[i] != 0)
          for (int j = 0; j < kDof; ++j) FUZZ_CHECK(out.tau_command_Nm[i][j] == 0.0f);
      }
    } else {
      FUZZ_CHECK((out.tick_faults & kTickRepeated) != 0);
    }
  }

  // Recovery: good ticks, each with a fresh walking frame (after a flush byte).
  link::PlannerCommand walk = link::damped_hold_command();
  walk.mode = link::BoardMode::kWalk;
  for (int i = 0; i < link::kNumLegs; ++i) {
    walk.legs[i].mode = i == 0 ? link::LegMode::kSwing : link::LegMode::kStance;
    walk.legs[i].swing_duration_ms = 270;
  }
  for (int k = 0; k < kRecoveryTicks; ++k) {
    tick = first ? tick : last_run + 1u;
    in = Input{};
    in.tick = tick;
    for (int i = 0; i < kLegs; ++i)
      for (int j = 0; j < kDof; ++j) in.joints[i][j] = good_sample(i, j, tick, 0);
    in.planner_bytes[0] = 0u;
    in.planner_byte_count = 1;
    add_frame(in, tx, walk);
    b.tick(in, out);
    check_torques(b, out);
    last_run = tick;
    first = false;
  }
  FUZZ_CHECK(!out.core.link_timed_out);
  FUZZ_CHECK(out.tick_faults == kTickOk);
  for (int i = 0; i < kLegs; ++i) {
    FUZZ_CHECK(out.core.sensor_faults[i] == 0);
    FUZZ_CHECK(out.core.observer_faults[i] == 0);
  }
  return 0;
}
