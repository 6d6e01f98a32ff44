// The configuration the image's benchmark uses and the host replay generator
// records (tests/firmware): Spirit-40 planar legs per corner (FL, BL, FR, BR),
// default observer and detector, 16-bit encoders, 10 mA current LSB, the
// joints' own torque constants, 1 kHz. Core code (header-only, no heap).
#pragma once

#include "firmware/board_core.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit40_params.hpp"

namespace untangle {

constexpr uint32_t kDefaultTickRateHz = 1000;

template <int NLegs> BoardConfig<PlanarLeg<float>, NLegs> default_planar_board_config() {
  BoardConfig<PlanarLeg<float>, NLegs> cfg;
  for (int i = 0; i < NLegs; ++i) {
    cfg.legs[i] = spirit40_planar_params<float>(static_cast<Corner>(i));
    for (int j = 0; j < PlanarLeg<float>::kDof; ++j) {
      JointSensorConfig<float>& s = cfg.sensors[i][j];
      s.counts_per_rev = 65536;
      s.current_lsb_A = 0.01f;
      s.torque_constant_NmpA = cfg.legs[i].joints[j].torque_constant_NmpA;
      s.period_s = 0.001f;
    }
  }
  cfg.observer.period_s = 0.001f;
  cfg.detector.period_s = 0.001f;
  cfg.travel = TravelDirection::kForward;
  cfg.link_timeout_ticks = 100;
  return cfg;
}

}  // namespace untangle
