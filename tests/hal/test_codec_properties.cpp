// Properties of the version-2 payloads, field by field:
//   - every in-range raw value of every field survives decode -> encode as the
//     identical bytes, and decode -> encode -> decode gives the identical
//     message (exhaustive over the 8- and 16-bit fields; edges and seeded
//     random values for the 32-bit ones); every out-of-range raw value rejects;
//   - a random in-range engineering value comes back within half a count
//     (half_lsb_bound, link_test_support.hpp) for every fixed-point field;
//   - the new fields reject out-of-range values with field_out_of_range;
//   - the frame sizes are the documented ones.
// The offsets below are written from hal/LINK_PROTOCOL.md, not from the
// codec's constants, so a layout change shows up here.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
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

// ---- Messages compared field by field, floats by bit pattern ------------------

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

bool same(const LegCommand& a, const LegCommand& b) {
  bool s = a.mode == b.mode && bits(a.gait_phase) == bits(b.gait_phase) &&
           a.time_to_liftoff_ms == b.time_to_liftoff_ms && a.time_to_touchdown_ms == b.time_to_touchdown_ms &&
           a.swing_duration_ms == b.swing_duration_ms && bits(a.foothold_x_m) == bits(b.foothold_x_m) &&
           bits(a.foothold_y_m) == bits(b.foothold_y_m) && bits(a.foothold_z_m) == bits(b.foothold_z_m) &&
           bits(a.clearance_m) == bits(b.clearance_m);
  for (int j = 0; j < kJointsPerLeg; ++j) {
    const JointCommandWire& x = a.joints[j];
    const JointCommandWire& y = b.joints[j];
    s = s && bits(x.q_des_rad) == bits(y.q_des_rad) && bits(x.qd_des_radps) == bits(y.qd_des_radps) &&
        bits(x.kp_Nmprad) == bits(y.kp_Nmprad) && bits(x.kd_Nmsprad) == bits(y.kd_Nmsprad) &&
        bits(x.tau_ff_Nm) == bits(y.tau_ff_Nm);
  }
  return s;
}

bool same(const PlannerCommand& a, const PlannerCommand& b) {
  bool s = a.mode == b.mode && a.strategy == b.strategy && a.walk_backward == b.walk_backward &&
           a.level3_accepted == b.level3_accepted && a.param_count == b.param_count;
  for (int i = 0; i < kNumLegs; ++i) s = s && same(a.legs[i], b.legs[i]);
  for (int k = 0; k < kMaxParamUpdates; ++k) {
    s = s && a.params[k].id == b.params[k].id && a.params[k].value_micro == b.params[k].value_micro;
  }
  return s;
}

bool same(const BoardStatus& a, const BoardStatus& b) {
  bool s = a.mode == b.mode && a.faults == b.faults && a.loop.overruns == b.loop.overruns &&
           a.loop.worst_tick_us == b.loop.worst_tick_us && a.loop.tick_counter == b.loop.tick_counter &&
           a.last_command_seq == b.last_command_seq && a.rx_rejected_frames == b.rx_rejected_frames;
  for (int i = 0; i < kNumLegs; ++i) {
    for (int j = 0; j < kJointsPerLeg; ++j) {
      s = s && bits(a.joint_torque_est_Nm[i][j]) == bits(b.joint_torque_est_Nm[i][j]) &&
          bits(a.joints[i][j].q_rad) == bits(b.joints[i][j].q_rad) &&
          bits(a.joints[i][j].qd_radps) == bits(b.joints[i][j].qd_radps) &&
          bits(a.joints[i][j].tau_Nm) == bits(b.joints[i][j].tau_Nm);
    }
    const LegStatus& x = a.legs[i];
    const LegStatus& y = b.legs[i];
    s = s && x.stuck == y.stuck && x.entrapped == y.entrapped && x.touchdown_late == y.touchdown_late &&
        x.reaction == y.reaction && x.consecutive_stuck_swings == y.consecutive_stuck_swings;
  }
  return s;
}

// ---- One wire field of a payload ------------------------------------------------

enum class Wire : uint8_t { kU8, kU16, kI16, kU32, kI32 };

std::size_t width(Wire w) {
  switch (w) {
    case Wire::kU8: return 1;
    case Wire::kU16:
    case Wire::kI16: return 2;
    case Wire::kU32:
    case Wire::kI32: return 4;
  }
  return 0;
}

struct FieldCase {
  char name[48];
  std::size_t offset;  ///< in the payload
  Wire wire;
  int64_t lo;          ///< accepted raw values: lo..hi with no reserved bit set
  int64_t hi;
  uint32_t reserved;
  bool representative;  ///< the one instance of its kind also run through whole frames

  bool accepts(int64_t raw) const {
    return raw >= lo && raw <= hi && (static_cast<uint64_t>(raw) & reserved) == 0u;
  }
  // Every value the wire type can carry, for the 8- and 16-bit fields.
  int64_t wire_min() const { return wire == Wire::kI16 ? -32768 : (wire == Wire::kI32 ? INT32_MIN : 0); }
  int64_t wire_max() const {
    switch (wire) {
      case Wire::kU8: return 255;
      case Wire::kU16: return 65535;
      case Wire::kI16: return 32767;
      case Wire::kU32: return 0xFFFFFFFFll;
      case Wire::kI32: return INT32_MAX;
    }
    return 0;
  }
};

void put_raw(uint8_t* payload, const FieldCase& f, int64_t raw) {
  const uint64_t u = static_cast<uint64_t>(raw);  // two's complement for the signed fields
  for (std::size_t k = 0; k < width(f.wire); ++k) payload[f.offset + k] = static_cast<uint8_t>((u >> (8 * k)) & 0xFFu);
}

struct FieldList {
  std::vector<FieldCase> fields;
  void add(const char* name, int leg, int joint, std::size_t offset, Wire wire, int64_t lo, int64_t hi,
           uint32_t reserved = 0, bool representative = true) {
    FieldCase f{};
    if (leg < 0) {
      std::snprintf(f.name, sizeof f.name, "%s", name);
    } else if (joint < 0) {
      std::snprintf(f.name, sizeof f.name, "%s [%d]", name, leg);
    } else {
      std::snprintf(f.name, sizeof f.name, "%s [%d][%d]", name, leg, joint);
    }
    f.offset = offset;
    f.wire = wire;
    f.lo = lo;
    f.hi = hi;
    f.reserved = reserved;
    f.representative = representative;
    fields.push_back(f);
  }
  void add(const char* name, int leg, int joint, std::size_t offset, Wire wire, const FieldSpec& spec, bool rep) {
    add(name, leg, joint, offset, wire, spec.raw_min, spec.raw_max, 0u, rep);
  }
};

// Every field of the command payload, at its documented offset. The parameter
// count is left out: it decides which slots are fields (its own test below).
std::vector<FieldCase> command_fields() {
  FieldList l;
  l.add("board mode", -1, -1, 0, Wire::kU8, 0, 2);
  l.add("strategy", -1, -1, 1, Wire::kU8, 0, kStrategyCount - 1);
  l.add("command flags", -1, -1, 2, Wire::kU8, 0, 255, 0xFCu);
  for (int i = 0; i < 4; ++i) {
    const std::size_t leg = 4 + 47 * static_cast<std::size_t>(i);
    const bool last_leg = i == 3;
    l.add("leg mode", i, -1, leg + 0, Wire::kU8, 0, 2, 0u, last_leg);
    l.add("gait phase", i, -1, leg + 1, Wire::kU16, kGaitPhaseSpec, last_leg);
    // The three times and the three foothold coordinates share their code and
    // range: one of each goes through whole frames.
    l.add("time to lift-off", i, -1, leg + 3, Wire::kU16, 0, 60000, 0u, false);
    l.add("time to touchdown", i, -1, leg + 5, Wire::kU16, 0, 60000, 0u, false);
    l.add("swing duration", i, -1, leg + 7, Wire::kU16, 0, 60000, 0u, last_leg);
    l.add("foothold x", i, -1, leg + 9, Wire::kI16, kFootholdSpec, false);
    l.add("foothold y", i, -1, leg + 11, Wire::kI16, kFootholdSpec, false);
    l.add("foothold z", i, -1, leg + 13, Wire::kI16, kFootholdSpec, last_leg);
    l.add("clearance", i, -1, leg + 15, Wire::kU16, kClearanceSpec, last_leg);
    for (int j = 0; j < 3; ++j) {
      const std::size_t joint = leg + 17 + 10 * static_cast<std::size_t>(j);
      const bool rep = last_leg && j == 2;
      l.add("q_des", i, j, joint + 0, Wire::kI16, -32767, 32767, 0u, rep);
      l.add("qd_des", i, j, joint + 2, Wire::kI16, -32767, 32767, 0u, rep);
      l.add("kp", i, j, joint + 4, Wire::kU16, 0, 65535, 0u, rep);
      l.add("kd", i, j, joint + 6, Wire::kU16, 0, 65535, 0u, rep);
      l.add("tau_ff", i, j, joint + 8, Wire::kI16, -32767, 32767, 0u, rep);
    }
  }
  for (int k = 0; k < 8; ++k) {  // the base command uses all eight slots
    const std::size_t slot = 192 + 5 * static_cast<std::size_t>(k);
    l.add("param id", k, -1, slot + 0, Wire::kU8, 0, 11, 0u, k == 7);
    l.add("param value", k, -1, slot + 1, Wire::kI32, -1000000000, 1000000000, 0u, k == 7);
  }
  return l.fields;
}

std::vector<FieldCase> status_fields() {
  FieldList l;
  l.add("board mode", -1, -1, 0, Wire::kU8, 0, 2);
  l.add("faults", -1, -1, 1, Wire::kU32, 0, 0xFFFFFFFFll, ~0x7Fu);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      const std::size_t n = static_cast<std::size_t>(3 * i + j);
      const bool rep = i == 3 && j == 2;
      l.add("torque estimate", i, j, 5 + 2 * n, Wire::kI16, -32000, 32000, 0u, rep);
      l.add("q", i, j, 29 + 6 * n + 0, Wire::kI16, -32767, 32767, 0u, rep);
      l.add("qd", i, j, 29 + 6 * n + 2, Wire::kI16, -32767, 32767, 0u, rep);
      l.add("tau", i, j, 29 + 6 * n + 4, Wire::kI16, -32767, 32767, 0u, rep);
    }
  }
  for (int i = 0; i < 4; ++i) {
    const std::size_t leg = 101 + 3 * static_cast<std::size_t>(i);
    l.add("leg flags", i, -1, leg + 0, Wire::kU8, 0, 255, 0xF8u, i == 3);
    l.add("reaction", i, -1, leg + 1, Wire::kU8, 0, 3, 0u, i == 3);
    l.add("stuck swings", i, -1, leg + 2, Wire::kU8, 0, 255, 0u, i == 3);
  }
  l.add("loop overruns", -1, -1, 113, Wire::kU32, 0, 0xFFFFFFFFll);
  l.add("worst tick", -1, -1, 117, Wire::kU16, 0, 65535);
  l.add("tick counter", -1, -1, 119, Wire::kU32, 0, 0xFFFFFFFFll);
  l.add("last command seq", -1, -1, 123, Wire::kU16, 0, 65535);
  l.add("rejected frames", -1, -1, 125, Wire::kU16, 0, 65535);
  return l.fields;
}

}  // namespace

// The documented ranges are the codec's (offsets aside, which only the bytes
// can show): a drift between the two fails here first. (Outside the anonymous
// namespace: CppUTest's group object is referenced from every TEST.)
TEST_GROUP(CodecProperties){};

namespace {

TEST(CodecProperties, FieldTablesUseTheCodecRanges) {
  const FieldSpec specs[] = {kJointQDesSpec, kJointQdDesSpec, kJointTauFfSpec, kJointQSpec, kJointQdSpec, kJointTauSpec};
  for (const FieldSpec& s : specs) {
    LONGS_EQUAL(-32767, s.raw_min);
    LONGS_EQUAL(32767, s.raw_max);
  }
  LONGS_EQUAL(0, kJointKpSpec.raw_min);
  LONGS_EQUAL(65535, kJointKpSpec.raw_max);
  LONGS_EQUAL(0, kJointKdSpec.raw_min);
  LONGS_EQUAL(65535, kJointKdSpec.raw_max);
  LONGS_EQUAL(-1000000000, kParamValueSpec.raw_min);
  LONGS_EQUAL(1000000000, kParamValueSpec.raw_max);
  LONGS_EQUAL(-32000, kJointTorqueSpec.raw_min);
  LONGS_EQUAL(32000, kJointTorqueSpec.raw_max);
  LONGS_EQUAL(60000, kTimeMsSpec.raw_max);
  LONGS_EQUAL(6, kStrategyCount);
  LONGS_EQUAL(4, kReactionStateCount);
  LONGS_EQUAL(12, kParamIdCount);
  // The tables cover each payload byte exactly once.
  for (int m = 0; m < 2; ++m) {
    const std::vector<FieldCase> fields = m == 0 ? command_fields() : status_fields();
    const std::size_t size = m == 0 ? kCommandPayloadSize : kStatusPayloadSize;
    std::vector<int> cover(size, 0);
    if (m == 0) cover[3] = 1;  // the parameter count
    for (const FieldCase& f : fields) {
      for (std::size_t k = 0; k < width(f.wire); ++k) ++cover[f.offset + k];
    }
    for (std::size_t b = 0; b < size; ++b) LONGS_EQUAL(1, cover[b]);
  }
}

// ---- Decode -> encode -> decode, on a payload and on a whole frame ---------------

PlannerCommand base_command() {
  PlannerCommand c = sample_command();
  c.param_count = kMaxParamUpdates;  // every slot is a field
  for (int k = 3; k < kMaxParamUpdates; ++k) {
    c.params[k] = ParamUpdate{static_cast<ParamId>(k + 1), -123456789 + 98765432 * k};
  }
  return c;
}

template <typename Message> std::vector<uint8_t> payload_of(const Message& m) {
  std::vector<uint8_t> p(MessageTraits<Message>::kPayloadSize);
  EncodeResult report{0u, 0u, 0u, 0u};
  CHECK(serialise_payload(m, p.data(), p.size(), report) == p.size());
  LONGS_EQUAL(0, report.clamped_fields + report.nan_fields + report.invalid_fields);
  return p;
}

// nullptr when the payload behaves: accepted and reproduced byte for byte (and
// the second decode equal to the first) if `in_range`, rejected otherwise.
template <typename Message> const char* payload_property(const uint8_t* p, bool in_range) {
  constexpr std::size_t n = MessageTraits<Message>::kPayloadSize;
  Message first{};
  const bool ok = parse_payload(p, n, first);
  if (!in_range) return ok ? "an out-of-range raw value was accepted" : nullptr;
  if (!ok) return "an in-range raw value was rejected";
  uint8_t again[n];
  EncodeResult report{0u, 0u, 0u, 0u};
  if (serialise_payload(first, again, n, report) != n) return "re-encoding failed";
  if (report.clamped_fields != 0u || report.nan_fields != 0u || report.invalid_fields != 0u) {
    return "re-encoding clamped or replaced a decoded value";
  }
  if (std::memcmp(again, p, n) != 0) return "re-encoded payload differs";
  Message second{};
  if (!parse_payload(again, n, second)) return "the re-encoded payload was rejected";
  if (!same(first, second)) return "decode -> encode -> decode changed the message";
  return nullptr;
}

// The same through whole frames: header, CRC and COBS built here from the
// documented layout, decoded by LinkDecoder, re-encoded by encode_frame with
// the same header, and decoded again by a second decoder.
template <typename Message> class FrameProbe {
 public:
  const char* run(const uint8_t* payload, bool in_range) {
    constexpr std::size_t n = MessageTraits<Message>::kPayloadSize;
    // One ahead of the last accepted frame, so any number of rejected frames
    // in a row never leaves the sequence window.
    sequence_ = first_.has_message() ? static_cast<uint16_t>(first_.last_sequence() + 1u) : uint16_t{1};
    uint8_t raw[kMaxRawFrameSize];
    raw[0] = 2;  // version
    raw[1] = 0;  // flags
    raw[2] = static_cast<uint8_t>(sequence_ & 0xFFu);
    raw[3] = static_cast<uint8_t>(sequence_ >> 8);
    raw[4] = static_cast<uint8_t>(MessageTraits<Message>::kType);
    raw[5] = static_cast<uint8_t>(n & 0xFFu);
    raw[6] = static_cast<uint8_t>(n >> 8);
    std::memcpy(raw + 7, payload, n);
    const uint32_t crc = crc32(raw, 7 + n);
    for (int k = 0; k < 4; ++k) raw[7 + n + static_cast<std::size_t>(k)] = static_cast<uint8_t>((crc >> (8 * k)) & 0xFFu);
    uint8_t sent[kMaxWireFrameSize];
    const CobsResult c = cobs_encode(raw, 7 + n + 4, sent, sizeof sent);
    if (c.status != CobsStatus::kOk) return "test frame did not encode";

    const uint32_t rejected_before = first_.stats().field_out_of_range;
    const RxStatus status = first_.decode(sent, c.length);
    if (!in_range) {
      if (status != RxStatus::kFieldOutOfRange || first_.stats().field_out_of_range != rejected_before + 1u) {
        return "an out-of-range raw value was not rejected as field_out_of_range";
      }
      return nullptr;
    }
    if (status != RxStatus::kAccepted) return "an in-range raw value was rejected";
    uint8_t again[kMaxWireFrameSize];
    const EncodeResult e = encode_frame(first_.last_good(), TxHeader{sequence_, false}, again, sizeof again);
    if (e.clamped_fields != 0u || e.nan_fields != 0u || e.invalid_fields != 0u) return "re-encoding changed a value";
    if (e.length != c.length + 1u || again[c.length] != 0u || std::memcmp(again, sent, c.length) != 0) {
      return "re-encoded frame differs";
    }
    if (second_.decode(again, e.length - 1u) != RxStatus::kAccepted) return "the re-encoded frame was rejected";
    if (!same(first_.last_good(), second_.last_good())) return "decode -> encode -> decode changed the message";
    return nullptr;
  }
  uint32_t accepted() const { return first_.stats().frames_accepted; }

 private:
  LinkDecoder<Message> first_;
  LinkDecoder<Message> second_;
  uint16_t sequence_ = 0;
};

void fail_at(const FieldCase& f, int64_t raw, const char* what, const char* where) {
  FAIL(StringFromFormat("%s, field %s (payload offset %u), raw %lld: %s", where, f.name,
                        static_cast<unsigned>(f.offset), static_cast<long long>(raw), what)
           .asCharString());
}

// The 32-bit samples: ends, one either side, zero, the counts where a float
// stops holding every integer, the value that drifted in version 1 (8060928),
// values at the 2^31 scale, then seeded random values inside the range and
// over the whole wire type.
std::vector<int64_t> samples_32(const FieldCase& f, int random_in_range, int random_any, uint32_t seed) {
  std::vector<int64_t> v;
  const int64_t specials[] = {0,
                              1,
                              -1,
                              f.lo,
                              f.hi,
                              f.lo - 1,
                              f.lo + 1,
                              f.hi - 1,
                              f.hi + 1,
                              -f.hi,
                              8060928,
                              8060929,
                              8060930,
                              -8060928,
                              (1 << 23) - 1,
                              (1 << 23) + 1,
                              1 << 24,
                              (1 << 24) - 1,
                              (1 << 24) + 1,
                              -(1 << 24),
                              -(1 << 24) - 1,
                              -(1 << 24) + 1,
                              (1 << 30) - 1,
                              1 << 30,
                              (1 << 30) + 1,
                              -(1 << 30),
                              999999999,
                              -999999999,
                              123456789,
                              2147483000,
                              -2147483000,
                              2147483646,
                              INT32_MAX,
                              INT32_MIN,
                              int64_t{INT32_MIN} + 1,
                              0x80000000ll,
                              0xFFFFFFFFll,
                              0xFFFFFF80ll,
                              0x7Fll,
                              0x80ll};
  for (int64_t s : specials) {
    if (s >= f.wire_min() && s <= f.wire_max()) v.push_back(s);
  }
  if (f.reserved != 0u) {
    // A masked field (faults): every value of the used bits, and each reserved bit alone.
    for (int64_t s = 0; s <= f.hi && s <= 0xFF; ++s) {
      if (f.accepts(s)) v.push_back(s);
    }
    for (int b = 0; b < 32; ++b) {
      if ((f.reserved >> b) & 1u) v.push_back(int64_t{1} << b);
    }
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int64_t> inside(f.lo, f.hi);
  std::uniform_int_distribution<int64_t> any(f.wire_min(), f.wire_max());
  for (int k = 0; k < random_in_range; ++k) v.push_back(inside(rng));
  for (int k = 0; k < random_any; ++k) v.push_back(any(rng));
  return v;
}

template <typename Message>
void run_field(const std::vector<uint8_t>& base, const FieldCase& f, bool through_frames, int random_in_range,
               int random_any, uint32_t& in_range_values, uint32_t& rejected_values) {
  std::vector<uint8_t> p = base;
  FrameProbe<Message> frames;
  const auto one = [&](int64_t raw) {
    put_raw(p.data(), f, raw);
    const bool in_range = f.accepts(raw);
    if (const char* why = payload_property<Message>(p.data(), in_range)) fail_at(f, raw, why, "payload");
    if (through_frames) {
      if (const char* why = frames.run(p.data(), in_range)) fail_at(f, raw, why, "frame");
    }
    if (in_range) {
      ++in_range_values;
    } else {
      ++rejected_values;
    }
  };
  if (width(f.wire) <= 2) {
    for (int64_t raw = f.wire_min(); raw <= f.wire_max(); ++raw) one(raw);
  } else {
    const uint32_t seed = static_cast<uint32_t>(f.offset) * 2654435761u + 17u;
    for (int64_t raw : samples_32(f, random_in_range, random_any, seed)) one(raw);
  }
}

}  // namespace

// Exhaustive: every value of every 8- and 16-bit command field, at each of its
// instances (4 legs, 3 joints, 8 slots) through the payload codec, and at one
// instance of each kind through whole frames. In range: identical bytes and an
// identical second decode; out of range: rejected.
TEST(CodecProperties, EveryRawValueOfEveryCommandFieldRoundTripsExactly) {
  const std::vector<uint8_t> base = payload_of(base_command());
  uint32_t in_range = 0;
  uint32_t rejected = 0;
  for (const FieldCase& f : command_fields()) {
    if (f.wire == Wire::kI32) continue;  // the parameter value: its own test
    run_field<PlannerCommand>(base, f, f.representative, 0, 0, in_range, rejected);
  }
  // 3 + 4 * (6 + 15) + 8 fields of 8 or 16 bits; the counts are what the
  // ranges imply (e.g. an i16 of +-32767 accepts 65535 of 65536 values).
  const uint32_t expected_in_range = 3 + 6 + 4 +                                 // modes, strategy, flags
                                     4 * (3 + 10001 + 3 * 60001 + 3 * 20001 + 5001) +  // leg fields
                                     12 * (3 * 65535 + 2 * 65536) +             // joint commands
                                     8 * 12;                                    // param ids
  LONGS_EQUAL(expected_in_range, in_range);
  CHECK(rejected > 0u);
}

// The parameter value: no float on the way, so every count in [-1e9, 1e9] is
// reproduced; here at every slot the edges, one either side, 8060928 (which
// drifted by a count per hop in version 1), 2^24 +- 1, 2^31-scale counts and
// seeded random counts: 300 000 in range and 20 000 over all of int32 through
// whole frames at one slot, 20 000 + 2 000 through the payload at the others.
TEST(CodecProperties, EveryParamValueSampleRoundTripsExactly) {
  const std::vector<uint8_t> base = payload_of(base_command());
  uint32_t in_range = 0;
  uint32_t rejected = 0;
  for (const FieldCase& f : command_fields()) {
    if (f.wire != Wire::kI32) continue;
    run_field<PlannerCommand>(base, f, f.representative, f.representative ? 300000 : 20000,
                              f.representative ? 20000 : 2000, in_range, rejected);
  }
  CHECK(in_range > 300000u + 7u * 20000u);
  CHECK(rejected > 8u * 4u);  // at least the four beyond-the-end specials per slot
}

// The value itself, not only the bytes: decode gives the count, and it does not
// move over repeated decode -> encode hops.
TEST(CodecProperties, ParamValueIsTheCountAndDoesNotDriftOverHops) {
  const int32_t counts[] = {8060928, -8060928, 16777217, -16777217, 1000000000, -1000000000, 999999999, 1, 0};
  for (int32_t count : counts) {
    PlannerCommand c = sample_command();
    c.params[1].value_micro = count;
    for (int hop = 0; hop < 5; ++hop) {
      const Bytes w = wire_frame(c, static_cast<uint16_t>(hop));
      LinkDecoder<PlannerCommand> d;
      CHECK(d.decode(w.data(), w.size() - 1) == RxStatus::kAccepted);
      LONGS_EQUAL(count, d.last_good().params[1].value_micro);
      c = d.last_good();
    }
  }
}

TEST(CodecProperties, ParamValueIsClampedAsAnIntegerOnEncode) {
  struct Case {
    int32_t sent;
    int32_t on_wire;
    uint16_t clamped;
  };
  const Case cases[] = {{INT32_MAX, 1000000000, 1}, {INT32_MIN, -1000000000, 1}, {1000000001, 1000000000, 1},
                        {-1000000001, -1000000000, 1}, {1000000000, 1000000000, 0}, {-1000000000, -1000000000, 0},
                        {8060928, 8060928, 0}};
  for (const Case& k : cases) {
    PlannerCommand c = sample_command();
    c.params[2].value_micro = k.sent;
    uint8_t out[kMaxWireFrameSize];
    const EncodeResult r = encode_frame(c, TxHeader{1, false}, out, sizeof out);
    LONGS_EQUAL(k.clamped, r.clamped_fields);
    LONGS_EQUAL(0, r.nan_fields + r.invalid_fields);
    LinkDecoder<PlannerCommand> d;
    CHECK(d.decode(out, r.length - 1) == RxStatus::kAccepted);
    LONGS_EQUAL(k.on_wire, d.last_good().params[2].value_micro);
  }
}

// The parameter count decides which slots are read; a payload with count c is
// canonical (what the encoder sends) with slots c..7 zero. Every count value.
TEST(CodecProperties, EveryParamCountRoundTripsExactly) {
  const std::vector<uint8_t> base = payload_of(base_command());
  FrameProbe<PlannerCommand> frames;
  FieldCase count{};
  std::snprintf(count.name, sizeof count.name, "param count");
  count.offset = 3;
  for (int c = 0; c <= 255; ++c) {
    std::vector<uint8_t> p = base;
    p[3] = static_cast<uint8_t>(c);
    for (int k = c; k < 8; ++k) {
      for (int b = 0; b < 5; ++b) p[192 + 5 * static_cast<std::size_t>(k) + static_cast<std::size_t>(b)] = 0;
    }
    const bool in_range = c <= 8;
    if (const char* why = payload_property<PlannerCommand>(p.data(), in_range)) fail_at(count, c, why, "payload");
    if (const char* why = frames.run(p.data(), in_range)) fail_at(count, c, why, "frame");
  }
  LONGS_EQUAL(9, frames.accepted());
}

// Exhaustive over every 8- and 16-bit status field at every instance; the
// 32-bit ones (faults, overruns, tick counter) at their edges, every fault-bit
// combination, each reserved bit, and 20 000 + 2 000 seeded random values.
TEST(CodecProperties, EveryRawValueOfEveryStatusFieldRoundTripsExactly) {
  const std::vector<uint8_t> base = payload_of(sample_status());
  uint32_t in_range = 0;
  uint32_t rejected = 0;
  uint32_t in_range_16 = 0;
  for (const FieldCase& f : status_fields()) {
    const uint32_t before = in_range;
    run_field<BoardStatus>(base, f, f.representative, 20000, 2000, in_range, rejected);
    if (width(f.wire) <= 2) in_range_16 += in_range - before;
  }
  const uint32_t expected_16 = 3 +                      // board mode
                               12 * 64001 +             // torque estimates
                               36 * 65535 +             // q, qd, tau
                               4 * (8 + 4 + 256) +      // leg flags, reaction, stuck swings
                               3 * 65536;               // worst tick, last seq, rejected frames
  LONGS_EQUAL(expected_16, in_range_16);
  CHECK(rejected > 0u);
}

// ---- Half a count, for every fixed-point field ---------------------------------

namespace {

using CommandAccess = float& (*)(PlannerCommand&, int leg, int joint);
using StatusAccess = float& (*)(BoardStatus&, int leg, int joint);

struct CommandFloat {
  const char* name;
  FieldSpec spec;
  CommandAccess at;
  bool per_joint;  ///< one per joint, else one per leg
};
struct StatusFloat {
  const char* name;
  FieldSpec spec;
  StatusAccess at;
};

// Every float of the command (per leg; per joint for the joint command).
const CommandFloat kCommandFloats[] = {
    {"gait phase", kGaitPhaseSpec, [](PlannerCommand& c, int i, int) -> float& { return c.legs[i].gait_phase; }, false},
    {"foothold x", kFootholdSpec, [](PlannerCommand& c, int i, int) -> float& { return c.legs[i].foothold_x_m; }, false},
    {"foothold y", kFootholdSpec, [](PlannerCommand& c, int i, int) -> float& { return c.legs[i].foothold_y_m; }, false},
    {"foothold z", kFootholdSpec, [](PlannerCommand& c, int i, int) -> float& { return c.legs[i].foothold_z_m; }, false},
    {"clearance", kClearanceSpec, [](PlannerCommand& c, int i, int) -> float& { return c.legs[i].clearance_m; }, false},
    {"q_des", kJointQDesSpec,
     [](PlannerCommand& c, int i, int j) -> float& { return c.legs[i].joints[j].q_des_rad; }, true},
    {"qd_des", kJointQdDesSpec,
     [](PlannerCommand& c, int i, int j) -> float& { return c.legs[i].joints[j].qd_des_radps; }, true},
    {"kp", kJointKpSpec, [](PlannerCommand& c, int i, int j) -> float& { return c.legs[i].joints[j].kp_Nmprad; }, true},
    {"kd", kJointKdSpec, [](PlannerCommand& c, int i, int j) -> float& { return c.legs[i].joints[j].kd_Nmsprad; }, true},
    {"tau_ff", kJointTauFfSpec,
     [](PlannerCommand& c, int i, int j) -> float& { return c.legs[i].joints[j].tau_ff_Nm; }, true},
};

const StatusFloat kStatusFloats[] = {
    {"torque estimate", kJointTorqueSpec, [](BoardStatus& s, int i, int j) -> float& { return s.joint_torque_est_Nm[i][j]; }},
    {"q", kJointQSpec, [](BoardStatus& s, int i, int j) -> float& { return s.joints[i][j].q_rad; }},
    {"qd", kJointQdSpec, [](BoardStatus& s, int i, int j) -> float& { return s.joints[i][j].qd_radps; }},
    {"tau", kJointTauSpec, [](BoardStatus& s, int i, int j) -> float& { return s.joints[i][j].tau_Nm; }},
};

// A random in-range engineering value: mostly uniform over the range; one in
// four exactly between two counts (the worst case: an error of half a count);
// one in sixty-four a range end.
float random_value(const FieldSpec& s, std::mt19937_64& rng) {
  const double cpu = static_cast<double>(s.counts_per_unit);
  const uint64_t pick = rng() % 64u;
  if (pick == 0u) return static_cast<float>(s.raw_min / cpu);
  if (pick == 1u) return static_cast<float>(s.raw_max / cpu);
  if (pick < 16u) {
    std::uniform_int_distribution<int64_t> count(s.raw_min, int64_t{s.raw_max} - 1);
    return static_cast<float>((static_cast<double>(count(rng)) + 0.5) / cpu);
  }
  std::uniform_real_distribution<double> counts(s.raw_min, s.raw_max);
  return static_cast<float>(counts(rng) / cpu);
}

// Tracks the worst error of one field in half counts, and fails past the bound.
struct ErrorStats {
  double worst_half_counts = 0.0;
  uint32_t checked = 0;
  void check(const char* name, float sent, float decoded, const FieldSpec& spec) {
    const double err = static_cast<double>(decoded) - static_cast<double>(sent);
    const double mag = err < 0 ? -err : err;
    if (mag > half_lsb_bound(sent, spec)) {
      FAIL(StringFromFormat("%s: sent %.9g, decoded %.9g, error %.3g > bound %.3g", name, static_cast<double>(sent),
                            static_cast<double>(decoded), mag, half_lsb_bound(sent, spec))
               .asCharString());
    }
    const double half_counts = mag * 2.0 * static_cast<double>(spec.counts_per_unit);
    if (half_counts > worst_half_counts) worst_half_counts = half_counts;
    ++checked;
  }
};

}  // namespace

// Seeded random values in every float field of both messages (every leg and
// joint), through whole frames: |decode(encode(x)) - x| <= half_lsb_bound(x),
// i.e. half a count (lsb/2) times (1 + FLT_EPSILON) plus FLT_EPSILON |x| (1 +
// FLT_EPSILON) for the two float roundings. The worst error seen must come
// within 1 % of half a count, so the test does reach the bound it checks.
TEST(CodecProperties, RandomValuesComeBackWithinHalfACount) {
  std::mt19937_64 rng(20261217u);
  constexpr int kCommandFields = sizeof kCommandFloats / sizeof kCommandFloats[0];
  constexpr int kStatusFields = sizeof kStatusFloats / sizeof kStatusFloats[0];
  ErrorStats command_stats[kCommandFields];
  ErrorStats status_stats[kStatusFields];
  LinkDecoder<PlannerCommand> command_decoder;
  LinkDecoder<BoardStatus> status_decoder;
  uint8_t wire[kMaxWireFrameSize];
  for (int n = 0; n < 20000; ++n) {
    const uint16_t seq = static_cast<uint16_t>(n + 1);
    PlannerCommand c = sample_command();
    for (int f = 0; f < kCommandFields; ++f) {
      for (int i = 0; i < kNumLegs; ++i) {
        for (int j = 0; j < (kCommandFloats[f].per_joint ? kJointsPerLeg : 1); ++j) {
          kCommandFloats[f].at(c, i, j) = random_value(kCommandFloats[f].spec, rng);
        }
      }
    }
    EncodeResult e = encode_frame(c, TxHeader{seq, false}, wire, sizeof wire);
    LONGS_EQUAL(0, e.nan_fields + e.invalid_fields);
    CHECK(command_decoder.decode(wire, e.length - 1) == RxStatus::kAccepted);
    PlannerCommand r = command_decoder.last_good();
    for (int f = 0; f < kCommandFields; ++f) {
      for (int i = 0; i < kNumLegs; ++i) {
        for (int j = 0; j < (kCommandFloats[f].per_joint ? kJointsPerLeg : 1); ++j) {
          command_stats[f].check(kCommandFloats[f].name, kCommandFloats[f].at(c, i, j), kCommandFloats[f].at(r, i, j),
                                 kCommandFloats[f].spec);
        }
      }
    }

    BoardStatus s = sample_status();
    for (int f = 0; f < kStatusFields; ++f) {
      for (int i = 0; i < kNumLegs; ++i) {
        for (int j = 0; j < kJointsPerLeg; ++j) kStatusFloats[f].at(s, i, j) = random_value(kStatusFloats[f].spec, rng);
      }
    }
    e = encode_frame(s, TxHeader{seq, false}, wire, sizeof wire);
    LONGS_EQUAL(0, e.nan_fields + e.invalid_fields);
    CHECK(status_decoder.decode(wire, e.length - 1) == RxStatus::kAccepted);
    BoardStatus q = status_decoder.last_good();
    for (int f = 0; f < kStatusFields; ++f) {
      for (int i = 0; i < kNumLegs; ++i) {
        for (int j = 0; j < kJointsPerLeg; ++j) {
          status_stats[f].check(kStatusFloats[f].name, kStatusFloats[f].at(s, i, j), kStatusFloats[f].at(q, i, j),
                                kStatusFloats[f].spec);
        }
      }
    }
  }
  for (const ErrorStats& st : command_stats) {
    CHECK(st.checked >= 20000u * 4u);
    CHECK(st.worst_half_counts > 0.99);
  }
  for (const ErrorStats& st : status_stats) {
    CHECK(st.checked == 20000u * 12u);
    CHECK(st.worst_half_counts > 0.99);
  }
}

// ---- Range rejection of the new fields, through the decoder -------------------

namespace {

// A decoder holding one accepted sample command at sequence 10; each forged
// frame goes out at sequence 11 (a rejected frame does not use its number up).
struct PrimedCommand {
  LinkDecoder<PlannerCommand> decoder;
  Bytes payload = command_payload(sample_command());
  PlannerCommand accepted{};
  uint32_t rejected = 0;
  PrimedCommand() {
    const Bytes enc = encoded_frame(sample_command(), 10);
    CHECK(decoder.decode(enc.data(), enc.size()) == RxStatus::kAccepted);
    accepted = decoder.last_good();
  }
  RxStatus send(const Bytes& p) {
    HeaderBytes h;
    h.sequence = 11;
    const Bytes enc = cobs(raw_frame(h, p));
    return decoder.decode(enc.data(), enc.size());
  }
  void expect_rejected(std::size_t offset, Wire wire, int64_t raw) {
    Bytes p = payload;
    FieldCase f{};
    f.offset = offset;
    f.wire = wire;
    put_raw(p.data(), f, raw);
    if (send(p) != RxStatus::kFieldOutOfRange) {
      FAIL(StringFromFormat("payload offset %u raw %lld not rejected", static_cast<unsigned>(offset),
                            static_cast<long long>(raw))
               .asCharString());
    }
    ++rejected;
  }
  void check_kept() const {
    LONGS_EQUAL(rejected, decoder.stats().field_out_of_range);
    LONGS_EQUAL(rejected, decoder.stats().rejected_total());
    LONGS_EQUAL(1, decoder.stats().frames_accepted);
    LONGS_EQUAL(10, decoder.last_sequence());
    CHECK(same(decoder.last_good(), accepted));
  }
};

}  // namespace

TEST(CodecProperties, OutOfRangeJointCommandsStrategyAndParamValuesReject) {
  PrimedCommand t;
  for (int i = 0; i < kNumLegs; ++i) {
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const std::size_t joint = 4 + 47 * static_cast<std::size_t>(i) + 17 + 10 * static_cast<std::size_t>(j);
      t.expect_rejected(joint + 0, Wire::kI16, -32768);  // q_des: -32768 is outside +-32767
      t.expect_rejected(joint + 2, Wire::kI16, -32768);  // qd_des
      t.expect_rejected(joint + 8, Wire::kI16, -32768);  // tau_ff
    }
  }
  t.expect_rejected(1, Wire::kU8, 6);  // strategy: one past the last code (5, ours_plus)
  t.expect_rejected(1, Wire::kU8, 255);
  for (int k = 0; k < 3; ++k) {  // the three used slots of the sample
    const std::size_t value = 192 + 5 * static_cast<std::size_t>(k) + 1;
    t.expect_rejected(value, Wire::kI32, 1000000001);
    t.expect_rejected(value, Wire::kI32, -1000000001);
    t.expect_rejected(value, Wire::kI32, INT32_MAX);
    t.expect_rejected(value, Wire::kI32, INT32_MIN);
  }
  LONGS_EQUAL(12 * 3 + 2 + 3 * 4, t.rejected);
  t.check_kept();
  // kp and kd use the whole u16: no wire value is outside their range (the
  // encoder clamps a negative or too large gain instead). Their top counts are
  // accepted, still at sequence 11.
  Bytes p = t.payload;
  const std::size_t abad = 4 + 17;  // leg 0
  for (std::size_t b = 4; b < 8; ++b) p[abad + b] = 0xFF;
  CHECK(t.send(p) == RxStatus::kAccepted);
  CHECK(t.decoder.last_good().legs[0].joints[0].kp_Nmprad == 655.35f);
  CHECK(t.decoder.last_good().legs[0].joints[0].kd_Nmsprad == 65.535f);
}

TEST(CodecProperties, OutOfRangeJointStatesAndReactionReject) {
  LinkDecoder<BoardStatus> d;
  const BoardStatus good = sample_status();
  uint8_t wire[kMaxWireFrameSize];
  const EncodeResult e = encode_frame(good, TxHeader{10, false}, wire, sizeof wire);
  CHECK(d.decode(wire, e.length - 1) == RxStatus::kAccepted);
  const Bytes base = status_payload(good);
  uint32_t rejected = 0;
  const auto reject = [&](std::size_t offset, Wire wire_type, int64_t raw) {
    Bytes p = base;
    FieldCase f{};
    f.offset = offset;
    f.wire = wire_type;
    put_raw(p.data(), f, raw);
    HeaderBytes h;
    h.type = static_cast<uint8_t>(MessageType::kBoardStatus);
    h.payload_length = static_cast<uint16_t>(kStatusPayloadSize);
    h.sequence = 11;
    const Bytes enc = cobs(raw_frame(h, p));
    CHECK(d.decode(enc.data(), enc.size()) == RxStatus::kFieldOutOfRange);
    ++rejected;
  };
  for (std::size_t n = 0; n < 12; ++n) {
    reject(29 + 6 * n + 0, Wire::kI16, -32768);  // q
    reject(29 + 6 * n + 2, Wire::kI16, -32768);  // qd
    reject(29 + 6 * n + 4, Wire::kI16, -32768);  // tau
  }
  for (std::size_t i = 0; i < 4; ++i) {
    reject(101 + 3 * i + 1, Wire::kU8, 4);    // reaction: one past the last code
    reject(101 + 3 * i + 1, Wire::kU8, 255);
  }
  LONGS_EQUAL(rejected, d.stats().field_out_of_range);
  LONGS_EQUAL(rejected, d.stats().rejected_total());
  LONGS_EQUAL(1, d.stats().frames_accepted);
  BoardStatus expected{};
  CHECK(parse_payload(base.data(), base.size(), expected));
  CHECK(same(d.last_good(), expected));
}

// ---- Encoder side of the new fields ---------------------------------------------

TEST(CodecProperties, InvalidStrategyAndReactionAreSentAsZeroAndReported) {
  for (uint8_t code : {uint8_t{6}, uint8_t{17}, uint8_t{255}}) {
    PlannerCommand c = sample_command();
    c.strategy = code;
    uint8_t out[kMaxWireFrameSize];
    EncodeResult r = encode_frame(c, TxHeader{1, false}, out, sizeof out);
    LONGS_EQUAL(1, r.invalid_fields);
    LinkDecoder<PlannerCommand> d;
    CHECK(d.decode(out, r.length - 1) == RxStatus::kAccepted);
    LONGS_EQUAL(0, d.last_good().strategy);

    BoardStatus s = sample_status();
    s.legs[1].reaction = static_cast<uint8_t>(code - 1u);  // 4, 16, 254
    r = encode_frame(s, TxHeader{1, false}, out, sizeof out);
    LONGS_EQUAL(1, r.invalid_fields);
    LinkDecoder<BoardStatus> ds;
    CHECK(ds.decode(out, r.length - 1) == RxStatus::kAccepted);
    LONGS_EQUAL(0, ds.last_good().legs[1].reaction);
    LONGS_EQUAL(2, ds.last_good().legs[2].reaction);  // the others as sent
  }
  for (uint8_t code = 0; code < kStrategyCount; ++code) {
    PlannerCommand c = sample_command();
    c.strategy = code;
    LinkDecoder<PlannerCommand> d;
    const Bytes w = wire_frame(c, 1);
    CHECK(d.decode(w.data(), w.size() - 1) == RxStatus::kAccepted);
    LONGS_EQUAL(code, d.last_good().strategy);
  }
}

TEST(CodecProperties, JointFieldsClampAndNaNFollowTheEncoderRule) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  PlannerCommand c = sample_command();
  c.legs[0].joints[0].q_des_rad = 4.0f;      // > 3.2767: clamped to 32767
  c.legs[0].joints[1].qd_des_radps = -inf;   // clamped to -32767
  c.legs[1].joints[2].kp_Nmprad = -1.0f;     // clamped to 0
  c.legs[2].joints[0].kd_Nmsprad = 70.0f;    // > 65.535: clamped to 65535
  c.legs[3].joints[1].tau_ff_Nm = nan;       // NaN: 0
  c.legs[3].joints[2].kp_Nmprad = nan;       // NaN: 0 (the end nearest zero)
  uint8_t out[kMaxWireFrameSize];
  const EncodeResult r = encode_frame(c, TxHeader{1, false}, out, sizeof out);
  LONGS_EQUAL(4, r.clamped_fields);
  LONGS_EQUAL(2, r.nan_fields);
  LONGS_EQUAL(0, r.invalid_fields);
  LinkDecoder<PlannerCommand> d;
  CHECK(d.decode(out, r.length - 1) == RxStatus::kAccepted);
  const PlannerCommand& k = d.last_good();
  CHECK(k.legs[0].joints[0].q_des_rad == 3.2767f);
  CHECK(k.legs[0].joints[1].qd_des_radps == -32.767f);
  CHECK(k.legs[1].joints[2].kp_Nmprad == 0.0f);
  CHECK(k.legs[2].joints[0].kd_Nmsprad == 65.535f);
  CHECK(k.legs[3].joints[1].tau_ff_Nm == 0.0f);
  CHECK(k.legs[3].joints[2].kp_Nmprad == 0.0f);

  BoardStatus s = sample_status();
  s.joints[0][0].q_rad = -10.0f;
  s.joints[1][1].qd_radps = 65.535f;  // above 65.534: clamped
  s.joints[2][2].tau_Nm = nan;
  const EncodeResult rs = encode_frame(s, TxHeader{1, false}, out, sizeof out);
  LONGS_EQUAL(2, rs.clamped_fields);
  LONGS_EQUAL(1, rs.nan_fields);
  LinkDecoder<BoardStatus> ds;
  CHECK(ds.decode(out, rs.length - 1) == RxStatus::kAccepted);
  CHECK(ds.last_good().joints[0][0].q_rad == -3.2767f);
  CHECK(ds.last_good().joints[1][1].qd_radps == 65.534f);
  CHECK(ds.last_good().joints[2][2].tau_Nm == 0.0f);
}

// ---- Sizes ------------------------------------------------------------------------

// LINK_PROTOCOL.md: command 7 + 232 + 4 = 243 raw bytes, 245 on the wire; status
// 7 + 127 + 4 = 138, 140 on the wire. Below 254 raw bytes COBS adds exactly one
// byte whatever the content, so these are the sizes of every frame, not bounds.
TEST(CodecProperties, FrameSizesAreTheDocumentedOnes) {
  LONGS_EQUAL(47, kLegCommandSize);
  LONGS_EQUAL(232, kCommandPayloadSize);
  LONGS_EQUAL(127, kStatusPayloadSize);
  LONGS_EQUAL(243, kMaxRawFrameSize);
  LONGS_EQUAL(244, kMaxEncodedFrameSize);
  LONGS_EQUAL(245, kMaxWireFrameSize);
  LONGS_EQUAL(2, kProtocolVersion);

  PlannerCommand busy = sample_command();
  for (LegCommand& l : busy.legs) {
    for (JointCommandWire& j : l.joints) j.kp_Nmprad = 2.55f;  // 255 = 0x00FF: zero bytes for COBS to replace
  }
  const PlannerCommand commands[] = {sample_command(), damped_hold_command(), base_command(), busy};
  for (const PlannerCommand& c : commands) {
    uint8_t out[kMaxWireFrameSize];
    const EncodeResult r = encode_frame(c, TxHeader{0x0100, true}, out, sizeof out);
    LONGS_EQUAL(245, r.length);
    const Bytes raw = [&] {
      Bytes b(kMaxRawFrameSize + 8);
      const CobsResult d = cobs_decode(out, r.length - 1, b.data(), b.size());
      CHECK(d.status == CobsStatus::kOk);
      b.resize(d.length);
      return b;
    }();
    LONGS_EQUAL(243, raw.size());
  }
  const BoardStatus statuses[] = {sample_status(), BoardStatus{}};
  for (const BoardStatus& s : statuses) {
    uint8_t out[kMaxWireFrameSize];
    const EncodeResult r = encode_frame(s, TxHeader{0, false}, out, sizeof out);
    LONGS_EQUAL(140, r.length);
    Bytes raw(kMaxRawFrameSize);
    const CobsResult d = cobs_decode(out, r.length - 1, raw.data(), raw.size());
    CHECK(d.status == CobsStatus::kOk);
    LONGS_EQUAL(138, d.length);
  }
  // Each encoder needs exactly its own frame's room.
  uint8_t out[kMaxWireFrameSize];
  CHECK(encode_frame(sample_status(), TxHeader{0, false}, out, 139).length == 0);
  CHECK(encode_frame(sample_status(), TxHeader{0, false}, out, 140).length == 140);
  CHECK(encode_frame(sample_command(), TxHeader{0, false}, out, 244).length == 0);
  CHECK(encode_frame(sample_command(), TxHeader{0, false}, out, 245).length == 245);
}
