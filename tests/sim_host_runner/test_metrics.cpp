// The metric definitions of summary.json (sim_runner/metrics.hpp) on
// hand-built tick sequences, where the right answer is known by construction.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim_cli/json_writer.hpp"
#include "sim_cli/summary_timeline.hpp"
#include "sim_runner/metrics.hpp"

#include <CppUTest/TestHarness.h>

using sim_runner::ContactEpisode;
using sim_runner::LegReaction;
using sim_runner::MetricsRecorder;
using sim_runner::MetricsSettings;
using sim_runner::ReactionState;
using sim_runner::TrialMetrics;
using untangle::sim::ContactFeature;
using untangle::sim::ContactRecord;
using untangle::sim::TickState;
using untangle::sim::Vec2d;

namespace {

constexpr double kDt = 0.001;

MetricsSettings settings() {
  MetricsSettings m;
  m.travel_sign = 1.0;
  m.settle_s = 0.002;
  m.gait_period_s = 0.54;
  m.gait_duty = 0.5;
  m.tau_contact_start_Nm = 2.0;
  m.t_up_s = 0.04;
  for (Vec2d& s : m.opposing_sign) s = Vec2d(-1.0, 1.0);  // Spirit, forward
  return m;
}

/// A quiet tick: every leg in stance, no contact, not stuck.
TickState tick_at(int64_t k) {
  TickState s;
  s.tick = k;
  s.time_s = static_cast<double>(k) * kDt;
  s.body_position_m = Vec2d(0.5 * s.time_s, 0.27);
  s.body_velocity_mps = Vec2d(0.5, 0.0);
  s.electrical_power_W = 50.0;
  for (auto& l : s.legs) l.stance = true;
  return s;
}

/// Leg `leg` in swing, past t_up (phase 0.6: 0.054 s into the swing).
void swing(TickState& s, int leg, double phase = 0.6) {
  s.legs[static_cast<size_t>(leg)].stance = false;
  s.legs[static_cast<size_t>(leg)].phase = phase;
}

void touch(TickState& s, int leg, double knee_Nm, double hip_Nm = 0.0) {
  auto& l = s.legs[static_cast<size_t>(leg)];
  l.obstacle_links = 2;
  l.obstacle_torque_Nm = Vec2d(hip_Nm, knee_Nm);
}

LegReaction nominal() {
  LegReaction r;
  r.fill(ReactionState::kNominal);
  return r;
}

}  // namespace

TEST_GROUP(Metrics){};

TEST(Metrics, PowerAndSpeedSplitIntoFreeAndContactTicks) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 10; ++k) {
    TickState s = tick_at(k);
    if (k < 2) s.electrical_power_W = 1000.0;  // before the settle time: in neither mean
    if (k >= 6) {
      touch(s, 2, 0.5);
      s.electrical_power_W = 150.0;
      s.body_velocity_mps = Vec2d(0.1, 0.0);
    }
    rec.add(s, 0, nominal());
  }
  const TrialMetrics m = rec.finish("timeout");
  DOUBLES_EQUAL(50.0, m.P_f_W.value(), 1e-12);   // ticks 2..5
  DOUBLES_EQUAL(150.0, m.P_o_W.value(), 1e-12);  // ticks 6..9
  DOUBLES_EQUAL(0.5, m.v_f_mps.value(), 1e-12);
  DOUBLES_EQUAL(0.1, m.v_o_mps.value(), 1e-12);
  DOUBLES_EQUAL(0.009, m.duration_s, 1e-15);
  DOUBLES_EQUAL(0.0045, m.distance_m, 1e-15);
  CHECK(!m.success);
  STRCMP_EQUAL("timeout", m.outcome.c_str());
}

// A cord on the torso alone is contact too: those ticks count in P_o, not P_f.
TEST(Metrics, TorsoContactCountsAsContact) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 10; ++k) {
    TickState s = tick_at(k);
    if (k >= 6) {
      s.torso_contact = true;
      s.electrical_power_W = 120.0;
    }
    rec.add(s, 0, nominal());
  }
  const TrialMetrics m = rec.finish("timeout");
  DOUBLES_EQUAL(50.0, m.P_f_W.value(), 1e-12);
  DOUBLES_EQUAL(120.0, m.P_o_W.value(), 1e-12);
  LONGS_EQUAL(0, m.contact_episodes);  // episodes are per leg: no leg was touched
}

TEST(Metrics, NoContactLeavesTheContactFiguresEmpty) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 5; ++k) rec.add(tick_at(k), 0, nominal());
  const TrialMetrics m = rec.finish("success");
  CHECK(m.success);
  CHECK(!m.P_o_W.has_value());
  CHECK(!m.v_o_mps.has_value());
  CHECK(!m.detection_latency_s.has_value());
  LONGS_EQUAL(0, m.contact_episodes);
}

TEST(Metrics, TrueFalseAndMissedDetectionsAndLatency) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 1000; ++k) {
    TickState s = tick_at(k);
    // Leg 0: contact 100..149, knee pushed against travel by 3 N m (above 2),
    // detected at 120 (latency 20 ms), released at 160.
    if (k >= 100 && k < 150) {
      swing(s, 0);
      touch(s, 0, 3.0);
    }
    if (k >= 120 && k < 160) s.legs[0].stuck = true;
    // Leg 0 again: stuck rises at 400, no contact within 0.1 s before: false.
    if (k >= 400 && k < 420) s.legs[0].stuck = true;
    // Leg 1: a significant contact 600..650 in swing, never detected: missed.
    if (k >= 600 && k <= 650) {
      swing(s, 1);
      touch(s, 1, 3.0);
    }
    // Leg 2: three contacts that are not "significant": below the threshold,
    // the other sign (an obstacle behind the leg), hip before t_up.
    if (k >= 700 && k < 720) {
      swing(s, 2);
      touch(s, 2, 1.0);
    }
    if (k >= 760 && k < 780) {
      swing(s, 2);
      touch(s, 2, -5.0);
    }
    if (k >= 820 && k < 840) {
      swing(s, 2, 0.51);  // 5.4 ms after lift-off, t_up is 40 ms
      touch(s, 2, 0.0, -3.0);
    }
    rec.add(s, 0, nominal());
  }
  const TrialMetrics m = rec.finish("stall");
  LONGS_EQUAL(1, m.true_detections);
  LONGS_EQUAL(1, m.false_detections);
  LONGS_EQUAL(1, m.missed_detections);      // leg 1: 3 N m for 50 filtered ticks, 3 (1 - e^-1.25) = 2.14 N m
  LONGS_EQUAL(1, m.missed_detections_raw);
  LONGS_EQUAL(5, m.contact_episodes);
  LONGS_EQUAL(1, static_cast<long>(m.latencies_s.size()));
  DOUBLES_EQUAL(0.020, m.detection_latency_s.value(), 1e-12);
}

TEST(Metrics, HipCountsOnceTUpHasPassed) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 300; ++k) {
    TickState s = tick_at(k);
    if (k >= 100 && k < 200) {
      swing(s, 3);  // phase 0.6: past t_up
      touch(s, 3, 0.0, -3.0);  // s_hip = -1: opposes travel by 3 N m
    }
    rec.add(s, 0, nominal());
  }
  const TrialMetrics m = rec.finish("timeout");
  LONGS_EQUAL(1, m.missed_detections_raw);
  LONGS_EQUAL(1, m.missed_detections);  // 99 filtered ticks: 3 (1 - e^-2.475) = 2.75 N m
}

TEST(Metrics, DetectionAfterTheContactEndedIsTrueWithinTheWindow) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 400; ++k) {
    TickState s = tick_at(k);
    if (k >= 100 && k <= 110) {
      swing(s, 0);
      touch(s, 0, 3.0);
    }
    if (k >= 180 && k < 200) s.legs[0].stuck = true;  // 70 ms after the last contact tick
    rec.add(s, 0, nominal());
  }
  const TrialMetrics m = rec.finish("timeout");
  LONGS_EQUAL(1, m.true_detections);
  LONGS_EQUAL(0, m.false_detections);
  LONGS_EQUAL(0, m.missed_detections);
  DOUBLES_EQUAL(0.080, m.detection_latency_s.value(), 1e-12);
}

TEST(Metrics, ShortGapsDoNotSplitAnEpisode) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 400; ++k) {
    TickState s = tick_at(k);
    const bool first = k >= 100 && k <= 110;
    const bool after_short_gap = k >= 126 && k <= 130;  // 15 ms gap: same episode
    const bool after_long_gap = k >= 200 && k <= 205;   // 69 ms gap: a new one
    if (first || after_short_gap || after_long_gap) touch(s, 0, 0.5);
    rec.add(s, 0, nominal());
  }
  LONGS_EQUAL(2, rec.finish("timeout").contact_episodes);
}

TEST(Metrics, RetractionsCountEntriesIntoRetract) {
  MetricsRecorder rec(settings());
  const ReactionState seq[] = {ReactionState::kNominal, ReactionState::kRetract, ReactionState::kRetract,
                               ReactionState::kExtendAdvance, ReactionState::kExtendDescend, ReactionState::kNominal,
                               ReactionState::kRetract};
  int64_t k = 0;
  for (ReactionState r : seq) {
    LegReaction legs = nominal();
    legs[1] = r;
    legs[3] = r;
    rec.add(tick_at(k++), 0, legs);
  }
  LONGS_EQUAL(4, rec.finish("timeout").retractions);  // twice on each of two legs
}

TEST(Metrics, ClearedIsTheLastCountAndObstaclesBehindUsesTheRearmostLeg) {
  MetricsSettings st = settings();
  st.obstacle_far_x_m = {0.6, 1.0, 2.0};
  MetricsRecorder rec(st);
  rec.add(tick_at(0), 0, nominal());
  rec.add(tick_at(1), 2, nominal());
  const TrialMetrics m = rec.finish("stall");
  LONGS_EQUAL(2, m.obstacles_cleared);
  LONGS_EQUAL(3, m.obstacles_total);

  const sim_runner::LegRearX rear = {1.5, 1.2, 1.5, 1.1};
  LONGS_EQUAL(2, sim_runner::obstacles_behind(st.obstacle_far_x_m, 1.0, rear));
  const sim_runner::LegRearX straddling = {1.5, 0.9, 1.5, 1.1};  // one leg still before 1.0
  LONGS_EQUAL(1, sim_runner::obstacles_behind(st.obstacle_far_x_m, 1.0, straddling));
  // Walking backward (toward -x), "behind" is +x.
  const sim_runner::LegRearX backward = {-1.5, -1.2, -1.5, -1.1};
  LONGS_EQUAL(2, sim_runner::obstacles_behind({-0.6, -1.0, -2.0}, -1.0, backward));
}

TEST(Metrics, MeanOfSkipsMissingValues) {
  DOUBLES_EQUAL(2.0, sim_runner::mean_of({1.0, std::nullopt, 3.0}).value(), 0.0);
  CHECK(!sim_runner::mean_of({std::nullopt}).has_value());
}

// ---- missed detections against the observed torque --------------------------
// The observer sees the true torque through dr/dt = K (tau - r), K = 25 1/s,
// re-initialised at lift-off and held at 0 for 30 ms; the hip is ignored for
// 40 ms. A constant tau from r = 0 gives r = tau (1 - e^{-K t}).

namespace {

constexpr int64_t kLiftOff = 100;  ///< the tick leg 0 lifts off in the sequences below

/// Leg `leg` in swing since `lift_off` (the gait's phase as the scheduler has it).
void swing_since(TickState& s, int leg, int64_t lift_off) {
  const MetricsSettings st = settings();
  const double t = static_cast<double>(s.tick - lift_off) * kDt;
  swing(s, leg, st.gait_duty + t / st.gait_period_s);
}

/// Leg 0 lifts off at kLiftOff and swings 0.25 s; the knee (or the hip) is
/// pushed against travel by `torque_Nm` at swing ticks [from, to).
TrialMetrics swing_with_pulse(int64_t from, int64_t to, double torque_Nm, bool hip = false) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 600; ++k) {
    TickState s = tick_at(k);
    if (k >= kLiftOff && k < kLiftOff + 250) swing_since(s, 0, kLiftOff);
    if (k >= kLiftOff + from && k < kLiftOff + to) {
      if (hip) {
        touch(s, 0, 0.0, -torque_Nm);  // s_hip = -1
      } else {
        touch(s, 0, torque_Nm);
      }
    }
    rec.add(s, 0, nominal());
  }
  return rec.finish("timeout");
}

}  // namespace

TEST_GROUP(ObservedMisses){};

// The filter's unit step response against the closed form 1 - e^{-K t}.
TEST(ObservedMisses, LowPassStepResponseIsOneMinusExpMinusKt) {
  for (const double gain : {25.0, 10.0, 60.0}) {
    sim_runner::ObserverLowPass f(gain, kDt);
    for (int k = 1; k <= 400; ++k) {
      const Vec2d r = f.step(Vec2d(1.0, -2.0));
      const double expected = 1.0 - std::exp(-gain * static_cast<double>(k) * kDt);
      DOUBLES_EQUAL(expected, r(0), 1e-12);
      DOUBLES_EQUAL(-2.0 * expected, r(1), 1e-12);
    }
    f.reset();
    DOUBLES_EQUAL(0.0, f.value().norm(), 0.0);
  }
  // One time constant (40 ticks at 25 1/s): 1 - 1/e.
  sim_runner::ObserverLowPass f(25.0, kDt);
  for (int k = 0; k < 40; ++k) f.step(Vec2d(1.0, 1.0));
  DOUBLES_EQUAL(1.0 - std::exp(-1.0), f.value()(0), 1e-12);
}

// 3 N m for 20 ms: above 2 N m raw, but 3 (1 - e^-0.5) = 1.18 N m observed.
TEST(ObservedMisses, ShortPulseIsMissedRawButNotObserved) {
  const TrialMetrics m = swing_with_pulse(60, 80, 3.0);
  LONGS_EQUAL(1, m.contact_episodes);
  LONGS_EQUAL(1, m.missed_detections_raw);
  LONGS_EQUAL(0, m.missed_detections);
}

// 3 N m for 100 ms: 3 (1 - e^-2.5) = 2.75 N m observed, missed both ways.
TEST(ObservedMisses, SustainedTorqueIsMissedBothWays) {
  const TrialMetrics m = swing_with_pulse(60, 160, 3.0);
  LONGS_EQUAL(1, m.missed_detections_raw);
  LONGS_EQUAL(1, m.missed_detections);
}

// 3 (1 - e^{-K n T}) > 2 first at n > ln 3 / (K T) = 43.9 ticks: a pulse of
// 44 ticks is observed above the threshold, one of 43 is not.
TEST(ObservedMisses, ThresholdCrossingFollowsTheClosedForm) {
  const double n_cross = std::log(3.0) / (25.0 * kDt);
  CHECK(n_cross > 43.0 && n_cross < 44.0);
  LONGS_EQUAL(0, swing_with_pulse(60, 60 + 43, 3.0).missed_detections);
  LONGS_EQUAL(1, swing_with_pulse(60, 60 + 44, 3.0).missed_detections);
  LONGS_EQUAL(1, swing_with_pulse(60, 60 + 43, 3.0).missed_detections_raw);
}

// 5 N m at swing ticks 5..24, inside the 30 ms reset window: the observer holds
// r = 0 throughout, and nothing is left when the window closes.
TEST(ObservedMisses, PulseInsideTheResetWindowIsNotObserved) {
  const TrialMetrics m = swing_with_pulse(5, 25, 5.0);
  LONGS_EQUAL(1, m.missed_detections_raw);
  LONGS_EQUAL(0, m.missed_detections);
}

// A pulse from swing tick 10 is only filtered from tick 30 (the window): to
// tick 79 that is 50 ticks, 3 (1 - e^-1.25) = 2.14 N m; to tick 69, 40 ticks,
// 3 (1 - e^-1) = 1.90 N m.
TEST(ObservedMisses, ResetWindowTruncatesAPulseThatStraddlesIt) {
  LONGS_EQUAL(1, swing_with_pulse(10, 80, 3.0).missed_detections);
  LONGS_EQUAL(0, swing_with_pulse(10, 70, 3.0).missed_detections);
}

// The hip: 20 N m at swing ticks 30..39, gone before t_up (40 ms), so the raw
// rule never counts it; the observed estimate is 20 (1 - e^-0.25) e^-0.025 =
// 4.31 N m when the hip arms at tick 40, still above 2 N m: observed.
TEST(ObservedMisses, HipEstimateCarriedPastTUpIsObserved) {
  const TrialMetrics m = swing_with_pulse(30, 40, 20.0, true);
  LONGS_EQUAL(0, m.missed_detections_raw);
  LONGS_EQUAL(1, m.missed_detections);
  // The same torque held only to tick 34: 20 (1 - e^-0.125) e^-0.15 = 2.02 N m
  // at tick 40; to tick 33: 20 (1 - e^-0.1) e^-0.175 = 1.60 N m.
  LONGS_EQUAL(1, swing_with_pulse(30, 35, 20.0, true).missed_detections);
  LONGS_EQUAL(0, swing_with_pulse(30, 34, 20.0, true).missed_detections);
}

// A detected episode is not missed under either rule.
TEST(ObservedMisses, DetectedEpisodeIsNotMissed) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 600; ++k) {
    TickState s = tick_at(k);
    if (k >= kLiftOff && k < kLiftOff + 250) swing_since(s, 0, kLiftOff);
    if (k >= kLiftOff + 60 && k < kLiftOff + 160) touch(s, 0, 3.0);
    if (k >= kLiftOff + 110 && k < kLiftOff + 170) s.legs[0].stuck = true;
    rec.add(s, 0, nominal());
  }
  const TrialMetrics m = rec.finish("timeout");
  LONGS_EQUAL(0, m.missed_detections);
  LONGS_EQUAL(0, m.missed_detections_raw);
  LONGS_EQUAL(1, m.true_detections);
}

// ---- contact timeline and held_by ----------------------------------------------

namespace {

ContactRecord record(int obstacle, int leg, ContactFeature feature, double force_N) {
  ContactRecord c;
  c.obstacle = obstacle;
  c.leg = leg;
  c.feature = feature;
  c.peak_force_N = force_N;
  return c;
}

MetricsSettings timeline_settings() {
  MetricsSettings st = settings();
  st.obstacle_type = {"rope", "bungee", "bungee"};
  return st;
}

}  // namespace

TEST_GROUP(ContactTimeline){};

TEST(ContactTimeline, EpisodesMergeShortGapsKeepPeakAndPhase) {
  MetricsRecorder rec(timeline_settings());
  for (int64_t k = 0; k < 300; ++k) {
    TickState s = tick_at(k);
    if (k >= 121) swing(s, 0);  // leg 0 lifts off at tick 121
    rec.add(s, 0, nominal());
    std::vector<ContactRecord> c;
    if (k >= 50 && k <= 60) c.push_back(record(1, -1, ContactFeature::kTorso, 4.0));
    // Obstacle 2 on FL's upper link: 100..110 (stance) at 5 N, then 20 ticks
    // without (111..130: merged), 131..140 (swing) at 9 N; then 21 ticks
    // without (141..161: a new episode), 162..170 at 3 N.
    if ((k >= 100 && k <= 110) || (k >= 131 && k <= 140)) c.push_back(record(2, 0, ContactFeature::kUpperLink, k <= 110 ? 5.0 : 9.0));
    if (k >= 162 && k <= 170) c.push_back(record(2, 0, ContactFeature::kUpperLink, 3.0));
    // Same obstacle and leg, another feature: its own episode.
    if (k >= 105 && k <= 107) c.push_back(record(2, 0, ContactFeature::kKnee, 1.5));
    rec.add_contacts(c);
  }
  const TrialMetrics m = rec.finish("success");
  LONGS_EQUAL(4, static_cast<long>(m.contact_timeline.size()));
  LONGS_EQUAL(0, m.contact_timeline_omitted);
  CHECK(!m.held_by.has_value());

  const ContactEpisode& torso = m.contact_timeline[0];
  LONGS_EQUAL(1, torso.obstacle);
  STRCMP_EQUAL("bungee", torso.type.c_str());
  CHECK(torso.torso());
  DOUBLES_EQUAL(0.050, torso.start_s, 1e-12);
  DOUBLES_EQUAL(0.060, torso.end_s, 1e-12);
  CHECK(!torso.swing_share().has_value());

  const ContactEpisode& merged = m.contact_timeline[1];
  LONGS_EQUAL(2, merged.obstacle);
  LONGS_EQUAL(0, merged.leg);
  CHECK(merged.feature == ContactFeature::kUpperLink);
  DOUBLES_EQUAL(0.100, merged.start_s, 1e-12);
  DOUBLES_EQUAL(0.140, merged.end_s, 1e-12);
  DOUBLES_EQUAL(9.0, merged.peak_force_N, 0.0);
  CHECK(!merged.swing_at_start);                       // stance at 0.100 s
  DOUBLES_EQUAL(10.0 / 21.0, merged.swing_share().value(), 1e-15);  // 11 stance + 10 swing contact ticks

  const ContactEpisode& knee = m.contact_timeline[2];
  CHECK(knee.feature == ContactFeature::kKnee);
  DOUBLES_EQUAL(0.105, knee.start_s, 1e-12);
  DOUBLES_EQUAL(0.107, knee.end_s, 1e-12);

  const ContactEpisode& later = m.contact_timeline[3];
  DOUBLES_EQUAL(0.162, later.start_s, 1e-12);
  DOUBLES_EQUAL(3.0, later.peak_force_N, 0.0);
  CHECK(later.swing_at_start);
  DOUBLES_EQUAL(1.0, later.swing_share().value(), 0.0);
}

// Stalled at 5 s: the torso on obstacle 0 since 3.1 s (24 N) and FR's shin on
// obstacle 1 (10 N) are still on; obstacle 2 pressed BL's knee at 100 N but let
// go at 4 s. The strongest open contact is the torso.
TEST(ContactTimeline, HeldByIsTheStrongestContactOpenAtTheEnd) {
  MetricsRecorder rec(timeline_settings());
  for (int64_t k = 0; k <= 5000; ++k) {
    rec.add(tick_at(k), 0, nominal());
    std::vector<ContactRecord> c;
    if (k >= 3100) c.push_back(record(0, -1, ContactFeature::kTorso, k == 4000 ? 24.0 : 20.0));
    if (k >= 3500 && k <= 4000) c.push_back(record(2, 1, ContactFeature::kKnee, 100.0));
    if (k >= 4200 && k % 10 != 0) c.push_back(record(1, 2, ContactFeature::kLowerLink, 10.0));
    rec.add_contacts(c);
  }
  const TrialMetrics m = rec.finish("stall");
  CHECK(m.held_by.has_value());
  LONGS_EQUAL(0, m.held_by->obstacle);
  STRCMP_EQUAL("rope", m.held_by->type.c_str());
  CHECK(m.held_by->torso());
  DOUBLES_EQUAL(3.1, m.held_by->start_s, 1e-12);
  DOUBLES_EQUAL(5.0, m.held_by->end_s, 1e-12);
  DOUBLES_EQUAL(24.0, m.held_by->peak_force_N, 0.0);
  LONGS_EQUAL(3, static_cast<long>(m.contact_timeline.size()));  // the 1-tick gaps of obstacle 1 merge
  STRCMP_EQUAL("trial 0 stalled: held by obstacle 0 (rope) on the torso from 3.100 s, 24.0 N\n",
               sim_cli::held_by_line(m).c_str());
  // Not stalled: nothing held it.
  CHECK(!rec.finish("success").held_by.has_value());
  CHECK(!rec.finish("fall").held_by.has_value());
  STRCMP_EQUAL("", sim_cli::held_by_line(rec.finish("success")).c_str());
}

// Nothing open at the end: the strongest contact of the last stall window (2 s).
TEST(ContactTimeline, HeldByFallsBackToTheLastStallWindow) {
  MetricsRecorder rec(timeline_settings());
  for (int64_t k = 0; k <= 6000; ++k) {
    TickState s = tick_at(k);
    rec.add(s, 0, nominal());
    std::vector<ContactRecord> c;
    if (k >= 1000 && k <= 3900) c.push_back(record(1, 3, ContactFeature::kToe, 50.0));      // ended 2.1 s before
    if (k >= 4500 && k <= 5500) c.push_back(record(2, 0, ContactFeature::kHipPod, 12.0));   // ended 0.5 s before
    if (k >= 4100 && k <= 4200) c.push_back(record(0, 1, ContactFeature::kUpperLink, 8.0)); // ended 1.8 s before
    rec.add_contacts(c);
  }
  const TrialMetrics m = rec.finish("timeout");
  CHECK(m.held_by.has_value());
  LONGS_EQUAL(2, m.held_by->obstacle);
  CHECK(m.held_by->feature == ContactFeature::kHipPod);
  STRCMP_EQUAL("trial 0 timed out: held by obstacle 2 (bungee) on FL hip_pod from 4.500 s, 12.0 N\n",
               sim_cli::held_by_line(m).c_str());
  // With no contact at all in the window, there is no holder.
  MetricsRecorder quiet(timeline_settings());
  for (int64_t k = 0; k <= 3000; ++k) {
    quiet.add(tick_at(k), 0, nominal());
    quiet.add_contacts(k < 500 ? std::vector<ContactRecord>{record(0, 0, ContactFeature::kToe, 5.0)}
                               : std::vector<ContactRecord>{});
  }
  CHECK(!quiet.finish("stall").held_by.has_value());
}

// 300 one-tick episodes 30 ticks apart: 256 kept (the first), 44 counted;
// held_by still sees the last one.
TEST(ContactTimeline, TimelineIsCappedAndTheRestCounted) {
  MetricsRecorder rec(timeline_settings());
  const int64_t episodes = 300;
  for (int64_t k = 0; k < episodes * 30; ++k) {
    rec.add(tick_at(k), 0, nominal());
    std::vector<ContactRecord> c;
    if (k % 30 == 0) c.push_back(record(1, 2, ContactFeature::kLowerLink, static_cast<double>(k / 30)));
    rec.add_contacts(c);
  }
  const TrialMetrics m = rec.finish("stall");
  LONGS_EQUAL(static_cast<long>(sim_runner::kContactTimelineCap), static_cast<long>(m.contact_timeline.size()));
  LONGS_EQUAL(episodes - 256, m.contact_timeline_omitted);
  DOUBLES_EQUAL(255.0 * 30 * kDt, m.contact_timeline.back().start_s, 1e-12);
  CHECK(m.held_by.has_value());
  DOUBLES_EQUAL(299.0, m.held_by->peak_force_N, 0.0);  // the last, 29 ticks before the end: in the stall window
}

TEST(ContactTimeline, JsonNamesLegFeatureAndPhase) {
  MetricsRecorder rec(timeline_settings());
  for (int64_t k = 0; k < 20; ++k) {
    TickState s = tick_at(k);
    if (k >= 10) swing(s, 2);
    rec.add(s, 0, nominal());
    rec.add_contacts({record(1, 2, ContactFeature::kLowerLink, 7.5), record(2, -1, ContactFeature::kTorso, 1.0)});
  }
  TrialMetrics m = rec.finish("stall");
  sim_cli::JsonWriter w(0);
  w.begin_object();
  sim_cli::write_trial_contacts(w, m);
  w.end_object();
  const std::string json = w.str();
  const auto has = [&json](const std::string& part) { return json.find(part) != std::string::npos; };
  const std::string fr = "{\"obstacle\": 1, \"type\": \"bungee\", \"leg\": \"FR\", \"feature\": \"lower_link\", \"start_s\": 0, ";
  CHECK_TEXT(has("\"contact_timeline\": [" + fr), json.c_str());
  CHECK_TEXT(has("\"peak_force_N\": 7.5, \"phase\": \"stance\", \"swing_share\": 0.5}"), json.c_str());
  CHECK_TEXT(has("{\"obstacle\": 2, \"type\": \"bungee\", \"leg\": \"torso\", \"feature\": \"torso\", \"start_s\": 0, "),
             json.c_str());
  CHECK_TEXT(has("\"peak_force_N\": 1, \"phase\": null, \"swing_share\": null}"), json.c_str());
  CHECK_TEXT(has("\"contact_timeline_omitted\": 0"), json.c_str());
  CHECK_TEXT(has("\"held_by\": " + fr), json.c_str());
  CHECK_TEXT(has("\"missed_detections_raw\": 0"), json.c_str());
}
