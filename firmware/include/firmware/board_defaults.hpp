// The Spirit-40 board configuration the image, its benchmark, the C API's
// defaults, the examples and the host replay generator use
// (tests/firmware): Spirit-40 planar legs per corner (FL, BL, FR, BR),
// default observer and detector, 16-bit encoders, 10 mA current LSB, the
// joints' own torque constants, 1 kHz. Core code (header-only, no heap).
// In any scalar type: the fixed-point images form the defaults in fixed point
// themselves, so no float arithmetic is linked in for them.
#pragma once

#include "firmware/board_core.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit40_params.hpp"

namespace untangle {

constexpr uint32_t kDefaultTickRateHz = 1000;

template <int NLegs, typename T = float> UNTANGLE_SETUP BoardConfig<PlanarLeg<T>, NLegs> default_planar_board_config() {
  BoardConfig<PlanarLeg<T>, NLegs> cfg;
  for (int i = 0; i < NLegs; ++i) {
    cfg.legs[i] = spirit40_planar_params<T>(static_cast<Corner>(i));
    for (int j = 0; j < PlanarLeg<T>::kDof; ++j) {
      JointSensorConfig<T>& s = cfg.sensors[i][j];
      s.counts_per_rev = 65536;
      s.current_lsb_A = T(0.01);
      s.torque_constant_NmpA = cfg.legs[i].joints[j].torque_constant_NmpA;
      s.period_s = T(0.001);
    }
  }
  cfg.observer.period_s = T(0.001);
  cfg.detector.period_s = T(0.001);
  cfg.travel = TravelDirection::kForward;
  cfg.link_timeout_ticks = 100;
  return cfg;
}

}  // namespace untangle
