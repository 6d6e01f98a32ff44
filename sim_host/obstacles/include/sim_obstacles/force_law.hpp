// Force laws of the obstacles (docs/METHOD.md section 7): how hard a cord, bar or
// strand pushes back when its contact point is deflected sideways by a
// distance d from its rest point.
//
// One family covers every type:
//   e = d / n - slack                        (n elements in series, slack per element)
//   F = 0                                     for e <= 0
//   F = k1 e                                  for 0 < e <= e_knee
//   F = k1 e_knee + k2 (e - e_knee)           beyond
//   F += c dd (deflection rate), F >= 0       (damping, used by the rigid bar only)
// n elements in series each carry the same force and share the deflection
// equally, so the series law is the single law at d / n: stiffness 1/n.
#pragma once

#include "sim_obstacles/obstacle_spec.hpp"

namespace untangle {
namespace sim {

struct ForceLaw {
  double stiffness_Npm = 0.0;         ///< k1: below the knee
  double knee_deflection_m = 1e9;     ///< e_knee, per element
  double beyond_knee_Npm = 0.0;       ///< k2: beyond the knee
  double slack_m = 0.0;               ///< per element: no force until the slack is taken up
  int series_count = 1;               ///< identical elements in series
  double damping_Nspm = 0.0;          ///< on the deflection rate, only while the spring is loaded
  double break_force_N = 0.0;         ///< > 0: the obstacle breaks when its force goes above this
};

/// Restoring force magnitude (>= 0) at deflection d (>= 0) and deflection rate dd.
double law_force_N(const ForceLaw& law, double deflection_m, double deflection_rate_mps = 0.0);

/// The elastic energy stored at deflection d (J): the integral of the spring
/// force (no damping) from 0 to d, in closed form.
double law_energy_J(const ForceLaw& law, double deflection_m);

/// The law of one cord-like obstacle (every type but net and vines, whose
/// strands get their laws in the field), from a spec with defaults filled.
ForceLaw cord_force_law(const ObstacleSpec& filled);

// ---- Constants of the laws (docs/METHOD.md section 7; "assumed" = not from the paper)
constexpr double kBungeeRestLength_m = 1.2;        ///< paper (informational: the sideways law is given directly)
constexpr double kBungeeStiffness_Npm = 250.0;     ///< paper, below 8 cm
constexpr double kBungeeKnee_m = 0.08;             ///< paper
constexpr double kBungeeBeyondKnee_Npm = 70.0;     ///< paper, beyond 8 cm
constexpr int kSoftBungeeSeries = 3;               ///< paper: three bungees in series
constexpr double kRopeSlack_m = 0.05;              ///< assumed
constexpr double kRopeTautStiffness_Npm = 5000.0;  ///< assumed
/// Rigid bar: a stiff spring-damper. 2e5 N/m is ten times the ground contact
/// and deflects 0.1 mm under 20 N ("effectively unyielding"). Stability under
/// the plant's semi-implicit Euler at its 1/3 ms step needs omega dt < 2 and
/// c dt / m < 2 for the lightest effective mass at a contact point; even at
/// 0.05 kg (the shin alone, without its knee rotor) omega dt = 0.67 and c dt / m = 1.3.
constexpr double kRigidStiffness_Npm = 2.0e5;      ///< assumed (see above)
/// About 0.4 of critical for 0.3 kg (the shin with the knee rotor reflected to the foot):
/// it stops the contact ringing; it pushes only (the total force never pulls).
constexpr double kRigidDamping_Nspm = 200.0;       ///< assumed
constexpr double kWireStiffness_Npm = 1000.0;      ///< assumed: taut thin wire (breaks at 5 mm)
constexpr double kWireBreakForce_N = 5.0;          ///< assumed
constexpr double kNetStrandStiffness_Npm = 200.0;  ///< assumed: one net strand, held loosely by the mesh
constexpr double kVineStiffnessMin_Npm = 50.0;     ///< assumed: vines log-uniform in [min, max]
constexpr double kVineStiffnessMax_Npm = 500.0;    ///< assumed
constexpr double kDefaultCordHeight_m = 0.15;      ///< assumed, for cords, bars and wires without a height
constexpr double kNetHeight_m = 0.076;             ///< paper (average height)
constexpr double kNetMesh_m = 0.14;                ///< paper
constexpr double kNetLength_m = 1.0;               ///< assumed ("the whole aisle": 1 m of it)
constexpr double kVinesDepth_m = 0.08;             ///< paper ("about 8 cm deep")
constexpr double kVinesDensity_per_m = 20.0;       ///< assumed
constexpr double kVinesLength_m = 2.0;             ///< assumed
/// Vines lower than this fraction of the depth lie under the feet (stepped
/// on, not caught); the planar model leaves them out.
constexpr double kVinesLowestFraction = 0.25;      ///< assumed

}  // namespace sim
}  // namespace untangle
