// Swing-leg inverse kinematics, the swing-foot splines, the trot schedule and
// the gait feasibility rule.
#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "sim_plant/gait.hpp"
#include "sim_plant/leg_ik.hpp"
#include "sim_plant/simulation.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;

TEST_GROUP(LegIk){};

TEST(LegIk, SpiritStandingPoseIsKneeBackwardWithTheFoot284mmUnderTheHip) {
  const Plant plant(PlantConfig{});
  for (int i = 0; i < kLegCount; ++i) {
    const Leg& leg = plant.leg(i);
    const Vec2d stand(0.76, 1.52);
    const Vec2d foot = leg.foot_position(stand);
    const Vec2d hip = plant.hip_offset_m(i);
    DOUBLES_EQUAL(0.0, foot.x() - hip.x(), 1e-3);
    DOUBLES_EQUAL(-0.284, foot.y() - hip.y(), 1e-3);
    CHECK(leg.knee_position(stand).x() < hip.x());  // knee behind the hip
    const IkResult ik = leg_inverse_kinematics(leg, foot);
    CHECK(ik.status == IkStatus::kOk);
    DOUBLES_EQUAL(0.76, ik.q(0), 1e-12);
    DOUBLES_EQUAL(1.52, ik.q(1), 1e-12);
  }
}

TEST(LegIk, RoundTripsOverTheSwingWorkspace) {
  const Plant plant(PlantConfig{});
  for (int i = 0; i < kLegCount; ++i) {
    const Leg& leg = plant.leg(i);
    const Vec2d hip = plant.hip_offset_m(i);
    // Footholds are within 0.07 m of the hip at 0.5 m/s; +-0.15 m is twice that.
    for (double dx = -0.15; dx <= 0.15 + 1e-9; dx += 0.05) {
      for (double dz = -0.34; dz <= -0.10 + 1e-9; dz += 0.02) {
        const Vec2d target = hip + Vec2d(dx, dz);
        const IkResult ik = leg_inverse_kinematics(leg, target);
        CHECK(ik.status == IkStatus::kOk);
        const Vec2d back = leg.foot_position(ik.q);
        DOUBLES_EQUAL(target.x(), back.x(), 1e-12);
        DOUBLES_EQUAL(target.y(), back.y(), 1e-12);
        CHECK(ik.q(1) > 0.0);  // knee backward (inside [0, pi])
      }
    }
  }
}

TEST(LegIk, RefusesUnreachableTargets) {
  const Plant plant(PlantConfig{});
  const Leg& leg = plant.leg(0);
  const Vec2d hip = plant.hip_offset_m(0);
  CHECK(leg_inverse_kinematics(leg, hip + Vec2d(0.0, -0.413)).status == IkStatus::kUnreachable);  // 0.412 m leg
  CHECK(leg_inverse_kinematics(leg, hip + Vec2d(0.35, -0.3)).status == IkStatus::kUnreachable);
  STRCMP_EQUAL("target out of the leg's reach", to_string(IkStatus::kUnreachable));
  // A back leg's hip stops at +pi/2 (URDF): a foot far in front of it is refused.
  const Leg& back = plant.leg(1);
  CHECK(leg_inverse_kinematics(back, plant.hip_offset_m(1) + Vec2d(0.2, -0.3)).status ==
        IkStatus::kOutsideJointLimits);
  Vec2d qd;
  CHECK(foot_velocity_to_joint(leg, Vec2d(0.5, 0.0), Vec2d(1.0, 0.0), qd) == IkStatus::kSingular);  // straight knee
}

TEST_GROUP(SwingTrajectory){};

TEST(SwingTrajectory, HermiteEndsAtRestAndPeaksAtTheApexAtMidSwing) {
  const double swing_s = 0.27;
  const SwingSample a = swing_foot(0.10, 0.37, 0.02, 0.09, 0.02, 0.0, swing_s);
  const SwingSample m = swing_foot(0.10, 0.37, 0.02, 0.09, 0.02, 0.5, swing_s);
  const SwingSample e = swing_foot(0.10, 0.37, 0.02, 0.09, 0.02, 1.0, swing_s);
  DOUBLES_EQUAL(0.10, a.x.p, 1e-15);
  DOUBLES_EQUAL(0.0, a.x.v, 1e-15);
  DOUBLES_EQUAL(0.0, a.z.v, 1e-15);
  DOUBLES_EQUAL(0.235, m.x.p, 1e-15);                 // halfway
  DOUBLES_EQUAL(1.5 * 0.27 / swing_s, m.x.v, 1e-12);  // peak speed 1.5 x mean
  DOUBLES_EQUAL(0.09, m.z.p, 1e-15);                  // apex
  DOUBLES_EQUAL(0.0, m.z.v, 1e-15);
  DOUBLES_EQUAL(0.37, e.x.p, 1e-15);
  DOUBLES_EQUAL(0.0, e.x.v, 1e-15);
  DOUBLES_EQUAL(0.02, e.z.p, 1e-15);
  DOUBLES_EQUAL(0.0, e.z.v, 1e-15);
}

TEST_GROUP(Gait){};

TEST(Gait, TrotPairsDiagonalsHalfACycleApart) {
  const GaitParams g;
  CHECK(validate_gait(g, 1e-3) == GaitStatus::kOk);
  const GaitScheduler s(g, 1e-3);
  LONGS_EQUAL(540, s.period_ticks());
  LONGS_EQUAL(270, s.stance_ticks());
  for (int64_t tick : {0, 100, 269, 270, 400, 539, 540, 1000}) {
    CHECK(s.phase(0, tick).stance == s.phase(3, tick).stance);  // FL with BR
    CHECK(s.phase(1, tick).stance == s.phase(2, tick).stance);  // BL with FR
    CHECK(s.phase(0, tick).stance != s.phase(1, tick).stance);
  }
  CHECK(s.phase(0, 0).stance);    // FL starts its stance at tick 0
  CHECK(!s.phase(1, 0).stance);   // BL starts its swing
  LONGS_EQUAL(0, s.phase(1, 0).ticks_into_mode);
  CHECK(!s.phase(0, 270).stance);  // FL lifts off after 270 ticks
  LONGS_EQUAL(0, s.phase(0, 270).ticks_into_mode);
}

TEST(Gait, APeriodTooShortForTheJointSpeedIsRefused) {
  GaitParams g;
  DOUBLES_EQUAL(2.0 * M_PI / 20.0, minimum_gait_period_s(g), 1e-12);  // 0.314 s at duty 0.5
  g.period_s = 0.25;
  CHECK(validate_gait(g, 1e-3) == GaitStatus::kPeriodTooShortForJointSpeed);
  g.period_s = 0.316;
  CHECK(validate_gait(g, 1e-3) == GaitStatus::kOk);
  g.period_s = 0.5405;  // not a whole number of 1 ms ticks
  CHECK(validate_gait(g, 1e-3) == GaitStatus::kPeriodNotWholeTicks);
  g.period_s = 0.54;
  g.duty = 1.0;
  CHECK(validate_gait(g, 1e-3) == GaitStatus::kBadDuty);
}

TEST(Gait, TheSimulatorRefusesAnInfeasibleGaitWithItsStatus) {
  SimulationConfig c;
  c.controller.gait.period_s = 0.25;
  bool refused = false;
  try {
    Simulation sim(c);
  } catch (const ConfigError& e) {
    refused = e.status() == GaitStatus::kPeriodTooShortForJointSpeed;
    CHECK(std::string(e.what()).find("too short") != std::string::npos);
  }
  CHECK(refused);
}
