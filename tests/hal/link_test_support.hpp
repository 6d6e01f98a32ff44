// Shared helpers for the link suites: sample messages, and a frame builder
// that assembles header bytes by hand (from the documented layout) around the
// real payload serialiser, CRC and COBS, so tests can forge frames that are
// wrong in exactly one way.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/link/cobs.hpp"
#include "hal/link/crc32.hpp"
#include "hal/link/link_codec.hpp"

namespace link_test {

using namespace untangle::link;

inline PlannerCommand sample_command() {
  PlannerCommand c{};
  c.mode = BoardMode::kWalk;
  c.strategy = 3;  // knee_forward
  c.walk_backward = true;
  c.level3_accepted = false;
  for (int i = 0; i < kNumLegs; ++i) {
    LegCommand& l = c.legs[i];
    l.mode = (i % 2 == 0) ? LegMode::kSwing : LegMode::kStance;
    l.gait_phase = 0.1234f + 0.2f * static_cast<float>(i);
    l.time_to_liftoff_ms = static_cast<uint16_t>(100 + i);
    l.time_to_touchdown_ms = static_cast<uint16_t>(270 + 3 * i);
    l.swing_duration_ms = 270;
    l.foothold_x_m = 0.0712f - 0.05f * static_cast<float>(i);
    l.foothold_y_m = (i < 2) ? 0.10098f : -0.10098f;
    l.foothold_z_m = -0.2701f;
    l.clearance_m = 0.07f;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      JointCommandWire& q = l.joints[j];
      const float k = static_cast<float>(i * kJointsPerLeg + j);  // 0..11
      q.q_des_rad = -1.2345f + 0.25f * k;
      q.qd_des_radps = 3.5f - 0.75f * k;
      q.kp_Nmprad = 20.5f + 10.0f * k;
      q.kd_Nmsprad = 0.25f + 0.125f * k;
      q.tau_ff_Nm = -2.5f + 0.4321f * k;
    }
  }
  c.param_count = 3;
  c.params[0] = ParamUpdate{ParamId::kRetractVel, 15000000};   // 15 rad/s
  c.params[1] = ParamUpdate{ParamId::kTDown, 135000};          // 0.135 s
  c.params[2] = ParamUpdate{ParamId::kTauContactEnd, -1750000};  // -1.75 N m
  return c;
}

inline BoardStatus sample_status() {
  BoardStatus s{};
  s.mode = BoardMode::kWalk;
  s.faults = kFaultTorqueSaturated | kFaultLoopOverrun;
  for (int i = 0; i < kNumLegs; ++i) {
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const float k = static_cast<float>(i * kJointsPerLeg + j);  // 0..11
      s.joint_torque_est_Nm[i][j] = -3.1416f + 1.1f * k;
      s.joints[i][j].q_rad = -1.5f + 0.2718f * k;
      s.joints[i][j].qd_radps = -40.0f + 7.3f * k;
      s.joints[i][j].tau_Nm = 2.5f - 0.61f * k;
    }
    s.legs[i].stuck = (i == 1);
    s.legs[i].entrapped = (i == 2);
    s.legs[i].touchdown_late = (i == 3);
    s.legs[i].reaction = static_cast<uint8_t>(i);  // nominal, retract, extend-advance, extend-descend
    s.legs[i].consecutive_stuck_swings = static_cast<uint8_t>(i * 7);
  }
  s.loop.overruns = 70000u;
  s.loop.worst_tick_us = 812u;
  s.loop.tick_counter = 0xDEADBEEFu;
  s.last_command_seq = 65535u;
  s.rx_rejected_frames = 42u;
  return s;
}

/// The stated error bound of one fixed-point field: |decode(encode(x)) - x|
/// for an in-range x is at most half a count (lsb = 1 / counts_per_unit)
/// plus the float rounding of the two conversions. With u = 2^-24 (single
/// precision, round to nearest): quantise() rounds x * counts to a float
/// (relative error <= u) and then to the nearest count (<= 1/2), so the count
/// is within lsb/2 + u |x| of x; dequantise() rounds raw / counts to a float
/// (relative error <= u of |raw / counts| <= |x| + lsb/2 + u |x|). Together,
/// <= (lsb/2)(1 + u) + |x| (2u + u^2), which the bound below covers with
/// FLT_EPSILON = 2u:  (lsb/2)(1 + FLT_EPSILON) + FLT_EPSILON |x| (1 + FLT_EPSILON).
inline double half_lsb_bound(float x, const FieldSpec& spec) {
  const double eps = 1.1920928955078125e-7;  // FLT_EPSILON, 2^-23
  const double half_lsb = 0.5 / static_cast<double>(spec.counts_per_unit);
  const double mag = x < 0 ? -static_cast<double>(x) : static_cast<double>(x);
  return half_lsb * (1.0 + eps) + eps * mag * (1.0 + eps);
}

/// Header fields as the layout defines them (LINK_PROTOCOL.md, Header).
struct HeaderBytes {
  uint8_t version = kProtocolVersion;
  uint8_t flags = 0;
  uint16_t sequence = 0;
  uint8_t type = static_cast<uint8_t>(MessageType::kPlannerCommand);
  uint16_t payload_length = static_cast<uint16_t>(kCommandPayloadSize);
};

inline void push_u16(std::vector<uint8_t>& v, uint16_t x) {
  v.push_back(static_cast<uint8_t>(x & 0xFFu));
  v.push_back(static_cast<uint8_t>(x >> 8));
}

/// Header + payload + CRC (correct unless the caller edits bytes afterwards).
inline std::vector<uint8_t> raw_frame(const HeaderBytes& h, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> v;
  v.push_back(h.version);
  v.push_back(h.flags);
  push_u16(v, h.sequence);
  v.push_back(h.type);
  push_u16(v, h.payload_length);
  v.insert(v.end(), payload.begin(), payload.end());
  const uint32_t crc = crc32(v.data(), v.size());
  for (int k = 0; k < 4; ++k) v.push_back(static_cast<uint8_t>((crc >> (8 * k)) & 0xFFu));
  return v;
}

/// COBS of a raw frame, without the delimiter (what LinkDecoder::decode takes).
inline std::vector<uint8_t> cobs(const std::vector<uint8_t>& raw) {
  std::vector<uint8_t> out(cobs_max_encoded_size(raw.size()));
  const CobsResult r = cobs_encode(raw.data(), raw.size(), out.data(), out.size());
  out.resize(r.status == CobsStatus::kOk ? r.length : 0u);
  return out;
}

inline std::vector<uint8_t> command_payload(const PlannerCommand& c) {
  std::vector<uint8_t> p(kCommandPayloadSize);
  EncodeResult report{};
  serialise_payload(c, p.data(), p.size(), report);
  return p;
}

inline std::vector<uint8_t> status_payload(const BoardStatus& s) {
  std::vector<uint8_t> p(kStatusPayloadSize);
  EncodeResult report{};
  serialise_payload(s, p.data(), p.size(), report);
  return p;
}

/// A wire frame (delimiter included) from the real encoder.
inline std::vector<uint8_t> wire_frame(const PlannerCommand& c, uint16_t seq, bool restart = false) {
  std::vector<uint8_t> out(kMaxWireFrameSize);
  const EncodeResult r = encode_frame(c, TxHeader{seq, restart}, out.data(), out.size());
  out.resize(r.length);
  return out;
}

/// The same frame with the delimiter stripped, for LinkDecoder::decode.
inline std::vector<uint8_t> encoded_frame(const PlannerCommand& c, uint16_t seq, bool restart = false) {
  std::vector<uint8_t> w = wire_frame(c, seq, restart);
  if (!w.empty()) w.pop_back();
  return w;
}

}  // namespace link_test
