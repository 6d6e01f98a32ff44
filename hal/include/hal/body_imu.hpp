// The body's inertial measurement unit: what a port's IMU driver reports.
//
// One sample per read, in the body (torso) frame of the planar robot: x
// forward, z up, pitch about +y (nose down positive, the plant's and
// BodyEstimate's convention). The accelerometer gives the specific force
// f = a - g (m/s^2): standing still and level it reads (0, +9.81). A unit
// with an attitude filter also gives the pitch; one without sets has_pitch
// false and the user integrates the rate or takes the pitch elsewhere.
//
// In this project's deployment the IMU belongs to the planner's computer,
// not to the motor board (the board has no IMU): the planner reads it and
// runs observer/body_force_estimator.hpp. The interface lives here, below
// every other layer, so that a board with an IMU could read it through the
// same type.
//
// A port's IMU driver is a static class passed as a template parameter (no
// virtual functions, no heap, no exceptions), as the actuator and clock
// drivers are:
//
//   struct MyImu {
//     static bool read(BodyImuSample<float>& out);  // false: no new sample since the last read
//   };
//
// A sample the driver cannot vouch for (a bus error, a saturated axis, a
// unit still starting up) is returned with valid = false, never with
// invented numbers: the estimator then holds its last estimate.
#pragma once

#include <cstdint>

#include "hal/actuator.hpp"  // detail::is_finite_value

namespace untangle {

template <typename T> struct BodyImuSample {
  uint32_t tick = 0;               ///< control tick of the measurement (hal/clock.hpp's counter)
  T specific_force_x_mps2 = T(0);  ///< accelerometer, body x (forward): a_x - g_x
  T specific_force_z_mps2 = T(0);  ///< accelerometer, body z (up): a_z - g_z (+9.81 at rest, level)
  T pitch_rate_radps = T(0);       ///< gyro about body +y
  T pitch_rad = T(0);              ///< the unit's attitude estimate (meaningful only with has_pitch)
  bool has_pitch = false;          ///< the unit gives an attitude estimate
  bool valid = false;              ///< every field above is a real measurement
};

/// True when a sample can be used: valid, and each field it claims finite
/// (comparisons only: the core has no libm, a fixed-point T is always finite).
template <typename T> constexpr bool usable(const BodyImuSample<T>& s) {
  return s.valid && detail::is_finite_value(s.specific_force_x_mps2) &&
         detail::is_finite_value(s.specific_force_z_mps2) && detail::is_finite_value(s.pitch_rate_radps) &&
         (!s.has_pitch || detail::is_finite_value(s.pitch_rad));
}

}  // namespace untangle
