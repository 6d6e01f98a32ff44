// The decision comparison (firmware/decision_compare.hpp) on hand-made tick
// sequences whose right verdict follows from the rule itself: a transition
// may move only while the reference's s r is within epsilon of a threshold,
// by at most epsilon / |rdot| + 1 ticks; r must stay within epsilon; shared
// inputs must agree. Each test builds a reference and a candidate that
// differ in exactly one way and checks that way, and only it, is reported.
#include <cstdint>
#include <vector>

#include "firmware/decision_compare.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;

namespace {

using Out = BoardTickOutput<double, 1, 2>;
using Cmp = DecisionComparator<double, 1, 2>;

/// One swing: the knee's s r ramps from 0 by `rate` N m per tick; the leg is
/// stuck from the first tick s r exceeds 2 N m (what the detector does).
std::vector<Out> ramp_swing(double rate, int ticks, int shift_stuck = 0) {
  std::vector<Out> seq(static_cast<std::size_t>(ticks));
  int first_stuck = -1;
  for (int t = 0; t < ticks; ++t) {
    Out& o = seq[static_cast<std::size_t>(t)];
    o = Out{};
    o.in_swing[0] = t > 0;  // lift-off at tick 1
    const double r = t > 0 ? rate * (t - 1) : 0.0;
    o.residual_Nm[0][1] = r;
    o.opposing_Nm[0][1] = o.in_swing[0] ? r : 0.0;
    if (first_stuck < 0 && r > 2.0) first_stuck = t;
  }
  const int from = first_stuck + shift_stuck;
  for (int t = from; t >= 0 && t < ticks; ++t) {
    seq[static_cast<std::size_t>(t)].stuck[0] = true;
    seq[static_cast<std::size_t>(t)].reaction_state[0] = ReactionState::kRetract;
  }
  return seq;
}

DecisionSummary<double> compare(const std::vector<Out>& ref, const std::vector<Out>& cand) {
  Cmp cmp(DecisionLimits<double>{0.05, 2.0, 2.0});
  for (std::size_t t = 0; t < ref.size(); ++t) cmp.add(static_cast<uint32_t>(t), ref[t], cand[t]);
  cmp.finish();
  return cmp.summary();
}

}  // namespace

TEST_GROUP(DecisionCompare){};

TEST(DecisionCompare, IdenticalRunsPassWithNothingMoved) {
  const auto ref = ramp_swing(0.02, 200);
  const DecisionSummary<double> s = compare(ref, ref);
  CHECK_TRUE(s.pass());
  CHECK_EQUAL(0u, s.differing_ticks);
  CHECK_EQUAL(2u, s.transitions);  // stuck and reaction state, once each
  CHECK_EQUAL(0u, s.shifted);
}

TEST(DecisionCompare, AMoveWithinTheBandAllowanceIsAccepted) {
  // 0.02 N m per tick: the 0.05 N m band takes 2.5 ticks, allowance 3 ticks.
  const auto ref = ramp_swing(0.02, 200);
  const auto cand = ramp_swing(0.02, 200, 3);
  const DecisionSummary<double> s = compare(ref, cand);
  CHECK_TRUE(s.pass());
  CHECK_EQUAL(2u, s.shifted);
  CHECK_EQUAL(3, s.max_shift_ticks);
  CHECK_EQUAL(3u, s.differing_ticks);
}

TEST(DecisionCompare, AMoveBeyondTheAllowanceIsAViolation) {
  const auto ref = ramp_swing(0.02, 200);
  const auto cand = ramp_swing(0.02, 200, 4);  // 4 > 0.05 / 0.02 + 1, and past the band
  const DecisionSummary<double> s = compare(ref, cand);
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kOutsideBand || s.first == DecisionViolation::kShiftTooLarge);
  CHECK(s.first_signal == DecisionSignal::kStuck);
}

TEST(DecisionCompare, AMoveWhereTheReferenceNeverNearedAThresholdIsOutsideTheBand) {
  // s r jumps from 0 to 3 N m: it is never within 0.05 N m of 2 N m, so the
  // decision is clear-cut and must not move at all.
  auto ref = ramp_swing(0.02, 200);
  for (std::size_t t = 1; t < ref.size(); ++t) {
    const double r = t < 50 ? 0.0 : 3.0;
    ref[t].residual_Nm[0][1] = ref[t].opposing_Nm[0][1] = r;
    ref[t].stuck[0] = t >= 50;
    ref[t].reaction_state[0] = t >= 50 ? ReactionState::kRetract : ReactionState::kNominal;
  }
  auto cand = ref;
  cand[50].stuck[0] = false;
  cand[50].reaction_state[0] = ReactionState::kNominal;
  const DecisionSummary<double> s = compare(ref, cand);
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kOutsideBand);
}

TEST(DecisionCompare, AResidualBeyondEpsilonIsAViolationEvenWithEqualDecisions) {
  const auto ref = ramp_swing(0.02, 200);
  auto cand = ref;
  cand[20].residual_Nm[0][0] += 0.051;
  const DecisionSummary<double> s = compare(ref, cand);
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kResidual);
  CHECK_EQUAL(1u, s.residual_over_epsilon);
  DOUBLES_EQUAL(0.051, s.max_residual_error_Nm, 1e-12);
}

TEST(DecisionCompare, AStuckBlipInsideTheBandIsAcceptedAndOneOutsideIsNot) {
  // The candidate comes free for one tick right after the crossing (its s r
  // dips just under the threshold while the reference's stays just above).
  const auto ref = ramp_swing(0.02, 200);
  int first = 0;
  while (!ref[static_cast<std::size_t>(first)].stuck[0]) ++first;
  auto cand = ref;
  cand[static_cast<std::size_t>(first) + 1].stuck[0] = false;
  DecisionSummary<double> s = compare(ref, cand);
  CHECK_TRUE(s.pass());
  CHECK_EQUAL(1u, s.blips);
  // The same blip 50 ticks later, far from the band (s r = 3 N m).
  cand = ref;
  cand[static_cast<std::size_t>(first) + 50].stuck[0] = false;
  s = compare(ref, cand);
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kOutsideBand);
}

TEST(DecisionCompare, AReferenceStuckLongPastTheThresholdCannotPassAsABlip) {
  // The reference is stuck for 100 ticks at 5 N m; the candidate never is.
  auto ref = ramp_swing(0.02, 200);
  for (std::size_t t = 1; t < ref.size(); ++t) {
    const bool on = t >= 60 && t < 160;
    ref[t].residual_Nm[0][1] = ref[t].opposing_Nm[0][1] = on ? 5.0 : 0.0;
    ref[t].stuck[0] = on;
    ref[t].reaction_state[0] = ReactionState::kNominal;
  }
  auto cand = ref;
  for (auto& o : cand) o.stuck[0] = false;
  for (auto& o : cand) o.residual_Nm[0][1] = 0.0;
  const DecisionSummary<double> s = compare(ref, cand);
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kResidual || s.first == DecisionViolation::kOutsideBand);
  // With the residuals kept equal, the decision alone still fails.
  for (std::size_t t = 0; t < cand.size(); ++t) cand[t].residual_Nm[0][1] = ref[t].residual_Nm[0][1];
  const DecisionSummary<double> d = compare(ref, cand);
  CHECK(d.first == DecisionViolation::kOutsideBand);
}

TEST(DecisionCompare, ATimerTransitionMovesOnlyAsTheStuckTransitionThatDroveIt) {
  // RETRACT at the crossing, EXTEND-ADVANCE 100 ticks later (min_switch).
  auto with_extend = [](std::vector<Out> seq, int extend_at) {
    for (std::size_t t = static_cast<std::size_t>(extend_at); t < seq.size(); ++t)
      seq[t].reaction_state[0] = ReactionState::kExtendAdvance;
    return seq;
  };
  const auto ref = with_extend(ramp_swing(0.02, 400), 250);
  // Stuck two ticks late, and EXTEND two ticks late too: inherited.
  DecisionSummary<double> s = compare(ref, with_extend(ramp_swing(0.02, 400, 2), 252));
  CHECK_TRUE(s.pass());
  // Stuck two ticks late but EXTEND five: not what the timer does.
  s = compare(ref, with_extend(ramp_swing(0.02, 400, 2), 255));
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kShiftNotInherited);
  // Stuck on time, EXTEND 150 ticks late: no stuck move to inherit.
  s = compare(ref, with_extend(ramp_swing(0.02, 400), 400 - 1));
  CHECK_FALSE(s.pass());
}

TEST(DecisionCompare, TheFirstTicksDecisionsMustAgree) {
  const auto ref = ramp_swing(0.02, 200);
  auto cand = ref;
  for (auto& o : cand) o.entrapped[0] = true;  // held from tick 0, never changing
  const DecisionSummary<double> s = compare(ref, cand);
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kInitialState);
}

TEST(DecisionCompare, JointTargetsAreJudgedWhereBothOverrideFromTheSameState) {
  auto ref = ramp_swing(0.02, 200);
  for (auto& o : ref) {
    o.overrides_nominal[0] = o.reaction_state[0] == ReactionState::kRetract;
    o.command[0][1] = JointTarget<double>{0.0, 0.0, 0.0, 0.0, o.overrides_nominal[0] ? -2.0 : 0.0};
  }
  auto cand = ref;
  DecisionSummary<double> s = compare(ref, cand);
  CHECK_TRUE(s.pass());
  for (auto& o : cand) o.command[0][1].tau_ff_Nm = 0.0;  // the knee push lost
  s = compare(ref, cand);
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kCommand);
  DOUBLES_EQUAL(2.0, s.max_tau_ff_error_Nm, 1e-12);
}

TEST(DecisionCompare, ATransitionInOneBuildOnlyIsUnpaired) {
  const auto ref = ramp_swing(0.02, 200);
  auto cand = ref;
  for (std::size_t k = 150; k < cand.size(); ++k) cand[k].entrapped[0] = true;  // raised by the candidate only
  const DecisionSummary<double> s = compare(ref, cand);
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kUnpaired);
  CHECK(s.first_signal == DecisionSignal::kEntrapped);
}

TEST(DecisionCompare, SharedInputsMustAgreeExactly) {
  const auto ref = ramp_swing(0.02, 200);
  auto cand = ref;
  cand[10].sensor_faults[0] = kJointSensorStale;
  DecisionSummary<double> s = compare(ref, cand);
  CHECK(s.first == DecisionViolation::kExactInput);
  cand = ref;
  cand[30].in_swing[0] = false;
  s = compare(ref, cand);
  CHECK(s.first == DecisionViolation::kExactInput);
}
