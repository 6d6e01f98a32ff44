// What the replay codec's sources share (firmware/src/replay_*.cpp): the
// bounds-checked little-endian cursor, the flag bits and the file order of
// the header's parameter blocks. Not a public header.
#pragma once

#include "firmware/replay.hpp"

#include "hal/byte_stream.hpp"
#include "hal/link/crc32.hpp"

namespace untangle {
namespace replay {
namespace detail {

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
constexpr uint8_t kMaxStrategy = static_cast<uint8_t>(SwingStrategy::kOursPlus);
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

inline bool dof_matches(ModelKind m, int dof) {
  return (m == ModelKind::kPlanar && dof == 2) || (m == ModelKind::kSpirit3 && dof == 3);
}

inline bool header_fields_valid(const ReplayHeader& h) {
  if (h.legs < 1 || h.legs > kMaxLegs || h.dof < 1 || h.dof > kMaxDof) return false;
  if (h.model != ModelKind::kPlanar && h.model != ModelKind::kSpirit3) return false;
  if (!dof_matches(h.model, h.dof)) return false;
  if (h.leg_params != LegParamsSource::kSpirit40DefaultsPerCorner && h.leg_params != LegParamsSource::kExplicit)
    return false;
  if (h.travel != TravelDirection::kForward && h.travel != TravelDirection::kBackward) return false;
  if (static_cast<uint8_t>(h.observer.discretisation) > 2 || static_cast<uint8_t>(h.observer.reset_mode) > 1 ||
      static_cast<uint8_t>(h.observer.torque_sampling) > 1 || static_cast<uint8_t>(h.strategy) > kMaxStrategy)
    return false;
  // Byte 27: ours_plus's additions, known bits only, and 0 under every other strategy.
  if ((h.reaction.plus_parts & ~kPlusPartsAll) != 0) return false;
  if (h.strategy != SwingStrategy::kOursPlus && h.reaction.plus_parts != 0) return false;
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

}  // namespace detail
}  // namespace replay
}  // namespace untangle
