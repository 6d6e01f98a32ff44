// Actuator command path: every torque sent is finite and within the joint's
// limit, whatever the command; an impedance command matches a double-precision
// evaluation of tau_ff + kp (q_des - q) + kd (qd_des - qd) inside the limits.
#include <cmath>
#include <cstdint>
#include <limits>

#include "hal/actuator.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;

namespace {

ActuatorLimits<float> limits(float tau_max) {
  ActuatorLimits<float> l;
  l.tau_max_Nm = tau_max;
  return l;
}

JointCommand<float> torque(float tau) {
  JointCommand<float> c;
  c.mode = ActuatorMode::kTorque;
  c.tau_ff_Nm = tau;
  return c;
}

JointCommand<float> impedance(float ff, float q_des, float qd_des, float kp, float kd) {
  JointCommand<float> c;
  c.mode = ActuatorMode::kImpedance;
  c.tau_ff_Nm = ff;
  c.q_des_rad = q_des;
  c.qd_des_radps = qd_des;
  c.kp_Nmprad = kp;
  c.kd_Nmsprad = kd;
  return c;
}

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

}  // namespace

TEST_GROUP(Actuator){};

TEST(Actuator, TorqueWithinLimitPassesUnchanged) {
  const ActuatorOutput<float> a = actuator_torque(torque(-12.5f), 0.0f, 0.0f, limits(21.0f));
  CHECK_EQUAL(-12.5f, a.tau_Nm);
  LONGS_EQUAL(kActuatorOk, a.faults);
}

TEST(Actuator, TorqueBeyondLimitSaturatesAndSaysSo) {
  const ActuatorOutput<float> hi = actuator_torque(torque(40.0f), 0.0f, 0.0f, limits(21.0f));
  CHECK_EQUAL(21.0f, hi.tau_Nm);
  LONGS_EQUAL(kActuatorSaturated, hi.faults);
  const ActuatorOutput<float> lo = actuator_torque(torque(-1e30f), 0.0f, 0.0f, limits(32.0f));
  CHECK_EQUAL(-32.0f, lo.tau_Nm);
  LONGS_EQUAL(kActuatorSaturated, lo.faults);
}

TEST(Actuator, NonFiniteCommandGivesZeroTorque) {
  const float bad[] = {kNaN, kInf, -kInf};
  for (float b : bad) {
    const ActuatorOutput<float> t = actuator_torque(torque(b), 0.0f, 0.0f, limits(21.0f));
    CHECK_EQUAL(0.0f, t.tau_Nm);
    LONGS_EQUAL(kActuatorNonFinite, t.faults);
    const ActuatorOutput<float> i = actuator_torque(impedance(0.0f, b, 0.0f, 10.0f, 0.1f), 0.5f, 0.0f, limits(21.0f));
    CHECK_EQUAL(0.0f, i.tau_Nm);
    LONGS_EQUAL(kActuatorNonFinite, i.faults);
    // A non-finite measurement is as bad as a non-finite command.
    const ActuatorOutput<float> m = actuator_torque(impedance(0.0f, 0.0f, 0.0f, 10.0f, 0.1f), 0.0f, b, limits(21.0f));
    CHECK_EQUAL(0.0f, m.tau_Nm);
    LONGS_EQUAL(kActuatorNonFinite, m.faults);
  }
}

TEST(Actuator, ImpedanceMatchesDoubleReferenceInsideLimits) {
  uint32_t s = 7u;
  auto next = [&s](double lo, double hi) {
    s = s * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<double>(s >> 8) / 16777216.0;
  };
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const float ff = static_cast<float>(next(-3, 3)), q_des = static_cast<float>(next(-1, 1));
    const float q = static_cast<float>(next(-1, 1)), qd_des = static_cast<float>(next(-5, 5));
    const float qd = static_cast<float>(next(-5, 5)), kp = static_cast<float>(next(0, 20));
    const float kd = static_cast<float>(next(0, 1));
    const double ref = double(ff) + double(kp) * (double(q_des) - double(q)) + double(kd) * (double(qd_des) - double(qd));
    const ActuatorOutput<float> a = actuator_torque(impedance(ff, q_des, qd_des, kp, kd), q, qd, limits(21.0f));
    if (std::fabs(ref) < 20.0) {
      DOUBLES_EQUAL(ref, a.tau_Nm, 1e-4);
      LONGS_EQUAL(kActuatorOk, a.faults);
      ++checked;
    } else {
      CHECK(std::fabs(a.tau_Nm) <= 21.0f);
    }
  }
  CHECK(checked > 1500);
}

TEST(Actuator, GainsOutsideTheirRangeAreClamped) {
  // kp = 1e6 would make 1 mrad of error 1 kN m: clamped to kp_max = 500.
  const ActuatorOutput<float> a = actuator_torque(impedance(0.0f, 0.01f, 0.0f, 1e6f, -3.0f), 0.0f, 0.0f, limits(21.0f));
  DOUBLES_EQUAL(5.0, a.tau_Nm, 1e-5);
  LONGS_EQUAL(kActuatorGainClamped, a.faults);
}

TEST(Actuator, UnknownModeAndBadLimitGiveZero) {
  JointCommand<float> c = torque(5.0f);
  c.mode = static_cast<ActuatorMode>(9);
  const ActuatorOutput<float> a = actuator_torque(c, 0.0f, 0.0f, limits(21.0f));
  CHECK_EQUAL(0.0f, a.tau_Nm);
  LONGS_EQUAL(kActuatorBadMode, a.faults);
  const ActuatorOutput<float> b = actuator_torque(torque(5.0f), 0.0f, 0.0f, limits(kNaN));
  CHECK_EQUAL(0.0f, b.tau_Nm);
  const ActuatorOutput<float> off = actuator_torque(JointCommand<float>{}, 0.0f, 0.0f, limits(21.0f));
  CHECK_EQUAL(0.0f, off.tau_Nm);
}

TEST(Actuator, ExtremeInputsNeverExceedTheLimit) {
  const float extremes[] = {0.0f, -0.0f, 1e-45f, 1e-38f, 1.0f, -1.0f, 1e10f, -1e10f, 3.4e38f, -3.4e38f, kNaN, kInf, -kInf};
  int n = 0;
  for (float a : extremes)
    for (float b : extremes)
      for (float c : extremes) {
        const ActuatorOutput<float> o = actuator_torque(impedance(a, b, c, c, a), b, a, limits(21.0f));
        CHECK(std::isfinite(o.tau_Nm));
        CHECK(std::fabs(o.tau_Nm) <= 21.0f);
        ++n;
      }
  LONGS_EQUAL(13 * 13 * 13, n);
}

TEST(Actuator, DampedHoldOpposesMotion) {
  const ActuatorOutput<float> a = actuator_torque(damped_hold_command(0.5f), 1.0f, 4.0f, limits(21.0f));
  DOUBLES_EQUAL(-2.0, a.tau_Nm, 1e-6);
}
