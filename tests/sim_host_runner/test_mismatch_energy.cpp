// The scenario's `mismatch:` keys (strict reading, defaults that change
// nothing) and the energy per metre of summary.json (energy_per_m_Jpm),
// against a second computation from the trial's own ticks.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim_cli/run_command.hpp"
#include "sim_runner/metrics.hpp"
#include "scenario_error.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/trial.hpp"

#include <CppUTest/TestHarness.h>

using sim_runner::parse_scenario;
using sim_runner::ScenarioError;
using untangle::sim::TickState;
using untangle::sim::Vec2d;

using sim_runner_test::parse_error;

namespace {

/// Every number of every tick a trial logs that the mismatch could touch.
class TickRecord : public sim_runner::TickSink {
 public:
  void start(const sim_runner::Scenario&, const sim_runner::TrialSimulation& trial) override { sim = trial.sim.get(); }
  void tick(const TickState& s, const sim_runner::LegReaction&) override {
    // The motors' work on the robot so far (the plant's energy ledger, up to the last step's start).
    if (sim != nullptr) actuator_J = sim->plant().energy_ledger().actuator_J;
    values.push_back(s.body_position_m.x());
    values.push_back(s.body_position_m.y());
    values.push_back(s.body_pitch_rad);
    values.push_back(s.electrical_power_W);
    for (const auto& l : s.legs) {
      for (int j = 0; j < 2; ++j) {
        values.push_back(l.q(j));
        values.push_back(l.tau_command_Nm(j));
        values.push_back(l.tau_applied_Nm(j));
        values.push_back(l.tau_measured_Nm(j));
        values.push_back(l.residual_Nm(j));
      }
      values.push_back(l.stuck ? 1.0 : 0.0);
    }
    energy_J += s.electrical_power_W * 1e-3;  // the control period
    last_x_m = s.body_position_m.x();
  }
  std::vector<double> values;
  const untangle::sim::Simulation* sim = nullptr;
  double actuator_J = 0.0;
  double energy_J = 0.0;
  double last_x_m = 0.0;
};

// A short free walk with a bungee ahead (contact and free ticks both).
const char* kWalk =
    "sim: {duration: 2.5, course_length: 3}\n"
    "obstacles:\n"
    "  - {type: bungee, x: 0.6, height: 0.15}\n";

}  // namespace

TEST_GROUP(MismatchKeys){};

TEST(MismatchKeys, DefaultsAreTheModel) {
  const sim_runner::Scenario s = parse_scenario("", "x.yaml");
  DOUBLES_EQUAL(0.0, s.mismatch.leg_mass, 0.0);
  DOUBLES_EQUAL(0.0, s.mismatch.joint_friction, 0.0);
  DOUBLES_EQUAL(0.0, s.mismatch.torque_constant, 0.0);
  DOUBLES_EQUAL(0.0, s.mismatch.current_bias_A, 0.0);
  const sim_runner::Scenario t = parse_scenario(
      "mismatch: {leg_mass: -0.5, joint_friction: 0.5, torque_constant: 0.1, current_bias: -0.25}\n", "x.yaml");
  DOUBLES_EQUAL(-0.5, t.mismatch.leg_mass, 0.0);
  DOUBLES_EQUAL(0.5, t.mismatch.joint_friction, 0.0);
  DOUBLES_EQUAL(0.1, t.mismatch.torque_constant, 0.0);
  DOUBLES_EQUAL(-0.25, t.mismatch.current_bias_A, 0.0);
}

TEST(MismatchKeys, OutOfRangeUnknownAndDuplicateKeysAreOneLine) {
  STRCMP_EQUAL(
      "scenarios/x.yaml:2: mismatch.leg_mass: 0.6 is too large: a relative error must be in [-0.5, 0.5] (the "
      "true robot's value is (1 + e) times the model's)",
      parse_error("gait: {speed: 0.5}\nmismatch: {leg_mass: 0.6}\n").c_str());
  STRCMP_CONTAINS(
      "scenarios/x.yaml:1: mismatch.torque_constant: -0.51 is too small: a relative error must be in [-0.5, 0.5]",
      parse_error("mismatch: {torque_constant: -0.51}\n").c_str());
  STRCMP_CONTAINS(
      "scenarios/x.yaml:1: mismatch.current_bias: 70 A is too large: a current bias must be within the "
      "phase-current ADC's range, [-65.532, 65.532] A",
      parse_error("mismatch: {current_bias: 70}\n").c_str());
  STRCMP_CONTAINS("scenarios/x.yaml:2: mismatch.leg_mas: unknown key (did you mean 'leg_mass'?)",
                  parse_error("mismatch:\n  leg_mas: 0.1\n").c_str());
  STRCMP_CONTAINS("scenarios/x.yaml:3: mismatch.joint_friction: duplicate key",
                  parse_error("mismatch:\n  joint_friction: 0.1\n  joint_friction: 0.2\n").c_str());
  STRCMP_CONTAINS("scenarios/x.yaml:1: mismatch.leg_mass: expected a number",
                  parse_error("mismatch: {leg_mass: \"0.1\"}\n").c_str());
}

// All four at 0 is the scenario without the section, bit for bit, at every
// tick; and each one, set, does change the trial (the key reaches the plant).
TEST(MismatchKeys, ZeroIsTodaysTrialBitForBit) {
  const std::string base = kWalk;
  TickRecord without, zeros;
  const sim_runner::TrialMetrics a = sim_runner::run_trial(parse_scenario(base, "a.yaml"), 0, 1, &without);
  const sim_runner::TrialMetrics b = sim_runner::run_trial(
      parse_scenario(base + "mismatch: {leg_mass: 0, joint_friction: 0, torque_constant: 0, current_bias: 0}\n",
                     "b.yaml"),
      0, 1, &zeros);
  CHECK(without.values.size() > 20000);
  CHECK(without.values == zeros.values);
  // And every summary field of the trial.
  const std::vector<sim_cli::TrialField> fa = sim_cli::trial_fields(a), fb = sim_cli::trial_fields(b);
  LONGS_EQUAL(fa.size(), fb.size());
  for (std::size_t k = 0; k < fa.size(); ++k) CHECK_TEXT(fa[k].value == fb[k].value, fa[k].key);
  CHECK(a.latencies_s == b.latencies_s);
  LONGS_EQUAL(a.contact_timeline.size(), b.contact_timeline.size());
  const std::string walk = "sim: {duration: 1.5, course_length: 3}\n";
  TickRecord plain;
  sim_runner::run_trial(parse_scenario(walk, "d.yaml"), 0, 1, &plain);
  for (const char* key : {"leg_mass: 0.1", "joint_friction: 0.1", "torque_constant: 0.1", "current_bias: 0.1"}) {
    TickRecord changed;
    sim_runner::run_trial(parse_scenario(walk + "mismatch: {" + key + "}\n", "c.yaml"), 0, 1, &changed);
    CHECK_TEXT(changed.values != plain.values, key);
  }
}

TEST_GROUP(EnergyPerMetre){};

// Hand-built ticks: 100 ticks at 200 W, 901 at 50 W, 1 ms each, while the
// body goes 0.5 m: (20 + 45.05) J / 0.5 m.
TEST(EnergyPerMetre, IsTheWholeTrialsEnergyOverTheDistance) {
  sim_runner::MetricsSettings settings;
  settings.control_period_s = 1e-3;
  for (Vec2d& s : settings.opposing_sign) s = Vec2d(-1.0, 1.0);
  sim_runner::MetricsRecorder rec(settings);
  sim_runner::LegReaction nominal;
  nominal.fill(sim_runner::ReactionState::kNominal);
  for (int k = 0; k <= 1000; ++k) {
    TickState s;
    s.tick = k;
    s.time_s = 1e-3 * k;
    s.body_position_m = Vec2d(0.5 * s.time_s, 0.27);
    s.electrical_power_W = k < 100 ? 200.0 : 50.0;
    for (auto& l : s.legs) l.stance = true;
    rec.add(s, 0, nominal);
  }
  const sim_runner::TrialMetrics m = rec.finish("timeout");
  DOUBLES_EQUAL(130.1, m.energy_per_m_Jpm.value(), 1e-9);
  // Under 5 cm there is no "per metre"; a sim_fault has no figures at all.
  CHECK(!sim_runner::energy_per_metre_Jpm(65.05, 0.049).has_value());
  DOUBLES_EQUAL(1301.0, sim_runner::energy_per_metre_Jpm(65.05, 0.05).value(), 1e-9);
  CHECK(!sim_runner::energy_per_metre_Jpm(65.05, -0.5).has_value());
  CHECK(!rec.finish("sim_fault").energy_per_m_Jpm.has_value());
}

// A real trial: the summary's figure against the power the trial logged at
// every tick, integrated here, over the body's own travel; and it is in
// summary.json's per-trial fields (and so in a sweep's rows).
TEST(EnergyPerMetre, MatchesTheTicksPowerIntegratedByTheTest) {
  TickRecord ticks;
  const sim_runner::TrialMetrics m = sim_runner::run_trial(parse_scenario(kWalk, "e.yaml"), 0, 1, &ticks);
  CHECK(ticks.last_x_m > 0.5);
  const double expected = ticks.energy_J / ticks.last_x_m;
  std::printf(
      "\n  2.5 s walk into a bungee: %.4f J over %.4f m = %.3f J/m (P_f %.2f W at %.3f m/s: %.1f J/m walking free)\n",
      ticks.energy_J, ticks.last_x_m, expected, m.P_f_W.value(), m.v_f_mps.value(),
      m.P_f_W.value() / m.v_f_mps.value());
  DOUBLES_EQUAL(expected, m.energy_per_m_Jpm.value(), 1e-9 * expected);
  // Physics, a third path: the electrical energy (each joint's tau qd + i^2 R,
  // clamped at 0) is at least the motors' net mechanical work, which the
  // plant's own ledger sums from the applied torques; and copper loss makes it
  // strictly more.
  std::printf("  motors' work (plant ledger) %.4f J <= electrical %.4f J\n", ticks.actuator_J, ticks.energy_J);
  CHECK(ticks.actuator_J > 1.0);
  CHECK(ticks.energy_J > 1.2 * ticks.actuator_J);
  bool written = false;
  for (const sim_cli::TrialField& f : sim_cli::trial_fields(m))
    written = written || std::string(f.key) == "energy_per_m_Jpm";
  CHECK(written);
  // A sim_fault trial writes it null, with every other figure.
  sim_runner::TrialMetrics faulted = m;
  faulted.outcome = "sim_fault";
  for (const sim_cli::TrialField& f : sim_cli::trial_fields(faulted))
    if (std::string(f.key) == "energy_per_m_Jpm") CHECK(std::holds_alternative<std::monostate>(f.value));
}
