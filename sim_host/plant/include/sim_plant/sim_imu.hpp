// The body IMU in the simulator: hal/body_imu.hpp's sample formed from the
// plant's truth, with seeded noise.
//
// In this project's deployment the IMU belongs to the planner's computer (the
// motor board has none), so this driver sits beside the board's port
// (sim_port.hpp), not in it: the planner reads it each tick. Assumed unit: an
// IMU at the torso centre, rigid with the torso, with an attitude filter that
// gives the pitch; white Gaussian noise on each channel (RMS per 1 kHz
// sample), no bias. The noise has its own random stream (seeded from the
// trial's seed through its own stream number), so adding the IMU leaves every
// other draw of a trial as it was.
#pragma once

#include <cstdint>
#include <random>

#include "hal/body_imu.hpp"
#include "sim_plant/plant.hpp"

namespace untangle {
namespace sim {

struct ImuSettings {
  /// RMS per sample. 0.05 m/s^2: a MEMS accelerometer of about 150 ug/sqrt(Hz)
  /// read at 1 kHz (0.7 N on Spirit-40's 13.3 kg). Assumed.
  double accel_noise_mps2 = 0.05;
  double gyro_noise_radps = 0.005;   ///< RMS per sample (assumed)
  double pitch_noise_rad = 0.002;    ///< RMS of the attitude filter's pitch (assumed)
  uint64_t seed = 1;                 ///< the IMU's own stream (simulation_setup: seeded_value(trial seed, its stream))
};

class SimBodyImu {
 public:
  explicit SimBodyImu(const ImuSettings& settings) : settings_(settings), rng_(settings.seed) {}

  /// The sample at control tick `tick`: the torso centre's acceleration (the
  /// plant's last step) less gravity, in the torso frame; pitch and its rate.
  BodyImuSample<double> sample(const Plant& plant, int64_t tick) {
    const Vec2d g(0.0, -plant.config().gravity_mps2);
    const Vec2d f = plant.world_to_body_direction(plant.body_acceleration() - g);
    BodyImuSample<double> s;
    s.tick = static_cast<uint32_t>(tick);
    s.specific_force_x_mps2 = f.x() + settings_.accel_noise_mps2 * noise_(rng_);
    s.specific_force_z_mps2 = f.y() + settings_.accel_noise_mps2 * noise_(rng_);
    s.pitch_rate_radps = plant.body_pitch_rate_radps() + settings_.gyro_noise_radps * noise_(rng_);
    s.pitch_rad = plant.body_pitch_rad() + settings_.pitch_noise_rad * noise_(rng_);
    s.has_pitch = true;
    s.valid = true;
    return s;
  }
  const ImuSettings& settings() const { return settings_; }

 private:
  ImuSettings settings_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace sim
}  // namespace untangle
