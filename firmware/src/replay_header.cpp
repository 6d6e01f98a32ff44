// Replay file codec, header part (firmware/REPLAY_FORMAT.md, "Header"):
// encode, peek and decode of the header, through the bounds-checked cursor of
// replay_internal.hpp: a short buffer is an error status, never an overrun.
#include "replay_internal.hpp"

#include <cstring>

namespace untangle {
namespace replay {

using namespace detail;

const char* to_string(ReplayStatus s) {
  switch (s) {
    case ReplayStatus::kOk: return "ok";
    case ReplayStatus::kBufferTooSmall: return "buffer too small";
    case ReplayStatus::kTruncated: return "truncated";
    case ReplayStatus::kBadMagic: return "bad magic";
    case ReplayStatus::kBadVersion: return "bad version";
    case ReplayStatus::kBadSize: return "bad size";
    case ReplayStatus::kBadCrc: return "bad crc";
    case ReplayStatus::kBadField: return "bad field";
    case ReplayStatus::kShapeMismatch: return "shape mismatch";
    case ReplayStatus::kConfigRejected: return "config rejected";
  }
  return "?";
}

ReplayStatus encode_header(const ReplayHeader& h, uint8_t* out, std::size_t capacity, std::size_t& written) {
  written = 0;
  if (!header_fields_valid(h)) return ReplayStatus::kBadField;
  const bool explicit_legs = h.leg_params == LegParamsSource::kExplicit;
  const std::size_t size = header_size(h.legs, h.dof, explicit_legs);
  if (out == nullptr || capacity < size) return ReplayStatus::kBufferTooSmall;
  Writer w(out, capacity);
  w.u32(kMagic);
  w.u16(kVersion);
  w.u16(static_cast<uint16_t>(size));
  w.u8(static_cast<uint8_t>(h.model));
  w.u8(h.legs);
  w.u8(h.dof);
  w.u8(static_cast<uint8_t>(h.leg_params));
  w.u32(h.tick_rate_hz);
  w.u32(h.tick_count);
  w.u8(static_cast<uint8_t>(static_cast<int8_t>(h.travel)));
  uint8_t flags = 0;
  if (h.observer.friction_compensation) flags = static_cast<uint8_t>(flags | kHeaderFlagFriction);
  if (h.detector.free_on_knee_only) flags = static_cast<uint8_t>(flags | kHeaderFlagFreeOnKneeOnly);
  w.u8(flags);
  w.u8(static_cast<uint8_t>(h.observer.discretisation));
  w.u8(static_cast<uint8_t>(h.observer.reset_mode));
  w.u8(static_cast<uint8_t>(h.observer.torque_sampling));
  w.u8(static_cast<uint8_t>(h.strategy));
  w.u8(h.reaction.entrapped_after);
  w.u8(h.reaction.plus_parts);
  w.u32(h.link_timeout_ticks);
  w.f32(h.observer.period_s);
  w.f32(h.observer.reset_window_s);
  w.f32(h.observer.position_margin_rad);
  w.f32(h.observer.velocity_bound_factor);
  w.f32(h.observer.torque_bound_factor);
  w.f32(h.detector.tau_contact_start_Nm);
  w.f32(h.detector.tau_contact_end_Nm);
  w.f32(h.detector.t_up_s);
  w.f32(h.detector.period_s);
  for_each_reaction_param(h.reaction, [&w](float v) { w.f32(v); });
  for (int j = 0; j < h.dof; ++j) w.f32(h.observer.gain_per_s[j]);
  for (int i = 0; i < h.legs; ++i) {
    for (int j = 0; j < h.dof; ++j) {
      const JointSensorConfig<float>& s = h.sensors[i][j];
      w.i32(s.counts_per_rev);
      w.f32(s.zero_offset_rad);
      w.f32(s.current_lsb_A);
      w.f32(s.torque_constant_NmpA);
      w.f32(s.period_s);
      w.f32(s.max_speed_radps);
      w.i16(s.current_rail_counts);
    }
  }
  if (explicit_legs)
    for (int i = 0; i < h.legs; ++i) for_each_leg_param(h.legs_params[i], h.dof, [&w](float v) { w.f32(v); });
  w.crc();
  if (!w.ok() || w.pos() != size) return ReplayStatus::kBufferTooSmall;
  written = size;
  return ReplayStatus::kOk;
}

ReplayStatus peek_header_size(const uint8_t* in, std::size_t length, std::size_t& size) {
  size = 0;
  if (in == nullptr || length < 8) return ReplayStatus::kTruncated;
  Reader r(in, length);
  if (r.u32() != kMagic) return ReplayStatus::kBadMagic;
  if (r.u16() != kVersion) return ReplayStatus::kBadVersion;
  const std::size_t s = r.u16();
  if (s < header_size(1, 1, false) || s > kMaxHeaderSize) return ReplayStatus::kBadSize;
  size = s;
  return ReplayStatus::kOk;
}

ReplayStatus decode_header(const uint8_t* in, std::size_t length, ReplayHeader& h, std::size_t& consumed) {
  consumed = 0;
  std::size_t size = 0;
  const ReplayStatus ps = peek_header_size(in, length, size);
  if (ps != ReplayStatus::kOk) return ps;
  if (length < size) return ReplayStatus::kTruncated;
  // The CRC first: a corrupt header is reported as such, not as a bad field.
  Reader crc_reader(in + size - kCrcSize, kCrcSize);
  if (crc_reader.u32() != link::crc32(in, size - kCrcSize)) return ReplayStatus::kBadCrc;
  Reader r(in, size - kCrcSize);
  r.u32();
  r.u16();
  r.u16();
  ReplayHeader out{};
  for (auto& lp : out.legs_params) for_each_leg_param(lp, kMaxDof, [](float& v) { v = 0.0f; });
  const uint8_t model = r.u8();
  out.legs = r.u8();
  out.dof = r.u8();
  const uint8_t source = r.u8();
  if (model > 1 || out.legs < 1 || out.legs > kMaxLegs || out.dof < 1 || out.dof > kMaxDof || source < 1 || source > 2)
    return ReplayStatus::kBadField;
  out.model = static_cast<ModelKind>(model);
  out.leg_params = static_cast<LegParamsSource>(source);
  const bool explicit_legs = out.leg_params == LegParamsSource::kExplicit;
  if (size != header_size(out.legs, out.dof, explicit_legs)) return ReplayStatus::kBadSize;
  out.tick_rate_hz = r.u32();
  out.tick_count = r.u32();
  const int8_t travel = static_cast<int8_t>(r.u8());
  out.travel = travel >= 0 ? TravelDirection::kForward : TravelDirection::kBackward;
  const uint8_t flags = r.u8();
  const uint8_t disc = r.u8();
  const uint8_t reset = r.u8();
  const uint8_t sampling = r.u8();
  const uint8_t strategy = r.u8();
  out.reaction.entrapped_after = r.u8();
  out.reaction.plus_parts = r.u8();
  if ((travel != 1 && travel != -1) || (flags & ~(kHeaderFlagFriction | kHeaderFlagFreeOnKneeOnly)) != 0 || disc > 2 ||
      reset > 1 || sampling > 1 || strategy > kMaxStrategy)
    return ReplayStatus::kBadField;
  out.strategy = static_cast<SwingStrategy>(strategy);
  out.observer.friction_compensation = (flags & kHeaderFlagFriction) != 0;
  out.detector.free_on_knee_only = (flags & kHeaderFlagFreeOnKneeOnly) != 0;
  out.observer.discretisation = static_cast<Discretisation>(disc);
  out.observer.reset_mode = static_cast<ResetMode>(reset);
  out.observer.torque_sampling = static_cast<TorqueSampling>(sampling);
  out.link_timeout_ticks = r.u32();
  out.observer.period_s = r.f32();
  out.observer.reset_window_s = r.f32();
  out.observer.position_margin_rad = r.f32();
  out.observer.velocity_bound_factor = r.f32();
  out.observer.torque_bound_factor = r.f32();
  out.detector.tau_contact_start_Nm = r.f32();
  out.detector.tau_contact_end_Nm = r.f32();
  out.detector.t_up_s = r.f32();
  out.detector.period_s = r.f32();
  for_each_reaction_param(out.reaction, [&r](float& v) { v = r.f32(); });
  for (int j = 0; j < out.dof; ++j) out.observer.gain_per_s[j] = r.f32();
  for (int i = 0; i < out.legs; ++i) {
    for (int j = 0; j < out.dof; ++j) {
      JointSensorConfig<float>& s = out.sensors[i][j];
      s.counts_per_rev = r.i32();
      s.zero_offset_rad = r.f32();
      s.current_lsb_A = r.f32();
      s.torque_constant_NmpA = r.f32();
      s.period_s = r.f32();
      s.max_speed_radps = r.f32();
      s.current_rail_counts = r.i16();
    }
  }
  if (explicit_legs)
    for (int i = 0; i < out.legs; ++i) for_each_leg_param(out.legs_params[i], out.dof, [&r](float& v) { v = r.f32(); });
  if (!r.ok() || r.pos() != size - kCrcSize) return ReplayStatus::kBadSize;
  if (!header_fields_valid(out)) return ReplayStatus::kBadField;
  h = out;
  consumed = size;
  return ReplayStatus::kOk;
}
}  // namespace replay
}  // namespace untangle
