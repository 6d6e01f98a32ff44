// Replay header <-> board configuration: the header a recording of a
// configuration carries, and the configuration (in the board's scalar) that a
// header describes.
#include "replay_internal.hpp"

#include "firmware/board_config_cast.hpp"
#include "leg_model/fixed_point.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"

namespace untangle {
namespace replay {

using namespace detail;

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
  // Only ours_plus reads its additions: every other strategy records 0 (REPLAY_FORMAT.md, byte 27).
  if (cfg.strategy != SwingStrategy::kOursPlus) h.reaction.plus_parts = 0;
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
// The shapes the library builds (firmware/src/board_core.cpp), and the
// fixed-point core (the FPU-less image) and the double reference (the host check).
template ReplayHeader make_header<PlanarLeg<float>, 4>(const BoardConfig<PlanarLeg<float>, 4>&, uint32_t);
template ReplayHeader make_header<Spirit3Leg<float>, 4>(const BoardConfig<Spirit3Leg<float>, 4>&, uint32_t);
template ReplayStatus make_board_config<PlanarLeg<float>, 4>(const ReplayHeader&, BoardConfig<PlanarLeg<float>, 4>&);
template ReplayStatus make_board_config<Spirit3Leg<float>, 4>(const ReplayHeader&, BoardConfig<Spirit3Leg<float>, 4>&);
template ReplayStatus make_board_config<PlanarLeg<Q20>, 4>(const ReplayHeader&, BoardConfig<PlanarLeg<Q20>, 4>&);
template ReplayStatus make_board_config<PlanarLeg<double>, 4>(const ReplayHeader&, BoardConfig<PlanarLeg<double>, 4>&);
template ReplayStatus make_board_config<Spirit3Leg<double>, 4>(const ReplayHeader&,
                                                               BoardConfig<Spirit3Leg<double>, 4>&);
template ReplayStatus make_board_config<Spirit3Leg<Q20>, 4>(const ReplayHeader&, BoardConfig<Spirit3Leg<Q20>, 4>&);

}  // namespace replay
}  // namespace untangle
