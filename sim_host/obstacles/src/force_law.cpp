#include "sim_obstacles/force_law.hpp"

#include <algorithm>
#include <stdexcept>

namespace untangle {
namespace sim {

double law_force_N(const ForceLaw& law, double deflection_m, double deflection_rate_mps) {
  const double n = static_cast<double>(law.series_count);
  // Each element of the series takes d / n; its spring starts after its slack.
  const double e = deflection_m / n - law.slack_m;
  if (e <= 0.0) return 0.0;
  double f = e <= law.knee_deflection_m
                 ? law.stiffness_Npm * e
                 : law.stiffness_Npm * law.knee_deflection_m + law.beyond_knee_Npm * (e - law.knee_deflection_m);
  // Damping on the element's rate (d / n)' ; the contact pushes, never pulls.
  f += law.damping_Nspm * deflection_rate_mps / n;
  return std::max(0.0, f);
}

double law_energy_J(const ForceLaw& law, double deflection_m) {
  const double n = static_cast<double>(law.series_count);
  const double e = deflection_m / n - law.slack_m;
  if (e <= 0.0) return 0.0;
  // F(x) = f(x / n - slack), dx = n de: the series stores n times one element's energy.
  const double knee = law.knee_deflection_m;
  const double element_J =
      e <= knee ? 0.5 * law.stiffness_Npm * e * e
                : 0.5 * law.stiffness_Npm * knee * knee + law.stiffness_Npm * knee * (e - knee) +
                      0.5 * law.beyond_knee_Npm * (e - knee) * (e - knee);
  return n * element_J;
}

ForceLaw cord_force_law(const ObstacleSpec& s) {
  ForceLaw law;
  const double k = s.stiffness_Npm.value_or(0.0);
  switch (s.type) {
    case ObstacleType::kSoftBungee:
      law.series_count = kSoftBungeeSeries;
      [[fallthrough]];
    case ObstacleType::kBungee: {
      // force_scale scales the whole law (both stretches), as a stronger or
      // weaker cord of the same make would.
      const double scale = s.force_scale.value_or(1.0);
      law.stiffness_Npm = scale * k;
      law.knee_deflection_m = kBungeeKnee_m;
      law.beyond_knee_Npm = scale * kBungeeBeyondKnee_Npm;
      break;
    }
    case ObstacleType::kRope:
      law.stiffness_Npm = k;
      law.slack_m = s.slack_m.value_or(0.0);
      break;
    case ObstacleType::kRigid:
      law.stiffness_Npm = k;
      law.damping_Nspm = kRigidDamping_Nspm;
      break;
    case ObstacleType::kWire:
      law.stiffness_Npm = k;
      law.break_force_N = s.break_force_N.value_or(0.0);
      break;
    case ObstacleType::kNet:
    case ObstacleType::kVines:
      throw std::invalid_argument("cord_force_law: net and vines are made of strands, not one cord");
  }
  return law;
}

}  // namespace sim
}  // namespace untangle
