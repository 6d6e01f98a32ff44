// Stuck / free detection from the observer's estimate (docs/METHOD.md section 3).
//
// Obstacles can only push on the front of a leg. For a pitch joint whose link
// hangs below it (the paper's assumption about legs), a force against the
// travel direction d applied below the joint produces a torque of one sign:
// with the link along -z and f = -d x, r x f = d y, so the torque about the
// joint's own axis a is d (a . y). That sign, s_j, is computed here from the
// axes and the travel direction, never hard-coded: Spirit's hip (0,-1,0) and
// knee (0,1,0) give s_hip = -1, s_knee = +1 walking forward, and walking
// backward flips both. Torques of the other sign come from obstacles behind
// the leg, which do not impede progress, and are ignored.
#pragma once

#include <cstddef>
#include <cstdint>

#include "leg_model/leg_params.hpp"
#include "leg_model/scalar_math.hpp"

namespace untangle {

enum class TravelDirection : int8_t { kForward = 1, kBackward = -1 };

/// s_j for joint axis `axis` (joint frame parallel to the base at q = 0):
/// +1 or -1 for a pitch joint (axis along y), 0 for a joint about x or z.
template <typename T> T travel_opposing_sign(const Vec3<T>& axis, TravelDirection travel) {
  const T along_y = axis.y();
  const T d = travel == TravelDirection::kForward ? T(1) : T(-1);
  return sign_of(d * along_y);
}

enum class DetectorConfigStatus : uint8_t {
  kOk = 0,
  kBadThreshold,  ///< thresholds must be in (0, 100] N m and end <= start
  kBadTime,       ///< t_up outside [0, 1] s or period outside [10 us, 100 ms]
};

const char* to_string(DetectorConfigStatus s);

template <typename T> struct DetectorConfig {
  T tau_contact_start_Nm = T(2.0);  ///< stuck threshold on s_j r_j
  T tau_contact_end_Nm = T(2.0);    ///< free threshold
  T t_up_s = T(0.04);               ///< hip-based detection ignored this long after lift-off
  T period_s = T(0.001);            ///< control period
  bool free_on_knee_only = false;   ///< the reference's rule: free when the knee alone is below the end threshold
};

template <typename T, int N> struct DetectorOutput {
  T opposing_Nm[std::size_t{N}];  ///< s_j r_j: the part of the estimate that opposes travel
  bool stuck_condition;           ///< this sample says stuck
  bool free_condition;            ///< this sample says free
  bool unloaded_condition;        ///< every |r_j| below the free threshold: no load of either sign (ours_plus)
  bool stuck;                     ///< latched: set by stuck_condition, cleared by free_condition
  bool input_fault;               ///< the estimate was out of range; the state was held
};

/// The hip is the second-to-last joint, the knee the last (planar: 0, 1;
/// spirit3: 1, 2). Joints with s_j = 0 (ab/ad) take no part.
template <typename T, int N> class EntanglementDetector {
 public:
  static constexpr int kHip = N - 2;
  static constexpr int kKnee = N - 1;

  /// Out of line, for size (set-up code): the members' initializers.
  UNTANGLE_SETUP EntanglementDetector() {}

  /// The configuration's own checks (what configure() refuses).
  static DetectorConfigStatus check(const DetectorConfig<T>& cfg) {
    if (!in_range(cfg.tau_contact_start_Nm, T(1e-3), T(100)) || !in_range(cfg.tau_contact_end_Nm, T(1e-3), T(100)) ||
        cfg.tau_contact_end_Nm > cfg.tau_contact_start_Nm)
      return DetectorConfigStatus::kBadThreshold;
    if (!in_range(cfg.t_up_s, T(0), T(1)) || !in_range(cfg.period_s, T(1e-5), T(0.1)) ||
        !reciprocal_representable(cfg.period_s))
      return DetectorConfigStatus::kBadTime;
    return DetectorConfigStatus::kOk;
  }

  template <typename Params>
  UNTANGLE_SETUP DetectorConfigStatus configure(const DetectorConfig<T>& cfg, const Params& leg,
                                                TravelDirection travel) {
    const DetectorConfigStatus s = check(cfg);
    if (s != DetectorConfigStatus::kOk) return s;
    cfg_ = cfg;
    travel_ = travel;
    for (int j = 0; j < N; ++j) sign_[j] = travel_opposing_sign(leg.joints[j].axis, travel);
    t_up_ticks_ = static_cast<int32_t>(cfg.t_up_s / cfg.period_s + T(0.5));
    start_swing();
    return DetectorConfigStatus::kOk;
  }

  /// Lift-off: the swing clock starts and the leg is free.
  void start_swing() {
    ticks_since_liftoff_ = 0;
    stuck_ = false;
  }

  /// One sample of the observer's estimate r (N m per joint).
  DetectorOutput<T, N> update(const Eigen::Matrix<T, N, 1>& r_Nm) {
    DetectorOutput<T, N> out{};
    out.input_fault = false;
    for (int j = 0; j < N; ++j) {
      // 1000 N m is far beyond any leg's torque, and inside every scalar's
      // range (a saturated fixed-point estimate, 2048 in Q20, is caught).
      if (!in_range(r_Nm(j), T(-1000), T(1000))) out.input_fault = true;
    }
    if (out.input_fault) {
      for (int j = 0; j < N; ++j) out.opposing_Nm[j] = T(0);
      out.stuck = stuck_;  // hold the last decision
      return out;
    }
    for (int j = 0; j < N; ++j) out.opposing_Nm[j] = sign_[j] * r_Nm(j);
    const bool hip_armed = ticks_since_liftoff_ >= t_up_ticks_;
    const T start = cfg_.tau_contact_start_Nm;
    const T end = cfg_.tau_contact_end_Nm;
    out.stuck_condition = out.opposing_Nm[kKnee] > start || (hip_armed && out.opposing_Nm[kHip] > start);
    bool all_below = true;
    bool unloaded = true;
    for (int j = 0; j < N; ++j) {
      if (exactly_equal(sign_[j], T(0))) continue;
      if (!(abs_value(out.opposing_Nm[j]) < end)) unloaded = false;
      if (cfg_.free_on_knee_only && j != kKnee) continue;
      if (!(out.opposing_Nm[j] < end)) all_below = false;
    }
    out.free_condition = all_below;
    out.unloaded_condition = unloaded;
    if (out.stuck_condition) {
      stuck_ = true;
    } else if (out.free_condition) {
      stuck_ = false;
    }
    out.stuck = stuck_;
    if (ticks_since_liftoff_ < kMaxTicks) ++ticks_since_liftoff_;
    return out;
  }

  T sign(int joint) const { return sign_[joint]; }
  TravelDirection travel() const { return travel_; }
  bool stuck() const { return stuck_; }
  int32_t ticks_since_liftoff() const { return ticks_since_liftoff_; }
  const DetectorConfig<T>& config() const { return cfg_; }

 private:
  static constexpr int32_t kMaxTicks = 1 << 30;  // saturate, never wrap
  DetectorConfig<T> cfg_{};
  TravelDirection travel_ = TravelDirection::kForward;
  T sign_[std::size_t{N}] = {};
  int32_t t_up_ticks_ = 40;
  int32_t ticks_since_liftoff_ = 0;
  bool stuck_ = false;
};

}  // namespace untangle
