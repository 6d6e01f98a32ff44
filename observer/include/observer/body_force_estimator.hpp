// External force on the body (torso and hip pods) from the whole robot's
// momentum balance: the force no joint can see.
//
// A cord that rides over the legs onto the torso holds the robot through
// parts rigid with the body: it makes no joint torque, so the legs' momentum
// observers (momentum_observer.hpp) read nothing. The whole robot's momentum
// balance sees it. With the legs' inertia neglected (every mass point taken
// to accelerate with the torso centre), for the robot of mass m:
//
//   m a_body = m g + sum_legs F_leg + F_body
//   F_body   = m (a_body - g) - sum_legs F_leg = m f_imu - sum_legs J_i^-T r_i
//
// in the body (torso) frame: f_imu the accelerometer's specific force
// (hal/body_imu.hpp), F_leg the force on leg i, found from its observer's
// residual r_i. The residual estimates the external joint torque, tau_ext =
// J^T F with F the force the environment puts on the foot (docs/METHOD.md
// section 2; the stance law's tau_ff = G - J^T f uses the same sign), so F =
// J^-T r, with J the foot's 2x2 Jacobian at the measured q in the torso
// frame (rows x, z; columns hip, knee). A stance foot's F is its ground force.
// Every leg is summed, stance and swing: a swing leg's J^-T r is the force
// at its foot that would make the same joint torques, so a cord on a shin or
// a thigh is taken out of the body force too (not exactly: a force off the
// foot maps to another force at the foot, an error of the order of that
// force times the ratio of lever arms; a leg snag is the legs' detector's
// business, not this estimator's).
//
// What is neglected, stated:
//   - Leg inertia: the legs are 4 x 0.903 kg of Spirit-40's 13.3 kg (27 %),
//     and accelerate relative to the torso in swing (the rest-to-rest swing
//     peaks near 20 m/s^2 at the toe, less at the heavy upper link's COM near
//     the hip). The error is sum m_link a_link_rel: a few newtons at the
//     swing's peaks, zero-mean over each swing (rest to rest), which the
//     output filter averages. The observers' fixed-base leg models also miss
//     the base's acceleration acting on the leg (-m_leg a_body), the same
//     size class. Measured in free walking: sim_plant_tests -g BodyForce.
//   - The IMU's offset from the torso centre (taken at the centre) and its
//     bias (0.05 m/s^2 of bias is 0.7 N on Spirit-40).
//
// Filtering, so that both terms of the balance pass one and the same filter:
//   - the residual is tau_ext = J^T F through the observer's first-order
//     low-pass (time constant 1/K_O, 40 ms by default); the IMU term goes
//     through the same filter (input_time_constant_s), and so does each
//     leg's Jacobian before it is inverted: in a stance the leg turns under a
//     nearly constant load (the hip 0.07 rad in 40 ms at 0.5 m/s), and the
//     unfiltered J would map the lagging r to a force 5 N off per stance leg
//     (measured before this: 9 N forward on the body in free walking);
//   - at the swing start the board re-initialises the leg's observer (r := 0)
//     while the stance force still sits in the filtered IMU term: the
//     estimator carries the leg's last force and lets it decay as the filter
//     would (measured before this: 20 N of vertical error in free walking);
//   - then a first-order output filter (output_time_constant_s, 0.15 s) takes
//     out the trot's periodic terms, the neglected leg inertia and the body's
//     sway at the step frequency (3.7 Hz at the 0.54 s period: down to 0.28
//     of its amplitude), while a hold, which lasts seconds, passes whole
//     within half a second.
// Measured in the closed loop (sim_plant_tests -g BodyForce, default sensor
// and IMU noise): 60 s of free walking at +-0.5 m/s, at most 0.73 N against
// travel; a scripted 20 N on the torso, estimated within 0.2 N on average
// (1.6 N at worst) of the true force through the same filters.
//
// "Body held": the horizontal world component against the travel direction
// (the direction the robot is trying to make progress in, given per step)
// above held_threshold_N for held_dwell_s; released below
// release_threshold_N. The torso holds a stalled robot's cord with 27-49 N
// in the grid's trials (README, "What holds the robot").
//
// Where it runs: in this project's deployment the IMU belongs to the
// planner's computer, so the planner runs this estimator beside its state
// estimate, reading the residuals from the board's status frames (the status
// carries r of every joint). It is not linked into the motor board's image
// and costs nothing of the board's 28 KB text budget. It is core code (no
// heap, no exceptions, no libm, fixed-size Eigen, bounded work: one 2x2
// solve per leg per step), templated on the scalar, so a board that has an
// IMU could run it in its own tick.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/body_imu.hpp"
#include "leg_model/leg_params.hpp"
#include "leg_model/sagittal_chain.hpp"
#include "leg_model/scalar_math.hpp"
#include "leg_model/setup_code.hpp"

namespace untangle {

template <typename T> using Mat2 = Eigen::Matrix<T, 2, 2>;

template <typename T> struct BodyForceConfig {
  T total_mass_kg = T(13.3);          ///< the whole robot (Spirit-40: 13.3 kg)
  T period_s = T(0.001);              ///< one step() per period
  T input_time_constant_s = T(0.04);  ///< the observers' 1/K_O: the IMU term is filtered alike
  T output_time_constant_s = T(0.15);
  T held_threshold_N = T(15);      ///< against travel, above this for the dwell: held
  T release_threshold_N = T(7.5);  ///< ... and free again below this
  T held_dwell_s = T(0.3);
  /// The board re-initialises each leg's observer at its swing start (a
  /// reset window above 0): then the leg's last stance force is carried and
  /// decayed; without the re-initialisation the observer's own filter does
  /// that, and a carry would count the force twice.
  bool observer_resets_at_swing_start = true;
  T min_jacobian_det_m2 = T(0.002);  ///< a leg nearer singular than this (|det J|) gives no force: the step is held
};

enum class BodyForceConfigStatus : uint8_t {
  kOk = 0,
  kBadMass,       ///< total mass not in (0, 1000] kg
  kBadPeriod,     ///< period not in [10 us, 100 ms]
  kBadFilter,     ///< a time constant below the period or above 10 s
  kBadThreshold,  ///< release above held, or held not positive
  kBadDwell,      ///< dwell not in [0, 10] s
  kBadDeterminant,
};

enum BodyForceFault : uint8_t {
  kBodyForceOk = 0,
  kBodyForceImuUnusable = 1u << 0,  ///< the IMU sample was not usable (hal/body_imu.hpp): estimate held
  kBodyForceLegUnusable = 1u << 1,  ///< a leg's residual was flagged (a sensor or observer fault): estimate held
  kBodyForceLegSingular = 1u << 2,  ///< a leg's Jacobian was (nearly) singular: estimate held
};

/// One leg's share of the balance.
template <typename T> struct BodyForceLegInput {
  Vec2<T> residual_Nm = Vec2<T>::Zero();      ///< the board's r (hip, knee)
  Mat2<T> foot_jacobian_m = Mat2<T>::Zero();  ///< d(toe)/dq at the measured q, torso frame (rows x, z)
  bool valid = false;                         ///< the residual is a good estimate (no fault this tick)
  /// The leg is in swing. At the swing start the board re-initialises its
  /// observer (r := 0 for the reset window), while a filter that had not
  /// been reset would let the stance force decay over 1/K_O: the estimator
  /// carries the leg's last stance force and decays it so (input_time_constant_s),
  /// which is what keeps the balance's two terms in the same filter.
  bool swing = false;
};

template <typename T> struct BodyForceOutput {
  Vec2<T> force_body_N = Vec2<T>::Zero();   ///< filtered, in the body frame (x forward, z up)
  Vec2<T> force_world_N = Vec2<T>::Zero();  ///< the same in the world (x, z), by the IMU's pitch (0 without)
  T against_travel_N = T(0);                ///< -d force_world_x: positive holds the robot back
  bool held = false;                        ///< the latched "body held" decision
  uint8_t faults = kBodyForceOk;            ///< BodyForceFault bits of this step
};

template <typename T, int Legs> class BodyForceEstimator {
 public:
  static_assert(Legs >= 1 && Legs <= 8, "a legged robot");
  static constexpr std::size_t kLegs = static_cast<std::size_t>(Legs);

  UNTANGLE_SETUP static BodyForceConfigStatus check(const BodyForceConfig<T>& c) {
    if (!(c.total_mass_kg > T(0) && c.total_mass_kg <= T(1000))) return BodyForceConfigStatus::kBadMass;
    if (!(c.period_s >= T(1e-5) && c.period_s <= T(0.1))) return BodyForceConfigStatus::kBadPeriod;
    const auto tc_ok = [&c](T tau) { return tau >= c.period_s && tau <= T(10); };
    if (!tc_ok(c.input_time_constant_s) || !tc_ok(c.output_time_constant_s)) return BodyForceConfigStatus::kBadFilter;
    if (!(c.held_threshold_N > T(0) && c.release_threshold_N >= T(0) && c.release_threshold_N <= c.held_threshold_N))
      return BodyForceConfigStatus::kBadThreshold;
    if (!(c.held_dwell_s >= T(0) && c.held_dwell_s <= T(10))) return BodyForceConfigStatus::kBadDwell;
    if (!(c.min_jacobian_det_m2 > T(0))) return BodyForceConfigStatus::kBadDeterminant;
    return BodyForceConfigStatus::kOk;
  }

  /// Takes the configuration and starts from rest (reset()); a refused one changes nothing.
  UNTANGLE_SETUP BodyForceConfigStatus configure(const BodyForceConfig<T>& c) {
    const BodyForceConfigStatus s = check(c);
    if (s != BodyForceConfigStatus::kOk) return s;
    config_ = c;
    // Tustin for the input filter (the observer's own discretisation), backward Euler for the output.
    const T a = c.period_s / (T(2) * c.input_time_constant_s);
    input_keep_ = (T(1) - a) / (T(1) + a);
    input_gain_ = a / (T(1) + a);
    output_gain_ = c.period_s / (c.output_time_constant_s + c.period_s);
    dwell_steps_ = static_cast<int32_t>(c.held_dwell_s / c.period_s + T(0.5));
    configured_ = true;
    reset();
    return s;
  }

  /// Forget the history: the next usable step starts the filters from its own value.
  void reset() {
    primed_ = false;
    imu_in_prev_ = Vec2<T>::Zero();
    imu_filtered_ = Vec2<T>::Zero();
    output_ = BodyForceOutput<T>{};
    above_steps_ = 0;
    for (std::size_t i = 0; i < kLegs; ++i) {
      was_swing_[i] = false;
      carry_N_[i] = Vec2<T>::Zero();
      last_foot_N_[i] = Vec2<T>::Zero();
      jacobian_primed_[i] = false;
    }
  }

  /// One period. `travel_sign` is +1 forward, -1 backward (the direction the
  /// robot is trying to make progress in). A step with an unusable input
  /// holds the last estimate and decision and reports why.
  const BodyForceOutput<T>& step(const BodyImuSample<T>& imu, const BodyForceLegInput<T> (&legs)[kLegs],
                                 T travel_sign) {
    output_.faults = kBodyForceOk;
    if (!configured_) return output_;
    if (!usable(imu)) output_.faults |= kBodyForceImuUnusable;
    Vec2<T> legs_N = Vec2<T>::Zero();
    Vec2<T> foot_N[kLegs];
    for (std::size_t i = 0; i < kLegs; ++i) {
      const BodyForceLegInput<T>& leg = legs[i];
      if (!leg.valid) {
        output_.faults |= kBodyForceLegUnusable;
        continue;
      }
      // The residual is J^T F through the observer's low-pass, with J
      // turning as the leg does (the hip turns 0.07 rad in 40 ms of a 0.5 m/s
      // trot's stance: 5 N of a foot's 65 N would come out sideways). So the
      // Jacobian goes through the same filter, and F = Jf^-T r.
      const Mat2<T> J = filtered_jacobian(i, leg.foot_jacobian_m);
      const T det = determinant(J);
      if (abs_value(det) < config_.min_jacobian_det_m2 ||
          abs_value(determinant(leg.foot_jacobian_m)) < config_.min_jacobian_det_m2) {
        output_.faults |= kBodyForceLegSingular;
        continue;
      }
      const Vec2<T>& r = leg.residual_Nm;
      foot_N[i] = Vec2<T>(J(1, 1) * r(0) - J(1, 0) * r(1), -J(0, 1) * r(0) + J(0, 0) * r(1)) / det;
    }
    if (output_.faults != kBodyForceOk) return output_;
    for (std::size_t i = 0; i < kLegs; ++i) {
      // The stance force left at the swing start decays as the observer's filter would let it.
      if (!config_.observer_resets_at_swing_start)
        carry_N_[i] = Vec2<T>::Zero();
      else if (legs[i].swing && !was_swing_[i])
        carry_N_[i] = last_foot_N_[i];
      else if (!legs[i].swing)
        carry_N_[i] = Vec2<T>::Zero();
      else
        carry_N_[i] *= input_keep_;
      was_swing_[i] = legs[i].swing;
      last_foot_N_[i] = foot_N[i] + carry_N_[i];
      legs_N += last_foot_N_[i];
    }

    const Vec2<T> imu_N = Vec2<T>(imu.specific_force_x_mps2, imu.specific_force_z_mps2) * config_.total_mass_kg;
    if (!primed_) {
      // From rest at the first value: no start-up transient of a filter run up from zero.
      imu_filtered_ = imu_N;
      imu_in_prev_ = imu_N;
      output_.force_body_N = imu_N - legs_N;
      primed_ = true;
    } else {
      imu_filtered_ = imu_filtered_ * input_keep_ + (imu_N + imu_in_prev_) * input_gain_;
      imu_in_prev_ = imu_N;
      const Vec2<T> raw = imu_filtered_ - legs_N;  // both terms through the observer's low-pass
      output_.force_body_N += (raw - output_.force_body_N) * output_gain_;
    }
    const SinCos<T> pitch = imu.has_pitch ? sin_cos(imu.pitch_rad) : SinCos<T>{T(0), T(1)};
    // Body to world: the sagittal chain's rotation.
    output_.force_world_N = SagittalGeometry<T>::rotate(pitch, output_.force_body_N);
    output_.against_travel_N = travel_sign < T(0) ? output_.force_world_N.x() : -output_.force_world_N.x();
    update_held();
    return output_;
  }

  const BodyForceOutput<T>& output() const { return output_; }
  const BodyForceConfig<T>& config() const { return config_; }

 private:
  static T determinant(const Mat2<T>& J) { return J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0); }

  /// Leg i's Jacobian through the input filter (Tustin, as the IMU term).
  Mat2<T> filtered_jacobian(std::size_t i, const Mat2<T>& J) {
    if (!jacobian_primed_[i]) {
      jacobian_filtered_[i] = J;
      jacobian_prev_[i] = J;
      jacobian_primed_[i] = true;
    } else {
      jacobian_filtered_[i] = jacobian_filtered_[i] * input_keep_ + (J + jacobian_prev_[i]) * input_gain_;
      jacobian_prev_[i] = J;
    }
    return jacobian_filtered_[i];
  }

  void update_held() {
    const T against = output_.against_travel_N;
    if (output_.held) {
      if (against < config_.release_threshold_N) {
        output_.held = false;
        above_steps_ = 0;
      }
      return;
    }
    above_steps_ = against > config_.held_threshold_N ? above_steps_ + 1 : 0;
    if (above_steps_ > dwell_steps_) output_.held = true;
  }

  BodyForceConfig<T> config_{};
  bool configured_ = false;
  bool primed_ = false;
  T input_keep_ = T(0);
  T input_gain_ = T(0);
  T output_gain_ = T(0);
  int32_t dwell_steps_ = 0;
  int32_t above_steps_ = 0;
  Vec2<T> imu_in_prev_ = Vec2<T>::Zero();
  Vec2<T> imu_filtered_ = Vec2<T>::Zero();
  BodyForceOutput<T> output_{};
  bool was_swing_[kLegs] = {};
  Vec2<T> carry_N_[kLegs];
  Vec2<T> last_foot_N_[kLegs];
  bool jacobian_primed_[kLegs] = {};
  Mat2<T> jacobian_filtered_[kLegs];
  Mat2<T> jacobian_prev_[kLegs];
};

}  // namespace untangle
