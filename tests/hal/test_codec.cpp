// Codec: both messages round-trip; the byte layout is the documented one;
// each rejection reason is detected, counted on its own counter, and leaves
// the last good command in place; sequence window and restart behave as
// LINK_PROTOCOL.md states.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/link/cobs.hpp"
#include "hal/link/crc32.hpp"
#include "hal/link/link_codec.hpp"
#include "link_test_support.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle::link;
using namespace link_test;

namespace {

using Bytes = std::vector<uint8_t>;

// |decoded - sent| within half a count, plus float rounding (half_lsb_bound).
void check_close(float sent, float decoded, const FieldSpec& spec) {
  DOUBLES_EQUAL(static_cast<double>(sent), static_cast<double>(decoded), half_lsb_bound(sent, spec));
}

RxStatus decode_bytes(LinkDecoder<PlannerCommand>& d, const Bytes& encoded) {
  return d.decode(encoded.data(), encoded.size());
}

Bytes unstuffed(const Bytes& wire) {
  Bytes raw(wire.size());
  const CobsResult r = cobs_decode(wire.data(), wire.size() - 1, raw.data(), raw.size());  // drop delimiter
  CHECK(r.status == CobsStatus::kOk);
  raw.resize(r.length);
  return raw;
}

uint32_t le32(const Bytes& b, std::size_t at) {
  return static_cast<uint32_t>(b[at]) | (static_cast<uint32_t>(b[at + 1]) << 8) |
         (static_cast<uint32_t>(b[at + 2]) << 16) | (static_cast<uint32_t>(b[at + 3]) << 24);
}
int le16s(const Bytes& b, std::size_t at) {
  const int v = b[at] | (b[at + 1] << 8);
  return v >= 0x8000 ? v - 0x10000 : v;
}
int le16u(const Bytes& b, std::size_t at) { return b[at] | (b[at + 1] << 8); }

// Every counter except `except` is zero.
void check_only_counter(const LinkStats& s, RxStatus except, uint32_t expected) {
  const RxStatus all[] = {RxStatus::kBadCobs,       RxStatus::kBadCrc,       RxStatus::kWrongLength,
                          RxStatus::kWrongVersion,  RxStatus::kUnknownType,  RxStatus::kDuplicateSeq,
                          RxStatus::kStaleSeq,      RxStatus::kFieldOutOfRange, RxStatus::kOverlongFrame};
  for (RxStatus r : all) LONGS_EQUAL(r == except ? expected : 0u, s.count(r));
}

// A decoder holding one accepted sample command at sequence 10.
struct Primed {
  LinkDecoder<PlannerCommand> decoder;
  PlannerCommand good = sample_command();
  Primed() { CHECK(decode_bytes(decoder, encoded_frame(good, 10)) == RxStatus::kAccepted); }
  void check_kept() const {
    CHECK(decoder.has_message());
    LONGS_EQUAL(10, decoder.last_sequence());
    const PlannerCommand& k = decoder.last_good();
    CHECK(k.mode == good.mode && k.strategy == good.strategy);
    check_close(good.legs[2].foothold_x_m, k.legs[2].foothold_x_m, kFootholdSpec);
    LONGS_EQUAL(good.param_count, k.param_count);
    LONGS_EQUAL(1, decoder.stats().frames_accepted);
  }
  // The good command's payload, edited, in an otherwise valid frame at sequence 11.
  Bytes forged(const Bytes& payload, HeaderBytes h = HeaderBytes{}) const {
    h.sequence = 11;
    return cobs(raw_frame(h, payload));
  }
};

}  // namespace

TEST_GROUP(Codec){};

TEST(Codec, CommandRoundTrip) {
  const PlannerCommand c = sample_command();
  LinkDecoder<PlannerCommand> d;
  CHECK_FALSE(d.has_message());
  const Bytes wire = wire_frame(c, 321);
  CHECK(!wire.empty() && wire.size() <= kMaxWireFrameSize);
  LONGS_EQUAL(0, wire.back());
  CHECK(d.decode(wire.data(), wire.size() - 1) == RxStatus::kAccepted);
  const PlannerCommand& r = d.last_good();
  CHECK(r.mode == c.mode);
  CHECK(r.strategy == c.strategy);
  CHECK(r.walk_backward == c.walk_backward);
  CHECK(r.level3_accepted == c.level3_accepted);
  for (int i = 0; i < kNumLegs; ++i) {
    CHECK(r.legs[i].mode == c.legs[i].mode);
    check_close(c.legs[i].gait_phase, r.legs[i].gait_phase, kGaitPhaseSpec);
    LONGS_EQUAL(c.legs[i].time_to_liftoff_ms, r.legs[i].time_to_liftoff_ms);
    LONGS_EQUAL(c.legs[i].time_to_touchdown_ms, r.legs[i].time_to_touchdown_ms);
    LONGS_EQUAL(c.legs[i].swing_duration_ms, r.legs[i].swing_duration_ms);
    check_close(c.legs[i].foothold_x_m, r.legs[i].foothold_x_m, kFootholdSpec);
    check_close(c.legs[i].foothold_y_m, r.legs[i].foothold_y_m, kFootholdSpec);
    check_close(c.legs[i].foothold_z_m, r.legs[i].foothold_z_m, kFootholdSpec);
    check_close(c.legs[i].clearance_m, r.legs[i].clearance_m, kClearanceSpec);
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const JointCommandWire& sent = c.legs[i].joints[j];
      const JointCommandWire& got = r.legs[i].joints[j];
      check_close(sent.q_des_rad, got.q_des_rad, kJointQDesSpec);
      check_close(sent.qd_des_radps, got.qd_des_radps, kJointQdDesSpec);
      check_close(sent.kp_Nmprad, got.kp_Nmprad, kJointKpSpec);
      check_close(sent.kd_Nmsprad, got.kd_Nmsprad, kJointKdSpec);
      check_close(sent.tau_ff_Nm, got.tau_ff_Nm, kJointTauFfSpec);
    }
  }
  LONGS_EQUAL(c.param_count, r.param_count);
  for (int k = 0; k < c.param_count; ++k) {
    CHECK(r.params[k].id == c.params[k].id);
    LONGS_EQUAL(c.params[k].value_micro, r.params[k].value_micro);  // the count itself: exact
  }
  for (int k = c.param_count; k < kMaxParamUpdates; ++k) CHECK(r.params[k].id == ParamId::kNone);
  LONGS_EQUAL(321, d.last_sequence());
  LONGS_EQUAL(1, d.stats().frames_accepted);
}

TEST(Codec, StatusRoundTrip) {
  const BoardStatus s = sample_status();
  uint8_t wire[kMaxWireFrameSize];
  const EncodeResult e = encode_frame(s, TxHeader{9, true}, wire, sizeof wire);
  CHECK(e.length > 0);
  LONGS_EQUAL(0, e.clamped_fields + e.nan_fields + e.invalid_fields);
  LinkDecoder<BoardStatus> d;
  CHECK(d.decode(wire, e.length - 1) == RxStatus::kAccepted);
  const BoardStatus& r = d.last_good();
  CHECK(r.mode == s.mode);
  LONGS_EQUAL(s.faults, r.faults);
  for (int i = 0; i < kNumLegs; ++i) {
    for (int j = 0; j < kJointsPerLeg; ++j) {
      check_close(s.joint_torque_est_Nm[i][j], r.joint_torque_est_Nm[i][j], kJointTorqueSpec);
      check_close(s.joints[i][j].q_rad, r.joints[i][j].q_rad, kJointQSpec);
      check_close(s.joints[i][j].qd_radps, r.joints[i][j].qd_radps, kJointQdSpec);
      check_close(s.joints[i][j].tau_Nm, r.joints[i][j].tau_Nm, kJointTauSpec);
    }
    CHECK(r.legs[i].stuck == s.legs[i].stuck);
    CHECK(r.legs[i].entrapped == s.legs[i].entrapped);
    CHECK(r.legs[i].touchdown_late == s.legs[i].touchdown_late);
    CHECK(r.legs[i].reaction == s.legs[i].reaction);
    LONGS_EQUAL(s.legs[i].consecutive_stuck_swings, r.legs[i].consecutive_stuck_swings);
  }
  LONGS_EQUAL(s.loop.overruns, r.loop.overruns);
  LONGS_EQUAL(s.loop.worst_tick_us, r.loop.worst_tick_us);
  UNSIGNED_LONGS_EQUAL(s.loop.tick_counter, r.loop.tick_counter);
  LONGS_EQUAL(s.last_command_seq, r.last_command_seq);
  LONGS_EQUAL(s.rx_rejected_frames, r.rx_rejected_frames);
  LONGS_EQUAL(1, d.stats().restarts);
}

TEST(Codec, CommandBytesFollowTheDocumentedLayout) {
  const PlannerCommand c = sample_command();
  const Bytes raw = unstuffed(wire_frame(c, 0xBEEF, true));
  LONGS_EQUAL(kHeaderSize + kCommandPayloadSize + kCrcSize, raw.size());
  LONGS_EQUAL(2, raw[0]);                       // version
  LONGS_EQUAL(0x01, raw[1]);                    // flags: restart
  LONGS_EQUAL(0xEF, raw[2]);                    // sequence, low byte first
  LONGS_EQUAL(0xBE, raw[3]);
  LONGS_EQUAL(0x01, raw[4]);                    // type: planner command
  LONGS_EQUAL(232, le16u(raw, 5));              // payload length
  UNSIGNED_LONGS_EQUAL(crc32(raw.data(), 7 + 232), le32(raw, 7 + 232));
  const std::size_t p = kHeaderSize;
  LONGS_EQUAL(2, raw[p + 0]);                   // board mode: walk
  LONGS_EQUAL(3, raw[p + 1]);                   // strategy: knee_forward
  LONGS_EQUAL(0x01, raw[p + 2]);                // flags: walk backward
  LONGS_EQUAL(3, raw[p + 3]);                   // param count
  const std::size_t leg1 = p + 4 + 47;
  LONGS_EQUAL(1, raw[leg1 + 0]);                // leg 1 mode: stance
  LONGS_EQUAL(3234, le16u(raw, leg1 + 1));      // phase 0.3234 in 1e-4
  LONGS_EQUAL(101, le16u(raw, leg1 + 3));       // time to lift-off, ms
  LONGS_EQUAL(273, le16u(raw, leg1 + 5));       // time to touchdown, ms
  LONGS_EQUAL(270, le16u(raw, leg1 + 7));       // swing duration, ms
  LONGS_EQUAL(212, le16s(raw, leg1 + 9));       // foothold x 0.0212 m in 0.1 mm
  LONGS_EQUAL(1010, le16s(raw, leg1 + 11));     // foothold y 0.10098 m rounds to 1010
  LONGS_EQUAL(-2701, le16s(raw, leg1 + 13));    // foothold z
  LONGS_EQUAL(700, le16u(raw, leg1 + 15));      // clearance 0.07 m
  const std::size_t leg1_hip = leg1 + 17 + 10;  // joint 1 of leg 1 (sample index 4)
  LONGS_EQUAL(-2345, le16s(raw, leg1_hip + 0));  // q_des -0.2345 rad in 1e-4 rad
  LONGS_EQUAL(500, le16s(raw, leg1_hip + 2));    // qd_des 0.5 rad/s in 1e-3 rad/s
  LONGS_EQUAL(6050, le16u(raw, leg1_hip + 4));   // kp 60.5 N m/rad in 0.01
  LONGS_EQUAL(750, le16u(raw, leg1_hip + 6));    // kd 0.75 N m s/rad in 1e-3
  LONGS_EQUAL(-772, le16s(raw, leg1_hip + 8));   // tau_ff -0.7716 N m in 1e-3 N m
  LONGS_EQUAL(-12345, le16s(raw, p + 4 + 17));   // leg 0 abad q_des -1.2345 rad
  const std::size_t slot0 = p + 4 + 4 * 47;
  LONGS_EQUAL(p + 192, slot0);
  LONGS_EQUAL(1, raw[slot0]);                   // param id retract_vel
  LONGS_EQUAL(15000000, static_cast<int32_t>(le32(raw, slot0 + 1)));  // 15 rad/s in 1e-6
  const std::size_t slot1 = slot0 + 5;
  LONGS_EQUAL(6, raw[slot1]);                   // param id t_down
  LONGS_EQUAL(135000, static_cast<int32_t>(le32(raw, slot1 + 1)));  // 0.135 s in 1e-6
  const std::size_t slot2 = slot0 + 10;
  LONGS_EQUAL(-1750000, static_cast<int32_t>(le32(raw, slot2 + 1)));
  for (std::size_t i = slot0 + 15; i < p + 232; ++i) LONGS_EQUAL(0, raw[i]);  // unused slots
}

TEST(Codec, StatusBytesFollowTheDocumentedLayout) {
  const BoardStatus s = sample_status();
  uint8_t wire[kMaxWireFrameSize];
  const EncodeResult e = encode_frame(s, TxHeader{2, false}, wire, sizeof wire);
  const Bytes raw = unstuffed(Bytes(wire, wire + e.length));
  LONGS_EQUAL(kHeaderSize + 127 + kCrcSize, raw.size());
  LONGS_EQUAL(2, raw[0]);
  LONGS_EQUAL(0x02, raw[4]);
  LONGS_EQUAL(127, le16u(raw, 5));
  const std::size_t p = kHeaderSize;
  LONGS_EQUAL(2, raw[p + 0]);
  UNSIGNED_LONGS_EQUAL(kFaultTorqueSaturated | kFaultLoopOverrun, le32(raw, p + 1));
  LONGS_EQUAL(-3142, le16s(raw, p + 5));            // r FL abad -3.1416 N m in mN m
  LONGS_EQUAL(4558, le16s(raw, p + 5 + 2 * 7));     // r FR hip (joint index 7): 4.5584 N m
  const std::size_t fr_hip = p + 29 + 6 * 7;         // measured joint state FR hip (index 7)
  LONGS_EQUAL(4026, le16s(raw, fr_hip + 0));        // q 0.4026 rad in 1e-4 rad
  LONGS_EQUAL(5550, le16s(raw, fr_hip + 2));        // qd 11.1 rad/s in 2e-3 rad/s
  LONGS_EQUAL(-1770, le16s(raw, fr_hip + 4));       // tau -1.77 N m in 1e-3 N m
  LONGS_EQUAL(-15000, le16s(raw, p + 29));          // q FL abad -1.5 rad
  LONGS_EQUAL(-20000, le16s(raw, p + 29 + 2));      // qd FL abad -40 rad/s
  const std::size_t leg2 = p + 101 + 3 * 2;
  LONGS_EQUAL(0x02, raw[leg2]);                     // entrapped
  LONGS_EQUAL(2, raw[leg2 + 1]);                    // EXTEND_ADVANCE
  LONGS_EQUAL(14, raw[leg2 + 2]);
  LONGS_EQUAL(0x04, raw[p + 101 + 9]);              // leg 3 touchdown late
  UNSIGNED_LONGS_EQUAL(70000u, le32(raw, p + 113));
  LONGS_EQUAL(812, le16u(raw, p + 117));
  UNSIGNED_LONGS_EQUAL(0xDEADBEEFu, le32(raw, p + 119));
  LONGS_EQUAL(65535, le16u(raw, p + 123));
  LONGS_EQUAL(42, le16u(raw, p + 125));
}

TEST(Codec, EncoderRefusesSmallBufferWithoutWritingPastIt) {
  const PlannerCommand c = sample_command();
  const std::size_t needed = wire_frame(c, 1).size();
  uint8_t out[kMaxWireFrameSize + 8];
  for (std::size_t i = 0; i < sizeof out; ++i) out[i] = 0xAA;
  const EncodeResult r = encode_frame(c, TxHeader{1, false}, out, needed - 1);
  LONGS_EQUAL(0, r.length);
  for (std::size_t i = needed - 1; i < sizeof out; ++i) LONGS_EQUAL(0xAA, out[i]);
}

TEST(Codec, InvalidEnumsAreSentAsZeroAndReported) {
  PlannerCommand c = sample_command();
  c.mode = static_cast<BoardMode>(9);
  c.legs[3].mode = static_cast<LegMode>(200);
  c.strategy = kStrategyCount;  // one past the last code
  c.param_count = 12;
  uint8_t out[kMaxWireFrameSize];
  const EncodeResult r = encode_frame(c, TxHeader{1, false}, out, sizeof out);
  LONGS_EQUAL(3, r.invalid_fields);
  LONGS_EQUAL(1, r.clamped_fields);
  LinkDecoder<PlannerCommand> d;
  CHECK(d.decode(out, r.length - 1) == RxStatus::kAccepted);
  CHECK(d.last_good().mode == BoardMode::kDampedHold);
  LONGS_EQUAL(0, d.last_good().strategy);  // ours
  CHECK(d.last_good().legs[3].mode == LegMode::kDampedHold);
  LONGS_EQUAL(kMaxParamUpdates, d.last_good().param_count);
}

TEST(Codec, RejectsBadCobs) {
  Primed t;
  const Bytes bad = {0x09, 0x01, 0x02};  // code promises 8 bytes, 2 follow
  CHECK(decode_bytes(t.decoder, bad) == RxStatus::kBadCobs);
  check_only_counter(t.decoder.stats(), RxStatus::kBadCobs, 1);
  t.check_kept();
}

TEST(Codec, RejectsBadCrc) {
  Primed t;
  Bytes raw = raw_frame(HeaderBytes{}, command_payload(t.good));
  raw[2] = 11;                    // sequence changed after the CRC was computed
  raw[kHeaderSize + 20] ^= 0x10;  // and a payload bit
  CHECK(decode_bytes(t.decoder, cobs(raw)) == RxStatus::kBadCrc);
  Bytes crc_flipped = raw_frame(HeaderBytes{}, command_payload(t.good));
  crc_flipped.back() ^= 0x80;
  CHECK(decode_bytes(t.decoder, cobs(crc_flipped)) == RxStatus::kBadCrc);
  check_only_counter(t.decoder.stats(), RxStatus::kBadCrc, 2);
  t.check_kept();
}

TEST(Codec, RejectsWrongLength) {
  Primed t;
  // Too short to hold a header and a CRC.
  CHECK(decode_bytes(t.decoder, cobs(Bytes{1, 0, 11, 0, 1, 0, 0, 0, 0, 0})) == RxStatus::kWrongLength);
  // Length field disagrees with the frame (CRC valid).
  HeaderBytes h;
  h.payload_length = static_cast<uint16_t>(kCommandPayloadSize - 1);
  CHECK(decode_bytes(t.decoder, t.forged(command_payload(t.good), h)) == RxStatus::kWrongLength);
  // Consistent length field, but not the command's size.
  Bytes short_payload = command_payload(t.good);
  short_payload.pop_back();
  h.payload_length = static_cast<uint16_t>(short_payload.size());
  CHECK(decode_bytes(t.decoder, t.forged(short_payload, h)) == RxStatus::kWrongLength);
  check_only_counter(t.decoder.stats(), RxStatus::kWrongLength, 3);
  t.check_kept();
}

TEST(Codec, RejectsWrongVersion) {
  Primed t;
  HeaderBytes h;
  h.version = 1;  // a version-1 sender (its payload would be 112 bytes; the version is checked first)
  CHECK(decode_bytes(t.decoder, t.forged(command_payload(t.good), h)) == RxStatus::kWrongVersion);
  h.version = 3;
  CHECK(decode_bytes(t.decoder, t.forged(command_payload(t.good), h)) == RxStatus::kWrongVersion);
  h.version = 0;
  CHECK(decode_bytes(t.decoder, t.forged(command_payload(t.good), h)) == RxStatus::kWrongVersion);
  check_only_counter(t.decoder.stats(), RxStatus::kWrongVersion, 3);
  t.check_kept();
}

TEST(Codec, RejectsUnknownType) {
  Primed t;
  HeaderBytes h;
  h.type = 0x07;
  CHECK(decode_bytes(t.decoder, t.forged(command_payload(t.good), h)) == RxStatus::kUnknownType);
  // A well-formed board status is not a type the board accepts.
  uint8_t wire[kMaxWireFrameSize];
  const EncodeResult e = encode_frame(sample_status(), TxHeader{11, false}, wire, sizeof wire);
  CHECK(t.decoder.decode(wire, e.length - 1) == RxStatus::kUnknownType);
  check_only_counter(t.decoder.stats(), RxStatus::kUnknownType, 2);
  t.check_kept();
}

TEST(Codec, RejectsDuplicateSequence) {
  Primed t;
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 10)) == RxStatus::kDuplicateSeq);
  PlannerCommand other = t.good;
  other.mode = BoardMode::kStand;  // different content, same number: still a duplicate
  CHECK(decode_bytes(t.decoder, encoded_frame(other, 10)) == RxStatus::kDuplicateSeq);
  check_only_counter(t.decoder.stats(), RxStatus::kDuplicateSeq, 2);
  t.check_kept();
}

TEST(Codec, RejectsStaleSequenceOutsideTheWindow) {
  Primed t;  // last accepted: 10
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 9)) == RxStatus::kStaleSeq);        // one behind
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 65535)) == RxStatus::kStaleSeq);    // eleven behind, across wrap
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 10 + kSeqWindow + 1)) == RxStatus::kStaleSeq);  // too far ahead
  check_only_counter(t.decoder.stats(), RxStatus::kStaleSeq, 3);
  t.check_kept();
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 10 + kSeqWindow)) == RxStatus::kAccepted);  // window edge
}

TEST(Codec, SequenceWrapsFrom65535To0) {
  LinkDecoder<PlannerCommand> d;
  const PlannerCommand c = sample_command();
  CHECK(decode_bytes(d, encoded_frame(c, 65534)) == RxStatus::kAccepted);
  CHECK(decode_bytes(d, encoded_frame(c, 65535)) == RxStatus::kAccepted);
  CHECK(decode_bytes(d, encoded_frame(c, 0)) == RxStatus::kAccepted);
  CHECK(decode_bytes(d, encoded_frame(c, 1)) == RxStatus::kAccepted);
  CHECK(decode_bytes(d, encoded_frame(c, 65535)) == RxStatus::kStaleSeq);  // behind, across the wrap
  CHECK(decode_bytes(d, encoded_frame(c, 1)) == RxStatus::kDuplicateSeq);
  // A gap across the wrap, inside the window.
  CHECK(decode_bytes(d, encoded_frame(c, 65000)) == RxStatus::kStaleSeq);
  LONGS_EQUAL(4, d.stats().frames_accepted);
}

TEST(Codec, SequenceTrackerWindowArithmetic) {
  SequenceTracker s;
  CHECK(s.check(40000, false) == RxStatus::kAccepted);  // first frame: any sequence
  s.commit(65000);
  CHECK(s.check(65000, false) == RxStatus::kDuplicateSeq);
  CHECK(s.check(static_cast<uint16_t>(65000 + kSeqWindow), false) == RxStatus::kAccepted);  // wraps to 488
  CHECK(s.check(static_cast<uint16_t>(65000 + kSeqWindow + 1), false) == RxStatus::kStaleSeq);
  CHECK(s.check(64999, false) == RxStatus::kStaleSeq);
  CHECK(s.check(64999, true) == RxStatus::kAccepted);
  CHECK(s.check(65000, true) == RxStatus::kDuplicateSeq);
  s.reset();
  CHECK(s.check(65000, false) == RxStatus::kAccepted);
}

TEST(Codec, RestartFlagResynchronises) {
  Primed t;  // last accepted: 10
  // A rebooted planner starts again from 0: without the flag that is stale...
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 0)) == RxStatus::kStaleSeq);
  // ...with it, accepted, and tracking restarts from there.
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 0, true)) == RxStatus::kAccepted);
  LONGS_EQUAL(1, t.decoder.stats().restarts);
  LONGS_EQUAL(0, t.decoder.last_sequence());
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 1)) == RxStatus::kAccepted);
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 10)) == RxStatus::kAccepted);  // 9 ahead of 1
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 5)) == RxStatus::kStaleSeq);
  LONGS_EQUAL(4, t.decoder.stats().frames_accepted);
  // A restart frame repeated verbatim is still a duplicate.
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 3, true)) == RxStatus::kAccepted);
  CHECK(decode_bytes(t.decoder, encoded_frame(t.good, 3, true)) == RxStatus::kDuplicateSeq);
  LONGS_EQUAL(2, t.decoder.stats().restarts);
}

TEST(Codec, RejectsOutOfRangeFieldsAndKeepsLastGoodCommand) {
  Primed t;
  const Bytes good = command_payload(t.good);
  struct Edit {
    std::size_t offset;
    uint8_t lo;
    uint8_t hi;
    bool two_bytes;
  };
  const std::size_t leg0 = 4, leg3 = 4 + 3 * 47, slot0 = 192;
  const Edit edits[] = {
      {0, 3, 0, false},                 // board mode 3
      {1, 6, 0, false},                 // strategy 6 (one past ours_plus)
      {2, 0x04, 0, false},              // reserved command flag
      {3, 9, 0, false},                 // param count 9 > 8
      {leg0 + 0, 3, 0, false},          // leg mode 3
      {leg0 + 1, 0x11, 0x27, true},     // phase 10001
      {leg0 + 3, 0x61, 0xEA, true},     // time to lift-off 60001 ms
      {leg3 + 7, 0xFF, 0xFF, true},     // swing duration 65535 ms
      {leg3 + 9, 0x11, 0x27, true},     // foothold x +10001
      {leg3 + 13, 0xEF, 0xD8, true},    // foothold z -10001
      {leg3 + 15, 0x89, 0x13, true},    // clearance 5001
      {slot0, 12, 0, false},            // param id 12 (unknown)
  };
  uint32_t rejected = 0;
  for (const Edit& e : edits) {
    Bytes p = good;
    p[e.offset] = e.lo;
    if (e.two_bytes) p[e.offset + 1] = e.hi;
    CHECK(decode_bytes(t.decoder, t.forged(p)) == RxStatus::kFieldOutOfRange);
    ++rejected;
  }
  // Param value 1e9 + 1 counts.
  Bytes p = good;
  const uint32_t too_big = 1000000001u;
  for (int k = 0; k < 4; ++k) p[slot0 + 1 + static_cast<std::size_t>(k)] = static_cast<uint8_t>(too_big >> (8 * k));
  CHECK(decode_bytes(t.decoder, t.forged(p)) == RxStatus::kFieldOutOfRange);
  ++rejected;
  // Reserved header flag bits.
  HeaderBytes h;
  h.flags = 0x02;
  CHECK(decode_bytes(t.decoder, t.forged(good, h)) == RxStatus::kFieldOutOfRange);
  ++rejected;
  check_only_counter(t.decoder.stats(), RxStatus::kFieldOutOfRange, rejected);
  t.check_kept();
  // A rejected frame does not use up its sequence number: 11 is still next.
  CHECK(decode_bytes(t.decoder, t.forged(good)) == RxStatus::kAccepted);
}

TEST(Codec, UnusedParamSlotsAreNotInterpreted) {
  Primed t;
  Bytes p = command_payload(t.good);
  p[192 + 5 * 7] = 200;  // slot 7 unused (count 3): an invalid id there is ignored
  CHECK(decode_bytes(t.decoder, t.forged(p)) == RxStatus::kAccepted);
  CHECK(t.decoder.last_good().params[7].id == ParamId::kNone);
}

TEST(Codec, StatusDecoderRejectsOutOfRangeFields) {
  LinkDecoder<BoardStatus> d;
  Bytes p = status_payload(sample_status());
  p[101 + 1] = 4;  // reaction state 4
  HeaderBytes h;
  h.type = static_cast<uint8_t>(MessageType::kBoardStatus);
  h.payload_length = static_cast<uint16_t>(kStatusPayloadSize);
  Bytes enc = cobs(raw_frame(h, p));
  CHECK(d.decode(enc.data(), enc.size()) == RxStatus::kFieldOutOfRange);
  p = status_payload(sample_status());
  p[1 + 3] = 0x80;  // reserved fault bit 31
  enc = cobs(raw_frame(h, p));
  CHECK(d.decode(enc.data(), enc.size()) == RxStatus::kFieldOutOfRange);
  p = status_payload(sample_status());
  p[5] = 0xFF;
  p[6] = 0x82;  // r = -32001 mN m, one count below the range
  enc = cobs(raw_frame(h, p));
  CHECK(d.decode(enc.data(), enc.size()) == RxStatus::kFieldOutOfRange);
  LONGS_EQUAL(3, d.stats().field_out_of_range);
  CHECK_FALSE(d.has_message());
}

TEST(Codec, TransmitterNumbersFramesAndFlagsTheFirst) {
  LinkTransmitter tx;
  uint8_t wire[kMaxWireFrameSize];
  const PlannerCommand c = sample_command();
  EncodeResult e = tx.send(c, wire, sizeof wire);
  Bytes raw = unstuffed(Bytes(wire, wire + e.length));
  LONGS_EQUAL(0x01, raw[1]);  // restart on the first frame
  LONGS_EQUAL(0, le16u(raw, 2));
  e = tx.send(c, wire, sizeof wire);
  raw = unstuffed(Bytes(wire, wire + e.length));
  LONGS_EQUAL(0x00, raw[1]);
  LONGS_EQUAL(1, le16u(raw, 2));
  // A failed send does not use a number.
  CHECK(tx.send(c, wire, 3).length == 0);
  LONGS_EQUAL(2, tx.next_sequence());
  // Wrap-around.
  for (int i = 0; i < 65534; ++i) tx.send(c, wire, sizeof wire);
  LONGS_EQUAL(0, tx.next_sequence());
  tx.announce_restart();
  e = tx.send(c, wire, sizeof wire);
  raw = unstuffed(Bytes(wire, wire + e.length));
  LONGS_EQUAL(0x01, raw[1]);
}

TEST(Codec, DampedHoldCommandHoldsEveryLeg) {
  const PlannerCommand c = damped_hold_command();
  CHECK(c.mode == BoardMode::kDampedHold);
  for (const LegCommand& l : c.legs) CHECK(l.mode == LegMode::kDampedHold);
  LONGS_EQUAL(0, c.param_count);
}
