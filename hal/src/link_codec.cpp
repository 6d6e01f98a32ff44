#include "hal/link/link_codec.hpp"

#include "hal/byte_stream.hpp"
#include "hal/link/crc32.hpp"

namespace untangle {
namespace link {
namespace {

using bytes::ByteReader;
using bytes::ByteWriter;

uint16_t get_u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t get_u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16) |
         (static_cast<uint32_t>(p[3]) << 24);
}

uint16_t saturating_increment(uint16_t a) { return a == 0xFFFFu ? a : static_cast<uint16_t>(a + 1u); }
void bump(uint32_t& counter) {
  if (counter != 0xFFFFFFFFu) ++counter;
}

// ---- Encoding one field, recording what had to change ----------------------

int32_t quantise_field(float value, const FieldSpec& spec, EncodeResult& report) {
  const Quantised q = quantise(value, spec);
  if (q.status == QuantStatus::kClamped) report.clamped_fields = saturating_increment(report.clamped_fields);
  if (q.status == QuantStatus::kNotANumber) report.nan_fields = saturating_increment(report.nan_fields);
  return q.raw;
}

// Integer fields already in counts (ms, us, the parameter value): only the
// range clamp applies; no float is involved.
int32_t clamp_field(int64_t value, const FieldSpec& spec, EncodeResult& report) {
  const Quantised q = clamp_raw(value, spec);
  if (q.status == QuantStatus::kClamped) report.clamped_fields = saturating_increment(report.clamped_fields);
  return q.raw;
}
uint16_t clamp_u16_field(uint32_t value, const FieldSpec& spec, EncodeResult& report) {
  return static_cast<uint16_t>(clamp_field(value, spec, report));
}

// An enum or wire code outside its set cannot be "clamped" meaningfully; 0 is
// the safe member of every link enum and code (damped hold, nominal, ours, none).
uint8_t enum_field(uint8_t value, uint8_t count, EncodeResult& report) {
  if (value < count) return value;
  report.invalid_fields = saturating_increment(report.invalid_fields);
  return 0;
}

uint8_t flag_bit(bool on, uint8_t bit) { return on ? bit : static_cast<uint8_t>(0u); }

void write_leg_command(ByteWriter& w, const LegCommand& leg, EncodeResult& r) {
  w.u8(enum_field(static_cast<uint8_t>(leg.mode), kLegModeCount, r));
  w.u16(static_cast<uint16_t>(quantise_field(leg.gait_phase, kGaitPhaseSpec, r)));
  w.u16(clamp_u16_field(leg.time_to_liftoff_ms, kTimeMsSpec, r));
  w.u16(clamp_u16_field(leg.time_to_touchdown_ms, kTimeMsSpec, r));
  w.u16(clamp_u16_field(leg.swing_duration_ms, kTimeMsSpec, r));
  w.i16(quantise_field(leg.foothold_x_m, kFootholdSpec, r));
  w.i16(quantise_field(leg.foothold_y_m, kFootholdSpec, r));
  w.i16(quantise_field(leg.foothold_z_m, kFootholdSpec, r));
  w.u16(static_cast<uint16_t>(quantise_field(leg.clearance_m, kClearanceSpec, r)));
  for (const JointCommandWire& j : leg.joints) {
    w.i16(quantise_field(j.q_des_rad, kJointQDesSpec, r));
    w.i16(quantise_field(j.qd_des_radps, kJointQdDesSpec, r));
    w.u16(static_cast<uint16_t>(quantise_field(j.kp_Nmprad, kJointKpSpec, r)));
    w.u16(static_cast<uint16_t>(quantise_field(j.kd_Nmsprad, kJointKdSpec, r)));
    w.i16(quantise_field(j.tau_ff_Nm, kJointTauFfSpec, r));
  }
}

// Unused slots are written as zeros so that equal commands give equal bytes.
void write_param_slots(ByteWriter& w, const PlannerCommand& c, uint8_t used, EncodeResult& r) {
  for (uint8_t k = 0; k < static_cast<uint8_t>(kMaxParamUpdates); ++k) {
    if (k >= used) {
      w.u8(0);
      w.i32(0);
      continue;
    }
    w.u8(enum_field(static_cast<uint8_t>(c.params[k].id), kParamIdCount, r));
    w.i32(clamp_field(c.params[k].value_micro, kParamValueSpec, r));
  }
}

uint8_t used_param_slots(const PlannerCommand& c, EncodeResult& r) {
  if (c.param_count <= kMaxParamUpdates) return c.param_count;
  r.clamped_fields = saturating_increment(r.clamped_fields);
  return static_cast<uint8_t>(kMaxParamUpdates);
}

uint8_t leg_status_flags(const LegStatus& leg) {
  return static_cast<uint8_t>(flag_bit(leg.stuck, kLegFlagStuck) | flag_bit(leg.entrapped, kLegFlagEntrapped) |
                              flag_bit(leg.touchdown_late, kLegFlagTouchdownLate));
}

uint32_t fault_field(uint32_t faults, EncodeResult& r) {
  if ((faults & ~kFaultMask) == 0u) return faults;
  r.invalid_fields = saturating_increment(r.invalid_fields);
  return faults & kFaultMask;
}

// ---- Decoding one field: read, then range-check -----------------------------

// Collects range failures across a payload so parsing stays straight-line.
struct FieldCheck {
  bool ok = true;
  void require(bool condition) { ok = ok && condition; }
};

float read_fixed_u16(ByteReader& r, const FieldSpec& spec, FieldCheck& check) {
  const int32_t raw = r.u16();
  check.require(raw_in_range(raw, spec));
  return dequantise(raw, spec);
}

float read_fixed_i16(ByteReader& r, const FieldSpec& spec, FieldCheck& check) {
  const int32_t raw = r.i16();
  check.require(raw_in_range(raw, spec));
  return dequantise(raw, spec);
}

uint16_t read_ms(ByteReader& r, FieldCheck& check) {
  const uint16_t raw = r.u16();
  check.require(raw_in_range(raw, kTimeMsSpec));
  return raw;
}

// Returns the raw value only when it names a member; the cast is then safe.
uint8_t read_enum(ByteReader& r, uint8_t count, FieldCheck& check) {
  const uint8_t raw = r.u8();
  check.require(raw < count);
  return raw < count ? raw : static_cast<uint8_t>(0u);
}

void read_leg_command(ByteReader& r, LegCommand& leg, FieldCheck& check) {
  leg.mode = static_cast<LegMode>(read_enum(r, kLegModeCount, check));
  leg.gait_phase = read_fixed_u16(r, kGaitPhaseSpec, check);
  leg.time_to_liftoff_ms = read_ms(r, check);
  leg.time_to_touchdown_ms = read_ms(r, check);
  leg.swing_duration_ms = read_ms(r, check);
  leg.foothold_x_m = read_fixed_i16(r, kFootholdSpec, check);
  leg.foothold_y_m = read_fixed_i16(r, kFootholdSpec, check);
  leg.foothold_z_m = read_fixed_i16(r, kFootholdSpec, check);
  leg.clearance_m = read_fixed_u16(r, kClearanceSpec, check);
  for (JointCommandWire& j : leg.joints) {
    j.q_des_rad = read_fixed_i16(r, kJointQDesSpec, check);
    j.qd_des_radps = read_fixed_i16(r, kJointQdDesSpec, check);
    j.kp_Nmprad = read_fixed_u16(r, kJointKpSpec, check);
    j.kd_Nmsprad = read_fixed_u16(r, kJointKdSpec, check);
    j.tau_ff_Nm = read_fixed_i16(r, kJointTauFfSpec, check);
  }
}

void read_joint_state(ByteReader& r, JointState& j, FieldCheck& check) {
  j.q_rad = read_fixed_i16(r, kJointQSpec, check);
  j.qd_radps = read_fixed_i16(r, kJointQdSpec, check);
  j.tau_Nm = read_fixed_i16(r, kJointTauSpec, check);
}

// Slots past param_count are not interpreted (the sender writes zeros). The
// value is the wire count itself: copied, never converted through a float.
void read_param_slots(ByteReader& r, PlannerCommand& c, FieldCheck& check) {
  for (int k = 0; k < kMaxParamUpdates; ++k) {
    const bool used = k < static_cast<int>(c.param_count);
    const uint8_t id = r.u8();
    const int32_t raw = r.i32();
    if (!used) {
      c.params[k] = ParamUpdate{ParamId::kNone, 0};
      continue;
    }
    check.require(id < kParamIdCount && raw_in_range(raw, kParamValueSpec));
    c.params[k].id = id < kParamIdCount ? static_cast<ParamId>(id) : ParamId::kNone;
    c.params[k].value_micro = raw_in_range(raw, kParamValueSpec) ? raw : 0;
  }
}

void read_leg_status(ByteReader& r, LegStatus& leg, FieldCheck& check) {
  const uint8_t flags = r.u8();
  check.require((flags & kLegFlagsReserved) == 0u);
  leg.stuck = (flags & kLegFlagStuck) != 0u;
  leg.entrapped = (flags & kLegFlagEntrapped) != 0u;
  leg.touchdown_late = (flags & kLegFlagTouchdownLate) != 0u;
  leg.reaction = read_enum(r, kReactionStateCount, check);
  leg.consecutive_stuck_swings = r.u8();
}

// ---- Frames -----------------------------------------------------------------

template <typename Message>
EncodeResult encode_frame_impl(const Message& msg, const TxHeader& header, uint8_t* out, std::size_t out_capacity) {
  EncodeResult report{0u, 0u, 0u, 0u};
  constexpr std::size_t payload_size = MessageTraits<Message>::kPayloadSize;
  constexpr std::size_t raw_size = kHeaderSize + payload_size + kCrcSize;
  if (out == nullptr || out_capacity < cobs_max_encoded_size(raw_size) + 1u) return report;

  uint8_t raw[kMaxRawFrameSize] = {};
  ByteWriter w(raw, sizeof raw);
  w.u8(kProtocolVersion);
  w.u8(header.restart ? kFlagRestart : static_cast<uint8_t>(0u));
  w.u16(header.sequence);
  w.u8(static_cast<uint8_t>(MessageTraits<Message>::kType));
  w.u16(static_cast<uint16_t>(payload_size));
  if (serialise_payload(msg, raw + kHeaderSize, payload_size, report) != payload_size) {
    report.length = 0;
    return report;
  }
  ByteWriter crc_writer(raw + kHeaderSize + payload_size, kCrcSize);
  crc_writer.u32(crc32(raw, kHeaderSize + payload_size));

  const CobsResult c = cobs_encode(raw, raw_size, out, out_capacity - 1u);
  if (c.status != CobsStatus::kOk) {
    report.length = 0;
    return report;
  }
  out[c.length] = 0u;  // the delimiter
  report.length = c.length + 1u;
  return report;
}

}  // namespace

PlannerCommand damped_hold_command() {
  PlannerCommand c{};
  c.mode = BoardMode::kDampedHold;
  c.strategy = 0;  // ours
  for (LegCommand& leg : c.legs) leg.mode = LegMode::kDampedHold;
  c.param_count = 0;
  return c;
}

std::size_t serialise_payload(const PlannerCommand& msg, uint8_t* out, std::size_t out_capacity, EncodeResult& report) {
  if (out == nullptr || out_capacity < kCommandPayloadSize) return 0;
  ByteWriter w(out, out_capacity);
  const uint8_t used = used_param_slots(msg, report);
  w.u8(enum_field(static_cast<uint8_t>(msg.mode), kBoardModeCount, report));
  w.u8(enum_field(msg.strategy, kStrategyCount, report));
  w.u8(static_cast<uint8_t>(flag_bit(msg.walk_backward, kCommandFlagWalkBackward) |
                            flag_bit(msg.level3_accepted, kCommandFlagLevel3Accepted)));
  w.u8(used);
  for (const LegCommand& leg : msg.legs) write_leg_command(w, leg, report);
  write_param_slots(w, msg, used, report);
  return !w.ok() ? 0u : w.position();
}

std::size_t serialise_payload(const BoardStatus& msg, uint8_t* out, std::size_t out_capacity, EncodeResult& report) {
  if (out == nullptr || out_capacity < kStatusPayloadSize) return 0;
  ByteWriter w(out, out_capacity);
  w.u8(enum_field(static_cast<uint8_t>(msg.mode), kBoardModeCount, report));
  w.u32(fault_field(msg.faults, report));
  for (const auto& leg : msg.joint_torque_est_Nm) {
    for (float r_Nm : leg) w.i16(quantise_field(r_Nm, kJointTorqueSpec, report));
  }
  for (const auto& leg : msg.joints) {
    for (const JointState& j : leg) {
      w.i16(quantise_field(j.q_rad, kJointQSpec, report));
      w.i16(quantise_field(j.qd_radps, kJointQdSpec, report));
      w.i16(quantise_field(j.tau_Nm, kJointTauSpec, report));
    }
  }
  for (const LegStatus& leg : msg.legs) {
    w.u8(leg_status_flags(leg));
    w.u8(enum_field(leg.reaction, kReactionStateCount, report));
    w.u8(leg.consecutive_stuck_swings);
  }
  w.u32(msg.loop.overruns);
  w.u16(clamp_u16_field(msg.loop.worst_tick_us, kWorstTickSpec, report));
  w.u32(msg.loop.tick_counter);
  w.u16(msg.last_command_seq);
  w.u16(msg.rx_rejected_frames);
  return !w.ok() ? 0u : w.position();
}

bool parse_payload(const uint8_t* payload, std::size_t length, PlannerCommand& msg) {
  if (payload == nullptr || length != kCommandPayloadSize) return false;
  ByteReader r(payload, length);
  FieldCheck check;
  msg.mode = static_cast<BoardMode>(read_enum(r, kBoardModeCount, check));
  msg.strategy = read_enum(r, kStrategyCount, check);
  const uint8_t flags = r.u8();
  check.require((flags & kCommandFlagsReserved) == 0u);
  msg.walk_backward = (flags & kCommandFlagWalkBackward) != 0u;
  msg.level3_accepted = (flags & kCommandFlagLevel3Accepted) != 0u;
  const uint8_t count = r.u8();
  check.require(count <= kMaxParamUpdates);
  msg.param_count = count <= kMaxParamUpdates ? count : static_cast<uint8_t>(0u);
  for (LegCommand& leg : msg.legs) read_leg_command(r, leg, check);
  read_param_slots(r, msg, check);
  return check.ok && r.ok() && r.position() == length;  // every byte read: the layout adds up
}

bool parse_payload(const uint8_t* payload, std::size_t length, BoardStatus& msg) {
  if (payload == nullptr || length != kStatusPayloadSize) return false;
  ByteReader r(payload, length);
  FieldCheck check;
  msg.mode = static_cast<BoardMode>(read_enum(r, kBoardModeCount, check));
  msg.faults = r.u32();
  check.require((msg.faults & ~kFaultMask) == 0u);
  for (auto& leg : msg.joint_torque_est_Nm) {
    for (float& r_Nm : leg) r_Nm = read_fixed_i16(r, kJointTorqueSpec, check);
  }
  for (auto& leg : msg.joints) {
    for (JointState& j : leg) read_joint_state(r, j, check);
  }
  for (LegStatus& leg : msg.legs) read_leg_status(r, leg, check);
  msg.loop.overruns = r.u32();
  msg.loop.worst_tick_us = r.u16();
  msg.loop.tick_counter = r.u32();
  msg.last_command_seq = r.u16();
  msg.rx_rejected_frames = r.u16();
  return check.ok && r.ok() && r.position() == length;
}

EncodeResult encode_frame(const PlannerCommand& msg, const TxHeader& header, uint8_t* out, std::size_t out_capacity) {
  return encode_frame_impl(msg, header, out, out_capacity);
}

EncodeResult encode_frame(const BoardStatus& msg, const TxHeader& header, uint8_t* out, std::size_t out_capacity) {
  return encode_frame_impl(msg, header, out, out_capacity);
}

// ---- Statistics ---------------------------------------------------------------

uint32_t LinkStats::count(RxStatus reason) const {
  switch (reason) {
    case RxStatus::kPending: return 0;
    case RxStatus::kAccepted: return frames_accepted;
    case RxStatus::kBadCobs: return bad_cobs;
    case RxStatus::kBadCrc: return bad_crc;
    case RxStatus::kWrongLength: return wrong_length;
    case RxStatus::kWrongVersion: return wrong_version;
    case RxStatus::kUnknownType: return unknown_type;
    case RxStatus::kDuplicateSeq: return duplicate_seq;
    case RxStatus::kStaleSeq: return stale_seq;
    case RxStatus::kFieldOutOfRange: return field_out_of_range;
    case RxStatus::kOverlongFrame: return overlong_frame;
  }
  return 0;
}

uint32_t LinkStats::rejected_total() const {
  // Summed in 64 bits and saturated: each counter may itself be saturated.
  const uint64_t sum = static_cast<uint64_t>(bad_cobs) + bad_crc + wrong_length + wrong_version + unknown_type +
                       duplicate_seq + stale_seq + field_out_of_range + overlong_frame;
  return sum > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<uint32_t>(sum);
}

namespace {

uint32_t* counter_for(LinkStats& s, RxStatus reason) {
  switch (reason) {
    case RxStatus::kAccepted: return &s.frames_accepted;
    case RxStatus::kBadCobs: return &s.bad_cobs;
    case RxStatus::kBadCrc: return &s.bad_crc;
    case RxStatus::kWrongLength: return &s.wrong_length;
    case RxStatus::kWrongVersion: return &s.wrong_version;
    case RxStatus::kUnknownType: return &s.unknown_type;
    case RxStatus::kDuplicateSeq: return &s.duplicate_seq;
    case RxStatus::kStaleSeq: return &s.stale_seq;
    case RxStatus::kFieldOutOfRange: return &s.field_out_of_range;
    case RxStatus::kOverlongFrame: return &s.overlong_frame;
    case RxStatus::kPending: return nullptr;
  }
  return nullptr;
}

}  // namespace

// ---- Sequence -----------------------------------------------------------------

RxStatus SequenceTracker::check(uint16_t sequence, bool restart) const {
  if (!synced_) return RxStatus::kAccepted;
  // Unsigned 16-bit difference: 65535 -> 0 is one ahead.
  const uint16_t ahead = static_cast<uint16_t>(sequence - last_);
  // A duplicate stays a duplicate even with RESTART set, so a sender stuck
  // re-sending its first frame cannot hold the link open either.
  if (ahead == 0u) return RxStatus::kDuplicateSeq;
  if (restart) return RxStatus::kAccepted;
  const uint16_t window = widened_ ? kSeqResyncWindow : kSeqWindow;
  if (ahead <= window) return RxStatus::kAccepted;
  return RxStatus::kStaleSeq;
}

void SequenceTracker::commit(uint16_t sequence) {
  last_ = sequence;
  synced_ = true;
  widened_ = false;
}

// ---- Decoder ------------------------------------------------------------------

template <typename Message> RxStatus LinkDecoder<Message>::record(RxStatus status) {
  uint32_t* c = counter_for(stats_, status);
  if (c != nullptr) bump(*c);
  return status;
}

template <typename Message> void LinkDecoder<Message>::note_overlong_frame() { record(RxStatus::kOverlongFrame); }

template <typename Message> void LinkDecoder<Message>::note_timeout() {
  bump(stats_.timeouts);
  resync();
}

// Checks run from the outside in, and the first failure names the frame's
// counter: framing, then integrity (CRC, so line noise counts as bad CRC and
// not as a wrong field), then the header, then sequence, then the payload.
template <typename Message> RxStatus LinkDecoder<Message>::decode(const uint8_t* encoded, std::size_t length) {
  uint8_t raw[kMaxRawFrameSize];
  const CobsResult c = cobs_decode(encoded, length, raw, sizeof raw);
  if (c.status == CobsStatus::kOutputTooSmall) return record(RxStatus::kWrongLength);
  if (c.status != CobsStatus::kOk) return record(RxStatus::kBadCobs);
  const std::size_t n = c.length;
  if (n < kHeaderSize + kCrcSize) return record(RxStatus::kWrongLength);

  const std::size_t covered = n - kCrcSize;
  if (crc32(raw, covered) != get_u32(raw + covered)) return record(RxStatus::kBadCrc);
  if (raw[0] != kProtocolVersion) return record(RxStatus::kWrongVersion);
  const std::size_t payload_length = get_u16(raw + 5);
  if (payload_length != covered - kHeaderSize) return record(RxStatus::kWrongLength);
  if (raw[4] != static_cast<uint8_t>(MessageTraits<Message>::kType)) return record(RxStatus::kUnknownType);
  if (payload_length != MessageTraits<Message>::kPayloadSize) return record(RxStatus::kWrongLength);

  const uint8_t flags = raw[1];
  if ((flags & kFlagsReserved) != 0u) return record(RxStatus::kFieldOutOfRange);
  const bool restart = (flags & kFlagRestart) != 0u;
  const uint16_t sequence = get_u16(raw + 2);
  const RxStatus seq_status = sequence_.check(sequence, restart);
  if (seq_status != RxStatus::kAccepted) return record(seq_status);

  Message scratch{};
  if (!parse_payload(raw + kHeaderSize, payload_length, scratch)) return record(RxStatus::kFieldOutOfRange);

  // Only a fully valid frame moves the sequence and replaces the command.
  sequence_.commit(sequence);
  last_good_ = scratch;
  has_message_ = true;
  if (restart) bump(stats_.restarts);
  return record(RxStatus::kAccepted);
}

template class LinkDecoder<PlannerCommand>;
template class LinkDecoder<BoardStatus>;

// ---- Transmitter --------------------------------------------------------------

void LinkTransmitter::after_send(const EncodeResult& r) {
  if (r.length == 0u) return;  // nothing went out: reuse the number
  next_sequence_ = static_cast<uint16_t>(next_sequence_ + 1u);
  restart_pending_ = false;
}

EncodeResult LinkTransmitter::send(const PlannerCommand& msg, uint8_t* out, std::size_t out_capacity) {
  const EncodeResult r = encode_frame(msg, next_header(), out, out_capacity);
  after_send(r);
  return r;
}

EncodeResult LinkTransmitter::send(const BoardStatus& msg, uint8_t* out, std::size_t out_capacity) {
  const EncodeResult r = encode_frame(msg, next_header(), out, out_capacity);
  after_send(r);
  return r;
}

}  // namespace link
}  // namespace untangle
