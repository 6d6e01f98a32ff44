// Closed loop: standing still, free walking at 0.5 m/s, and run-to-run
// determinism.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <Eigen/Core>

#include "sim_plant/simulation.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;

namespace {

struct WalkFigures {
  double mean_speed_mps = 0.0;
  double z_min_m = 1e9;
  double z_max_m = -1e9;
  double worst_slip_m = 0.0;          ///< largest toe slide within one contact
  double worst_tau_ratio = 0.0;       ///< max |applied tau| / tau_max over all joints
  double saturated_fraction = 0.0;    ///< share of joint-ticks with the command at the limit
  int ik_failures = 0;
  double mean_power_W = 0.0;
  double distance_m = 0.0;
};

/// 5 s of free walking at the default gait, figures taken after a 1 s start-up.
/// Computed once (plain data, no heap kept) and shared by the walking tests.
const WalkFigures& free_walk() {
  static bool done = false;
  static WalkFigures f;
  if (done) return f;
  const auto wall_start = std::chrono::steady_clock::now();
  Simulation sim(SimulationConfig{});
  const int64_t startup = 1000;
  const int64_t end = 5000;
  double v_sum = 0.0;
  double p_sum = 0.0;
  int64_t saturated = 0;
  double x_start = 0.0;
  for (int64_t k = 0; k < end; ++k) {
    sim.step();
    const TickState& s = sim.state();
    if (s.tick == startup) x_start = s.body_position_m.x();
    if (s.tick <= startup) continue;
    v_sum += s.body_velocity_mps.x();
    p_sum += s.electrical_power_W;
    f.z_min_m = std::min(f.z_min_m, s.body_position_m.y());
    f.z_max_m = std::max(f.z_max_m, s.body_position_m.y());
    for (int i = 0; i < kLegCount; ++i) {
      const LegTickState& l = s.legs[static_cast<size_t>(i)];
      f.worst_slip_m = std::max(f.worst_slip_m, l.slip_m);
      if (l.ik != IkStatus::kOk) ++f.ik_failures;
      for (int j = 0; j < kLegJoints; ++j) {
        const double limit = sim.plant().leg(i).params().joints[j].tau_max_Nm;
        f.worst_tau_ratio = std::max(f.worst_tau_ratio, std::fabs(l.tau_applied_Nm(j)) / limit);
        f.worst_tau_ratio = std::max(f.worst_tau_ratio, std::fabs(l.tau_command_Nm(j)) / limit);
        if (std::fabs(l.tau_command_Nm(j)) >= limit) ++saturated;
      }
    }
  }
  const double n = static_cast<double>(end - startup);
  f.mean_speed_mps = v_sum / n;
  f.mean_power_W = p_sum / n;
  f.saturated_fraction = static_cast<double>(saturated) / (n * kLegCount * kLegJoints);
  f.distance_m = sim.state().body_position_m.x() - x_start;
  done = true;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf("\n  free walk: 5 s simulated in %.3f s wall (%.0f x real time, shared machine)", wall_s, 5.0 / wall_s);
  std::printf("\n  free walk 1-5 s: mean speed %.4f m/s (distance/time %.4f), height [%.4f, %.4f] m, worst slip %.2f mm,"
              " peak |tau|/limit %.2f, saturated %.3f %%, power %.1f W\n",
              f.mean_speed_mps, f.distance_m / 4.0, f.z_min_m, f.z_max_m, 1e3 * f.worst_slip_m, f.worst_tau_ratio,
              100.0 * f.saturated_fraction, f.mean_power_W);
  return f;
}

/// Every double of a tick's state, as bits, for exact comparison.
void append_bits(const TickState& s, std::array<uint64_t, 128>& out, size_t& n) {
  auto put = [&](double v) {
    uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    out[n++] = b;
  };
  n = 0;
  put(s.time_s);
  put(s.body_position_m.x());
  put(s.body_position_m.y());
  put(s.body_velocity_mps.x());
  put(s.body_velocity_mps.y());
  put(s.electrical_power_W);
  for (const LegTickState& l : s.legs) {
    for (int j = 0; j < 2; ++j) {
      put(l.q(j));
      put(l.qd(j));
      put(l.tau_command_Nm(j));
      put(l.tau_applied_Nm(j));
      put(l.contact_force_N(j));
    }
    put(l.slip_m);
    put(l.phase);
  }
}

}  // namespace

TEST_GROUP(Standing){};

// Standing on four feet at 0.27 m: in steady state the feet carry the whole
// robot (13.3 kg: 130.5 N) with no net moment about the centre of mass (the
// legs' COM is behind the torso centre, knees back, so the back feet carry a
// little more than a quarter), and each stance leg's joint torques are its
// static load G(q) - J^T f for the force f its foot measures. Tolerance 0.1
// N m on torques of about 5 N m (hip) and 9 N m (knee) and 0.5 N on the
// forces: what is left is the stance PD acting on the few-mm contact sag.
TEST(Standing, StanceTorquesMatchTheStaticLoad) {
  SimulationConfig c;
  c.controller.gait.stand_still = true;
  Simulation sim(c);
  sim.run_ticks(2000);
  const Plant& plant = sim.plant();
  const double weight_N = plant.total_mass_kg() * 9.81;
  double worst_tau = 0.0;
  Vec2d total_force = Vec2d::Zero();
  double moment_about_com = 0.0;
  // COM of the whole robot (world x): torso and pods (symmetric about the centre), then the legs' links.
  double mass_x = (plant.body_mass_kg()) * plant.body_position().x();
  for (int i = 0; i < kLegCount; ++i) {
    const Leg& leg = plant.leg(i);
    const LegTickState& l = sim.state().legs[static_cast<size_t>(i)];
    for (int link = 0; link < 2; ++link)
      mass_x += leg.params().links[link].mass_kg *
                plant.body_to_world(leg.point_position(l.q, link, leg.params().links[link].com_m)).x();
  }
  const double com_x = mass_x / plant.total_mass_kg();
  for (int i = 0; i < kLegCount; ++i) {
    const LegTickState& l = sim.state().legs[static_cast<size_t>(i)];
    const Leg& leg = plant.leg(i);
    const Vec2d f_torso = plant.world_to_body_direction(l.contact_force_N);
    const Vec2d expected = leg.gravity(l.q) - leg.foot_jacobian(l.q).transpose() * f_torso;
    CHECK(l.in_contact);
    for (int j = 0; j < 2; ++j) worst_tau = std::max(worst_tau, std::fabs(l.tau_applied_Nm(j) - expected(j)));
    total_force += l.contact_force_N;
    const Vec2d d = plant.foot_world(i) - Vec2d(com_x, plant.body_position().y());
    moment_about_com += d.y() * l.contact_force_N.x() - d.x() * l.contact_force_N.y();
  }
  DOUBLES_EQUAL(weight_N, total_force.y(), 0.5);
  DOUBLES_EQUAL(0.0, total_force.x(), 0.5);
  DOUBLES_EQUAL(0.0, moment_about_com, 0.1);   // N m: a 1 cm COM error at the full weight would be 1.3
  DOUBLES_EQUAL(0.0, plant.body_pitch_rad(), 2e-3);
  const double worst_force = std::max(std::fabs(total_force.y() - weight_N), std::fabs(total_force.x()));
  CHECK(sim.state().body_velocity_mps.norm() < 2e-3);
  CHECK(sim.plant().body_acceleration().norm() < 1e-2);
  const LegTickState& fl = sim.state().legs[0];
  std::printf("\n  standing: FL tau (%.3f, %.3f) N m, worst torque error %.4f N m, worst force error %.3f N, height %.4f m\n",
              fl.tau_applied_Nm(0), fl.tau_applied_Nm(1), worst_tau, worst_force, sim.state().body_position_m.y());
  // Standing still the joints do no work: the electrical power is the copper
  // loss alone, sum (tau / kt)^2 R.
  double copper_W = 0.0;
  for (int i = 0; i < kLegCount; ++i)
    for (int j = 0; j < 2; ++j) {
      const auto& jp = sim.plant().leg(i).params().joints[j];
      const double current_A = sim.state().legs[static_cast<size_t>(i)].tau_applied_Nm(j) / jp.torque_constant_NmpA;
      copper_W += current_A * current_A * jp.winding_resistance_ohm;
    }
  std::printf("  standing: electrical power %.3f W, copper loss %.3f W\n", sim.state().electrical_power_W, copper_W);
  DOUBLES_EQUAL(copper_W, sim.state().electrical_power_W, 0.01 * copper_W);
  CHECK(worst_tau < 0.1);
  CHECK(worst_force < 0.5);
  DOUBLES_EQUAL(0.27, sim.state().body_position_m.y(), 0.005);
}

TEST_GROUP(FreeWalking){};

TEST(FreeWalking, HoldsTheCommandedSpeed) {
  const WalkFigures& f = free_walk();
  DOUBLES_EQUAL(0.5, f.mean_speed_mps, 0.05);
  DOUBLES_EQUAL(0.5 * 4.0, f.distance_m, 0.2);
  LONGS_EQUAL(0, f.ik_failures);
}

// Body height band: within 1 cm of the commanded 0.27 m.
TEST(FreeWalking, HoldsTheBodyHeight) {
  const WalkFigures& f = free_walk();
  CHECK(f.z_min_m > 0.26);
  CHECK(f.z_max_m < 0.28);
}

// No toe slides more than 5 mm within one stance (the tangential spring creeps
// a little at every touchdown; a real slip would be centimetres).
TEST(FreeWalking, FeetDoNotSlip) { CHECK(free_walk().worst_slip_m < 0.005); }

TEST(FreeWalking, StaysWithinTheTorqueLimits) { CHECK(free_walk().worst_tau_ratio <= 1.0); }

// Same configuration, two runs: bit-identical state at every tick.
TEST(FreeWalking, TwoRunsAreBitIdentical) {
  Simulation a(SimulationConfig{});
  Simulation b(SimulationConfig{});
  std::array<uint64_t, 128> bits_a{};
  std::array<uint64_t, 128> bits_b{};
  size_t na = 0;
  size_t nb = 0;
  bool same = true;
  for (int k = 0; k < 2000 && same; ++k) {
    a.step();
    b.step();
    append_bits(a.state(), bits_a, na);
    append_bits(b.state(), bits_b, nb);
    same = na == nb && a.state().tick == b.state().tick && bits_a == bits_b;
  }
  CHECK(same);
  LONGS_EQUAL(2000, a.state().tick);
}

// The invariant monitor's energy balance on a walk: the residual (E - E0 -
// work) is the integrator's error, first order in the step, so halving the
// step halves it; the ground can only take energy (work + stored <= 0 to
// within the same error). This is what the tolerances of invariants.hpp stand on.
namespace {

struct LedgerFigures {
  double worst_residual_J = 0.0;
  double worst_ground_J = -1e300;
  double throughput_J = 0.0;
  bool fault = false;
};

LedgerFigures walk_ledger(double step_s) {
  SimulationConfig c;
  c.plant.step_s = step_s;
  Simulation sim(c);
  LedgerFigures out;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    const Plant::EnergyLedger& e = sim.plant().energy_ledger();
    out.worst_residual_J = std::max(out.worst_residual_J, std::fabs(e.residual_J()));
    out.worst_ground_J = std::max(out.worst_ground_J, e.ground_given_J());
    out.throughput_J = e.throughput_J;
  }
  out.fault = sim.fault().has_value();
  return out;
}

}  // namespace

TEST(FreeWalking, EnergyResidualIsFirstOrderInTheStep) {
  const LedgerFigures coarse = walk_ledger(1e-3 / 3.0);
  const LedgerFigures fine = walk_ledger(1e-3 / 6.0);
  std::printf("\n  walk 3 s: worst |E - E0 - W| %.3f J (%.3f J at dt/2: ratio %.2f) of %.0f J through;"
              " ground work + stored at most %.3f J (%.3f)\n",
              coarse.worst_residual_J, fine.worst_residual_J, coarse.worst_residual_J / fine.worst_residual_J,
              coarse.throughput_J, coarse.worst_ground_J, fine.worst_ground_J);
  CHECK_FALSE(coarse.fault);
  CHECK_FALSE(fine.fault);
  CHECK(coarse.worst_residual_J / fine.worst_residual_J > 1.6);
  CHECK(coarse.worst_residual_J / fine.worst_residual_J < 2.4);
  const InvariantLimits limits{};
  CHECK(coarse.worst_residual_J < 0.25 * limits.energy_tolerance_J);
  CHECK(coarse.worst_ground_J < 0.25 * limits.passivity_tolerance_J);
}

// ---- The pitching body: free walks across the gait schema must not fall or drift.

namespace {

struct PitchWalk {
  bool fell = false;
  bool fault = false;
  double fall_time_s = -1.0;
  double mean_speed_mps = 0.0;  ///< after 1 s of start-up
  double worst_pitch_rad = 0.0;
};

struct PitchWalkSpec {
  double speed_mps = 0.5;
  double period_s = 0.54;
  double duty = 0.5;
  double body_height_m = 0.27;
  int encoder_bits = 16;
  /// The runner's seeded start: every offset moved by this share of the period (whole ticks).
  double phase_shift = 0.0;
};

SimulationConfig pitch_walk_config(const PitchWalkSpec& w) {
  SimulationConfig c;
  c.controller.gait.speed_mps = w.speed_mps;
  c.controller.gait.period_s = w.period_s;
  c.controller.gait.duty = w.duty;
  c.controller.gait.body_height_m = w.body_height_m;
  const double period_ticks = std::round(w.period_s / c.control_period_s);
  const double shift = std::round(w.phase_shift * period_ticks);
  for (double& o : c.controller.gait.phase_offset) o = std::fmod(std::round(o * period_ticks) + shift, period_ticks) / period_ticks;
  c.board.sensors.encoder_bits = w.encoder_bits;
  // Backward: the mirrored posture, knees away from the travel (as the runner sets it).
  if (w.speed_mps < 0.0) {
    c.plant.posture = LegPosture::kKneeForward;
    c.board.travel = TravelDirection::kBackward;
  }
  return c;
}

PitchWalk pitch_walk(const SimulationConfig& config, double seconds = 6.0) {
  PitchWalk out;
  Simulation sim(config);
  const int64_t startup = 1000;
  const int64_t end = static_cast<int64_t>(std::llround(seconds / config.control_period_s));
  double v_sum = 0.0;
  for (int64_t k = 0; k < end; ++k) {
    sim.step();
    if (sim.fault()) {
      out.fault = true;
      break;
    }
    out.worst_pitch_rad = std::max(out.worst_pitch_rad, std::fabs(sim.plant().body_pitch_rad()));
    if (k >= startup) v_sum += sim.plant().body_velocity().x();
    if (has_fallen(sim.plant())) {
      out.fell = true;
      out.fall_time_s = sim.state().time_s;
      break;
    }
  }
  out.mean_speed_mps = v_sum / static_cast<double>(std::max<int64_t>(1, end - startup));
  return out;
}

/// Walks, does not fall, does not run away or the wrong way, pitch within `pitch_bound_rad`.
void check_walks(const PitchWalkSpec& w, double pitch_bound_rad, const char* what) {
  const PitchWalk r = pitch_walk(pitch_walk_config(w));
  std::printf("\n  %s: v %+.2f T %.2f duty %.2f h %.2f %d bit: %s, mean speed %+.3f m/s, worst pitch %.3f rad", what,
              w.speed_mps, w.period_s, w.duty, w.body_height_m, w.encoder_bits,
              r.fault ? "FAULT" : r.fell ? "FELL" : "walks", r.mean_speed_mps, r.worst_pitch_rad);
  if (r.fell) std::printf(" (fell at %.3f s)", r.fall_time_s);
  CHECK_FALSE(r.fault);
  CHECK_FALSE(r.fell);
  CHECK(std::fabs(r.mean_speed_mps) <= 1.5 * std::fabs(w.speed_mps) + 0.15);
  // Not the other way: at the smallest speeds only the drift bound above applies.
  if (std::fabs(w.speed_mps) >= 0.1) CHECK(r.mean_speed_mps * w.speed_mps > 0.0);
  CHECK(r.worst_pitch_rad < pitch_bound_rad);
}

}  // namespace

TEST_GROUP(PitchingWalk){};

// Cause: the board's one-tick encoder difference (one 8-bit count in 1 ms =
// 24.5 rad/s) through kd, and the board holding a reading whose current sat at
// the rail. Without NominalControllerConfig::joint_speed_window_ticks (set it
// to 0) every 8-bit walk of the sweep fell (188 of 189), the default gait at 0.6 s.
TEST(PitchingWalk, EightBitEncodersDoNotThrowTheRobotOver) {
  PitchWalkSpec w;
  w.encoder_bits = 8;
  check_walks(w, 0.05, "8-bit encoders, default gait");
  w.period_s = 1.0;
  w.phase_shift = 0.07;
  check_walks(w, 0.05, "8-bit encoders, period 1 s");
}

// Cause: a stride the legs cannot sweep (v duty T beyond twice the half
// stride at the body height), and in the trot's two-foot stance a front toe
// trailing so far that the body centre passes ahead of it. Without the support
// limit (support_margin_m = -1) this 2 s trot at 0.5 m/s and 0.2 m unloads the
// back foot and pitches over the front one at 0.96 s (worst pitch 0.26 rad).
// The stride limit caps the command at 2 half / (duty T) (0.35 m/s here).
TEST(PitchingWalk, StrideBeyondReachWalksSlowerInsteadOfFalling) {
  PitchWalkSpec w;
  w.speed_mps = 0.5;
  w.period_s = 2.0;
  w.body_height_m = 0.2;
  const SimulationConfig c = pitch_walk_config(w);
  NominalController probe(c.controller, robot_model_of(Plant(c.plant)));
  check_walks(w, 0.15, "stride beyond reach");
  const PitchWalk r = pitch_walk(c);
  CHECK(r.mean_speed_mps <= probe.stride_speed_limit_mps() + 0.05);
  CHECK(probe.stride_speed_limit_mps() < w.speed_mps);
}

// Cause: at start-up a stance leg stands under its hip and has a whole
// stance, not half of one, to sweep, and a body running ahead of v_ref sweeps
// the toes farther than the foothold plan: without stance_reach_guard_enabled
// the 1 m/s, 1 s trot falls at 3.0 s and the 1.5 m/s backward one (runner seed 2) at 1.9 s.
TEST(PitchingWalk, StartUpDoesNotSweepAStanceLegPastItsReach) {
  PitchWalkSpec w;
  w.speed_mps = 1.0;
  w.period_s = 1.0;
  check_walks(w, 0.1, "start-up at 1 m/s, period 1 s");
  w.speed_mps = -1.5;
  w.period_s = 0.54;
  check_walks(w, 0.1, "start-up backward at 1.5 m/s");
}

// Points of the scenario schema (duty >= 0.5, period <= 2 s): backward,
// 0.01 and 1.5 m/s, period 0.4 and 1.0 s, duty 0.5 and 0.8, height 0.2 and
// 0.33 m, 8 and 16 bits, a seeded start. Pitch within 0.15 rad.
TEST(PitchingWalk, SchemaPointsWalkWithoutFallingOrDrifting) {
  const double speeds[] = {-0.5, 0.01, 1.5};
  const double heights[] = {0.2, 0.33};
  const int bits[] = {8, 16};
  struct Gait {
    double period_s, duty;
  };
  const Gait gaits[] = {{0.4, 0.5}, {1.0, 0.5}, {1.0, 0.8}};
  int k = 0;
  for (double v : speeds)
    for (double h : heights)
      for (int b : bits)
        for (const Gait& g : gaits) {
          PitchWalkSpec w;
          w.speed_mps = v;
          w.period_s = g.period_s;
          w.duty = g.duty;
          w.body_height_m = h;
          w.encoder_bits = b;
          w.phase_shift = 0.01 * static_cast<double>(k++ % 10);
          check_walks(w, 0.15, "schema point");
        }
  std::printf("\n");
}
