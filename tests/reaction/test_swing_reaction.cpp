// One test per rule of the swing reaction's state machine, each of which
// fails if its rule is broken, plus the directions checked against the leg's
// Jacobian and the inverse kinematics against forward kinematics.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "leg_model/planar_ik.hpp"
#include "leg_model/spirit40_params.hpp"
#include "no_heap.hpp"
#include "reaction/soft_stops.hpp"
#include "reaction/swing_reaction.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;

namespace {

using Leg = PlanarLeg<double>;
using Reaction = SwingReaction<double>;

const Eigen::Vector2d kStand(0.76, 1.52);

bool bits_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Leg spirit_leg(Corner c = Corner::kFrontLeft) {
  Leg leg;
  leg.set_params(spirit40_planar_params<double>(c));
  return leg;
}

/// Drives one reaction through swings of 270 ticks with scripted detector
/// signals; the leg follows the commanded targets perfectly when `follow`.
struct Driver {
  Leg leg = spirit_leg();
  Reaction reaction;
  Eigen::Vector2d q = kStand;
  Eigen::Vector2d foothold;
  int swing_ticks = 270;
  bool follow = false;

  explicit Driver(SwingStrategy s = SwingStrategy::kOurs, TravelDirection d = TravelDirection::kForward) {
    CHECK(reaction.configure(ReactionParams<double>{}, leg, s, d) == ReactionConfigStatus::kOk);
    foothold = leg.foot_position(kStand) + Eigen::Vector2d(0.07, 0.0);
  }

  SwingOutput<double> tick(int k, bool stuck, bool free_now, bool swing = true) {
    SwingInput<double> in{};
    in.swing = swing;
    in.ticks_to_touchdown = swing_ticks - k;
    in.stuck = stuck;
    in.free_condition = free_now;
    in.q_rad = q;
    in.qd_radps = Eigen::Vector2d::Zero();
    in.foothold_m = foothold;
    const SwingOutput<double> out = reaction.update(in);
    if (follow && out.overrides_nominal && out.state != ReactionState::kRetract)
      q = Eigen::Vector2d(out.joints[0].q_des_rad, out.joints[1].q_des_rad);
    return out;
  }

  /// A whole swing; stuck from tick `stuck_from` to `stuck_to` (exclusive). Returns the state at tick `probe`.
  ReactionState swing(int stuck_from = -1, int stuck_to = -1, int probe = -1) {
    ReactionState at_probe = ReactionState::kNominal;
    for (int k = 0; k < swing_ticks; ++k) {
      const bool stuck = k >= stuck_from && k < stuck_to;
      const SwingOutput<double> out = tick(k, stuck, !stuck);
      if (k == probe) at_probe = out.state;
    }
    tick(swing_ticks, false, true, false);  // stance
    return at_probe;
  }
};

}  // namespace

TEST_GROUP(ReactionDirections){};

// Spirit forward: -15 rad/s about the hip axis (0,-1,0), -2 N m about the knee
// axis (0,1,0); walking backward flips both.
TEST(ReactionDirections, SpiritSignsFromGeometry) {
  Driver fwd(SwingStrategy::kOurs, TravelDirection::kForward);
  LONGS_EQUAL(-1, fwd.reaction.hip_back_sign());
  LONGS_EQUAL(-1, fwd.reaction.knee_forward_sign());
  Driver back(SwingStrategy::kOurs, TravelDirection::kBackward);
  LONGS_EQUAL(1, back.reaction.hip_back_sign());
  LONGS_EQUAL(1, back.reaction.knee_forward_sign());
}

// Independent of the sign rule: through the Jacobian at standing and swing
// poses, the retract hip speed moves the foot back (against travel) and up,
// and turning the knee the push way moves the foot forward.
TEST(ReactionDirections, RetractMovesFootBackAndKneePushMovesItForward) {
  const Leg leg = spirit_leg();
  for (TravelDirection d : {TravelDirection::kForward, TravelDirection::kBackward}) {
    Reaction r;
    CHECK(r.configure(ReactionParams<double>{}, leg, SwingStrategy::kOurs, d) == ReactionConfigStatus::kOk);
    const double travel = d == TravelDirection::kForward ? 1.0 : -1.0;
    for (const Eigen::Vector2d& q : {kStand, Eigen::Vector2d(0.4, 1.9), Eigen::Vector2d(1.1, 1.6)}) {
      const Eigen::Matrix2d jac = leg.foot_jacobian(q);
      CHECK_TRUE(travel * jac(0, 0) * r.hip_back_sign() < 0.0);      // foot x moves against travel
      CHECK_TRUE(travel * jac(0, 1) * r.knee_forward_sign() > 0.0);  // foot x moves with travel
    }
  }
}

TEST_GROUP(ReactionRules){};

// A free swing never retracts: the nominal command runs throughout.
TEST(ReactionRules, FreeSwingStaysNominal) {
  Driver drv;
  for (int k = 0; k < drv.swing_ticks; ++k) {
    const SwingOutput<double> out = drv.tick(k, false, true);
    CHECK_FALSE(out.overrides_nominal);
    CHECK(out.state == ReactionState::kNominal);
  }
}

// Stuck -> RETRACT with the reference's commands: hip kp 0, kd 1, -15 rad/s;
// knee kp = kd = 0 and -2 N m feed-forward.
TEST(ReactionRules, StuckStartsRetractWithReferenceCommands) {
  Driver drv;
  drv.tick(0, false, true);
  const SwingOutput<double> out = drv.tick(1, true, false);
  CHECK(out.state == ReactionState::kRetract);
  CHECK_TRUE(out.overrides_nominal);
  DOUBLES_EQUAL(0.0, out.joints[0].kp_Nmprad, 0.0);
  DOUBLES_EQUAL(1.0, out.joints[0].kd_Nmsprad, 0.0);
  DOUBLES_EQUAL(-15.0, out.joints[0].qd_des_radps, 0.0);
  DOUBLES_EQUAL(0.0, out.joints[1].kp_Nmprad, 0.0);
  DOUBLES_EQUAL(0.0, out.joints[1].kd_Nmsprad, 0.0);
  DOUBLES_EQUAL(-2.0, out.joints[1].tau_ff_Nm, 0.0);
}

// Free right after the hit: RETRACT lasts min_switch (100 ticks), then extends.
TEST(ReactionRules, MinSwitchHoldsRetract) {
  Driver drv;
  drv.tick(0, true, false);  // stuck at once: RETRACT from tick 0
  for (int k = 1; k < 100; ++k) CHECK(drv.tick(k, false, true).state == ReactionState::kRetract);
  CHECK(drv.tick(100, false, true).state == ReactionState::kExtendAdvance);
}

// Still stuck but less than t_down left: extend anyway, and latch.
TEST(ReactionRules, TDownForcesExtensionAndLatches) {
  Driver drv;
  // Stuck from tick 10 on: RETRACT while at least t_down = 135 ticks are left.
  for (int k = 0; k <= 135; ++k) CHECK(drv.tick(k, k >= 10, k < 10).state != ReactionState::kExtendAdvance);
  const SwingOutput<double> out = drv.tick(136, true, false);  // 134 ticks left
  CHECK(out.state == ReactionState::kExtendAdvance);
  CHECK_TRUE(out.stuck_latched);
  for (int k = 137; k < drv.swing_ticks; ++k) drv.tick(k, true, false);
  drv.tick(drv.swing_ticks, false, true, false);
  // The next swing starts retracting.
  CHECK(drv.tick(0, false, true).state == ReactionState::kRetract);
}

// A late hit (within the last t_down) while NOMINAL does not retract now but
// latches, and the next swing starts in RETRACT (the paper's Fig. 6).
TEST(ReactionRules, LateHitLatchesIntoNextSwing) {
  Driver drv;
  CHECK(drv.swing(200, 270, 230) == ReactionState::kNominal);
  CHECK(drv.tick(0, false, true).state == ReactionState::kRetract);
}

// Without the latch the next swing is nominal again.
TEST(ReactionRules, EarlyFreedSwingDoesNotLatch) {
  Driver drv;
  drv.swing(10, 30);
  CHECK(drv.tick(0, false, true).state == ReactionState::kNominal);
}

// EXTEND_ADVANCE keeps the foot at the height it had and moves it over the
// foothold; then EXTEND_DESCEND brings it down onto the foothold by touchdown.
TEST(ReactionRules, AdvanceIsHorizontalThenDescendReachesFoothold) {
  Driver drv;
  drv.follow = true;
  drv.q = Eigen::Vector2d(0.2, 1.9);  // as a retraction leaves it: foot up and back
  drv.tick(0, true, false);
  int k = 1;
  for (; k < 100; ++k) drv.tick(k, false, true);  // min_switch
  const double start_height = drv.leg.foot_position(drv.q).y();
  SwingOutput<double> out = drv.tick(k++, false, true);
  CHECK(out.state == ReactionState::kExtendAdvance);
  bool descended = false;
  for (; k < drv.swing_ticks; ++k) {
    out = drv.tick(k, false, true);
    if (out.state == ReactionState::kExtendAdvance) DOUBLES_EQUAL(start_height, drv.leg.foot_position(drv.q).y(), 1e-9);
    if (out.state == ReactionState::kExtendDescend && !descended) {
      descended = true;
      DOUBLES_EQUAL(drv.foothold.x(), drv.leg.foot_position(drv.q).x(), 0.011);
    }
  }
  CHECK_TRUE(descended);
  const Eigen::Vector2d final_foot = drv.leg.foot_position(drv.q);
  DOUBLES_EQUAL(drv.foothold.x(), final_foot.x(), 0.011);
  DOUBLES_EQUAL(drv.foothold.y(), final_foot.y(), 0.005);
  LONGS_EQUAL(0, out.faults);
}

// A foot that does not follow (held back, or lagging): the advance still
// hands over to the descent on time, so the leg is on its way down before
// the planned touchdown.
TEST(ReactionRules, AdvanceEndsOnTimeWhenTheFootLags) {
  Driver drv;  // follow = false: the measured leg stays where it is
  drv.tick(0, true, false);
  int descend_at = -1;
  for (int k = 1; k < drv.swing_ticks; ++k) {
    const SwingOutput<double> out = drv.tick(k, false, true);
    if (out.state == ReactionState::kExtendDescend && descend_at < 0) descend_at = k;
  }
  CHECK_TRUE(descend_at > 100);
  CHECK_TRUE(descend_at < drv.swing_ticks - 20);
}

// While extending, the damping reference is the target's own speed (the
// change of the IK target per tick), not zero.
TEST(ReactionRules, ExtendFeedsTheTargetSpeedForward) {
  Driver drv;
  drv.follow = true;
  drv.q = Eigen::Vector2d(0.2, 1.9);
  drv.tick(0, true, false);
  double largest = 0.0;
  bool first = true;  // the segment's first target has no previous one: speed 0
  for (int k = 1; k < drv.swing_ticks; ++k) {
    const Eigen::Vector2d before = drv.q;
    const SwingOutput<double> out = drv.tick(k, false, true);
    if (out.state != ReactionState::kExtendAdvance) continue;
    if (first) {
      DOUBLES_EQUAL(0.0, out.joints[0].qd_des_radps, 0.0);
      first = false;
      continue;
    }
    // With perfect tracking q follows q_des, so qd_des is the step per tick.
    const Eigen::Vector2d step_speed = (drv.q - before) * 1000.0;
    DOUBLES_EQUAL(step_speed(0), out.joints[0].qd_des_radps, 1e-6 + 1e-9 * std::fabs(step_speed(0)));
    largest = std::fmax(largest, std::fabs(out.joints[0].qd_des_radps));
    for (int j = 0; j < 2; ++j)
      CHECK_TRUE(std::fabs(out.joints[j].qd_des_radps) <= drv.leg.params().joints[j].qd_max_radps);
  }
  CHECK_TRUE(largest > 0.1);
}

// Late hits count as stuck swings for the escalation: three swings running
// with a hit in their last t_down raise ENTRAPPED.
TEST(ReactionRules, LateHitsCountTowardEntrapped) {
  Driver drv;
  for (int swing = 0; swing < 3; ++swing) drv.swing(200, 270);
  const SwingOutput<double> out = drv.tick(0, false, true, false);
  LONGS_EQUAL(3, out.consecutive_stuck_swings);
  CHECK_TRUE(out.entrapped);
}

// Stuck again during the advance (after min_switch): back to RETRACT.
TEST(ReactionRules, StuckAgainDuringAdvanceRetracts) {
  int k = 0;
  // A long swing, so that min_switch in EXTEND_ADVANCE passes before t_down.
  Driver longer;
  longer.swing_ticks = 600;
  longer.tick(0, true, false);
  for (k = 1; k <= 100; ++k) longer.tick(k, false, true);
  for (; k < 201; ++k) CHECK(longer.tick(k, false, true).state == ReactionState::kExtendAdvance);
  CHECK(longer.tick(201, true, false).state == ReactionState::kRetract);
}

// Soft stops: the hip stops retracting at -0.5 rad, the knee stops pushing at 0.3 rad.
TEST(ReactionRules, SoftStopsHoldTheJoints) {
  Driver drv;
  drv.q = Eigen::Vector2d(-0.6, 0.2);
  const SwingOutput<double> out = drv.tick(0, true, false);
  CHECK(out.state == ReactionState::kRetract);
  DOUBLES_EQUAL(0.0, out.joints[0].qd_des_radps, 0.0);
  DOUBLES_EQUAL(-0.5, out.joints[0].q_des_rad, 0.0);
  CHECK_TRUE(out.joints[0].kp_Nmprad > 0.0);
  DOUBLES_EQUAL(0.0, out.joints[1].tau_ff_Nm, 0.0);
  DOUBLES_EQUAL(0.3, out.joints[1].q_des_rad, 0.0);
}

// always_retract: every swing starts in RETRACT and extends after min_switch
// whatever the detector says.
TEST(ReactionRules, AlwaysRetractRunsEverySwing) {
  Driver drv(SwingStrategy::kAlwaysRetract);
  for (int swing = 0; swing < 3; ++swing) {
    CHECK(drv.tick(0, false, false).state == ReactionState::kRetract);
    for (int k = 1; k < 100; ++k) CHECK(drv.tick(k, false, false).state == ReactionState::kRetract);
    CHECK(drv.tick(100, false, false).state == ReactionState::kExtendAdvance);
    for (int k = 101; k < drv.swing_ticks; ++k) drv.tick(k, false, false);
    drv.tick(drv.swing_ticks, false, true, false);
  }
}

// default, high_step and knee_forward never override the nominal swing.
TEST(ReactionRules, BaselinesNeverReact) {
  for (SwingStrategy s : {SwingStrategy::kDefault, SwingStrategy::kHighStep, SwingStrategy::kKneeForward}) {
    Driver drv(s);
    for (int k = 0; k < drv.swing_ticks; ++k) CHECK_FALSE(drv.tick(k, true, false).overrides_nominal);
  }
}

// ENTRAPPED after entrapped_after (3) consecutive stuck swings; a free swing resets the count.
TEST(ReactionRules, EscalationAfterConsecutiveStuckSwings) {
  Driver drv;
  drv.swing(5, 20);
  drv.swing(5, 20);
  SwingOutput<double> out = drv.tick(0, false, true, false);
  CHECK_FALSE(out.entrapped);
  LONGS_EQUAL(2, out.consecutive_stuck_swings);
  drv.swing(5, 20);
  out = drv.tick(0, false, true, false);
  CHECK_TRUE(out.entrapped);
  drv.swing();
  out = drv.tick(0, false, true, false);
  CHECK_FALSE(out.entrapped);
  LONGS_EQUAL(0, out.consecutive_stuck_swings);
}

TEST_GROUP(ReactionBadInput){};

TEST(ReactionBadInput, NonFiniteStateGivesDampedHold) {
  Driver drv;
  drv.q = Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 1.5);
  const SwingOutput<double> out = drv.tick(0, true, false);
  CHECK_TRUE((out.faults & kReactionFaultInput) != 0);
  for (const JointTarget<double>& j : out.joints) {
    DOUBLES_EQUAL(0.0, j.kp_Nmprad, 0.0);
    DOUBLES_EQUAL(0.0, j.tau_ff_Nm, 0.0);
    CHECK_TRUE(std::isfinite(j.q_des_rad) && std::isfinite(j.kd_Nmsprad));
  }
}

// A foothold beyond the stretched leg: the target is moved inside the reach
// and flagged, and the leg still gets a touchdown plan.
TEST(ReactionBadInput, UnreachableFootholdIsClampedAndFlagged) {
  Driver drv;
  drv.follow = true;
  drv.foothold = Eigen::Vector2d(2.0, -1.0);
  drv.tick(0, true, false);
  SwingOutput<double> out{};
  for (int k = 1; k < drv.swing_ticks; ++k) out = drv.tick(k, false, true);
  CHECK_TRUE((out.faults & kReactionFaultFoothold) != 0);
  CHECK(out.state == ReactionState::kExtendDescend || out.state == ReactionState::kExtendAdvance);
  CHECK_TRUE(std::isfinite(out.joints[0].q_des_rad) && std::isfinite(out.joints[1].q_des_rad));
}

// A latched leg whose swing has no time left goes straight to descend.
TEST(ReactionBadInput, NoTimeLeftDescends) {
  Driver drv;
  drv.swing(200, 270);  // latch
  drv.swing_ticks = 0;
  const SwingOutput<double> out = drv.tick(0, false, true);
  CHECK(out.state == ReactionState::kExtendDescend);
  CHECK_TRUE((out.faults & kReactionFaultNoTimeLeft) != 0);
}

TEST(ReactionBadInput, RejectsBadParams) {
  const Leg leg = spirit_leg();
  Reaction r;
  ReactionParams<double> p;
  p.min_switch_s = -0.1;
  CHECK(r.configure(p, leg, SwingStrategy::kOurs, TravelDirection::kForward) == ReactionConfigStatus::kBadParam);
  p = ReactionParams<double>{};
  p.retract_vel_radps = std::numeric_limits<double>::quiet_NaN();
  CHECK(r.configure(p, leg, SwingStrategy::kOurs, TravelDirection::kForward) == ReactionConfigStatus::kBadParam);
  Leg empty;
  CHECK(r.configure(ReactionParams<double>{}, empty, SwingStrategy::kOurs, TravelDirection::kForward) ==
        ReactionConfigStatus::kModelNotConfigured);
}

TEST(ReactionBadInput, RunsWithoutAllocating) {
  Driver drv;
  drv.follow = true;
  untangle_test::NoHeapScope guard;
  drv.swing(10, 40);
  drv.swing(200, 270);
  CHECK_TRUE(std::isfinite(drv.q(0)));
}

TEST_GROUP(PlanarIk){};

// IK against FK: random reachable poses inside the limits come back exactly.
TEST(PlanarIk, RoundTripsForwardKinematics) {
  for (Corner c : {Corner::kFrontLeft, Corner::kBackRight}) {
    const Leg leg = spirit_leg(c);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> hip(-1.0, 1.5), knee(0.3, 2.8);
    double worst = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector2d q(hip(rng), knee(rng));
      const PlanarIkResult<double> ik = planar_inverse_kinematics(leg, leg.foot_position(q));
      CHECK(ik.status == PlanarIkStatus::kOk);
      worst = std::fmax(worst, (leg.foot_position(ik.q) - leg.foot_position(q)).norm());
      DOUBLES_EQUAL(q(1), ik.q(1), 1e-7);  // knee-backward branch: the same solution
    }
    CHECK_TRUE(worst < 1e-12);
  }
  const Leg leg = spirit_leg();
  CHECK(planar_inverse_kinematics(leg, Eigen::Vector2d(0.2263, -1.0)).status == PlanarIkStatus::kUnreachable);
  // Float agrees with double within float rounding.
  PlanarLeg<float> legf;
  legf.set_params(spirit40_planar_params<float>(Corner::kFrontLeft));
  const PlanarIkResult<float> f = planar_inverse_kinematics(legf, Eigen::Vector2f(0.25f, -0.26f));
  const PlanarIkResult<double> d = planar_inverse_kinematics(leg, Eigen::Vector2d(0.25, -0.26));
  CHECK(f.status == PlanarIkStatus::kOk && d.status == PlanarIkStatus::kOk);
  DOUBLES_EQUAL(d.q(0), f.q(0), 1e-5);
  DOUBLES_EQUAL(d.q(1), f.q(1), 1e-5);
}

// ---- soft stops: inside the joint limits, and derived from the geometry

TEST_GROUP(ReactionSoftStops){};

namespace {

/// A Go1-class leg, written out here (not from a robot file): zero pose
/// straight down, both axes +y, thigh and shin 0.213 m, the SDK's limits.
Leg straight_down_leg() {
  LegParams<double, 2> p = spirit40_planar_params<double>(Corner::kFrontLeft);
  p.joints[0].axis = Vec3<double>(0.0, 1.0, 0.0);
  p.joints[1].axis = Vec3<double>(0.0, 1.0, 0.0);
  p.joints[1].origin_m = Vec3<double>(0.0, 0.0, -0.213);
  p.foot_m = Vec3<double>(0.0, 0.0, -0.213);
  p.links[0].com_m = Vec3<double>(0.0, 0.0, -0.02);
  p.links[1].com_m = Vec3<double>(0.0, 0.0, -0.1);
  p.joints[0].q_min_rad = -0.663;
  p.joints[0].q_max_rad = 2.966;
  p.joints[1].q_min_rad = -2.721;
  p.joints[1].q_max_rad = -0.837;
  Leg leg;
  CHECK(leg.set_params(p) == ParamStatus::kOk);
  return leg;
}

/// The thigh's elevation above the horizontal and whether it points against
/// travel, and the angle between thigh and shin, from the leg's own forward
/// kinematics (positions, not the angle formulas under test).
struct Pose {
  double thigh_elevation_rad;
  double thigh_x;
  double interior_rad;
};
Pose pose_at(const Leg& leg, double hip_rad, double knee_rad) {
  const Eigen::Vector2d q(hip_rad, knee_rad);
  const Eigen::Vector2d hip(leg.params().joints[0].origin_m.x(), leg.params().joints[0].origin_m.z());
  const Eigen::Vector2d thigh = leg.knee_position(q) - hip;
  const Eigen::Vector2d shin = leg.foot_position(q) - leg.knee_position(q);
  const double cos_interior = (-thigh).dot(shin) / (thigh.norm() * shin.norm());
  return {std::asin(thigh.y() / thigh.norm()), thigh.x(), std::acos(cos_interior)};
}

}  // namespace

// The published stops are Spirit's geometry: thigh 0.5 rad above the
// horizontal behind the hip, 0.3 rad left between thigh and shin.
TEST(ReactionSoftStops, SpiritForwardGivesThePublishedValues) {
  for (Corner c : {Corner::kFrontLeft, Corner::kBackLeft, Corner::kFrontRight, Corner::kBackRight}) {
    const SoftStops<double> s = derived_soft_stops(spirit_leg(c), TravelDirection::kForward);
    DOUBLES_EQUAL(ReactionParams<double>{}.hip_soft_stop_rad, s.hip_rad, 1e-9);
    DOUBLES_EQUAL(ReactionParams<double>{}.knee_soft_stop_rad, s.knee_rad, 1e-9);
  }
}

// Walking backward the simulator mirrors the legs (knees away from travel):
// the same joint angles are the mirrored pose, so the stops carry over.
TEST(ReactionSoftStops, MirroredSpiritBackwardGivesTheSameAngles) {
  Leg leg;
  CHECK(leg.set_params(spirit40_knee_forward_params<double>(Corner::kFrontLeft)) == ParamStatus::kOk);
  const SoftStops<double> s = derived_soft_stops(leg, TravelDirection::kBackward);
  DOUBLES_EQUAL(-0.5, s.hip_rad, 1e-9);
  DOUBLES_EQUAL(0.3, s.knee_rad, 1e-9);
  const Pose p = pose_at(leg, s.hip_rad, s.knee_rad);
  DOUBLES_EQUAL(0.5, p.thigh_elevation_rad, 1e-9);
  CHECK_TRUE(p.thigh_x > 0.0);  // against travel (-x) is +x
}

// A leg hanging straight down at zero: the hip stop puts the thigh 0.5 rad
// above the horizontal behind the hip (checked on the leg's positions), and
// the knee's 0.3 rad fold lies beyond its limit, so the stop sits 0.05 rad
// inside the limit, folded as far as the joint allows.
TEST(ReactionSoftStops, StraightDownLegGetsGeometricStopsInsideItsLimits) {
  const Leg leg = straight_down_leg();
  const SoftStops<double> s = derived_soft_stops(leg, TravelDirection::kForward);
  const Pose p = pose_at(leg, s.hip_rad, s.knee_rad);
  DOUBLES_EQUAL(0.5, p.thigh_elevation_rad, 1e-6);
  CHECK_TRUE(p.thigh_x < 0.0);
  DOUBLES_EQUAL(-2.721 + 0.05, s.knee_rad, 1e-12);
  // The published Spirit angles are refused on this leg; the derived ones taken.
  Reaction r;
  CHECK(r.configure(ReactionParams<double>{}, leg, SwingStrategy::kOurs, TravelDirection::kForward) ==
        ReactionConfigStatus::kSoftStopOutsideJointRange);
  ReactionParams<double> derived;
  derived.hip_soft_stop_rad = s.hip_rad;
  derived.knee_soft_stop_rad = s.knee_rad;
  CHECK(r.configure(derived, leg, SwingStrategy::kOurs, TravelDirection::kForward) == ReactionConfigStatus::kOk);
  // With a looser knee the 0.3 rad fold itself is reachable and is taken.
  LegParams<double, 2> loose = leg.params();
  loose.joints[1].q_min_rad = -3.0;
  Leg loose_leg;
  CHECK(loose_leg.set_params(loose) == ParamStatus::kOk);
  const SoftStops<double> l = derived_soft_stops(loose_leg, TravelDirection::kForward);
  DOUBLES_EQUAL(0.3, pose_at(loose_leg, l.hip_rad, l.knee_rad).interior_rad, 1e-6);
  DOUBLES_EQUAL(-(M_PI - 0.3), l.knee_rad, 1e-6);  // folded backward (knee angles negative)
}

// In every posture and travel direction (knees away from travel, as the
// simulator walks, or toward it, as a robot backing up without turning its
// knees round) each stop lies beyond the standing pose in the direction the
// reaction drives that joint (the reaction's own signs), inside the limits:
// a stop short of the stance would hold the joint against the retraction.
TEST(ReactionSoftStops, EveryStopLiesBeyondTheStanceInTheDriveDirection) {
  struct Case {
    const char* name;
    Leg leg;
    Eigen::Vector2d stance;
  };
  Leg mirrored_spirit;
  CHECK(mirrored_spirit.set_params(spirit40_knee_forward_params<double>(Corner::kFrontLeft)) == ParamStatus::kOk);
  Leg mirrored_down;
  CHECK(mirrored_down.set_params(mirrored_front_to_back(straight_down_leg().params())) == ParamStatus::kOk);
  const Case cases[] = {{"spirit FL", spirit_leg(Corner::kFrontLeft), kStand},
                        {"spirit BL", spirit_leg(Corner::kBackLeft), kStand},
                        {"spirit mirrored", mirrored_spirit, kStand},
                        {"straight down", straight_down_leg(), Eigen::Vector2d(0.9, -1.8)},
                        {"straight down mirrored", mirrored_down, Eigen::Vector2d(0.9, -1.8)}};
  for (const Case& c : cases) {
    for (TravelDirection d : {TravelDirection::kForward, TravelDirection::kBackward}) {
      const SoftStops<double> s = derived_soft_stops(c.leg, d);
      ReactionParams<double> p;
      p.hip_soft_stop_rad = s.hip_rad;
      p.knee_soft_stop_rad = s.knee_rad;
      Reaction r;
      CHECK_TEXT(r.configure(p, c.leg, SwingStrategy::kOurs, d) == ReactionConfigStatus::kOk, c.name);
      CHECK_TEXT(r.hip_back_sign() * (s.hip_rad - c.stance(0)) > 0.1, c.name);
      CHECK_TEXT(r.knee_forward_sign() * (s.knee_rad - c.stance(1)) > 0.1, c.name);
    }
  }
}

// Each stop must be reachable: outside its joint's range configure and a
// run-time change both refuse it, and the reaction keeps what it had.
TEST(ReactionSoftStops, ConfigureRefusesStopsOutsideTheJointLimits) {
  const Leg leg = spirit_leg(Corner::kFrontLeft);  // hip [-1.57, 3.14], knee [0, pi]
  Reaction r;
  ReactionParams<double> p;
  p.knee_soft_stop_rad = -0.01;
  CHECK(r.configure(p, leg, SwingStrategy::kOurs, TravelDirection::kForward) ==
        ReactionConfigStatus::kSoftStopOutsideJointRange);
  p = ReactionParams<double>{};
  p.hip_soft_stop_rad = -1.6;
  CHECK(r.configure(p, leg, SwingStrategy::kOurs, TravelDirection::kForward) ==
        ReactionConfigStatus::kSoftStopOutsideJointRange);
  p.hip_soft_stop_rad = -1.57;  // on the limit: reachable
  CHECK(r.configure(p, leg, SwingStrategy::kOurs, TravelDirection::kForward) == ReactionConfigStatus::kOk);
  p.hip_soft_stop_rad = 3.2;
  CHECK(r.change_settings(p, SwingStrategy::kOurs, TravelDirection::kForward) ==
        ReactionConfigStatus::kSoftStopOutsideJointRange);
  DOUBLES_EQUAL(-1.57, r.params().hip_soft_stop_rad, 0.0);
  STRCMP_CONTAINS("soft stop", to_string(ReactionConfigStatus::kSoftStopOutsideJointRange));
}

// ---- ours_plus: each addition on its own, and none of them when switched off

namespace {

struct Signals {
  bool stuck;
  bool free_condition;
  bool unloaded;
};

/// One swing of `ticks` ticks with the given detector signals; the states the
/// reaction went through, tick by tick.
std::vector<ReactionState> run_swing(SwingStrategy strategy, uint8_t parts, const std::vector<Signals>& signals) {
  const Leg leg = spirit_leg();
  Reaction r;
  ReactionParams<double> p;
  p.plus_parts = parts;
  CHECK(r.configure(p, leg, strategy, TravelDirection::kForward) == ReactionConfigStatus::kOk);
  const int ticks = static_cast<int>(signals.size());
  std::vector<ReactionState> states;
  for (int k = 0; k < ticks; ++k) {
    SwingInput<double> in{};
    in.swing = true;
    in.ticks_to_touchdown = ticks - k;
    in.stuck = signals[static_cast<std::size_t>(k)].stuck;
    in.free_condition = signals[static_cast<std::size_t>(k)].free_condition;
    in.unloaded = signals[static_cast<std::size_t>(k)].unloaded;
    in.q_rad = kStand;
    in.qd_radps = Eigen::Vector2d::Zero();
    in.foothold_m = leg.foot_position(kStand) + Eigen::Vector2d(0.07, 0.0);
    states.push_back(r.update(in).state);
  }
  return states;
}

int retractions_in(const std::vector<ReactionState>& states) {
  int n = 0;
  for (std::size_t k = 0; k < states.size(); ++k)
    if (states[k] == ReactionState::kRetract && (k == 0 || states[k - 1] != ReactionState::kRetract)) ++n;
  return n;
}

/// Stuck during [from, to); free (opposing part below end) otherwise; loaded
/// (some |r| above end) during [loaded_from, loaded_to).
std::vector<Signals> pulses(int ticks, const std::vector<std::pair<int, int>>& stuck, int loaded_from = -1,
                            int loaded_to = -1) {
  std::vector<Signals> s(static_cast<std::size_t>(ticks), Signals{false, true, true});
  for (const auto& [from, to] : stuck)
    for (int k = from; k < to; ++k) s[static_cast<std::size_t>(k)] = Signals{true, false, false};
  for (int k = loaded_from; k >= 0 && k < loaded_to; ++k) s[static_cast<std::size_t>(k)].unloaded = false;
  return s;
}

}  // namespace

TEST_GROUP(OursPlus){};

// A leg retracting against a rope that pulls it back reads free to the
// published test (its opposing part is below the threshold) while the load is
// still on it: ours advances after its dwell, ours_plus with free_by_load
// keeps retracting until the load has gone.
TEST(OursPlus, FreeByLoadRetractsUntilTheLoadHasGone) {
  const std::vector<Signals> s = pulses(600, {{60, 70}}, 70, 300);
  const std::vector<ReactionState> ours = run_swing(SwingStrategy::kOurs, kPlusPartsAll, s);
  const std::vector<ReactionState> plus = run_swing(SwingStrategy::kOursPlus, kPlusFreeByLoad, s);
  CHECK(ours[61] == ReactionState::kRetract && plus[61] == ReactionState::kRetract);
  CHECK(ours[200] == ReactionState::kExtendAdvance);  // left at 160: min_switch, and free by sign
  CHECK(plus[200] == ReactionState::kRetract);
  CHECK(plus[299] == ReactionState::kRetract);
  CHECK(plus[301] == ReactionState::kExtendAdvance);  // the load gone (and dwelt): advance
}

// A catch soon after the leg began to advance again: ours waits out the
// min_switch dwell in EXTEND-ADVANCE (by then the 10-tick catch has passed and
// the leg reads free) and retracts twice in the swing; ours_plus with
// retract_again retracts on each of the three catches, at once. Both keep
// the 100-tick dwell in RETRACT (the lift).
TEST(OursPlus, RetractAgainOnEveryCatch) {
  const std::vector<Signals> s = pulses(600, {{20, 30}, {130, 140}, {250, 260}});
  const std::vector<ReactionState> ours = run_swing(SwingStrategy::kOurs, kPlusPartsAll, s);
  const std::vector<ReactionState> plus = run_swing(SwingStrategy::kOursPlus, kPlusRetractAgain, s);
  LONGS_EQUAL(2, retractions_in(ours));
  LONGS_EQUAL(3, retractions_in(plus));
  CHECK(ours[119] == ReactionState::kRetract && plus[119] == ReactionState::kRetract);
  CHECK(ours[121] == ReactionState::kExtendAdvance && plus[121] == ReactionState::kExtendAdvance);
  CHECK(ours[131] == ReactionState::kExtendAdvance);
  CHECK(plus[131] == ReactionState::kRetract);
}

namespace {

/// Five swings of 270 ticks with 30 ticks of stance between, random detector
/// signals, the leg following every extend command: every output, in order.
std::vector<SwingOutput<double>> run_swings(SwingStrategy strategy, uint8_t parts, uint32_t seed) {
  const Leg leg = spirit_leg();
  Reaction r;
  ReactionParams<double> p;
  p.plus_parts = parts;
  CHECK(r.configure(p, leg, strategy, TravelDirection::kForward) == ReactionConfigStatus::kOk);
  std::mt19937 rng(seed);
  std::vector<SwingOutput<double>> outs;
  Eigen::Vector2d q = kStand;
  bool stuck = false;
  for (int swing = 0; swing < 5; ++swing) {
    for (int k = 0; k < 300; ++k) {
      if (rng() % 23 == 0) stuck = !stuck;
      SwingInput<double> in{};
      in.swing = k < 270;
      in.ticks_to_touchdown = 270 - k;
      in.stuck = stuck;
      in.free_condition = !stuck && rng() % 5 != 0;
      in.unloaded = !stuck && rng() % 3 != 0;
      // Residuals that place contacts (ours must ignore them).
      in.r_Nm = Eigen::Vector2d(-0.001 * static_cast<double>(rng() % 20000), 0.001 * static_cast<double>(rng() % 8000));
      in.q_rad = q;
      in.qd_radps = Eigen::Vector2d::Zero();
      in.foothold_m = leg.foot_position(kStand) + Eigen::Vector2d(0.07, 0.0);
      const SwingOutput<double> out = r.update(in);
      if (out.overrides_nominal && out.state != ReactionState::kRetract)
        q = Eigen::Vector2d(out.joints[0].q_des_rad, out.joints[1].q_des_rad);
      if (!in.swing) q = kStand;
      outs.push_back(out);
    }
  }
  return outs;
}

bool same_output(const SwingOutput<double>& a, const SwingOutput<double>& b) {
  bool same = a.state == b.state && a.overrides_nominal == b.overrides_nominal && a.entrapped == b.entrapped &&
              a.consecutive_stuck_swings == b.consecutive_stuck_swings && a.faults == b.faults &&
              a.stuck_latched == b.stuck_latched;
  for (int j = 0; j < 2; ++j) {
    const JointTarget<double>& x = a.joints[j];
    const JointTarget<double>& y = b.joints[j];
    same = same && bits_equal(x.q_des_rad, y.q_des_rad) && bits_equal(x.qd_des_radps, y.qd_des_radps) &&
           bits_equal(x.kp_Nmprad, y.kp_Nmprad) && bits_equal(x.kd_Nmsprad, y.kd_Nmsprad) &&
           bits_equal(x.tau_ff_Nm, y.tau_ff_Nm);
  }
  return same;
}

}  // namespace

// With every addition switched off ours_plus is ours, tick for tick and bit
// for bit (every output field, the latch and the stuck-swing count carried
// over five swings), on arbitrary detector signals; and ours ignores plus_parts.
TEST(OursPlus, WithNoPartsItIsThePublishedMethod) {
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    const std::vector<SwingOutput<double>> ours = run_swings(SwingStrategy::kOurs, kPlusPartsAll, seed);
    const std::vector<SwingOutput<double>> ours_no_parts = run_swings(SwingStrategy::kOurs, 0, seed);
    const std::vector<SwingOutput<double>> plus_off = run_swings(SwingStrategy::kOursPlus, 0, seed);
    LONGS_EQUAL(ours.size(), plus_off.size());
    int retracting = 0;
    for (std::size_t k = 0; k < ours.size(); ++k) {
      CHECK_TEXT(same_output(ours[k], ours_no_parts[k]), ("ours, tick " + std::to_string(k)).c_str());
      CHECK_TEXT(same_output(ours[k], plus_off[k]), ("ours_plus with no parts, tick " + std::to_string(k)).c_str());
      retracting += ours[k].state == ReactionState::kRetract ? 1 : 0;
    }
    CHECK_TRUE(retracting > 0);  // the signals did drive the reaction
  }
}

TEST(OursPlus, UnknownPartBitsAreRefused) {
  ReactionParams<double> p;
  p.plus_parts = static_cast<uint8_t>(kPlusPartsAll | 0x80u);
  CHECK(Reaction::check(p) == ReactionConfigStatus::kBadParam);
}

namespace {

/// One swing of ours or ours_plus with localise only: stuck during ticks
/// [20, 30) at the pose `caught`, the residual being what a 30 N horizontal
/// push against travel at share `share` of the lower link turns there (tau =
/// J^T F with the point's Jacobian); from tick 30 on the leg stands at
/// `retracted` and reads free. Every output.
std::vector<SwingOutput<double>> localised_swing(SwingStrategy strategy, const Eigen::Vector2d& caught, double share,
                                                 const Eigen::Vector2d& retracted) {
  const Leg leg = spirit_leg();
  Reaction r;
  ReactionParams<double> p;
  p.plus_parts = kPlusLocalise;
  CHECK(r.configure(p, leg, strategy, TravelDirection::kForward) == ReactionConfigStatus::kOk);
  const Vec3<double> offset = share * leg.params().foot_m;
  const Eigen::Vector2d tau = leg.point_jacobian(caught, 1, offset).transpose() * Eigen::Vector2d(-30.0, 0.0);
  std::vector<SwingOutput<double>> outs;
  for (int k = 0; k < 270; ++k) {
    const bool stuck = k >= 20 && k < 30;
    SwingInput<double> in{};
    in.swing = true;
    in.ticks_to_touchdown = 270 - k;
    in.stuck = stuck;
    in.free_condition = !stuck;
    in.unloaded = !stuck;
    in.r_Nm = stuck ? tau : Eigen::Vector2d(0.0, 0.0);
    in.q_rad = k < 30 ? caught : retracted;
    in.qd_radps = Eigen::Vector2d::Zero();
    in.foothold_m = leg.foot_position(kStand) + Eigen::Vector2d(0.07, 0.0);
    outs.push_back(r.update(in));
  }
  return outs;
}

}  // namespace

// RETRACT ends once the toe is above the placed contact plus the toe's radius
// and 2 cm (or as high as the soft stops let it), and the advance runs no
// lower than that; ours ends RETRACT on its dwell and advances at the height
// retraction left. A contact low on the shin changes nothing.
TEST(OursPlus, LocaliseRetractsAndAdvancesAboveThePlacedContact) {
  const Leg leg = spirit_leg();
  const ReactionParams<double> p;
  const auto goal_of = [&](const Eigen::Vector2d& q, double share) {
    return leg.point_position(q, 1, share * leg.params().foot_m).y() + leg.params().foot_radius_m + 0.02;
  };
  const auto target_height = [&](const SwingOutput<double>& o) {
    return leg.foot_position(Eigen::Vector2d(o.joints[0].q_des_rad, o.joints[1].q_des_rad)).y();
  };
  const double toe_at_stops_m = leg.foot_position(Eigen::Vector2d(p.hip_soft_stop_rad, p.knee_soft_stop_rad)).y();
  const Eigen::Vector2d low_toe(0.2, 1.0);                                        // toe 0.19 m below the hip
  const Eigen::Vector2d at_stops(p.hip_soft_stop_rad, p.knee_soft_stop_rad);  // toe 0.05 m below it

  // Caught just below the knee standing; held where the toe is below the goal:
  // ours advances after its dwell, ours_plus retracts until t_down is left.
  CHECK(leg.foot_position(low_toe).y() < goal_of(kStand, 0.1));
  const auto ours = localised_swing(SwingStrategy::kOurs, kStand, 0.1, low_toe);
  const auto plus = localised_swing(SwingStrategy::kOursPlus, kStand, 0.1, low_toe);
  CHECK(ours[125].state == ReactionState::kExtendAdvance);
  CHECK(plus[125].state == ReactionState::kRetract);
  CHECK(plus[134].state == ReactionState::kRetract);
  CHECK(plus[136].state == ReactionState::kExtendAdvance);  // t_down: extend anyway

  // The same contact with the toe lifted above its goal: as ours.
  const auto plus_cleared = localised_swing(SwingStrategy::kOursPlus, kStand, 0.1, at_stops);
  CHECK(plus_cleared[121].state == ReactionState::kExtendAdvance);
  DOUBLES_EQUAL(toe_at_stops_m, target_height(plus_cleared[125]), 1e-9);

  // Caught just below the knee with the leg half lifted: the goal lies above
  // what the soft stops reach, so RETRACT ends at the stops and the advance
  // climbs to the goal; ours advances at the stops' height.
  const Eigen::Vector2d half_lifted(0.2, 1.0);
  const double high_goal_m = goal_of(half_lifted, 0.1);
  CHECK(high_goal_m > toe_at_stops_m);
  const auto ours_high = localised_swing(SwingStrategy::kOurs, half_lifted, 0.1, at_stops);
  const auto plus_high = localised_swing(SwingStrategy::kOursPlus, half_lifted, 0.1, at_stops);
  CHECK(plus_high[121].state == ReactionState::kExtendAdvance);
  DOUBLES_EQUAL(toe_at_stops_m, target_height(ours_high[125]), 1e-9);
  DOUBLES_EQUAL(high_goal_m, target_height(plus_high[125]), 1e-9);

  // Caught at the toe: its goal lies below where the toe stands retracted.
  const auto ours_toe = localised_swing(SwingStrategy::kOurs, kStand, 1.0, low_toe);
  const auto plus_toe = localised_swing(SwingStrategy::kOursPlus, kStand, 1.0, low_toe);
  CHECK(plus_toe[121].state == ReactionState::kExtendAdvance);
  DOUBLES_EQUAL(target_height(ours_toe[125]), target_height(plus_toe[125]), 0.0);
}

namespace {

/// One swing with no detector decision at all and the knee's estimate
/// opposing travel at `knee_Nm` from tick 10 on (Spirit forward: s_knee =
/// +1), except at tick `gap`: the state at every tick.
std::vector<ReactionState> held_swing(SwingStrategy strategy, double knee_Nm, int gap = -1, double min_switch_s = 0.1) {
  const Leg leg = spirit_leg();
  Reaction r;
  ReactionParams<double> p;
  p.plus_parts = kPlusHeldLoad;
  p.min_switch_s = min_switch_s;
  CHECK(r.configure(p, leg, strategy, TravelDirection::kForward) == ReactionConfigStatus::kOk);
  std::vector<ReactionState> states;
  for (int k = 0; k < 270; ++k) {
    SwingInput<double> in{};
    in.swing = true;
    in.ticks_to_touchdown = 270 - k;
    in.stuck = false;
    in.free_condition = true;
    in.unloaded = true;
    in.r_Nm = Eigen::Vector2d(0.0, k >= 10 && k != gap ? knee_Nm : 0.0);
    in.q_rad = kStand;
    in.qd_radps = Eigen::Vector2d::Zero();
    in.foothold_m = leg.foot_position(kStand) + Eigen::Vector2d(0.07, 0.0);
    states.push_back(r.update(in).state);
  }
  return states;
}

}  // namespace

// A knee load above 1 N m (half the detector's threshold) held for min_switch
// (100 ticks) counts as stuck under held_load: RETRACT from tick 109, the
// 100th loaded tick. A break resets the count; 0.9 N m never counts; ours
// ignores it.
TEST(OursPlus, HeldLoadRetractsOnALoadThatStays) {
  const std::vector<ReactionState> plus = held_swing(SwingStrategy::kOursPlus, 1.2);
  CHECK(plus[108] == ReactionState::kNominal);
  CHECK(plus[109] == ReactionState::kRetract);
  const std::vector<ReactionState> broken = held_swing(SwingStrategy::kOursPlus, 1.2, 20);
  CHECK(broken[119] == ReactionState::kNominal);
  CHECK(broken[120] == ReactionState::kRetract);  // 100 loaded ticks from 21
  LONGS_EQUAL(0, retractions_in(held_swing(SwingStrategy::kOursPlus, 0.9)));
  LONGS_EQUAL(0, retractions_in(held_swing(SwingStrategy::kOurs, 1.2)));
  // A load of the other sign (an obstacle behind the leg) does not count.
  LONGS_EQUAL(0, retractions_in(held_swing(SwingStrategy::kOursPlus, -1.2)));
  // With no dwell at all a loaded tick counts at once, and no load never does.
  CHECK(held_swing(SwingStrategy::kOursPlus, 1.2, -1, 0.0)[10] == ReactionState::kRetract);
  LONGS_EQUAL(0, retractions_in(held_swing(SwingStrategy::kOursPlus, 0.0, -1, 0.0)));
}
