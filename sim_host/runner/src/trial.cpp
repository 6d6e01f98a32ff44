#include "sim_runner/trial.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "observer/entanglement_detector.hpp"
#include "sim_runner/simulation_setup.hpp"
#include "replay_writer.hpp"

#ifndef SIM_RUNNER_HAVE_OBSTACLE_FIELD
#define SIM_RUNNER_HAVE_OBSTACLE_FIELD 0
#endif

namespace sim_runner {

using untangle::sim::kLegCount;
using untangle::sim::Plant;
using untangle::sim::Vec2d;

namespace {

double travel_sign_of(const Scenario& s) { return s.gait.speed_mps < 0.0 ? -1.0 : 1.0; }

}  // namespace

std::vector<double> obstacle_far_edges_m(const Scenario& s) {
  const double d = travel_sign_of(s);
  std::vector<double> far;
  for (const untangle::sim::ObstacleSpec& o : s.obstacles) {
    // Net and vines start at x and extend along travel (assumed; the obstacle
    // models define the geometry). Cords are at x.
    const double extent = o.length_m.value_or(0.0);
    far.push_back(o.x_m + d * extent);
  }
  return far;
}

LegRearX leg_rear_x_m(const Plant& plant, double travel_sign) {
  LegRearX rear{};
  const Vec2d body = plant.body_position();
  for (int i = 0; i < kLegCount; ++i) {
    const untangle::sim::LegKinematics k(plant.leg(i), plant.leg_state(i).q);
    const double hip = body.x() + k.hip.x();
    const double knee = hip + k.knee_rel.x();
    const double toe = plant.foot_world(i).x();
    const double along = std::min({travel_sign * hip, travel_sign * knee, travel_sign * toe}) -
                         plant.leg(i).params().foot_radius_m;
    rear[static_cast<std::size_t>(i)] = travel_sign * along;
  }
  return rear;
}

MetricsSettings metrics_settings(const Scenario& s, const Plant& plant) {
  MetricsSettings m;
  m.travel_sign = travel_sign_of(s);
  const untangle::sim::NominalControllerConfig defaults{};
  m.settle_s = std::fabs(s.gait.speed_mps) / defaults.start_acceleration_mps2 + s.gait.period_s;
  m.gait_period_s = s.gait.period_s;
  m.gait_duty = s.gait.duty;
  m.tau_contact_start_Nm = s.controller.tau_contact_start_Nm;
  m.t_up_s = s.controller.t_up_s;
  const untangle::TravelDirection dir =
      m.travel_sign > 0.0 ? untangle::TravelDirection::kForward : untangle::TravelDirection::kBackward;
  for (int i = 0; i < kLegCount; ++i) {
    const auto& joints = plant.leg(i).params().joints;
    m.opposing_sign[static_cast<std::size_t>(i)] =
        Vec2d(untangle::travel_opposing_sign(joints[0].axis, dir), untangle::travel_opposing_sign(joints[1].axis, dir));
  }
  m.obstacle_far_x_m = obstacle_far_edges_m(s);
  m.control_period_s = kControlPeriod_s;
  m.observer_gain_per_s = s.controller.observer_gain_per_s;
  m.reset_window_s = s.controller.reset_window_s;
  m.stall_window_s = kStallWindow_s;
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
  for (const untangle::sim::ObstacleSpec& o : s.obstacles)
    m.obstacle_type.push_back(untangle::sim::obstacle_type_name(o.type));
#endif
  return m;
}

namespace {

constexpr double kWalkedOnProgress_m = 0.10;

FaultReport fault_report(const untangle::sim::Simulation& sim, const std::string& outcome, double travel_sign,
                         double fault_end_progress_m) {
  FaultReport r;
  r.counts = sim.port().fault_counts();
  r.progress_after_m = travel_sign * sim.state().body_position_m.x() - fault_end_progress_m;
  const bool holding = sim.state().safe_mode;
  // Under the damped hold the robot is meant to sink: it comes down level
  // (a torso corner on the ground) and that is the safe stop; tipping over
  // (|pitch| > 0.5 rad) is not, held or not.
  const bool tipped = std::fabs(sim.plant().body_pitch_rad()) > untangle::sim::kFallPitch_rad;
  if (outcome == "sim_fault" || (outcome == "fall" && (!holding || tipped)))
    r.response = "unsafe";
  else if (holding)
    r.response = "stopped_safely";
  else if (outcome == "success" || r.progress_after_m >= kWalkedOnProgress_m)
    r.response = "walked_on";
  else
    r.response = "halted";
  return r;
}

}  // namespace

TrialMetrics run_trial(const Scenario& s, int trial, uint64_t seed, TickSink* sink) {
  TrialSimulation t = make_trial_simulation(s, seed);
  untangle::sim::Simulation& sim = *t.sim;
  const MetricsSettings settings = metrics_settings(s, sim.plant());
  MetricsRecorder recorder(settings);
  const double d = settings.travel_sign;
  const int64_t max_ticks = static_cast<int64_t>(std::llround(s.sim.duration_s / sim.control_period_s()));
  const int64_t stall_ticks = static_cast<int64_t>(std::llround(kStallWindow_s / sim.control_period_s()));
  const double stall_progress_m =
      std::min(kStallProgress_m, kStallProgressShareOfCommand * std::fabs(s.gait.speed_mps) * kStallWindow_s);
  LegReaction reaction{};
  reaction.fill(ReactionState::kNominal);
  if (sink != nullptr) sink->start(s, t);

  const int total = static_cast<int>(s.obstacles.size());
  auto observe = [&]() {
    // The board's per-leg reaction state (same numbering as ReactionState here).
    for (int i = 0; i < kLegCount; ++i)
      reaction[static_cast<std::size_t>(i)] =
          static_cast<ReactionState>(static_cast<uint8_t>(sim.state().legs[static_cast<std::size_t>(i)].reaction));
    const int cleared = t.obstacles_cleared ? t.obstacles_cleared()
                                            : obstacles_behind(settings.obstacle_far_x_m, d, leg_rear_x_m(sim.plant(), d));
    recorder.add(sim.state(), cleared, reaction);
    if (t.contacts) recorder.add_contacts(t.contacts());
    if (sink != nullptr) {
      sink->tick(sim.state(), reaction);
      sink->board_tick(sim.port());
    }
    return cleared;
  };
  observe();
  double best_progress_m = 0.0;
  int64_t best_tick = 0;
  std::string outcome = "timeout";
  // The last injected fault's end, and the body's progress there.
  int64_t faults_end_tick = 0;
  for (const untangle::sim::FaultEvent& e : sim.port().faults().events)
    faults_end_tick = std::max(faults_end_tick, e.start_tick + e.ticks);
  double fault_end_progress_m = 0.0;
  while (sim.tick() < max_ticks) {
    sim.step();
    if (sim.tick() <= faults_end_tick) fault_end_progress_m = d * sim.state().body_position_m.x();
    if (sim.fault()) {
      // The state left physics: this tick is not observed (no metrics, no log
      // row from it; an energy trip can lag one plant step, see
      // invariants.hpp); the fault says what broke.
      outcome = "sim_fault";
      break;
    }
    const int cleared = observe();
    if (untangle::sim::has_fallen(sim.plant())) {
      outcome = "fall";
      break;
    }
    const double progress_m = d * sim.state().body_position_m.x();
    if (progress_m >= d * s.sim.course_length_m && cleared == total) {
      outcome = "success";
      break;
    }
    if (progress_m > best_progress_m + stall_progress_m) {
      best_progress_m = progress_m;
      best_tick = sim.tick();
    }
    // Level 4 (ours_plus body_hold) gives up progress on purpose: while it
    // backs up and walks back to where it began, the stall window restarts.
    if (sim.controller().recovering()) best_tick = sim.tick();
    if (sim.tick() - best_tick >= stall_ticks) {
      outcome = "stall";
      break;
    }
  }
  TrialMetrics m = recorder.finish(outcome);
  m.level4_backups = sim.controller().level4_backups();
  m.fault = sim.fault();
  if (!s.faults.empty()) m.faults = fault_report(sim, outcome, d, fault_end_progress_m);
  m.trial = trial;
  m.seed = seed;
  return m;
}

struct ReplaySink::Impl {
  untangle::replay::ReplayWriter writer;
};

ReplaySink::ReplaySink(std::string path) : path_(std::move(path)), impl_(std::make_unique<Impl>()) {}

ReplaySink::~ReplaySink() = default;  // an unclosed writer removes its temporary file

void ReplaySink::board_tick(const untangle::sim::SimPort& board) {
  untangle::replay::ReplayWriter& w = impl_->writer;
  if (!w.is_open()) {
    // The header carries the board's whole configuration, so the image can
    // set itself up exactly as the simulator's board was.
    if (!w.open(path_, untangle::replay::make_header(board.core_config(), 1000)))
      throw std::runtime_error("--record: " + path_ + ": " + w.error());
  }
  // Every call of the board's loop, with the supervisor's whole output (a
  // missed tick has none; a repeated tick's second call, where the
  // supervisor holds its outputs, is a record like any other).
  for (const untangle::sim::BoardCall& call : board.calls()) {
    untangle::replay::RecordedOutput<untangle::sim::kLegCount, untangle::sim::kLegJoints> out;
    untangle::replay::to_recorded(call, out);
    if (!w.append(call.input, out)) throw std::runtime_error("--record: " + path_ + ": " + w.error());
  }
}

void ReplaySink::commit() {
  if (!impl_->writer.close()) throw std::runtime_error("--record: " + path_ + ": " + impl_->writer.error());
}

}  // namespace sim_runner
