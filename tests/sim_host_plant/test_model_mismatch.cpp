// Model mismatch (PlantMismatch, SensorSettings::current_bias_A): the true
// robot differs from the one the board knows. Checked on a rig where the
// answer has a closed form: the torso held, no ground, every leg held in the
// air at rest by the board's impedance law. At rest the plant's motor torque
// balances gravity, tau_applied = G_plant(q), and the observer's residual
// settles at r = G_model(q) - tau_measured (momentum observer with no motion:
// dp/dt = tau_m - G + tau_ext = 0). G_plant and G_model are computed here
// from leg_model with the two parameter sets, scaled by this test, not read
// from the plant.
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include <Eigen/Core>

#include "sim_plant/simulation.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;

namespace {

/// Every leg held at the angles it stood at, by a stiff impedance command
/// with no feed-forward: the board's PD carries gravity. The angles are taken
/// from the board's status at tick 10 (before, no status has come back yet:
/// the motors are off for those 10 ms).
class HoldController : public Controller {
 public:
  ControllerOutput compute(const ControllerInput& in) override {
    ControllerOutput out;
    if (in.tick < 10) return out;
    if (!captured_) {
      for (int i = 0; i < kLegCount; ++i) hold_[static_cast<size_t>(i)] = in.legs[static_cast<size_t>(i)].q;
      captured_ = true;
    }
    for (int i = 0; i < kLegCount; ++i) {
      for (int j = 0; j < kLegJoints; ++j) {
        sim::JointCommand& c = out.legs[static_cast<size_t>(i)].joints[static_cast<size_t>(j)];
        c.mode = ActuatorMode::kImpedance;
        c.q_des_rad = hold_[static_cast<size_t>(i)](j);
        c.kp_Nmprad = 60.0;
        c.kd_Nmsprad = 1.5;
      }
    }
    return out;
  }

 private:
  bool captured_ = false;
  std::array<Vec2d, kLegCount> hold_{};
};

/// Legs in the air: torso fixed, no ground, no sensor noise (the closed forms
/// are for the mean), the default strategy (no reaction).
SimulationConfig air_rig(const PlantMismatch& mismatch, double bias_A = 0.0) {
  SimulationConfig c;
  c.plant.body_fixed = true;
  c.plant.ground_contact = false;
  c.plant.mismatch = mismatch;
  c.board.sensors.current_noise_A = 0.0;
  // 24-bit encoders: at 16 bits the PD on the count steps (1e-4 rad: a
  // 0.1 rad/s speed step per count) keeps the legs in a small limit cycle.
  c.board.sensors.encoder_bits = 24;
  c.board.sensors.current_bias_A = bias_A;
  return c;
}

/// Spirit-40's leg `i` (knees backward) under world gravity, link masses times `mass_factor`.
Leg spirit_leg(int i, double mass_factor) {
  LegParams<double, 2> p = spirit40_planar_params<double>(kCorners[i]);
  p.gravity_mps2 = Vec3<double>(0.0, 0.0, -9.81);
  for (LinkParams<double>& l : p.links) l.mass_kg *= mass_factor;
  Leg leg;
  CHECK(leg.set_params(p) == ParamStatus::kOk);
  return leg;
}

/// Runs the rig for `ticks`, then returns it (at rest: speeds under 1e-4 rad/s checked).
std::unique_ptr<Simulation> settled(const SimulationConfig& c, int64_t ticks = 1500) {
  auto sim = std::make_unique<Simulation>(c, std::make_unique<HoldController>());
  sim->run_ticks(ticks);
  if (sim->fault()) std::printf("\n  rig fault: %s %s\n", sim->fault()->invariant.c_str(), sim->fault()->values.c_str());
  CHECK(!sim->fault());
  LONGS_EQUAL(ticks, sim->tick());
  for (int i = 0; i < kLegCount; ++i) CHECK(sim->plant().leg_state(i).qd.cwiseAbs().maxCoeff() < 1e-4);
  return sim;
}

/// On to the tick where leg `i` has been in stance on the board for 200 ticks:
/// the residual has then run at least 0.44 s since the swing-start
/// re-initialisation (11 observer time constants).
void run_to_end_of_stance(Simulation& sim, int i) {
  int stance_ticks = 0;
  for (int k = 0; k < 1200; ++k) {
    sim.step();
    stance_ticks = sim.state().legs[static_cast<size_t>(i)].stance ? stance_ticks + 1 : 0;
    if (stance_ticks == 200) return;
  }
  FAIL("no 200 ticks of stance within 1.2 s");
}

}  // namespace

TEST_GROUP(ModelMismatch){};

// Torque constant: the motor makes (1 + e) times the torque the board
// commands, at every tick (the envelope does not bind at rest), and the board,
// converting the true current back with its nominal k_t, measures its own
// command. So at rest the residual reads r = G - G / (1 + e) = G e / (1 + e).
TEST(ModelMismatch, TorqueConstantScalesTheAppliedTorque) {
  const double e = 0.3;
  PlantMismatch m;
  m.torque_constant = e;
  auto sim = settled(air_rig(m));
  double worst_ratio_error = 0.0, worst_measured_error = 0.0, worst_r_error = 0.0;
  for (int i = 0; i < kLegCount; ++i) {
    run_to_end_of_stance(*sim, i);
    // The command the board sent in this tick is what the motors hold over the next one.
    const Vec2d command = sim->state().legs[static_cast<size_t>(i)].tau_command_Nm;
    sim->step();
    const LegTickState& l = sim->state().legs[static_cast<size_t>(i)];
    const Vec2d g = spirit_leg(i, 1.0).gravity(l.q);
    for (int j = 0; j < kLegJoints; ++j) {
      CHECK(std::fabs(command(j)) > (j == 0 ? 0.1 : 0.02));  // holding real weight (the shin is light)
      worst_ratio_error = std::max(worst_ratio_error, std::fabs(l.tau_applied_Nm(j) - (1.0 + e) * command(j)));
      worst_measured_error = std::max(worst_measured_error, std::fabs(l.tau_measured_Nm(j) - command(j)));
      worst_r_error = std::max(worst_r_error, std::fabs(l.residual_Nm(j) - g(j) * e / (1.0 + e)));
    }
  }
  std::printf("\n  k_t +30 %%: |tau_applied - 1.3 tau_cmd| <= %.2g N m, |tau_meas - tau_cmd| <= %.2g N m, "
              "|r - G e/(1+e)| <= %.2g N m\n",
              worst_ratio_error, worst_measured_error, worst_r_error);
  CHECK(worst_ratio_error < 1e-9);
  CHECK(worst_measured_error < 2e-3);  // the 2 mA ADC count at k_t 0.546 N m/A, and float
  CHECK(worst_r_error < 5e-3);
}

// Leg mass: a heavier true leg at rest needs G_plant(q); the board's model
// expects G_model(q), so r = G_model - G_plant: the extra weight reads as an
// external torque. Both G from leg_model, the masses scaled here.
TEST(ModelMismatch, LegMassErrorReadsAsTheGravityTorqueDifference) {
  for (double e : {0.3, -0.3}) {
    PlantMismatch m;
    m.leg_mass = e;
    auto sim = settled(air_rig(m));
    double worst = 0.0, largest = 0.0;
    for (int i = 0; i < kLegCount; ++i) {
      run_to_end_of_stance(*sim, i);
      const LegTickState& l = sim->state().legs[static_cast<size_t>(i)];
      const Vec2d expected = spirit_leg(i, 1.0).gravity(l.q) - spirit_leg(i, 1.0 + e).gravity(l.q);
      worst = std::max(worst, (l.residual_Nm - expected).cwiseAbs().maxCoeff());
      largest = std::max(largest, expected.cwiseAbs().maxCoeff());
    }
    std::printf("\n  leg mass %+.0f %%: |G_model - G_plant| up to %.3f N m, |r - (G_model - G_plant)| <= %.2g N m\n",
                100.0 * e, largest, worst);
    CHECK(largest > 0.05);  // a difference the test can see
    CHECK(worst < 5e-3);
  }
}

// Current bias b: every reading is b too high, so the board measures
// tau_applied + k_t b (k_t is the joint-side constant: the gear is inside it)
// and at rest r = G - (G + k_t b) = -k_t b on every joint.
TEST(ModelMismatch, CurrentBiasOffsetsTheMeasuredTorqueByKtTimesBias) {
  const double b = 0.5;
  auto sim = settled(air_rig(PlantMismatch{}, b));
  double worst_measured = 0.0, worst_r = 0.0;
  for (int i = 0; i < kLegCount; ++i) {
    run_to_end_of_stance(*sim, i);
    const LegTickState& l = sim->state().legs[static_cast<size_t>(i)];
    const LegParams<double, 2> p = spirit40_planar_params<double>(kCorners[i]);
    for (int j = 0; j < kLegJoints; ++j) {
      const double kt_b = p.joints[j].torque_constant_NmpA * b;
      worst_measured = std::max(worst_measured, std::fabs(l.tau_measured_Nm(j) - l.tau_applied_Nm(j) - kt_b));
      worst_r = std::max(worst_r, std::fabs(l.residual_Nm(j) + kt_b));
    }
  }
  std::printf("\n  bias 0.5 A: |tau_meas - tau_applied - k_t b| <= %.2g N m, |r + k_t b| <= %.2g N m\n", worst_measured,
              worst_r);
  CHECK(worst_measured < 2e-3);
  CHECK(worst_r < 5e-3);
}

// Friction: the plant's joint friction is (1 + e) times the model's at any
// speed (Coulomb and viscous alike), while the board keeps the model: its
// configured legs carry the nominal friction and masses.
TEST(ModelMismatch, FrictionAndMassScaleInThePlantOnly) {
  PlantMismatch m;
  m.joint_friction = -0.2;
  m.leg_mass = 0.25;
  const Simulation sim(air_rig(m), std::make_unique<HoldController>());
  for (int i = 0; i < kLegCount; ++i) {
    const Leg nominal = spirit_leg(i, 1.0);
    for (const Vec2d& qd : {Vec2d(0.03, -0.05), Vec2d(2.0, -7.0), Vec2d(-15.0, 20.0)}) {
      const Vec2d expected = 0.8 * nominal.friction(qd);
      CHECK((sim.plant().leg(i).friction(qd) - expected).cwiseAbs().maxCoeff() < 1e-12);
    }
    const LegParams<double, 2> p = spirit40_planar_params<double>(kCorners[i]);
    const auto& board = sim.port().core_config().legs[i];
    for (int j = 0; j < kLegJoints; ++j) {
      DOUBLES_EQUAL(1.25 * p.links[j].mass_kg, sim.plant().leg(i).params().links[j].mass_kg, 1e-12);
      DOUBLES_EQUAL(static_cast<float>(p.links[j].mass_kg), board.links[j].mass_kg, 0.0);
      DOUBLES_EQUAL(static_cast<float>(p.joints[j].coulomb_friction_Nm), board.joints[j].coulomb_friction_Nm, 0.0);
      DOUBLES_EQUAL(static_cast<float>(p.joints[j].torque_constant_NmpA),
                    sim.port().core_config().sensors[i][j].torque_constant_NmpA, 0.0);
    }
  }
  // The whole robot is heavier by e times the legs' mass; the planner's model is not.
  double legs_kg = 0.0;
  for (int i = 0; i < kLegCount; ++i)
    for (const LinkParams<double>& l : spirit40_planar_params<double>(kCorners[i]).links) legs_kg += l.mass_kg;
  DOUBLES_EQUAL(0.25 * legs_kg, sim.plant().total_mass_kg() - sim.plant().model_total_mass_kg(), 1e-12);
}
