// The metric definitions of summary.json (sim_runner/metrics.hpp) on
// hand-built tick sequences, where the right answer is known by construction.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim_runner/metrics.hpp"

#include <CppUTest/TestHarness.h>

using sim_runner::LegReaction;
using sim_runner::MetricsRecorder;
using sim_runner::MetricsSettings;
using sim_runner::ReactionState;
using sim_runner::TrialMetrics;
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
  LONGS_EQUAL(1, m.missed_detections);
  LONGS_EQUAL(5, m.contact_episodes);
  LONGS_EQUAL(1, static_cast<long>(m.latencies_s.size()));
  DOUBLES_EQUAL(0.020, m.detection_latency_s.value(), 1e-12);
}

TEST(Metrics, HipCountsOnceTUpHasPassed) {
  MetricsRecorder rec(settings());
  for (int64_t k = 0; k < 300; ++k) {
    TickState s = tick_at(k);
    if (k >= 100 && k < 120) {
      swing(s, 3);  // phase 0.6: past t_up
      touch(s, 3, 0.0, -3.0);  // s_hip = -1: opposes travel by 3 N m
    }
    rec.add(s, 0, nominal());
  }
  LONGS_EQUAL(1, rec.finish("timeout").missed_detections);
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
