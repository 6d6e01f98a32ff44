// Bad input on the board (issue 5): sensor values out of range, jumping or
// stale; a tick twice or late; corrupt and malicious planner frames; a lost
// link. In every case: no non-finite output, no command above the torque
// limit, the fault is flagged in the tick it happens, and the board recovers
// once inputs are good again.
#include <cmath>
#include <type_traits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "fw_test_support.hpp"
#include "hal/link/crc32.hpp"
#include "no_heap.hpp"
#include "replay_scenario.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace fw_test;

namespace {

Board& fresh_board() {
  static Board board;  // large, and not copyable: one instance, re-configured per test
  const BoardConfig<Model, 4> cfg = default_planar_board_config<4>();
  CHECK(board.configure(cfg) == BoardConfigStatus::kOk);
  return board;
}

struct Run {
  Board& board;
  link::LinkTransmitter tx;
  uint32_t t = 0;
  Board::Output out{};

  explicit Run(Board& b) : board(b) {}

  /// A good tick (a fresh command frame every 10 ticks, FL swinging).
  Board::Output& good() { return step(still_input(t)); }
  Board::Output& step(Input in) {
    if (in.tick % 10 == 0 && in.planner_byte_count == 0) add_frame(in, tx, walk_command(0));
    {
      untangle_test::NoHeapScope no_heap;
      board.tick(in, out);
    }
    CHECK(output_sane(board, out));
    t = in.tick + 1;
    return out;
  }
  void warm_up(int n) {
    for (int k = 0; k < n; ++k) good();
  }
};

}  // namespace

TEST_GROUP(BadInput){};

TEST(BadInput, GoodInputsRaiseNoFault) {
  Run r(fresh_board());
  r.warm_up(100);
  for (int i = 0; i < 4; ++i) {
    LONGS_EQUAL(0, r.out.core.sensor_faults[i]);
    LONGS_EQUAL(0, r.out.core.observer_faults[i]);
  }
  CHECK_FALSE(r.out.core.link_timed_out);
  CHECK(r.out.core.in_swing[0]);
  LONGS_EQUAL(0, r.out.board_faults);
  LONGS_EQUAL(kTickOk, r.out.tick_faults);
}

TEST(BadInput, CurrentAtTheRailIsFlaggedAtOnceAndRecovers) {
  Run r(fresh_board());
  r.warm_up(60);
  Input in = still_input(r.t);
  in.joints[0][1].current_counts = 32767;
  r.step(in);
  CHECK(r.out.core.sensor_faults[0] & kJointSensorCurrentRange);
  CHECK(r.out.board_faults & link::kFaultCurrentSensor);
  CHECK_EQUAL(0.0f, r.out.tau_command_Nm[0][0]);  // a leg with a bad sensor gets no torque
  CHECK_EQUAL(0.0f, r.out.tau_command_Nm[0][1]);
  LONGS_EQUAL(0, r.out.core.sensor_faults[1]);    // the other legs carry on
  r.good();
  LONGS_EQUAL(0, r.out.core.sensor_faults[0]);
  LONGS_EQUAL(0, r.out.board_faults);
}

TEST(BadInput, EncoderJumpIsFlaggedAtOnceAndRecovers) {
  Run r(fresh_board());
  r.warm_up(60);
  const float q_before = r.out.core.q_rad[2][0];
  Input in = still_input(r.t);
  in.joints[2][0].encoder_counts += 5000;  // 0.48 rad in 1 ms: 480 rad/s
  r.step(in);
  CHECK(r.out.core.sensor_faults[2] & kJointSensorEncoderJump);
  CHECK(r.out.board_faults & link::kFaultEncoder);
  CHECK_EQUAL(q_before, r.out.core.q_rad[2][0]);  // the last good reading is held
  r.good();
  LONGS_EQUAL(0, r.out.core.sensor_faults[2]);
  r.warm_up(3);
  LONGS_EQUAL(0, r.out.core.observer_faults[2]);
}

TEST(BadInput, PositionOutOfRangeIsRefusedByTheObserver) {
  Run r(fresh_board());
  r.warm_up(60);
  const float r_before = r.out.core.residual_Nm[1][1];
  // Walk the knee out of its range (pi + 0.5 margin) at a legal speed.
  Input in = still_input(r.t);
  int32_t counts = pose_counts(1, 1);
  const int32_t target = static_cast<int32_t>(4.0 * 65536.0 / (2.0 * M_PI));
  bool flagged = false;
  for (int k = 0; k < 400 && !flagged; ++k) {
    counts = counts + 700 < target ? counts + 700 : target;  // 67 rad/s, below the jump limit
    in = still_input(r.t);
    in.joints[1][1].encoder_counts = counts;
    r.step(in);
    flagged = (r.out.core.observer_faults[1] & kObserverFaultPosition) != 0;
  }
  CHECK(flagged);
  CHECK_EQUAL(r_before, r.out.core.residual_Nm[1][1]);  // r held while refused
  // Back into range: the observer accepts samples again.
  for (int k = 0; k < 400 && counts > pose_counts(1, 1); ++k) {
    counts = counts - 700 > pose_counts(1, 1) ? counts - 700 : pose_counts(1, 1);
    in = still_input(r.t);
    in.joints[1][1].encoder_counts = counts;
    r.step(in);
  }
  r.warm_up(5);
  LONGS_EQUAL(0, r.out.core.observer_faults[1]);
}

TEST(BadInput, StaleSampleIsMissingNotUsed) {
  Run r(fresh_board());
  r.warm_up(60);
  Input in = still_input(r.t);
  in.joints[3][0].sample_tick = r.t - 1;  // last tick's sample, delivered again
  in.joints[3][0].encoder_counts += 50;
  const float q_before = r.out.core.q_rad[3][0];
  r.step(in);
  CHECK(r.out.core.sensor_faults[3] & kJointSensorStale);
  CHECK_EQUAL(q_before, r.out.core.q_rad[3][0]);
  r.good();
  LONGS_EQUAL(0, r.out.core.sensor_faults[3]);
}

TEST(BadInput, TickTwiceIsFlaggedAndNotRunAgain) {
  Run r(fresh_board());
  r.warm_up(60);
  const Board::Output before = r.out;
  Input again = still_input(r.t - 1);
  again.joints[0][0].encoder_counts += 100;  // would change q if it were run
  r.step(again);
  LONGS_EQUAL(kTickRepeated, r.out.tick_faults);
  CHECK_EQUAL(before.core.q_rad[0][0], r.out.core.q_rad[0][0]);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) CHECK_EQUAL(0.0f, r.out.tau_command_Nm[i][j]);
  r.good();
  LONGS_EQUAL(kTickOk, r.out.tick_faults);
}

TEST(BadInput, LateTickIsFlaggedAndRecovers) {
  Run r(fresh_board());
  r.warm_up(60);
  r.t += 5;  // five ticks lost
  r.good();
  LONGS_EQUAL(kTickLate, r.out.tick_faults);
  r.good();
  LONGS_EQUAL(kTickOk, r.out.tick_faults);
}

TEST(BadInput, CorruptFrameIsRejectedAndTheLastGoodCommandKept) {
  Board& b = fresh_board();
  Run r(b);
  r.warm_up(30);
  CHECK(r.out.core.in_swing[0]);
  const uint32_t bad_crc_before = b.core().link_stats().bad_crc;
  Input in = still_input(r.t);
  add_frame(in, r.tx, walk_command(2));  // would move the swing to FR
  in.planner_bytes[60] = static_cast<uint8_t>(in.planner_bytes[60] == 0xFFu ? 0x01u : in.planner_bytes[60] + 1u);
  const uint32_t accepted_before = b.core().link_stats().frames_accepted;
  const uint32_t rejected_before = b.core().link_stats().rejected_total();
  r.step(in);
  CHECK(b.core().link_stats().rejected_total() > rejected_before);  // counted in the same tick
  LONGS_EQUAL(accepted_before, b.core().link_stats().frames_accepted);
  CHECK(b.core().link_stats().bad_crc + b.core().link_stats().bad_cobs > bad_crc_before);
  CHECK(r.out.core.in_swing[0]);
  CHECK_FALSE(r.out.core.in_swing[2]);
}

TEST(BadInput, MaliciousFrameWithValidCrcIsRejected) {
  Board& b = fresh_board();
  Run r(b);
  r.warm_up(30);
  // A well-formed frame whose board mode is 7: built from the documented
  // layout (header, payload, CRC, COBS) around a valid payload.
  uint8_t raw[link::kMaxRawFrameSize];
  raw[0] = link::kProtocolVersion;
  raw[1] = 0;
  raw[2] = 0x34;  // a sequence just ahead of the transmitter's
  raw[3] = 0x00;
  raw[4] = static_cast<uint8_t>(link::MessageType::kPlannerCommand);
  raw[5] = static_cast<uint8_t>(link::kCommandPayloadSize & 0xFFu);
  raw[6] = static_cast<uint8_t>(link::kCommandPayloadSize >> 8);
  link::EncodeResult rep{};
  CHECK(link::serialise_payload(walk_command(3), raw + 7, link::kCommandPayloadSize, rep) ==
        link::kCommandPayloadSize);
  raw[7] = 7;  // board mode out of its set
  const std::size_t n = 7 + link::kCommandPayloadSize;
  const uint32_t crc = link::crc32(raw, n);
  for (int k = 0; k < 4; ++k) raw[n + k] = static_cast<uint8_t>(crc >> (8 * k));
  Input in = still_input(r.t);
  const std::size_t enc = link::cobs_encode(raw, n + 4, in.planner_bytes, kMaxPlannerBytesPerTick).length;
  CHECK(enc > 0);
  in.planner_bytes[enc] = 0;
  in.planner_byte_count = static_cast<uint16_t>(enc + 1);
  const uint32_t before = b.core().link_stats().field_out_of_range;
  r.step(in);
  LONGS_EQUAL(before + 1, b.core().link_stats().field_out_of_range);
  CHECK(r.out.core.in_swing[0]);
}

TEST(BadInput, GarbageStreamNeverBreaksTheBoard) {
  Board& b = fresh_board();
  Run r(b);
  uint32_t s = 99u;
  for (int k = 0; k < 3000; ++k) {
    Input in = still_input(r.t);
    if (k % 7 == 3) {
      in.planner_bytes[0] = 0;  // the sender's flush: ends whatever garbage came before
      in.planner_byte_count = 1;
      add_frame(in, r.tx, walk_command(k % 4));
    } else {
      s = s * 1664525u + 1013904223u;
      const uint16_t n = static_cast<uint16_t>((s >> 16) % (kMaxPlannerBytesPerTick + 1));
      for (uint16_t i = 0; i < n; ++i) {
        s = s * 1664525u + 1013904223u;
        in.planner_bytes[i] = static_cast<uint8_t>(s >> 24);
      }
      in.planner_byte_count = n;
    }
    // A count beyond the buffer is clipped by the core, never read past it.
    if (k % 500 == 250) in.planner_byte_count = 0xFFFFu;
    r.step(in);
  }
  CHECK(b.core().link_stats().rejected_total() > 100);
  CHECK(b.core().link_stats().frames_accepted > 100);
}

TEST(BadInput, LinkLossGivesDampedHoldAndRecovers) {
  Board& b = fresh_board();
  Run r(b);
  r.warm_up(30);
  // No frames for the timeout (100 ticks): safe mode.
  for (int k = 0; k < 101; ++k) {
    Input in = still_input(r.t);
    in.planner_byte_count = 0;
    in.joints[0][1].encoder_counts += k;  // the knee creeps: 0.1 mrad/ms
    b.tick(in, r.out);
    r.t = in.tick + 1;
  }
  CHECK(r.out.core.link_timed_out);
  CHECK(r.out.board_faults & link::kFaultLinkTimeout);
  for (int i = 0; i < 4; ++i) CHECK_FALSE(r.out.core.in_swing[i]);
  // Damped hold: the moving knee is braked (negative torque for positive speed).
  CHECK(r.out.core.qd_radps[0][1] > 0.0f);
  CHECK(r.out.tau_command_Nm[0][1] < 0.0f);
  CHECK(output_sane(b, r.out));
  r.warm_up(12);  // frames again
  CHECK_FALSE(r.out.core.link_timed_out);
  CHECK(r.out.core.in_swing[0]);
}

TEST(BadInput, NonFiniteConfigurationIsRefused) {
  static Board board;
  BoardConfig<Model, 4> cfg = default_planar_board_config<4>();
  cfg.sensors[1][0].current_lsb_A = std::numeric_limits<float>::quiet_NaN();
  CHECK(board.configure(cfg) == BoardConfigStatus::kBadSensorConfig);
  cfg = default_planar_board_config<4>();
  cfg.observer.gain_per_s[1] = std::numeric_limits<float>::infinity();
  CHECK(board.configure(cfg) == BoardConfigStatus::kBadObserverConfig);
  cfg = default_planar_board_config<4>();
  cfg.detector.tau_contact_start_Nm = std::numeric_limits<float>::quiet_NaN();
  CHECK(board.configure(cfg) == BoardConfigStatus::kBadDetectorConfig);
}

TEST(BadInput, ExtremeCountsStayFinite) {
  Run r(fresh_board());
  r.warm_up(40);
  const int32_t extremes[] = {INT32_MAX, INT32_MIN, 0, -1, INT32_MAX - 1};
  for (int32_t c : extremes) {
    r.good();  // each extreme arrives after a good sample
    Input in = still_input(r.t);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 2; ++j) {
        in.joints[i][j].encoder_counts = c;
        in.joints[i][j].current_counts = static_cast<int16_t>(c);
      }
    r.step(in);
    bool any = false;
    for (int i = 0; i < 4; ++i) any = any || r.out.core.sensor_faults[i] != 0 || r.out.core.observer_faults[i] != 0;
    CHECK(any);
  }
  for (int k = 0; k < 5; ++k) r.good();
  for (int i = 0; i < 4; ++i) {
    LONGS_EQUAL(0, r.out.core.sensor_faults[i]);
    LONGS_EQUAL(0, r.out.core.observer_faults[i]);
  }
}

TEST(BadInput, ReactionTargetsAreSaturatedLikeAnyCommand) {
  // Run the recorded scenario's inputs through the board: wherever the
  // reaction overrides the swing, the torque sent is its impedance law,
  // saturated at the joint's limit.
  static Board board;
  CHECK(board.configure(default_planar_board_config<4>()) == BoardConfigStatus::kOk);
  int overriding = 0;
  int recorded_overrides = 0, raw = 0, faulted = 0;
  untangle_test::run_scenario(900, [&](const Input& in, const replay::RecordedOutput<4, 2>& rec) {
    Board::Output out{};
    board.tick(in, out);
    for (int i = 0; i < 4; ++i) recorded_overrides += rec.core.overrides_nominal[i] ? 1 : 0;
    for (int i = 0; i < 4; ++i) raw += out.core.overrides_nominal[i] ? 1 : 0;
    for (int i = 0; i < 4; ++i) faulted += out.core.sensor_faults[i] != 0 ? 1 : 0;
    CHECK(output_sane(board, out));
    for (int i = 0; i < 4; ++i) {
      if (!out.core.overrides_nominal[i] || out.core.sensor_faults[i] != 0 || out.core.link_timed_out) continue;
      ++overriding;
      for (int j = 0; j < 2; ++j) {
        const JointTarget<float>& t = out.core.command[i][j];
        const JointCommand<float> c = std::remove_reference_t<decltype(board)>::from_target(t);
        const ActuatorOutput<float> a = actuator_torque(c, out.core.q_rad[i][j], board.damping_speed(i, j), board.limits(i, j));
        CHECK_EQUAL(a.tau_Nm, out.tau_command_Nm[i][j]);
      }
    }
  });
  LONGS_EQUAL(recorded_overrides, raw);
  LONGS_EQUAL(0, faulted);
  CHECK(overriding > 50);
}
