#include "sim_plant/gait.hpp"

#include <algorithm>
#include <cmath>

namespace untangle {
namespace sim {

const char* to_string(GaitStatus s) {
  switch (s) {
    case GaitStatus::kOk: return "ok";
    case GaitStatus::kPeriodTooShortForJointSpeed:
      return "gait period too short: a swing through pi/2 and back needs pi/((1-duty) T) <= working joint speed";
    case GaitStatus::kPeriodNotWholeTicks: return "gait period or phase boundary is not a whole number of control ticks";
    case GaitStatus::kBadDuty: return "duty must be in (0, 1)";
    case GaitStatus::kBadPhaseOffset: return "phase offsets must be in [0, 1)";
    case GaitStatus::kBadHeight: return "body height / clearance not positive or out of the leg's reach";
    case GaitStatus::kBadSpeed: return "speed must be finite and |speed| <= 2 m/s";
  }
  return "?";
}

namespace {

/// Whole ticks in `seconds`, or -1 when it is not within 1e-9 s of a whole number.
int64_t whole_ticks(double seconds, double dt) {
  const double n = std::round(seconds / dt);
  if (std::fabs(n * dt - seconds) > 1e-9) return -1;
  return static_cast<int64_t>(n);
}

}  // namespace

double minimum_gait_period_s(const GaitParams& g) {
  return M_PI / ((1.0 - g.duty) * g.working_joint_speed_radps);
}

GaitStatus validate_gait(const GaitParams& g, double control_period_s) {
  if (!(g.duty > 0.0 && g.duty < 1.0)) return GaitStatus::kBadDuty;
  if (!(std::fabs(g.speed_mps) <= 2.0)) return GaitStatus::kBadSpeed;
  // Reach: the body height within what the trot walks at (gait.hpp);
  // clearance positive, and the toe at the apex still kMinApexBelowHip_m
  // under the hip (the folded leg's room).
  if (!(g.body_height_m >= kMinBodyHeight_m && g.body_height_m <= kMaxBodyHeight_m) || !(g.ground_clearance_m > 0.0) ||
      !(g.ground_clearance_m < g.body_height_m - kMinApexBelowHip_m))
    return GaitStatus::kBadHeight;
  for (double o : g.phase_offset)
    if (!(o >= 0.0 && o < 1.0)) return GaitStatus::kBadPhaseOffset;
  if (!(g.working_joint_speed_radps > 0.0) || !(g.period_s >= minimum_gait_period_s(g)))
    return GaitStatus::kPeriodTooShortForJointSpeed;
  const int64_t period = whole_ticks(g.period_s, control_period_s);
  if (period <= 0) return GaitStatus::kPeriodNotWholeTicks;
  if (whole_ticks(g.duty * g.period_s, control_period_s) <= 0) return GaitStatus::kPeriodNotWholeTicks;
  for (double o : g.phase_offset)
    if (whole_ticks(o * g.period_s, control_period_s) < 0) return GaitStatus::kPeriodNotWholeTicks;
  return GaitStatus::kOk;
}

GaitScheduler::GaitScheduler(const GaitParams& g, double control_period_s)
    : stand_still_(g.stand_still),
      dt_(control_period_s),
      period_ticks_(static_cast<int64_t>(std::llround(g.period_s / control_period_s))),
      stance_ticks_(static_cast<int64_t>(std::llround(g.duty * g.period_s / control_period_s))) {
  for (int i = 0; i < kLegCount; ++i)
    offset_ticks_[static_cast<size_t>(i)] =
        static_cast<int64_t>(std::llround(g.phase_offset[static_cast<size_t>(i)] * g.period_s / control_period_s));
}

GaitPhase GaitScheduler::phase(int leg, int64_t tick) const {
  int64_t t = (tick + offset_ticks_[static_cast<size_t>(leg)]) % period_ticks_;
  if (t < 0) t += period_ticks_;
  GaitPhase out;
  if (stand_still_) {
    out.mode_ticks = period_ticks_;
    return out;  // stance, phase 0: no leg ever lifts
  }
  out.phase = static_cast<double>(t) / static_cast<double>(period_ticks_);
  out.stance = t < stance_ticks_;
  out.ticks_into_mode = out.stance ? t : t - stance_ticks_;
  out.mode_ticks = out.stance ? stance_ticks_ : period_ticks_ - stance_ticks_;
  out.progress = static_cast<double>(out.ticks_into_mode) / static_cast<double>(out.mode_ticks);
  return out;
}

Sample1d hermite_rest_to_rest(double p0, double p1, double s, double duration_s) {
  s = std::clamp(s, 0.0, 1.0);
  const double d = p1 - p0;
  Sample1d out;
  out.p = p0 + d * s * s * (3.0 - 2.0 * s);
  out.v = d * 6.0 * s * (1.0 - s) / duration_s;
  out.a = d * (6.0 - 12.0 * s) / (duration_s * duration_s);
  return out;
}

SwingSample swing_foot(double x0, double x1, double z0, double z_apex, double z1, double s, double swing_s) {
  SwingSample out;
  out.x = hermite_rest_to_rest(x0, x1, s, swing_s);
  const double half = 0.5 * swing_s;
  out.z = s < 0.5 ? hermite_rest_to_rest(z0, z_apex, 2.0 * s, half) : hermite_rest_to_rest(z_apex, z1, 2.0 * s - 1.0, half);
  return out;
}

}  // namespace sim
}  // namespace untangle
