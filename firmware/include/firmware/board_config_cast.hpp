// A board configuration in another scalar type: the float configuration a
// replay header or the host describes, for the fixed-point core (or the
// double reference). Every scalar goes through static_cast<To>, which for the
// fixed-point type is saturating and, from float, integer-only. Saturation
// cannot pass unnoticed: every configure() bounds its values far inside the
// fixed-point range (e.g. torques <= 1000 N m against +-2048 in Q20), so a
// saturated value is refused there.
#pragma once

#include "firmware/board_core.hpp"
#include "firmware/board_output_fields.hpp"

namespace untangle {

template <typename To, typename From, int N>
ObserverConfig<To, N> cast_observer_config(const ObserverConfig<From, N>& c) {
  ObserverConfig<To, N> out;
  out.period_s = static_cast<To>(c.period_s);
  for (int j = 0; j < N; ++j) out.gain_per_s[j] = static_cast<To>(c.gain_per_s[j]);
  out.discretisation = c.discretisation;
  out.reset_mode = c.reset_mode;
  out.reset_window_s = static_cast<To>(c.reset_window_s);
  out.friction_compensation = c.friction_compensation;
  out.torque_sampling = c.torque_sampling;
  out.position_margin_rad = static_cast<To>(c.position_margin_rad);
  out.velocity_bound_factor = static_cast<To>(c.velocity_bound_factor);
  out.torque_bound_factor = static_cast<To>(c.torque_bound_factor);
  return out;
}

template <typename To, typename From> DetectorConfig<To> cast_detector_config(const DetectorConfig<From>& c) {
  DetectorConfig<To> out;
  out.tau_contact_start_Nm = static_cast<To>(c.tau_contact_start_Nm);
  out.tau_contact_end_Nm = static_cast<To>(c.tau_contact_end_Nm);
  out.t_up_s = static_cast<To>(c.t_up_s);
  out.period_s = static_cast<To>(c.period_s);
  out.free_on_knee_only = c.free_on_knee_only;
  return out;
}

template <typename To, typename From> JointSensorConfig<To> cast_sensor_config(const JointSensorConfig<From>& c) {
  JointSensorConfig<To> out;
  out.counts_per_rev = c.counts_per_rev;
  out.zero_offset_rad = static_cast<To>(c.zero_offset_rad);
  out.current_lsb_A = static_cast<To>(c.current_lsb_A);
  out.torque_constant_NmpA = static_cast<To>(c.torque_constant_NmpA);
  out.period_s = static_cast<To>(c.period_s);
  out.max_speed_radps = static_cast<To>(c.max_speed_radps);
  out.current_rail_counts = c.current_rail_counts;
  return out;
}

template <typename To, typename From> ReactionParams<To> cast_reaction_params(const ReactionParams<From>& p) {
  ReactionParams<To> out;
  out.retract_vel_radps = static_cast<To>(p.retract_vel_radps);
  out.tau_push_Nm = static_cast<To>(p.tau_push_Nm);
  out.min_switch_s = static_cast<To>(p.min_switch_s);
  out.t_down_s = static_cast<To>(p.t_down_s);
  out.retract_kd_Nms = static_cast<To>(p.retract_kd_Nms);
  out.extend_kp_Nm = static_cast<To>(p.extend_kp_Nm);
  out.extend_kd_Nms = static_cast<To>(p.extend_kd_Nms);
  out.soft_stop_kp_Nm = static_cast<To>(p.soft_stop_kp_Nm);
  out.hip_soft_stop_rad = static_cast<To>(p.hip_soft_stop_rad);
  out.knee_soft_stop_rad = static_cast<To>(p.knee_soft_stop_rad);
  out.advance_share = static_cast<To>(p.advance_share);
  out.over_foothold_m = static_cast<To>(p.over_foothold_m);
  out.reach_margin = static_cast<To>(p.reach_margin);
  out.entrapped_after = p.entrapped_after;
  out.plus_parts = p.plus_parts;
  out.period_s = static_cast<To>(p.period_s);
  return out;
}

/// The same configuration for a core of model ToModel (same topology, other scalar).
template <typename ToModel, typename FromModel, int NLegs>
BoardConfig<ToModel, NLegs> cast_board_config(const BoardConfig<FromModel, NLegs>& c) {
  static_assert(ToModel::kDof == FromModel::kDof, "same leg topology");
  using To = typename ToModel::Scalar;
  constexpr int kDof = FromModel::kDof;
  BoardConfig<ToModel, NLegs> out;
  for (int i = 0; i < NLegs; ++i) {
    out.legs[i] = cast_leg_params<To>(c.legs[i]);
    for (int j = 0; j < kDof; ++j) out.sensors[i][j] = cast_sensor_config<To>(c.sensors[i][j]);
  }
  out.observer = cast_observer_config<To>(c.observer);
  out.detector = cast_detector_config<To>(c.detector);
  out.reaction = cast_reaction_params<To>(c.reaction);
  out.strategy = c.strategy;
  out.travel = c.travel;
  out.link_timeout_ticks = c.link_timeout_ticks;
  return out;
}

/// One tick's outputs in another scalar type (e.g. a Q20 board's outputs as
/// float, for a simulator that consumes float).
template <typename To, typename From, int NLegs, int Dof>
void cast_tick_output(const BoardTickOutput<From, NLegs, Dof>& in, BoardTickOutput<To, NLegs, Dof>& out) {
  output_fields::cast_core_fields(in, out);  // the field list: board_output_fields.hpp
}

}  // namespace untangle
