// Trot gait scheduler and the Quad-SDK swing-foot trajectory.
//
// Time is integer control ticks. A leg's phase tick is
//   (tick + offset_ticks) mod period_ticks;
// it is in stance for phase ticks [0, stance_ticks) and in swing after, so at
// tick 0 a leg with offset 0 starts its stance and one with offset 0.5 its
// swing. Swings start at the planned lift-off (as in the reference).
#pragma once

#include <array>
#include <cstdint>

#include "sim_plant/plant.hpp"

namespace untangle {
namespace sim {

struct GaitParams {
  double period_s = 0.54;
  double duty = 0.5;
  double speed_mps = 0.5;
  double body_height_m = 0.27;        ///< torso centre above the ground
  double ground_clearance_m = 0.07;   ///< swing apex: toe bottom this high above the ground
  /// Phase offsets, Spirit order FL, BL, FR, BR: a trot pairs FL with BR.
  std::array<double, kLegCount> phase_offset = {0.0, 0.5, 0.5, 0.0};
  /// The paper's free-running joint speed: a swing that sweeps a joint through
  /// pi/2 and back in the swing time (1 - duty) T needs pi / ((1 - duty) T) of it
  /// (= 2 pi / T at duty 0.5), so T >= 0.31 s. The URDF's 25.1 rad/s is a limit,
  /// not a working speed.
  double working_joint_speed_radps = 20.0;
  /// Stand still: every leg in stance all the time (the speed is then ignored).
  bool stand_still = false;
};

/// The swing apex must leave the toe at least this far below the hip.
constexpr double kMinApexBelowHip_m = 0.05;
/// The body heights the trot controller walks at. Above 0.37 m (0.9 of the
/// stretched 0.412 m leg) a stance leg has no knee travel left for the stride
/// and the height law (measured: at 0.399 m and 8-bit encoders the body crept
/// 0.17 m/s at a 0.01 m/s command); below 0.15 m the knee folds past ~145
/// degrees and the torso's underside is 10 cm off the ground (measured: at
/// 0.101 m a free walk fell within 2 s).
constexpr double kMinBodyHeight_m = 0.15;
constexpr double kMaxBodyHeight_m = 0.37;

enum class GaitStatus : uint8_t {
  kOk = 0,
  kPeriodTooShortForJointSpeed,  ///< pi / ((1 - duty) T) > working joint speed
  kPeriodNotWholeTicks,          ///< T, or a phase boundary, is not a whole number of control ticks
  kBadDuty,                      ///< duty outside (0, 1)
  kBadPhaseOffset,               ///< an offset outside [0, 1)
  kBadHeight,                    ///< body height or clearance not positive, or out of the leg's reach
  kBadSpeed,                     ///< |speed| above 2 m/s, or not finite
};
const char* to_string(GaitStatus s);

/// Checks a gait against the control period. A refused gait must not be run.
GaitStatus validate_gait(const GaitParams& g, double control_period_s);

/// Shortest period the joint speed allows at this duty: pi / ((1 - duty) w).
double minimum_gait_period_s(const GaitParams& g);

/// One leg's place in the gait at a tick.
struct GaitPhase {
  bool stance = true;
  double phase = 0.0;            ///< 0..1 over the whole cycle (0 = touchdown)
  double progress = 0.0;         ///< 0..1 through the current stance or swing
  int64_t ticks_into_mode = 0;   ///< ticks since this stance or swing began (0 = first tick)
  int64_t mode_ticks = 0;        ///< length of the current stance or swing in ticks
};

class GaitScheduler {
 public:
  /// `g` must have passed validate_gait for this control period.
  GaitScheduler(const GaitParams& g, double control_period_s);
  GaitPhase phase(int leg, int64_t tick) const;
  int64_t period_ticks() const { return period_ticks_; }
  int64_t stance_ticks() const { return stance_ticks_; }
  int64_t swing_ticks() const { return period_ticks_ - stance_ticks_; }
  double control_period_s() const { return dt_; }

 private:
  bool stand_still_;
  double dt_;
  int64_t period_ticks_;
  int64_t stance_ticks_;
  std::array<int64_t, kLegCount> offset_ticks_{};
};

/// Position, velocity and acceleration of a 1-D reference.
struct Sample1d {
  double p = 0.0;
  double v = 0.0;
  double a = 0.0;
};

/// Cubic Hermite from p0 to p1 with zero end velocities over `duration_s`,
/// at `s` in [0, 1] (clamped).
Sample1d hermite_rest_to_rest(double p0, double p1, double s, double duration_s);

/// Quad-SDK swing foot: x by one rest-to-rest Hermite from x0 to x1; z by two
/// halves, z0 up to z_apex at mid-swing, then down to z1.
struct SwingSample {
  Sample1d x;
  Sample1d z;
};
SwingSample swing_foot(double x0, double x1, double z0, double z_apex, double z1, double s, double swing_s);

}  // namespace sim
}  // namespace untangle
