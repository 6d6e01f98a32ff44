// Closed loop with the Simulation: the default controller walking at 0.5 m/s
// into a rigid bar (stalls), a wire (breaks, walks on) and a bungee (caught).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim_obstacles/obstacle_field.hpp"
#include "sim_plant/simulation.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;

namespace {

ObstacleSpec cord(ObstacleType type, double x_m, double height_m) {
  ObstacleSpec s;
  s.type = type;
  s.x_m = x_m;
  s.height_m = height_m;
  return s;
}

/// A Simulation with the default controller and a field of obstacles attached.
struct Walk {
  Simulation sim{SimulationConfig{}};
  ObstacleField field;
  explicit Walk(const std::vector<ObstacleSpec>& specs) : field(specs, config_for(sim)) {
    sim.plant().set_external_loads(&field);
  }
  static ObstacleFieldConfig config_for(const Simulation& s) {
    ObstacleFieldConfig c;
    c.plant_steps_per_tick = s.plant_steps_per_tick();
    c.aisle_origin_x_m = s.plant().body_position().x();  // the body centre's start (0 for the Simulation)
    return c;
  }
  double x() const { return sim.state().body_position_m.x(); }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_GROUP(ClosedLoop){};

// Knee height walking: hip at 0.27 m, toe centre at 0.02 m, two 0.206 m links:
// the knee is 0.125 m below the hip, at about 0.145 m. A rigid bar there at
// x = 0.6 m: no progress over 2 s.
TEST(ClosedLoop, RigidBarAtKneeHeightStallsTheRobot) {
  const auto t0 = std::chrono::steady_clock::now();
  Walk w({cord(ObstacleType::kRigid, 0.6, 0.145)});
  w.sim.run_ticks(2500);
  const double x_stalled = w.x();
  w.sim.run_ticks(2000);
  const double progress_m = w.x() - x_stalled;
  std::printf("\n  rigid bar at 0.145 m, x 0.6 m: body x %.3f m at 2.5 s, progress over the next 2 s %.4f m, "
              "peak bar force %.1f N (%.2f s wall)\n",
              x_stalled, progress_m, w.field.status(0).max_force_N, seconds_since(t0));
  CHECK(w.field.status(0).max_force_N > 10.0);
  CHECK(std::fabs(progress_m) < 0.05);
  CHECK(x_stalled < 0.6);
  CHECK_FALSE(w.field.cleared(0));
}

// A 5 N wire at 0.12 m: the first leg that meets it breaks it; the robot walks on past.
TEST(ClosedLoop, WireBreaksAndTheRobotWalksOn) {
  const auto t0 = std::chrono::steady_clock::now();
  Walk w({cord(ObstacleType::kWire, 0.6, 0.12)});
  w.sim.run_ticks(4000);
  const ObstacleStatus& s = w.field.status(0);
  std::printf("\n  wire at 0.12 m, x 0.6 m: broken %d at %.4f s (peak %.2f N), body x %.3f m at 4 s, cleared %d"
              " (%.2f s wall)\n",
              s.broken ? 1 : 0, static_cast<double>(s.broken_at_step) * 1e-4, s.max_force_N, w.x(),
              w.field.cleared(0) ? 1 : 0, seconds_since(t0));
  CHECK(s.broken);
  CHECK(w.x() > 1.5);  // free walking covers ~1.9 m in 4 s with the start-up ramp
  CHECK(w.field.cleared(0));
}

// A bungee at 0.203 m, x = 0.6 m (anchor A of the 4-bungee course): the front
// legs are caught. Ground truth records the lower link, and the true obstacle
// torque on the knee opposes travel: for Spirit's knee axis +y, a force
// against travel on the shin gives a positive knee torque.
TEST(ClosedLoop, BungeeCatchesTheFrontLegsOnTheLowerLink) {
  const auto t0 = std::chrono::steady_clock::now();
  Walk w({cord(ObstacleType::kBungee, 0.6, 0.203)});
  int lower_ticks[kLegCount] = {0, 0, 0, 0};
  int upper_ticks[kLegCount] = {0, 0, 0, 0};
  double peak_knee_Nm[kLegCount] = {0, 0, 0, 0};
  double least_knee_Nm[kLegCount] = {1e9, 1e9, 1e9, 1e9};
  double least_hip_Nm[kLegCount] = {1e9, 1e9, 1e9, 1e9};
  double peak_hip_Nm[kLegCount] = {-1e9, -1e9, -1e9, -1e9};
  double first_contact_s = -1.0;
  for (int k = 0; k < 3000; ++k) {
    w.sim.step();
    const TickTruth& t = w.field.tick_truth();
    for (int i = 0; i < kLegCount; ++i) {
      const LegObstacleTruth& l = t.legs[static_cast<size_t>(i)];
      if (l.links != 0 && first_contact_s < 0.0) first_contact_s = w.sim.state().time_s;
      if (l.links & 1) ++upper_ticks[i];
      if (l.links & 2) {
        ++lower_ticks[i];
        peak_knee_Nm[i] = std::max(peak_knee_Nm[i], l.torque_Nm.y());
        least_knee_Nm[i] = std::min(least_knee_Nm[i], l.torque_Nm.y());
      }
      if (l.links != 0) {
        least_hip_Nm[i] = std::min(least_hip_Nm[i], l.torque_Nm.x());
        peak_hip_Nm[i] = std::max(peak_hip_Nm[i], l.torque_Nm.x());
      }
    }
  }
  std::printf("\n  bungee at 0.203 m, x 0.6 m: first contact %.3f s, body x %.3f m at 3 s, peak force %.1f N"
              " (%.2f s wall)\n",
              first_contact_s, w.x(), w.field.status(0).max_force_N, seconds_since(t0));
  for (int i = 0; i < kLegCount; ++i)
    std::printf("    %s: lower-link ticks %d, upper-link ticks %d, knee obstacle torque [%.4f, %.4f] N m on lower-link"
                " ticks, hip [%.3f, %.3f] N m\n",
                leg_name(i), lower_ticks[i], upper_ticks[i], least_knee_Nm[i], peak_knee_Nm[i], least_hip_Nm[i],
                peak_hip_Nm[i]);
  // The sign opposes travel on every tick (knee >= 0 with the lower link
  // touched; hip <= 0, s_hip = -1, whenever touched), and the knee torque is
  // clearly resolved (0.1 N m, ten times the observer's free-swing residual).
  // Its size is set by where the cord sits: at 0.203 m it rides down the upper
  // link into the crook of the knee, close to the knee axis.
  for (int i : {0, 2}) {  // FL, FR
    CHECK(lower_ticks[i] > 0);
    CHECK(least_knee_Nm[i] >= -1e-9);
    CHECK(peak_hip_Nm[i] <= 1e-9);
    CHECK(peak_knee_Nm[i] > 0.1);
  }
  for (int i : {1, 3}) LONGS_EQUAL(0, lower_ticks[i] + upper_ticks[i]);  // the rear legs never reach it
  CHECK(w.x() < 1.0);  // held: free walking would be at ~1.4 m
}

// Overlapping strands (a net, a vines tangle over it, two ropes and a bungee
// in the same 10 cm): the case that used to pinch a strand between the shin
// and the toe and launch the robot. Every plant step's forces stay within
// their bounds (the field's own report, read after every tick), the body
// stays a walking body, and the simulator keeps its speed.
TEST(ClosedLoop, OverlappingStrandsNeverExplode) {
  ObstacleSpec net;
  net.type = ObstacleType::kNet;
  net.x_m = 0.5;
  ObstacleSpec vines;
  vines.type = ObstacleType::kVines;
  vines.x_m = 0.45;
  Walk w({net, vines, cord(ObstacleType::kRope, 0.6, 0.10), cord(ObstacleType::kRope, 0.62, 0.12),
          cord(ObstacleType::kBungee, 0.65, 0.15)});
  const auto t0 = std::chrono::steady_clock::now();
  const int ticks = 6000;
  std::string violation;
  double fastest_mps = 0.0;
  size_t most_records = 0;
  for (int k = 0; k < ticks; ++k) {
    w.sim.step();
    if (violation.empty()) violation = w.field.law_violation();
    fastest_mps = std::max(fastest_mps, w.sim.plant().body_velocity().norm());
    most_records = std::max(most_records, w.field.tick_truth().contacts.size());
  }
  const double wall_s = seconds_since(t0);
  Walk free_walk({});
  const auto t1 = std::chrono::steady_clock::now();
  free_walk.sim.run_ticks(ticks);
  const double free_wall_s = seconds_since(t1);
  double peak_N = 0.0;
  for (int i = 0; i < w.field.obstacle_count(); ++i) peak_N = std::max(peak_N, w.field.status(i).max_force_N);
  std::printf("\n  overlapping net + vines + ropes + bungee: body x %.3f m at %.0f s, fastest body %.3f m/s, peak strand "
              "force %.1f N, at most %zu contact records in a tick, %.0fx real time (free walking %.0fx)\n",
              w.x(), ticks * 1e-3, fastest_mps, peak_N, most_records, ticks * 1e-3 / wall_s, ticks * 1e-3 / free_wall_s);
  STRCMP_EQUAL("", violation.c_str());
  CHECK(std::isfinite(w.x()));
  CHECK(fastest_mps < 3.0);  // walking is 0.5 m/s; 1,000 m/s was the failure
  CHECK(peak_N < 500.0);     // the stiffest strand here, a 5000 N/m rope, at 10 cm
}
