// The C API (capi/include/untangle/untangle.h) over BoardSupervisor<PlanarLeg<float>, 4>.
// Core code: no heap, no exceptions, no RTTI. The handle lives in the caller's
// storage (placement new); each step copies the C input into the board's
// input, runs one supervisor tick and copies the outputs back.
#include "untangle/untangle.h"

#include <cstddef>
#include <cstdint>
#include <new>

#include "firmware/board_defaults.hpp"
#include "firmware/board_supervisor.hpp"
#include "hal/link/link_codec.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "reaction/soft_stops.hpp"

namespace {

using namespace untangle;
using Model = PlanarLeg<float>;
constexpr int kLegs = UNTANGLE_NUM_LEGS;
using Board = BoardSupervisor<Model, kLegs>;
constexpr int kDof = Board::kDof;
constexpr uint32_t kMagic = 0x554e5447u;  // "UNTG"

static_assert(kDof == UNTANGLE_LEG_DOF, "planar legs: hip and knee");
static_assert(kMaxPlannerBytesPerTick == UNTANGLE_MAX_PLANNER_BYTES, "header's planner byte bound");
static_assert(link::kMaxWireFrameSize == UNTANGLE_MAX_STATUS_FRAME, "header's status frame bound");
static_assert(static_cast<int>(BoardConfigStatus::kBadLegParams) == UNTANGLE_BAD_LEG_PARAMS &&
                  static_cast<int>(BoardConfigStatus::kBadObserverConfig) == UNTANGLE_BAD_OBSERVER_CONFIG &&
                  static_cast<int>(BoardConfigStatus::kBadDetectorConfig) == UNTANGLE_BAD_DETECTOR_CONFIG &&
                  static_cast<int>(BoardConfigStatus::kBadSensorConfig) == UNTANGLE_BAD_SENSOR_CONFIG &&
                  static_cast<int>(BoardConfigStatus::kBadReactionConfig) == UNTANGLE_BAD_REACTION_CONFIG &&
                  static_cast<int>(BoardConfigStatus::kSoftStopOutsideJointRange) ==
                      UNTANGLE_SOFT_STOP_OUTSIDE_JOINT_RANGE,
              "untangle_status maps BoardConfigStatus one to one");
static_assert(kSwingStrategyCount == UNTANGLE_STRATEGY_OURS_PLUS + 1, "strategy codes");

/// What the opaque handle points at.
struct Handle {
  uint32_t magic = 0;
  Board board;
  Board::Input in{};
  Board::Output out{};
  link::LinkTransmitter tx{};
  LoopTiming timing{};
};

static_assert(sizeof(Handle) <= UNTANGLE_BOARD_STORAGE_SIZE, "UNTANGLE_BOARD_STORAGE_SIZE too small");
static_assert(sizeof(Handle) + 64 > UNTANGLE_BOARD_STORAGE_SIZE, "UNTANGLE_BOARD_STORAGE_SIZE wastes RAM: lower it");
static_assert(alignof(Handle) <= UNTANGLE_BOARD_STORAGE_ALIGN, "UNTANGLE_BOARD_STORAGE_ALIGN too small");

Vec3<float> vec(const float (&v)[3]) { return Vec3<float>(v[0], v[1], v[2]); }
void put(const Vec3<float>& v, float (&out)[3]) {
  for (int k = 0; k < 3; ++k) out[k] = v(k);
}

UNTANGLE_SETUP Model::Params leg_from_c(const untangle_planar_leg_params& c) {
  Model::Params p{};
  for (int j = 0; j < kDof; ++j) {
    const untangle_joint_params& cj = c.joints[j];
    JointParams<float>& pj = p.joints[j];
    pj.axis = vec(cj.axis);
    pj.origin_m = vec(cj.origin_m);
    pj.rotor_inertia_kgm2 = cj.rotor_inertia_kgm2;
    pj.coulomb_friction_Nm = cj.coulomb_friction_Nm;
    pj.viscous_friction_Nms = cj.viscous_friction_Nms;
    pj.q_min_rad = cj.q_min_rad;
    pj.q_max_rad = cj.q_max_rad;
    pj.qd_max_radps = cj.qd_max_radps;
    pj.tau_max_Nm = cj.tau_max_Nm;
    pj.gear_ratio = cj.gear_ratio;
    pj.torque_constant_NmpA = cj.torque_constant_NmpA;
    pj.winding_resistance_ohm = cj.winding_resistance_ohm;
    p.links[j].mass_kg = c.links[j].mass_kg;
    p.links[j].com_m = vec(c.links[j].com_m);
    p.links[j].inertia_diag_kgm2 = vec(c.links[j].inertia_diag_kgm2);
  }
  p.foot_m = vec(c.foot_m);
  p.foot_radius_m = c.foot_radius_m;
  p.shin_radius_m = c.shin_radius_m;
  p.gravity_mps2 = vec(c.gravity_mps2);
  p.friction_smoothing_radps = c.friction_smoothing_radps;
  return p;
}

UNTANGLE_SETUP void leg_to_c(const Model::Params& p, untangle_planar_leg_params& c) {
  for (int j = 0; j < kDof; ++j) {
    untangle_joint_params& cj = c.joints[j];
    const JointParams<float>& pj = p.joints[j];
    put(pj.axis, cj.axis);
    put(pj.origin_m, cj.origin_m);
    cj.rotor_inertia_kgm2 = pj.rotor_inertia_kgm2;
    cj.coulomb_friction_Nm = pj.coulomb_friction_Nm;
    cj.viscous_friction_Nms = pj.viscous_friction_Nms;
    cj.q_min_rad = pj.q_min_rad;
    cj.q_max_rad = pj.q_max_rad;
    cj.qd_max_radps = pj.qd_max_radps;
    cj.tau_max_Nm = pj.tau_max_Nm;
    cj.gear_ratio = pj.gear_ratio;
    cj.torque_constant_NmpA = pj.torque_constant_NmpA;
    cj.winding_resistance_ohm = pj.winding_resistance_ohm;
    c.links[j].mass_kg = p.links[j].mass_kg;
    put(p.links[j].com_m, c.links[j].com_m);
    put(p.links[j].inertia_diag_kgm2, c.links[j].inertia_diag_kgm2);
  }
  put(p.foot_m, c.foot_m);
  c.foot_radius_m = p.foot_radius_m;
  c.shin_radius_m = p.shin_radius_m;
  put(p.gravity_mps2, c.gravity_mps2);
  c.friction_smoothing_radps = p.friction_smoothing_radps;
}

void set_status(untangle_status* status, untangle_status s) {
  if (status != nullptr) *status = s;
}

Handle* handle_of(untangle_board* b) {
  Handle* h = reinterpret_cast<Handle*>(b);
  return h != nullptr && h->magic == kMagic ? h : nullptr;
}

/// The C++ configuration for a C one.
UNTANGLE_SETUP BoardConfig<Model, kLegs> board_config_from_c(const untangle_board_config& c) {
  BoardConfig<Model, kLegs> cfg;
  const float period = c.control_period_s;
  for (int i = 0; i < kLegs; ++i) {
    cfg.legs[i] = leg_from_c(c.legs[i]);
    for (int j = 0; j < kDof; ++j) {
      const untangle_sensor_config& cs = c.sensors[i][j];
      JointSensorConfig<float>& s = cfg.sensors[i][j];
      s.counts_per_rev = cs.counts_per_rev;
      s.zero_offset_rad = cs.zero_offset_rad;
      s.current_lsb_A = cs.current_lsb_A;
      s.torque_constant_NmpA = cs.torque_constant_NmpA;
      s.period_s = period;
      s.max_speed_radps = cs.max_speed_radps;
      s.current_rail_counts = cs.current_rail_counts;
    }
  }
  cfg.observer.period_s = period;
  for (int j = 0; j < kDof; ++j) cfg.observer.gain_per_s[j] = c.observer.gain_per_s[j];
  cfg.observer.reset_window_s = c.observer.reset_window_s;
  cfg.detector.tau_contact_start_Nm = c.detector.tau_contact_start_Nm;
  cfg.detector.tau_contact_end_Nm = c.detector.tau_contact_end_Nm;
  cfg.detector.t_up_s = c.detector.t_up_s;
  cfg.detector.period_s = period;
  cfg.detector.free_on_knee_only = c.detector.free_on_knee_only != 0;
  const untangle_reaction_params& r = c.reaction;
  cfg.reaction.retract_vel_radps = r.retract_vel_radps;
  cfg.reaction.tau_push_Nm = r.tau_push_Nm;
  cfg.reaction.min_switch_s = r.min_switch_s;
  cfg.reaction.t_down_s = r.t_down_s;
  cfg.reaction.retract_kd_Nms = r.retract_kd_Nms;
  cfg.reaction.extend_kp_Nm = r.extend_kp_Nm;
  cfg.reaction.extend_kd_Nms = r.extend_kd_Nms;
  cfg.reaction.soft_stop_kp_Nm = r.soft_stop_kp_Nm;
  cfg.reaction.hip_soft_stop_rad = r.hip_soft_stop_rad;
  cfg.reaction.knee_soft_stop_rad = r.knee_soft_stop_rad;
  cfg.reaction.advance_share = r.advance_share;
  cfg.reaction.over_foothold_m = r.over_foothold_m;
  cfg.reaction.reach_margin = r.reach_margin;
  cfg.reaction.entrapped_after = r.entrapped_after;
  cfg.reaction.plus_parts = r.plus_parts;
  cfg.reaction.period_s = period;
  cfg.strategy = static_cast<SwingStrategy>(c.strategy < kSwingStrategyCount ? c.strategy : 0);
  cfg.travel = c.walk_backward != 0 ? TravelDirection::kBackward : TravelDirection::kForward;
  cfg.link_timeout_ticks = c.link_timeout_ticks;
  cfg.damping_speed_window_ticks = c.damping_speed_window_ticks;
  return cfg;
}

}  // namespace

extern "C" {

const char* untangle_status_string(untangle_status status) {
  switch (status) {
    case UNTANGLE_OK: return "ok";
    case UNTANGLE_BAD_LEG_PARAMS: return "bad leg parameters";
    case UNTANGLE_BAD_OBSERVER_CONFIG: return "bad observer configuration";
    case UNTANGLE_BAD_DETECTOR_CONFIG: return "bad detector configuration";
    case UNTANGLE_BAD_SENSOR_CONFIG: return "bad sensor configuration";
    case UNTANGLE_BAD_REACTION_CONFIG: return "bad reaction configuration";
    case UNTANGLE_SOFT_STOP_OUTSIDE_JOINT_RANGE: return "a reaction soft stop lies outside a leg's joint limits";
    case UNTANGLE_BAD_ARGUMENT: return "bad argument";
    case UNTANGLE_BAD_STORAGE: return "bad storage (null, too small or misaligned)";
    case UNTANGLE_NOT_CONFIGURED: return "board not configured";
  }
  return "unknown status";
}

UNTANGLE_SETUP untangle_status untangle_derive_soft_stops(const untangle_planar_leg_params* leg, uint8_t walk_backward,
                                                          untangle_reaction_params* reaction) {
  if (leg == nullptr || reaction == nullptr) return UNTANGLE_BAD_ARGUMENT;
  Model model;
  if (model.set_params(leg_from_c(*leg)) != ParamStatus::kOk) return UNTANGLE_BAD_LEG_PARAMS;
  const SoftStops<float> stops =
      derived_soft_stops(model, walk_backward != 0 ? TravelDirection::kBackward : TravelDirection::kForward);
  reaction->hip_soft_stop_rad = stops.hip_rad;
  reaction->knee_soft_stop_rad = stops.knee_rad;
  return UNTANGLE_OK;
}

UNTANGLE_SETUP void untangle_spirit40_planar_defaults(untangle_board_config* cfg) {
  if (cfg == nullptr) return;
  *cfg = untangle_board_config{};
  // The board's Spirit-40 configuration, in the C structs.
  const Board::Config d = default_planar_board_config<kLegs>();
  for (int i = 0; i < kLegs; ++i) {
    leg_to_c(d.legs[i], cfg->legs[i]);
    for (int j = 0; j < kDof; ++j) {
      untangle_sensor_config& s = cfg->sensors[i][j];
      const JointSensorConfig<float>& base = d.sensors[i][j];
      s.counts_per_rev = base.counts_per_rev;
      s.zero_offset_rad = base.zero_offset_rad;
      s.current_lsb_A = base.current_lsb_A;
      s.torque_constant_NmpA = base.torque_constant_NmpA;
      s.max_speed_radps = base.max_speed_radps;
      s.current_rail_counts = base.current_rail_counts;
    }
  }
  for (int j = 0; j < kDof; ++j) cfg->observer.gain_per_s[j] = d.observer.gain_per_s[j];
  cfg->observer.reset_window_s = d.observer.reset_window_s;
  cfg->detector.tau_contact_start_Nm = d.detector.tau_contact_start_Nm;
  cfg->detector.tau_contact_end_Nm = d.detector.tau_contact_end_Nm;
  cfg->detector.t_up_s = d.detector.t_up_s;
  cfg->detector.free_on_knee_only = d.detector.free_on_knee_only ? 1 : 0;
  untangle_reaction_params& r = cfg->reaction;
  r.retract_vel_radps = d.reaction.retract_vel_radps;
  r.tau_push_Nm = d.reaction.tau_push_Nm;
  r.min_switch_s = d.reaction.min_switch_s;
  r.t_down_s = d.reaction.t_down_s;
  r.retract_kd_Nms = d.reaction.retract_kd_Nms;
  r.extend_kp_Nm = d.reaction.extend_kp_Nm;
  r.extend_kd_Nms = d.reaction.extend_kd_Nms;
  r.soft_stop_kp_Nm = d.reaction.soft_stop_kp_Nm;
  r.hip_soft_stop_rad = d.reaction.hip_soft_stop_rad;
  r.knee_soft_stop_rad = d.reaction.knee_soft_stop_rad;
  r.advance_share = d.reaction.advance_share;
  r.over_foothold_m = d.reaction.over_foothold_m;
  r.reach_margin = d.reaction.reach_margin;
  r.entrapped_after = d.reaction.entrapped_after;
  r.plus_parts = d.reaction.plus_parts;
  cfg->control_period_s = d.observer.period_s;
  cfg->link_timeout_ticks = d.link_timeout_ticks;
  cfg->damping_speed_window_ticks = d.damping_speed_window_ticks;
  cfg->hold_kd_Nmsprad = 0.5f;
  cfg->strategy = UNTANGLE_STRATEGY_OURS;
  cfg->walk_backward = 0;
}

UNTANGLE_SETUP untangle_board* untangle_board_init(void* storage, size_t size, const untangle_board_config* cfg,
                                                   untangle_status* status) {
  if (cfg == nullptr) {
    set_status(status, UNTANGLE_BAD_ARGUMENT);
    return nullptr;
  }
  if (storage == nullptr || size < sizeof(Handle) || reinterpret_cast<uintptr_t>(storage) % alignof(Handle) != 0) {
    set_status(status, UNTANGLE_BAD_STORAGE);
    return nullptr;
  }
  if (cfg->strategy >= kSwingStrategyCount || !(cfg->control_period_s > 0.0f)) {
    set_status(status, UNTANGLE_BAD_ARGUMENT);
    return nullptr;
  }
  Handle* h = new (storage) Handle();
  const BoardConfigStatus s = h->board.configure(board_config_from_c(*cfg), cfg->hold_kd_Nmsprad);
  if (s != BoardConfigStatus::kOk) {
    h->magic = 0;
    set_status(status, static_cast<untangle_status>(s));
    return nullptr;
  }
  h->magic = kMagic;
  set_status(status, UNTANGLE_OK);
  return reinterpret_cast<untangle_board*>(h);
}

untangle_status untangle_board_step(untangle_board* board, const untangle_tick_input* in, untangle_tick_output* out) {
  if (board == nullptr || in == nullptr || out == nullptr) return UNTANGLE_BAD_ARGUMENT;
  Handle* h = handle_of(board);
  if (h == nullptr) return UNTANGLE_NOT_CONFIGURED;
  if (in->planner_byte_count > static_cast<size_t>(kMaxPlannerBytesPerTick) ||
      (in->planner_byte_count > 0 && in->planner_bytes == nullptr))
    return UNTANGLE_BAD_ARGUMENT;
  Board::Input& bi = h->in;
  bi.tick = in->tick;
  for (int i = 0; i < kLegs; ++i) {
    for (int j = 0; j < kDof; ++j) {
      bi.joints[i][j].encoder_counts = in->joints[i][j].encoder_counts;
      bi.joints[i][j].current_counts = in->joints[i][j].current_counts;
      bi.joints[i][j].sample_tick = in->joints[i][j].sample_tick;
    }
  }
  bi.planner_byte_count = static_cast<uint16_t>(in->planner_byte_count);
  for (size_t k = 0; k < in->planner_byte_count; ++k) bi.planner_bytes[k] = in->planner_bytes[k];
  h->board.tick(bi, h->out);
  ++h->timing.ticks;
  const Board::Output& o = h->out;
  for (int i = 0; i < kLegs; ++i) {
    untangle_leg_output& l = out->legs[i];
    for (int j = 0; j < kDof; ++j) {
      out->tau_command_Nm[i][j] = o.tau_command_Nm[i][j];
      l.residual_Nm[j] = o.core.residual_Nm[i][j];
    }
    l.stuck = o.core.stuck[i] ? 1 : 0;
    l.in_swing = o.core.in_swing[i] ? 1 : 0;
    l.reaction_state = static_cast<uint8_t>(o.core.reaction_state[i]);
    l.entrapped = o.core.entrapped[i] ? 1 : 0;
    l.sensor_faults = o.core.sensor_faults[i];
  }
  out->board_faults = o.board_faults;
  out->tick_faults = o.tick_faults;
  return UNTANGLE_OK;
}

size_t untangle_board_status_frame(untangle_board* board, uint8_t* out, size_t cap) {
  Handle* h = handle_of(board);
  if (h == nullptr || out == nullptr) return 0;
  const link::BoardStatus st = h->board.status(h->timing, 1u);
  const link::EncodeResult r = h->tx.send(st, out, cap);
  return r.length;
}

}  // extern "C"
