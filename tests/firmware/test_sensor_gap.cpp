// A sensor gap must not fake a contact. After a gap the first good sample's
// speed spans an unknown time; if the observer seeded on it, the next sample
// would return K_O M dqd as a residual (about 2 N m after 20 ticks at a swing's
// acceleration: the detection threshold). The board skips that sample.
#include <cmath>
#include <cstdint>

#include "firmware/board_defaults.hpp"
#include "firmware/board_core.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit40_params.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;

namespace {

using Core = BoardCore<PlanarLeg<float>, 4>;

/// The knee swinging at 2 Hz through 1 rad (peak acceleration 158 rad/s^2),
/// with the exact motor torque for that motion (M qdd + C qd + G - tau_f).
struct KneeSwing {
  PlanarLeg<double> model;
  KneeSwing() { model.set_params(spirit40_planar_params<double>(Corner::kFrontLeft)); }
  Eigen::Vector2d q(double t) const { return {0.7, 1.4 + 0.5 * std::sin(4.0 * M_PI * t)}; }
  Eigen::Vector2d qd(double t) const { return {0.0, 0.5 * 4.0 * M_PI * std::cos(4.0 * M_PI * t)}; }
  Eigen::Vector2d qdd(double t) const { return {0.0, -0.5 * 16.0 * M_PI * M_PI * std::sin(4.0 * M_PI * t)}; }
  Eigen::Vector2d torque(double t) const {
    LegDynamics<double, 2> d;
    model.dynamics(q(t), qd(t), d);
    return d.mass * qdd(t) + d.coriolis + d.gravity - model.friction(qd(t));
  }
};

/// Worst |r| on leg 0 over the run, with `gap_ticks` stale samples from tick 300.
double worst_residual(int gap_ticks) {
  Core core;
  const BoardConfig<PlanarLeg<float>, 4> cfg = default_planar_board_config<4>();
  CHECK(core.configure(cfg) == BoardConfigStatus::kOk);
  const KneeSwing swing;
  const double counts_per_rad = 65536.0 / (2.0 * M_PI);
  double worst = 0.0;
  for (uint32_t k = 0; k < 600; ++k) {
    // The torque held over the step that ends at this sample: its midpoint.
    const double t = 1e-3 * k;
    const Eigen::Vector2d tau = swing.torque(t - 0.5e-3);
    Core::Input in{};
    in.tick = k;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 2; ++j) {
        const double q = i == 0 ? swing.q(t)(j) : (j == 0 ? 0.7 : 1.4);
        const double current_A = i == 0 ? tau(j) / static_cast<double>(cfg.sensors[i][j].torque_constant_NmpA) : 0.0;
        const bool stale = i == 0 && k >= 300 && k < 300 + static_cast<uint32_t>(gap_ticks);
        in.joints[i][j] = RawJointSample{static_cast<int32_t>(std::lround(q * counts_per_rad)),
                                         static_cast<int16_t>(std::lround(current_A / static_cast<double>(cfg.sensors[i][j].current_lsb_A))),
                                         stale ? k - 1 : k};
      }
    }
    Core::Output out{};
    core.tick(in, out);
    if (k > 200) worst = std::fmax(worst, std::fmax(std::fabs(out.residual_Nm[0][0]), std::fabs(out.residual_Nm[0][1])));
  }
  return worst;
}

}  // namespace

TEST_GROUP(SensorGap){};

TEST(SensorGap, GapDoesNotFakeAResidual) {
  const double without_gap = worst_residual(0);
  const double after_gap = worst_residual(20);
  std::printf("\n  knee swing, worst |r|: %.3f N m without a gap, %.3f N m around a 20-tick gap\n", without_gap, after_gap);
  CHECK_TRUE(without_gap < 0.3);
  CHECK_TRUE(after_gap < 0.3);  // 2 N m if the observer seeded on the held speed
}
