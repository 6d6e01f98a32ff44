// Writes the seed corpora: fuzz_gen_corpus <fuzz/corpus dir>. Each seed is a
// small, valid input in the form its target reads (see the targets' headers).
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hal/link/cobs.hpp"
#include "hal/link/link_codec.hpp"

using namespace untangle::link;
using Bytes = std::vector<uint8_t>;

namespace {

bool write(const std::string& dir, const std::string& target, const std::string& name, const Bytes& b) {
  const std::string path = dir + "/" + target + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return false;
  }
  const bool ok = std::fwrite(b.data(), 1, b.size(), f) == b.size();
  return std::fclose(f) == 0 && ok;
}

PlannerCommand walk_command() {
  PlannerCommand c = damped_hold_command();
  c.mode = BoardMode::kWalk;
  for (int i = 0; i < kNumLegs; ++i) {
    c.legs[i].mode = i == 0 ? LegMode::kSwing : LegMode::kStance;
    c.legs[i].swing_duration_ms = 270;
    c.legs[i].gait_phase = 0.25f;
    c.legs[i].clearance_m = 0.08f;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      c.legs[i].joints[j] = JointCommandWire{0.7f, 0.0f, 40.0f, 1.0f, 0.5f};
    }
  }
  c.param_count = 2;
  c.params[0] = ParamUpdate{ParamId::kTauPush, 3000000};
  c.params[1] = ParamUpdate{ParamId::kRetractVel, 4000000};
  return c;
}

BoardStatus some_status() {
  BoardStatus s{};
  s.mode = BoardMode::kStand;
  s.faults = kFaultTorqueSaturated;
  s.legs[1].stuck = true;
  s.legs[1].reaction = 1;
  s.legs[1].consecutive_stuck_swings = 2;
  s.joints[0][1].q_rad = 0.7f;
  s.joint_torque_est_Nm[2][2] = -1.5f;
  s.loop.tick_counter = 12345;
  s.last_command_seq = 7;
  return s;
}

template <typename M> Bytes wire(const M& m, uint16_t seq, bool restart) {
  uint8_t out[kMaxWireFrameSize];
  const EncodeResult r = encode_frame(m, TxHeader{seq, restart}, out, sizeof out);
  return Bytes(out, out + r.length);
}

/// The receiver target's form: a control byte (chunk length, tick) before each chunk.
Bytes receiver_form(const Bytes& stream) {
  Bytes b;
  for (std::size_t k = 0; k < stream.size(); k += 63) {
    const std::size_t n = stream.size() - k < 63 ? stream.size() - k : 63;
    b.push_back(static_cast<uint8_t>(n | 0x40u));
    b.insert(b.end(), stream.begin() + static_cast<long>(k), stream.begin() + static_cast<long>(k + n));
  }
  return b;
}

/// The frame target's raw form: mode byte 1, then header + payload (no CRC, no COBS).
Bytes raw_form(const Bytes& w) {
  uint8_t raw[kMaxRawFrameSize];
  const CobsResult c = cobs_decode(w.data(), w.size() - 1, raw, sizeof raw);
  Bytes b{1u};
  b.insert(b.end(), raw, raw + c.length - kCrcSize);
  return b;
}

Bytes encoded_form(const Bytes& w) {
  Bytes b{0u};
  b.insert(b.end(), w.begin(), w.end() - 1);
  return b;
}

Bytes board_ticks(int ticks) {
  Bytes b{0x10u, 0x00u, 0x00u, 0x00u};  // first tick number 16
  for (int t = 0; t < ticks; ++t) {
    b.push_back(3u);                                   // next tick
    for (int k = 0; k < 8; ++k) b.push_back(0x61u);    // good samples, no offset
    if (t % 5 == 0) {
      b.push_back(1u);                                 // a shaped valid frame
      b.push_back(0x02u);                              // walk
      b.push_back(0x59u);                              // leg modes: swing, stance x3
      for (int i = 0; i < 4; ++i) {
        const uint8_t leg[4] = {64u, 68u, 40u, 40u};
        b.insert(b.end(), leg, leg + 4);
        for (int j = 0; j < 3; ++j) {
          const uint8_t joint[4] = {156u, 16u, 4u, 130u};
          b.insert(b.end(), joint, joint + 4);
        }
      }
      b.push_back(0u);                                 // no parameter updates
    } else {
      b.push_back(0u);
    }
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <fuzz/corpus dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const Bytes cmd = wire(walk_command(), 1, true);
  const Bytes hold = wire(damped_hold_command(), 2, false);
  const Bytes st = wire(some_status(), 9, true);
  Bytes two = cmd;
  two.insert(two.end(), hold.begin(), hold.end());
  Bytes noisy{0x11u, 0x22u, 0x00u};
  noisy.insert(noisy.end(), st.begin(), st.end());

  bool ok = true;
  ok &= write(dir, "fuzz_link_receiver", "command_frames", receiver_form(two));
  ok &= write(dir, "fuzz_link_receiver", "status_frame_after_noise", receiver_form(noisy));
  ok &= write(dir, "fuzz_frame_roundtrip", "command_encoded", encoded_form(cmd));
  ok &= write(dir, "fuzz_frame_roundtrip", "status_encoded", encoded_form(st));
  ok &= write(dir, "fuzz_frame_roundtrip", "command_raw", raw_form(hold));
  ok &= write(dir, "fuzz_frame_roundtrip", "status_raw", raw_form(st));
  ok &= write(dir, "fuzz_cobs", "command_frame", Bytes(cmd.begin(), cmd.end() - 1));
  ok &= write(dir, "fuzz_cobs", "zeros", Bytes{0u, 1u, 0u, 0u, 2u, 0u});
  ok &= write(dir, "fuzz_cobs", "long_run", Bytes(300, 0x5Au));
  ok &= write(dir, "fuzz_board_tick", "walk_30_ticks", board_ticks(30));
  return ok ? 0 : 1;
}
