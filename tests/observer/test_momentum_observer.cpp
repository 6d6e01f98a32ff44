// Momentum observer against closed-form facts: the first-order response to a
// constant external torque, the order of the discretisation error, the reset
// window, friction, the reference reset's spike, and bad input.
#include <cmath>
#include <cstdio>
#include <limits>

#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "no_heap.hpp"
#include "observer/momentum_observer.hpp"
#include "observer_run.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle_test;

namespace {

using Planar = PlanarLeg<double>;
using Spirit = Spirit3Leg<double>;

Planar planar_leg() {
  Planar m;
  m.set_params(spirit40_planar_params<double>(Corner::kFrontLeft));
  return m;
}
Spirit spirit_leg(Corner c = Corner::kFrontLeft) {
  Spirit m;
  m.set_params(spirit40_leg_params<double>(c));
  return m;
}

SwingReference<Planar::Vector> planar_swing() {
  SwingReference<Planar::Vector> ref;
  ref.q0 = Planar::Vector(0.76, 1.52);
  ref.amplitude_rad = Planar::Vector(0.5, 0.6);
  ref.frequency_hz = 2.0;
  return ref;
}
SwingReference<Spirit::Vector> spirit_swing() {
  SwingReference<Spirit::Vector> ref;
  ref.q0 = Spirit::Vector(0.05, 0.76, 1.52);
  ref.amplitude_rad = Spirit::Vector(0.1, 0.5, 0.6);
  ref.frequency_hz = 2.0;
  return ref;
}

auto no_external = [](double) { return Planar::Vector::Zero().eval(); };
auto no_hook = [](int, auto&) {};

/// Largest |r| component over samples with t >= from_s.
template <typename Run> double max_abs_residual(const Run& run, double from_s) {
  double m = 0.0;
  for (size_t k = 0; k < run.t_s.size(); ++k)
    if (run.t_s[k] >= from_s) m = std::fmax(m, run.r[k].cwiseAbs().maxCoeff());
  return m;
}

double free_swing_error(Discretisation d, double period_s) {
  const Planar model = planar_leg();
  MomentumObserver<Planar> obs(model);
  CHECK(obs.configure(observer_config<Planar>(period_s, d)) == ObserverConfigStatus::kOk);
  const int samples = static_cast<int>(0.6 / period_s);
  const auto run = run_observer(model, obs, planar_swing(), period_s, samples, false, no_external, no_hook);
  return max_abs_residual(run, 0.2);  // after five time constants of start-up
}

}  // namespace

TEST_GROUP(ObserverResponse){};

// dr/dt = K (tau_ext - r): a step of tau_ext at t0 gives r = tau (1 - e^{-K (t - t0)}),
// 63.2 % at t0 + 1/K. The plant moves through a swing meanwhile, so this also
// checks that M qd and beta are consistent with the true dynamics.
TEST(ObserverResponse, ConstantExternalTorqueGivesFirstOrderResponse) {
  const Planar model = planar_leg();
  const double period = 0.001;
  const double t0 = 0.2;
  const Planar::Vector tau(1.5, -3.0);
  for (Discretisation d : {Discretisation::kTrapezoidal, Discretisation::kExponential}) {
    MomentumObserver<Planar> obs(model);
    CHECK(obs.configure(observer_config<Planar>(period, d)) == ObserverConfigStatus::kOk);
    auto external = [&](double t) { return t >= t0 - 1e-12 ? tau : Planar::Vector::Zero().eval(); };
    const auto run = run_observer(model, obs, planar_swing(), period, 500, false, external, no_hook);
    double worst = 0.0;
    double at_time_constant = 0.0;
    for (size_t k = 0; k < run.t_s.size(); ++k) {
      const double since = run.t_s[k] - t0;
      if (since < 0.0) continue;
      const double expected = 1.0 - std::exp(-25.0 * since);
      for (int j = 0; j < 2; ++j) worst = std::fmax(worst, std::fabs(run.r[k](j) - tau(j) * expected));
      if (std::fabs(since - 0.04) < 1e-9) at_time_constant = run.r[k](1) / tau(1);
    }
    // Tolerance: 0.5 % of the 3 N m step; the discretisations differ from the
    // continuous response by < 0.1 % of it and the free-swing residual is ~1e-3 N m.
    CHECK_TRUE(worst < 0.015);
    DOUBLES_EQUAL(1.0 - std::exp(-1.0), at_time_constant, 0.005);
  }
}

// With no external torque the residual is the discretisation error. Halving T
// halves it for the reference's Euler (order T) and quarters it for the
// trapezoidal rule (order T^2).
TEST(ObserverResponse, DiscretisationErrorOrder) {
  const double e_euler[3] = {free_swing_error(Discretisation::kEulerReference, 0.004),
                             free_swing_error(Discretisation::kEulerReference, 0.002),
                             free_swing_error(Discretisation::kEulerReference, 0.001)};
  const double e_trap[3] = {free_swing_error(Discretisation::kTrapezoidal, 0.004),
                            free_swing_error(Discretisation::kTrapezoidal, 0.002),
                            free_swing_error(Discretisation::kTrapezoidal, 0.001)};
  const double e_exp = free_swing_error(Discretisation::kExponential, 0.001);
  std::printf("\n  free-swing residual, N m: Euler 250/500/1000 Hz %.4g %.4g %.4g; trapezoidal %.3g %.3g %.3g; "
              "exponential 1 kHz %.3g\n",
              e_euler[0], e_euler[1], e_euler[2], e_trap[0], e_trap[1], e_trap[2], e_exp);
  for (int i = 0; i < 2; ++i) {
    const double euler_ratio = e_euler[i] / e_euler[i + 1];
    const double trap_ratio = e_trap[i] / e_trap[i + 1];
    CHECK_TRUE(euler_ratio > 1.6 && euler_ratio < 2.5);
    CHECK_TRUE(trap_ratio > 3.2 && trap_ratio < 5.0);
  }
  // The trapezoidal rule at 1 kHz is far below the 2 N m threshold.
  CHECK_TRUE(e_trap[2] < 0.01);
  CHECK_TRUE(e_exp < 0.01);
  CHECK_TRUE(e_euler[0] > 10.0 * e_trap[0]);
}

// Spirit3: a constant force against travel at a point on the shin shows up as
// J^T f after convergence (five time constants: 99.3 %).
TEST(ObserverResponse, Spirit3ShinForceGivesJacobianTransposeTorque) {
  const Spirit model = spirit_leg();
  MomentumObserver<Spirit> obs(model);
  CHECK(obs.configure(observer_config<Spirit>(0.001)) == ObserverConfigStatus::kOk);
  const Vec3<double> shin_point(0.12, 0.0, 0.0);
  const Vec3<double> force(-8.0, 0.0, 1.0);
  Spirit::Vector expected_now = Spirit::Vector::Zero();
  // Hold the leg still at the standing pose so J^T f is constant.
  SwingReference<Spirit::Vector> still = spirit_swing();
  still.amplitude_rad.setZero();
  LegRig<Spirit> rig(model, still.q0);
  Spirit::Vector held = pd_torque(model, rig.q, rig.qd, still.q0, Spirit::Vector::Zero());
  for (int k = 0; k < 400; ++k) {
    obs.step(rig.q, rig.qd, held, 0.001);
    held = pd_torque(model, rig.q, rig.qd, still.q0, Spirit::Vector::Zero());
    rig.tau_ext = model.point_jacobian(rig.q, 2, shin_point).transpose() * force;
    expected_now = rig.tau_ext;
    rig.advance(held, 0.001);
  }
  for (int j = 0; j < 3; ++j) DOUBLES_EQUAL(expected_now(j), obs.residual()(j), 0.01 * expected_now.norm() + 1e-3);
}

TEST_GROUP(ObserverReset){};

// Ours: r = 0 exactly on every sample of the window, starting with the first
// one after start_swing().
TEST(ObserverReset, ResidualIsZeroThroughTheWindow) {
  const Planar model = planar_leg();
  MomentumObserver<Planar> obs(model);
  auto cfg = observer_config<Planar>(0.001);
  cfg.reset_window_s = 0.03;
  CHECK(obs.configure(cfg) == ObserverConfigStatus::kOk);
  LONGS_EQUAL(30, obs.reset_window_ticks());
  const Planar::Vector tau_load(4.0, -6.0);  // a stance-like load before lift-off
  auto external = [&](double t) { return t < 0.2 ? tau_load : Planar::Vector::Zero().eval(); };
  auto hook = [](int k, MomentumObserver<Planar>& o) {
    if (k == 200) o.start_swing();
  };
  const auto run = run_observer(model, obs, planar_swing(), 0.001, 260, false, external, hook);
  CHECK_TRUE(run.r[199].norm() > 3.0);  // the load was seen before lift-off
  for (int k = 200; k < 230; ++k) {
    DOUBLES_EQUAL(0.0, run.r[k](0), 0.0);
    DOUBLES_EQUAL(0.0, run.r[k](1), 0.0);
  }
  // After the window it integrates from rest: no stance torque lingers.
  CHECK_TRUE(max_abs_residual(run, 0.230) < 0.01);
}

// Without re-initialisation the stance load decays with the 40 ms time
// constant and lingers into swing (the paper's Fig. 5, top).
TEST(ObserverReset, WithoutResetStanceTorqueLingers) {
  const Planar model = planar_leg();
  MomentumObserver<Planar> obs(model);
  CHECK(obs.configure(observer_config<Planar>(0.001)) == ObserverConfigStatus::kOk);
  const Planar::Vector tau_load(4.0, -6.0);
  auto external = [&](double t) { return t < 0.2 ? tau_load : Planar::Vector::Zero().eval(); };
  auto hook = [](int k, MomentumObserver<Planar>& o) {
    if (k == 200) o.start_swing();
  };
  const auto run = run_observer(model, obs, planar_swing(), 0.001, 260, false, external, hook);
  // 30 ms after lift-off, e^{-0.75} = 47 % of the 6 N m knee load remains.
  DOUBLES_EQUAL(-6.0 * std::exp(-25.0 * 0.030), run.r[230](1), 0.05);
}

// The reference's p_hat := 0 leaves r = K M qd when the window closes: a spike
// of several N m on a leg that lifts off moving. Ours shows none.
TEST(ObserverReset, ReferenceResetSpikesAndOursDoesNot) {
  const Planar model = planar_leg();
  double peak[2] = {0.0, 0.0};
  double expected_spike = 0.0;
  for (int mode = 0; mode < 2; ++mode) {
    MomentumObserver<Planar> obs(model);
    auto cfg = observer_config<Planar>(0.001);
    cfg.reset_window_s = 0.03;
    cfg.reset_mode = mode == 0 ? ResetMode::kHoldMomentum : ResetMode::kZeroMomentum;
    CHECK(obs.configure(cfg) == ObserverConfigStatus::kOk);
    // Lift-off timed so the window closes at the knee's fastest (t = 0.25 s).
    auto hook = [](int k, MomentumObserver<Planar>& o) {
      if (k == 220) o.start_swing();
    };
    const auto run = run_observer(model, obs, planar_swing(), 0.001, 300, false, no_external, hook);
    const size_t first_after = 250;
    for (size_t k = first_after; k < first_after + 5; ++k) peak[mode] = std::fmax(peak[mode], run.r[k].cwiseAbs().maxCoeff());
    if (mode == 1) {
      Planar::Vector q = planar_swing().position(run.t_s[first_after - 1]);
      const Planar::Vector p = model.mass_matrix(q) * run.qd[first_after - 1];
      expected_spike = (25.0 * p).cwiseAbs().maxCoeff();
    }
  }
  std::printf("\n  reset spike: ours %.3g N m, reference %.3g N m (K M qd = %.3g N m)\n", peak[0], peak[1], expected_spike);
  CHECK_TRUE(peak[0] < 0.01);
  CHECK_TRUE(expected_spike > 1.0);
  DOUBLES_EQUAL(expected_spike, peak[1], 0.15 * expected_spike);
}

TEST_GROUP(ObserverFriction){};

// The plant feels friction. With compensation the observer removes it; without,
// the friction torque is mistaken for an external one (r ~ tau_f).
TEST(ObserverFriction, CompensationRemovesModelledCoulombTorque) {
  const Planar model = planar_leg();
  for (int comp = 0; comp < 2; ++comp) {
    MomentumObserver<Planar> obs(model);
    auto cfg = observer_config<Planar>(0.001);
    cfg.friction_compensation = comp == 1;
    CHECK(obs.configure(cfg) == ObserverConfigStatus::kOk);
    const auto run = run_observer(model, obs, planar_swing(), 0.001, 500, true, no_external, no_hook);
    if (comp == 1) {
      CHECK_TRUE(max_abs_residual(run, 0.2) < 0.01);
    } else {
      // Uncompensated friction is mistaken for an external torque: r is then
      // tau_f through the observer's own first-order low-pass, e^{-K T} per step.
      const double decay = std::exp(-25.0 * 0.001);
      double filtered = 0.0;
      int checked = 0;
      for (size_t k = 1; k < run.t_s.size(); ++k) {
        const double tau_f_mid = model.friction(0.5 * (run.qd[k] + run.qd[k - 1]))(1);
        filtered = decay * filtered + (1.0 - decay) * tau_f_mid;
        if (run.t_s[k] < 0.2) continue;
        DOUBLES_EQUAL(filtered, run.r[k](1), 0.03);
        ++checked;
      }
      CHECK_TRUE(checked > 10);
    }
  }
}

TEST_GROUP(ObserverBadInput){};

// Non-finite or out-of-range input: flagged, estimate held, never non-finite;
// good input afterwards resumes.
TEST(ObserverBadInput, FaultsAreFlaggedAndOutputHeld) {
  const Planar model = planar_leg();
  MomentumObserver<Planar> obs(model);
  CHECK(obs.configure(observer_config<Planar>(0.001)) == ObserverConfigStatus::kOk);
  const Planar::Vector q(0.76, 1.52);
  const Planar::Vector qd(1.0, -1.0);
  const Planar::Vector tau = model.gravity(q) + Planar::Vector(1.0, 1.0);
  for (int k = 0; k < 50; ++k) obs.step(q, qd, tau, 0.001);
  const Planar::Vector held = obs.residual();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    Planar::Vector q, qd, tau;
    double dt;
    uint8_t fault;
  };
  const Case cases[] = {
      {Planar::Vector(nan, 1.52), qd, tau, 0.001, kObserverFaultPosition},
      {Planar::Vector(0.76, 9.0), qd, tau, 0.001, kObserverFaultPosition},
      {q, Planar::Vector(inf, 0.0), tau, 0.001, kObserverFaultVelocity},
      {q, Planar::Vector(0.0, 80.0), tau, 0.001, kObserverFaultVelocity},
      {q, qd, Planar::Vector(0.0, -inf), 0.001, kObserverFaultTorque},
      {q, qd, Planar::Vector(1e6, 0.0), 0.001, kObserverFaultTorque},
      {q, qd, tau, nan, kObserverFaultPeriod},
      {q, qd, tau, 0.0, kObserverFaultPeriod},
      {q, qd, tau, 0.002, kObserverFaultPeriod},
      {q, qd, tau, -0.001, kObserverFaultPeriod},
  };
  for (const Case& c : cases) {
    LONGS_EQUAL(c.fault, obs.step(c.q, c.qd, c.tau, c.dt));
    LONGS_EQUAL(c.fault, obs.last_fault());
    CHECK_TRUE(std::isfinite(obs.residual()(0)) && std::isfinite(obs.residual()(1)));
    DOUBLES_EQUAL(held(0), obs.residual()(0), 0.0);
    DOUBLES_EQUAL(held(1), obs.residual()(1), 0.0);
  }
  LONGS_EQUAL(kObserverFaultNone, obs.step(q, qd, tau, 0.001));
  LONGS_EQUAL(kObserverFaultNone, obs.step(q, qd, tau, 0.001));
  CHECK_TRUE(std::isfinite(obs.residual()(0)));
}

TEST(ObserverBadInput, UnconfiguredObserverRefusesToStep) {
  const Planar model = planar_leg();
  MomentumObserver<Planar> obs(model);
  LONGS_EQUAL(kObserverFaultNotConfigured, obs.step(Planar::Vector(0.7, 1.5), Planar::Vector::Zero(),
                                                    Planar::Vector::Zero(), 0.001));
  DOUBLES_EQUAL(0.0, obs.residual().norm(), 0.0);
}

TEST_GROUP(ObserverConfigCheck){};

TEST(ObserverConfigCheck, RejectsBadConfiguration) {
  const Planar model = planar_leg();
  MomentumObserver<Planar> obs(model);
  auto cfg = observer_config<Planar>(0.001);
  auto with = [&](auto change) {
    auto c = cfg;
    change(c);
    return obs.configure(c);
  };
  using C = ObserverConfig<double, 2>;
  CHECK(with([](C& c) { c.gain_per_s[1] = 1000.0; }) == ObserverConfigStatus::kGainTimesPeriodTooLarge);
  CHECK(with([](C& c) { c.gain_per_s[0] = 250.0; c.period_s = 0.004; }) == ObserverConfigStatus::kGainTimesPeriodTooLarge);
  CHECK(with([](C& c) { c.gain_per_s[0] = 0.0; }) == ObserverConfigStatus::kGainNotPositive);
  CHECK(with([](C& c) { c.gain_per_s[0] = -25.0; }) == ObserverConfigStatus::kGainNotPositive);
  CHECK(with([](C& c) { c.gain_per_s[0] = std::nan(""); }) == ObserverConfigStatus::kGainNotPositive);
  CHECK(with([](C& c) { c.period_s = 0.0; }) == ObserverConfigStatus::kBadPeriod);
  CHECK(with([](C& c) { c.period_s = std::nan(""); }) == ObserverConfigStatus::kBadPeriod);
  CHECK(with([](C& c) { c.reset_window_s = -0.01; }) == ObserverConfigStatus::kBadResetWindow);
  CHECK(with([](C& c) { c.reset_window_s = 2.0; }) == ObserverConfigStatus::kBadResetWindow);
  CHECK_FALSE(obs.configured());  // nothing refused was applied
  CHECK(obs.configure(cfg) == ObserverConfigStatus::kOk);
  CHECK_TRUE(obs.configured());

  Planar empty;
  MomentumObserver<Planar> no_model(empty);
  CHECK(no_model.configure(cfg) == ObserverConfigStatus::kModelNotConfigured);
  STRCMP_EQUAL("K_O * T must be below 1 (raise the rate or lower the gain)",
               to_string(ObserverConfigStatus::kGainTimesPeriodTooLarge));
}

// A change requested at run time waits for the next swing boundary.
TEST(ObserverConfigCheck, RequestedConfigAppliesAtNextSwing) {
  const Planar model = planar_leg();
  MomentumObserver<Planar> obs(model);
  auto cfg = observer_config<Planar>(0.001);
  CHECK(obs.configure(cfg) == ObserverConfigStatus::kOk);
  auto faster = cfg;
  faster.gain_per_s[0] = faster.gain_per_s[1] = 50.0;
  CHECK(obs.request_config(faster) == ObserverConfigStatus::kOk);
  DOUBLES_EQUAL(25.0, obs.config().gain_per_s[0], 0.0);
  obs.start_swing();
  DOUBLES_EQUAL(50.0, obs.config().gain_per_s[0], 0.0);
  auto bad = cfg;
  bad.gain_per_s[0] = 2000.0;
  CHECK(obs.request_config(bad) == ObserverConfigStatus::kGainNotPositive);
  obs.start_swing();
  DOUBLES_EQUAL(50.0, obs.config().gain_per_s[0], 0.0);
}

TEST_GROUP(ObserverPrecision){};

// The float build (motor board) tracks the double reference closely on the
// same samples: the gap is rounding, far below the 2 N m threshold.
TEST(ObserverPrecision, FloatTracksDouble) {
  const Spirit model_d = spirit_leg();
  Spirit3Leg<float> model_f;
  CHECK(model_f.set_params(spirit40_leg_params<float>(Corner::kFrontLeft)) == ParamStatus::kOk);
  MomentumObserver<Spirit> obs_d(model_d);
  MomentumObserver<Spirit3Leg<float>> obs_f(model_f);
  ObserverConfig<float, 3> cfg_f;
  cfg_f.friction_compensation = false;
  CHECK(obs_d.configure(observer_config<Spirit>(0.001)) == ObserverConfigStatus::kOk);
  cfg_f.reset_window_s = 0.0f;
  CHECK(obs_f.configure(cfg_f) == ObserverConfigStatus::kOk);
  double worst = 0.0;
  LegRig<Spirit> rig(model_d, spirit_swing().q0);
  const auto ref = spirit_swing();
  Spirit::Vector held = pd_torque(model_d, rig.q, rig.qd, ref.position(0), ref.velocity(0));
  for (int k = 0; k < 400; ++k) {
    obs_d.step(rig.q, rig.qd, held, 0.001);
    obs_f.step(rig.q.cast<float>(), rig.qd.cast<float>(), held.cast<float>(), 0.001f);
    worst = std::fmax(worst, (obs_d.residual() - obs_f.residual().cast<double>()).cwiseAbs().maxCoeff());
    held = pd_torque(model_d, rig.q, rig.qd, ref.position(k * 0.001), ref.velocity(k * 0.001));
    rig.advance(held, 0.001);
  }
  std::printf("\n  float vs double observer, max |dr| = %.3g N m\n", worst);
  CHECK_TRUE(worst < 0.02);
}

TEST_GROUP(ObserverNoHeap){};

TEST(ObserverNoHeap, StepsWithoutAllocating) {
  const Spirit model = spirit_leg();
  MomentumObserver<Spirit> obs(model);
  CHECK(obs.configure(observer_config<Spirit>(0.001)) == ObserverConfigStatus::kOk);
  const Spirit::Vector q(0.1, 0.8, 1.4);
  {
    NoHeapScope guard;
    for (int k = 0; k < 1000; ++k) obs.step(q, Spirit::Vector(0.0, 1.0, -2.0), Spirit::Vector(0.0, 1.0, 1.0), 0.001);
    obs.start_swing();
    obs.step(q, Spirit::Vector::Zero(), Spirit::Vector::Zero(), 0.001);
  }
  CHECK_TRUE(std::isfinite(obs.residual()(1)));
}
