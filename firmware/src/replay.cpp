// Replay file codec (firmware/REPLAY_FORMAT.md). Byte-by-byte little-endian
// access through a bounds-checked cursor: a short buffer is an error status,
// never an overrun.
#include "firmware/replay.hpp"

#include "hal/byte_stream.hpp"

#include <cstring>

#include "hal/link/crc32.hpp"
#include "firmware/board_config_cast.hpp"
#include "leg_model/fixed_point.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"

namespace untangle {
namespace replay {
namespace {

using bytes::bits_float;
using bytes::float_bits;

/// The shared little-endian writer plus the record's closing CRC-32.
class Writer : public bytes::ByteWriter {
 public:
  using ByteWriter::ByteWriter;
  void bytes(const uint8_t* p, std::size_t n) { raw(p, n); }
  /// CRC-32 of everything written so far, appended.
  void crc() {
    if (!ok()) return;
    u32(link::crc32(data(), position()));
  }
  std::size_t pos() const { return position(); }
};

class Reader : public bytes::ByteReader {
 public:
  using ByteReader::ByteReader;
  std::size_t pos() const { return position(); }
};

constexpr uint8_t kHeaderFlagFriction = 0x01u;
constexpr uint8_t kHeaderFlagFreeOnKneeOnly = 0x02u;
constexpr uint8_t kLegFlagInSwing = 0x01u;
constexpr uint8_t kLegFlagStuck = 0x02u;
constexpr uint8_t kBoardFlagLinkTimedOut = 0x01u;
constexpr uint8_t kReactionFlagOverrides = 0x01u;
constexpr uint8_t kReactionFlagEntrapped = 0x02u;
constexpr uint8_t kMaxStrategy = static_cast<uint8_t>(SwingStrategy::kAlwaysRetract);
constexpr uint8_t kMaxReactionState = static_cast<uint8_t>(ReactionState::kExtendDescend);

/// The reaction parameters in their file order (REPLAY_FORMAT.md, offsets 68..120).
template <typename P, typename F> void for_each_reaction_param(P& p, F&& f) {
  f(p.retract_vel_radps);
  f(p.tau_push_Nm);
  f(p.min_switch_s);
  f(p.t_down_s);
  f(p.retract_kd_Nms);
  f(p.extend_kp_Nm);
  f(p.extend_kd_Nms);
  f(p.soft_stop_kp_Nm);
  f(p.hip_soft_stop_rad);
  f(p.knee_soft_stop_rad);
  f(p.advance_share);
  f(p.over_foothold_m);
  f(p.reach_margin);
  f(p.period_s);
}

bool dof_matches(ModelKind m, int dof) {
  return (m == ModelKind::kPlanar && dof == 2) || (m == ModelKind::kSpirit3 && dof == 3);
}

bool header_fields_valid(const ReplayHeader& h) {
  if (h.legs < 1 || h.legs > kMaxLegs || h.dof < 1 || h.dof > kMaxDof) return false;
  if (h.model != ModelKind::kPlanar && h.model != ModelKind::kSpirit3) return false;
  if (!dof_matches(h.model, h.dof)) return false;
  if (h.leg_params != LegParamsSource::kSpirit40DefaultsPerCorner && h.leg_params != LegParamsSource::kExplicit)
    return false;
  if (h.travel != TravelDirection::kForward && h.travel != TravelDirection::kBackward) return false;
  if (static_cast<uint8_t>(h.observer.discretisation) > 2 || static_cast<uint8_t>(h.observer.reset_mode) > 1 ||
      static_cast<uint8_t>(h.observer.torque_sampling) > 1 || static_cast<uint8_t>(h.strategy) > kMaxStrategy)
    return false;
  return true;
}

/// One leg's parameters in file order (REPLAY_FORMAT.md, "Leg parameters"):
/// per joint 16 values, per link 7, then 9 for the leg. `f` takes a float
/// (encode) or float& (decode).
template <typename P, typename F> void for_each_leg_param(P& p, int dof, F&& f) {
  for (int j = 0; j < dof; ++j) {
    auto& jp = p.joints[j];
    for (int k = 0; k < 3; ++k) f(jp.axis(k));
    for (int k = 0; k < 3; ++k) f(jp.origin_m(k));
    f(jp.rotor_inertia_kgm2);
    f(jp.coulomb_friction_Nm);
    f(jp.viscous_friction_Nms);
    f(jp.q_min_rad);
    f(jp.q_max_rad);
    f(jp.qd_max_radps);
    f(jp.tau_max_Nm);
    f(jp.gear_ratio);
    f(jp.torque_constant_NmpA);
    f(jp.winding_resistance_ohm);
  }
  for (int j = 0; j < dof; ++j) {
    auto& lp = p.links[j];
    f(lp.mass_kg);
    for (int k = 0; k < 3; ++k) f(lp.com_m(k));
    for (int k = 0; k < 3; ++k) f(lp.inertia_diag_kgm2(k));
  }
  for (int k = 0; k < 3; ++k) f(p.foot_m(k));
  f(p.foot_radius_m);
  f(p.shin_radius_m);
  for (int k = 0; k < 3; ++k) f(p.gravity_mps2(k));
  f(p.friction_smoothing_radps);
}

}  // namespace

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

const char* to_string(OutputField f) {
  switch (f) {
    case OutputField::kNone: return "none";
    case OutputField::kQ: return "q_rad";
    case OutputField::kQd: return "qd_radps";
    case OutputField::kTauMeasured: return "tau_measured_Nm";
    case OutputField::kResidual: return "residual_Nm";
    case OutputField::kOpposing: return "opposing_Nm";
    case OutputField::kInSwing: return "in_swing";
    case OutputField::kStuck: return "stuck";
    case OutputField::kSensorFaults: return "sensor_faults";
    case OutputField::kObserverFaults: return "observer_faults";
    case OutputField::kLinkTimedOut: return "link_timed_out";
    case OutputField::kCommand: return "command";
    case OutputField::kReactionState: return "reaction_state";
    case OutputField::kOverridesNominal: return "overrides_nominal";
    case OutputField::kEntrapped: return "entrapped";
    case OutputField::kReactionFaults: return "reaction_faults";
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
  w.u8(0);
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
  const uint8_t reserved8 = r.u8();
  if ((travel != 1 && travel != -1) || (flags & ~(kHeaderFlagFriction | kHeaderFlagFreeOnKneeOnly)) != 0 ||
      disc > 2 || reset > 1 || sampling > 1 || strategy > kMaxStrategy || reserved8 != 0)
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

ReplayStatus peek_record_size(const uint8_t* in, std::size_t length, std::size_t& size) {
  size = 0;
  if (in == nullptr || length < 2) return ReplayStatus::kTruncated;
  Reader r(in, 2);
  const std::size_t s = r.u16();
  if (s < record_size(1, 1, 0) || s > kMaxRecordSize) return ReplayStatus::kBadSize;
  size = s;
  return ReplayStatus::kOk;
}

template <int NLegs, int Dof>
ReplayStatus encode_tick(const BoardTickInput<NLegs, Dof>& in, const BoardTickOutput<float, NLegs, Dof>& out,
                         uint8_t* buf, std::size_t capacity, std::size_t& written) {
  static_assert(NLegs >= 1 && NLegs <= kMaxLegs && Dof >= 1 && Dof <= kMaxDof, "replay shape");
  written = 0;
  if (in.planner_byte_count > kMaxPlannerBytesPerTick) return ReplayStatus::kBadField;
  const std::size_t size = record_size(NLegs, Dof, in.planner_byte_count);
  if (buf == nullptr || capacity < size) return ReplayStatus::kBufferTooSmall;
  Writer w(buf, capacity);
  w.u16(static_cast<uint16_t>(size));
  w.u32(in.tick);
  for (int i = 0; i < NLegs; ++i) {
    for (int j = 0; j < Dof; ++j) {
      w.i32(in.joints[i][j].encoder_counts);
      w.i16(in.joints[i][j].current_counts);
      w.u32(in.joints[i][j].sample_tick);
    }
  }
  w.u16(in.planner_byte_count);
  w.bytes(in.planner_bytes, in.planner_byte_count);
  const float(*const arrays[5])[Dof] = {out.q_rad, out.qd_radps, out.tau_measured_Nm, out.residual_Nm,
                                        out.opposing_Nm};
  for (const auto* a : arrays)
    for (int i = 0; i < NLegs; ++i)
      for (int j = 0; j < Dof; ++j) w.f32(a[i][j]);
  for (int i = 0; i < NLegs; ++i) {
    uint8_t f = 0;
    if (out.in_swing[i]) f = static_cast<uint8_t>(f | kLegFlagInSwing);
    if (out.stuck[i]) f = static_cast<uint8_t>(f | kLegFlagStuck);
    w.u8(f);
  }
  for (int i = 0; i < NLegs; ++i) w.u8(out.sensor_faults[i]);
  for (int i = 0; i < NLegs; ++i) w.u8(out.observer_faults[i]);
  w.u8(out.link_timed_out ? kBoardFlagLinkTimedOut : uint8_t{0});
  for (int i = 0; i < NLegs; ++i) {
    for (int j = 0; j < Dof; ++j) {
      const JointTarget<float>& c = out.command[i][j];
      w.f32(c.q_des_rad);
      w.f32(c.qd_des_radps);
      w.f32(c.kp_Nmprad);
      w.f32(c.kd_Nmsprad);
      w.f32(c.tau_ff_Nm);
    }
  }
  for (int i = 0; i < NLegs; ++i) {
    uint8_t f = 0;
    if (out.overrides_nominal[i]) f = static_cast<uint8_t>(f | kReactionFlagOverrides);
    if (out.entrapped[i]) f = static_cast<uint8_t>(f | kReactionFlagEntrapped);
    w.u8(static_cast<uint8_t>(out.reaction_state[i]));
    w.u8(f);
    w.u8(out.reaction_faults[i]);
  }
  w.crc();
  if (!w.ok() || w.pos() != size) return ReplayStatus::kBufferTooSmall;
  written = size;
  return ReplayStatus::kOk;
}

template <int NLegs, int Dof>
ReplayStatus decode_tick(const uint8_t* buf, std::size_t length, BoardTickInput<NLegs, Dof>& in,
                         BoardTickOutput<float, NLegs, Dof>& out, std::size_t& consumed) {
  consumed = 0;
  std::size_t size = 0;
  const ReplayStatus ps = peek_record_size(buf, length, size);
  if (ps != ReplayStatus::kOk) return ps;
  if (length < size) return ReplayStatus::kTruncated;
  const std::size_t fixed = record_size(NLegs, Dof, 0);
  if (size < fixed || size - fixed > static_cast<std::size_t>(kMaxPlannerBytesPerTick))
    return ReplayStatus::kBadSize;
  Reader crc_reader(buf + size - kCrcSize, kCrcSize);
  if (crc_reader.u32() != link::crc32(buf, size - kCrcSize)) return ReplayStatus::kBadCrc;
  Reader r(buf, size - kCrcSize);
  r.u16();
  in.tick = r.u32();
  for (int i = 0; i < NLegs; ++i) {
    for (int j = 0; j < Dof; ++j) {
      in.joints[i][j].encoder_counts = r.i32();
      in.joints[i][j].current_counts = r.i16();
      in.joints[i][j].sample_tick = r.u32();
    }
  }
  const uint16_t n = r.u16();
  if (record_size(NLegs, Dof, n) != size) return ReplayStatus::kBadSize;
  in.planner_byte_count = n;
  for (int k = 0; k < kMaxPlannerBytesPerTick; ++k) in.planner_bytes[k] = k < n ? r.u8() : uint8_t{0};
  float(*const arrays[5])[Dof] = {out.q_rad, out.qd_radps, out.tau_measured_Nm, out.residual_Nm, out.opposing_Nm};
  for (auto* a : arrays)
    for (int i = 0; i < NLegs; ++i)
      for (int j = 0; j < Dof; ++j) a[i][j] = r.f32();
  bool fields_ok = true;
  for (int i = 0; i < NLegs; ++i) {
    const uint8_t f = r.u8();
    if ((f & ~(kLegFlagInSwing | kLegFlagStuck)) != 0) fields_ok = false;
    out.in_swing[i] = (f & kLegFlagInSwing) != 0;
    out.stuck[i] = (f & kLegFlagStuck) != 0;
  }
  for (int i = 0; i < NLegs; ++i) out.sensor_faults[i] = r.u8();
  for (int i = 0; i < NLegs; ++i) out.observer_faults[i] = r.u8();
  const uint8_t board = r.u8();
  if ((board & ~kBoardFlagLinkTimedOut) != 0) fields_ok = false;
  out.link_timed_out = (board & kBoardFlagLinkTimedOut) != 0;
  for (int i = 0; i < NLegs; ++i) {
    for (int j = 0; j < Dof; ++j) {
      JointTarget<float>& c = out.command[i][j];
      c.q_des_rad = r.f32();
      c.qd_des_radps = r.f32();
      c.kp_Nmprad = r.f32();
      c.kd_Nmsprad = r.f32();
      c.tau_ff_Nm = r.f32();
    }
  }
  for (int i = 0; i < NLegs; ++i) {
    const uint8_t state = r.u8();
    const uint8_t f = r.u8();
    out.reaction_faults[i] = r.u8();
    if (state > kMaxReactionState || (f & ~(kReactionFlagOverrides | kReactionFlagEntrapped)) != 0) fields_ok = false;
    out.reaction_state[i] = static_cast<ReactionState>(state <= kMaxReactionState ? state : 0);
    out.overrides_nominal[i] = (f & kReactionFlagOverrides) != 0;
    out.entrapped[i] = (f & kReactionFlagEntrapped) != 0;
  }
  if (!r.ok() || r.pos() != size - kCrcSize) return ReplayStatus::kBadSize;
  if (!fields_ok) return ReplayStatus::kBadField;
  consumed = size;
  return ReplayStatus::kOk;
}

template <int NLegs, int Dof>
OutputDiff compare_outputs(const BoardTickOutput<float, NLegs, Dof>& a, const BoardTickOutput<float, NLegs, Dof>& b) {
  OutputDiff d{0, OutputField::kNone, -1, -1};
  auto note = [&d](bool differs, OutputField f, int leg, int joint) {
    if (!differs) return;
    if (d.differing_fields < 0xFFFFu) ++d.differing_fields;
    if (d.first == OutputField::kNone) {
      d.first = f;
      d.leg = static_cast<int8_t>(leg);
      d.joint = static_cast<int8_t>(joint);
    }
  };
  const float(*const xa[5])[Dof] = {a.q_rad, a.qd_radps, a.tau_measured_Nm, a.residual_Nm, a.opposing_Nm};
  const float(*const xb[5])[Dof] = {b.q_rad, b.qd_radps, b.tau_measured_Nm, b.residual_Nm, b.opposing_Nm};
  const OutputField names[5] = {OutputField::kQ, OutputField::kQd, OutputField::kTauMeasured, OutputField::kResidual,
                                OutputField::kOpposing};
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < NLegs; ++i)
      for (int j = 0; j < Dof; ++j) note(float_bits(xa[k][i][j]) != float_bits(xb[k][i][j]), names[k], i, j);
  for (int i = 0; i < NLegs; ++i) note(a.in_swing[i] != b.in_swing[i], OutputField::kInSwing, i, -1);
  for (int i = 0; i < NLegs; ++i) note(a.stuck[i] != b.stuck[i], OutputField::kStuck, i, -1);
  for (int i = 0; i < NLegs; ++i) note(a.sensor_faults[i] != b.sensor_faults[i], OutputField::kSensorFaults, i, -1);
  for (int i = 0; i < NLegs; ++i)
    note(a.observer_faults[i] != b.observer_faults[i], OutputField::kObserverFaults, i, -1);
  note(a.link_timed_out != b.link_timed_out, OutputField::kLinkTimedOut, -1, -1);
  for (int i = 0; i < NLegs; ++i) {
    for (int j = 0; j < Dof; ++j) {
      const JointTarget<float>& x = a.command[i][j];
      const JointTarget<float>& y = b.command[i][j];
      note(float_bits(x.q_des_rad) != float_bits(y.q_des_rad) || float_bits(x.qd_des_radps) != float_bits(y.qd_des_radps) ||
               float_bits(x.kp_Nmprad) != float_bits(y.kp_Nmprad) || float_bits(x.kd_Nmsprad) != float_bits(y.kd_Nmsprad) ||
               float_bits(x.tau_ff_Nm) != float_bits(y.tau_ff_Nm),
           OutputField::kCommand, i, j);
    }
  }
  for (int i = 0; i < NLegs; ++i) note(a.reaction_state[i] != b.reaction_state[i], OutputField::kReactionState, i, -1);
  for (int i = 0; i < NLegs; ++i)
    note(a.overrides_nominal[i] != b.overrides_nominal[i], OutputField::kOverridesNominal, i, -1);
  for (int i = 0; i < NLegs; ++i) note(a.entrapped[i] != b.entrapped[i], OutputField::kEntrapped, i, -1);
  for (int i = 0; i < NLegs; ++i) note(a.reaction_faults[i] != b.reaction_faults[i], OutputField::kReactionFaults, i, -1);
  return d;
}

template <typename Model> constexpr ModelKind kind_of() {
  return Model::kDof == 2 ? ModelKind::kPlanar : ModelKind::kSpirit3;
}

/// The observer settings between the board's N-joint configuration and the
/// header's kMaxDof one; gains beyond the smaller count are 0.
template <int From, int To>
void copy_observer_config(const ObserverConfig<float, From>& from, ObserverConfig<float, To>& to) {
  to.period_s = from.period_s;
  for (int j = 0; j < To; ++j) to.gain_per_s[j] = j < From ? from.gain_per_s[j] : 0.0f;
  to.discretisation = from.discretisation;
  to.reset_mode = from.reset_mode;
  to.reset_window_s = from.reset_window_s;
  to.friction_compensation = from.friction_compensation;
  to.torque_sampling = from.torque_sampling;
  to.position_margin_rad = from.position_margin_rad;
  to.velocity_bound_factor = from.velocity_bound_factor;
  to.torque_bound_factor = from.torque_bound_factor;
}

template <typename Model, int NLegs>
ReplayHeader make_header(const BoardConfig<Model, NLegs>& cfg, uint32_t tick_rate_hz) {
  constexpr int kDof = Model::kDof;
  ReplayHeader h{};
  h.model = kind_of<Model>();
  h.legs = static_cast<uint8_t>(NLegs);
  h.dof = static_cast<uint8_t>(kDof);
  h.leg_params = LegParamsSource::kExplicit;
  for (int i = 0; i < NLegs; ++i) {
    LegParams<float, kMaxDof>& dst = h.legs_params[i];
    for_each_leg_param(dst, kMaxDof, [](float& v) { v = 0.0f; });  // Eigen members start uninitialised
    for (int j = 0; j < kDof; ++j) {
      dst.joints[j] = cfg.legs[i].joints[j];
      dst.links[j] = cfg.legs[i].links[j];
    }
    dst.foot_m = cfg.legs[i].foot_m;
    dst.foot_radius_m = cfg.legs[i].foot_radius_m;
    dst.shin_radius_m = cfg.legs[i].shin_radius_m;
    dst.gravity_mps2 = cfg.legs[i].gravity_mps2;
    dst.friction_smoothing_radps = cfg.legs[i].friction_smoothing_radps;
  }
  h.tick_rate_hz = tick_rate_hz;
  h.tick_count = 0;
  h.travel = cfg.travel;
  h.link_timeout_ticks = cfg.link_timeout_ticks;
  copy_observer_config(cfg.observer, h.observer);
  h.detector = cfg.detector;
  h.reaction = cfg.reaction;
  h.strategy = cfg.strategy;
  for (int i = 0; i < NLegs; ++i)
    for (int j = 0; j < kDof; ++j) h.sensors[i][j] = cfg.sensors[i][j];
  return h;
}

/// The configuration the header describes, in the core's scalar type: the
/// header's floats are cast (for the fixed-point core, through their bits,
/// with no float arithmetic) and the Spirit-40 defaults are formed in that
/// type, so a fixed-point image needs no float code to configure itself.
template <typename Model, int NLegs>
ReplayStatus make_board_config(const ReplayHeader& h, BoardConfig<Model, NLegs>& cfg) {
  using T = typename Model::Scalar;
  constexpr int kDof = Model::kDof;
  if (h.legs != NLegs || h.dof != kDof || h.model != kind_of<Model>()) return ReplayStatus::kShapeMismatch;
  for (int i = 0; i < NLegs; ++i) {
    if (h.leg_params == LegParamsSource::kExplicit) {
      const LegParams<float, kMaxDof>& src = h.legs_params[i];
      LegParams<float, kDof> leg;
      for (int j = 0; j < kDof; ++j) {
        leg.joints[j] = src.joints[j];
        leg.links[j] = src.links[j];
      }
      leg.foot_m = src.foot_m;
      leg.foot_radius_m = src.foot_radius_m;
      leg.shin_radius_m = src.shin_radius_m;
      leg.gravity_mps2 = src.gravity_mps2;
      leg.friction_smoothing_radps = src.friction_smoothing_radps;
      cfg.legs[i] = cast_leg_params<T>(leg);
    } else if (h.leg_params == LegParamsSource::kSpirit40DefaultsPerCorner) {
      const Corner corner = static_cast<Corner>(i);
      if constexpr (kDof == 2) {
        cfg.legs[i] = spirit40_planar_params<T>(corner);
      } else {
        cfg.legs[i] = spirit40_leg_params<T>(corner);
      }
    } else {
      return ReplayStatus::kBadField;
    }
  }
  ObserverConfig<float, kDof> observer;
  copy_observer_config(h.observer, observer);
  cfg.observer = cast_observer_config<T>(observer);
  cfg.detector = cast_detector_config<T>(h.detector);
  cfg.reaction = cast_reaction_params<T>(h.reaction);
  cfg.strategy = h.strategy;
  for (int i = 0; i < NLegs; ++i)
    for (int j = 0; j < kDof; ++j) cfg.sensors[i][j] = cast_sensor_config<T>(h.sensors[i][j]);
  cfg.travel = h.travel;
  cfg.link_timeout_ticks = h.link_timeout_ticks;
  return ReplayStatus::kOk;
}

// The shapes the library builds (firmware/src/board_core.cpp).
#define UNTANGLE_REPLAY_INSTANTIATE(MODEL, LEGS)                                                               \
  template ReplayStatus encode_tick<LEGS, MODEL::kDof>(const BoardTickInput<LEGS, MODEL::kDof>&,               \
                                                       const BoardTickOutput<float, LEGS, MODEL::kDof>&,       \
                                                       uint8_t*, std::size_t, std::size_t&);                   \
  template ReplayStatus decode_tick<LEGS, MODEL::kDof>(const uint8_t*, std::size_t,                            \
                                                       BoardTickInput<LEGS, MODEL::kDof>&,                     \
                                                       BoardTickOutput<float, LEGS, MODEL::kDof>&,             \
                                                       std::size_t&);                                          \
  template OutputDiff compare_outputs<LEGS, MODEL::kDof>(const BoardTickOutput<float, LEGS, MODEL::kDof>&,     \
                                                         const BoardTickOutput<float, LEGS, MODEL::kDof>&);    \
  template ReplayHeader make_header<MODEL, LEGS>(const BoardConfig<MODEL, LEGS>&, uint32_t);                   \
  template ReplayStatus make_board_config<MODEL, LEGS>(const ReplayHeader&, BoardConfig<MODEL, LEGS>&);

UNTANGLE_REPLAY_INSTANTIATE(PlanarLeg<float>, 4)
UNTANGLE_REPLAY_INSTANTIATE(Spirit3Leg<float>, 4)
// The fixed-point core (the FPU-less image) and the double reference (the host check).
template ReplayStatus make_board_config<PlanarLeg<Q20>, 4>(const ReplayHeader&, BoardConfig<PlanarLeg<Q20>, 4>&);
template ReplayStatus make_board_config<PlanarLeg<double>, 4>(const ReplayHeader&, BoardConfig<PlanarLeg<double>, 4>&);
template ReplayStatus make_board_config<Spirit3Leg<double>, 4>(const ReplayHeader&, BoardConfig<Spirit3Leg<double>, 4>&);
template ReplayStatus make_board_config<Spirit3Leg<Q20>, 4>(const ReplayHeader&, BoardConfig<Spirit3Leg<Q20>, 4>&);

#undef UNTANGLE_REPLAY_INSTANTIATE

}  // namespace replay
}  // namespace untangle
