// Instruction-count benchmark image. Runs the board on a synthetic walk
// (leg FL in swing, the others in stance; a planner frame every 10 ticks),
// and brackets the measured pieces with calls to bench_begin() / bench_end().
// tools/qemu_icount.py runs this under `qemu-system-arm -singlestep -d
// exec,nochain` and counts the executed instructions between the two markers.
// No SysTick: nothing interrupts a measured segment. Built in float for the
// Cortex-M4F (untangle_bench) and, with UNTANGLE_FIXED_POINT_IMAGE, in Q20
// for the Cortex-M3 (untangle_bench_q20): the same segments, so the two
// counts stand side by side.
//
// Segments per measured tick, in this order (printed by the image too):
//   tick      BoardSupervisor::tick, all four legs (sensors, observer,
//             detector on the swing leg, link receiver, actuator commands)
//   sensors   JointSensor::update for the two joints of one leg
//   observer  MomentumObserver::step for one leg
//   detector  EntanglementDetector::update for one leg
//   reaction  SwingReaction::update for one leg, nominal swing (the typical path)
//   retract   the same in RETRACT (stuck; hip driven back, knee pushed)
//   extend    the same in EXTEND-ADVANCE (foot target tracked through the
//             inverse kinematics)
//   catch     the same on the tick a swing begins stuck: the switch to
//             RETRACT and ours_plus placing the contact
// The reactions run ours_plus with every addition (whose ticks cost at
// least ours's); the worst path is the costliest of retract, extend, catch.
//   telemetry BoardSupervisor::status + encoding the BoardStatus frame (the
//             loop does this every 10th tick)
//   empty     nothing (the markers' own cost, subtracted by the script)
#include <cstddef>
#include <cstdint>
#include <new>

#include "firmware/board_defaults.hpp"
#include "firmware/board_supervisor.hpp"
#include "hal/link/link_codec.hpp"
#include "hal/ports.hpp"
#include "observer/entanglement_detector.hpp"
#include "observer/momentum_observer.hpp"
#include "reaction/swing_reaction.hpp"
#ifdef UNTANGLE_FIXED_POINT_IMAGE
#include "leg_model/fixed_point.hpp"
#endif

extern "C" {
__attribute__((noinline, used)) void bench_begin() { asm volatile("" ::: "memory"); }
__attribute__((noinline, used)) void bench_end() { asm volatile("" ::: "memory"); }
}

namespace {

using namespace untangle;
#ifdef UNTANGLE_FIXED_POINT_IMAGE
using S = Q20;
#else
using S = float;
#endif
using Model = PlanarLeg<S>;
constexpr int kLegs = 4;
using Board = BoardSupervisor<Model, kLegs>;
constexpr int kDof = Board::kDof;
constexpr uint32_t kWarmupTicks = 50;  // past the 30 ms reset window and t_up = 40 ms
constexpr uint32_t kMeasuredTicks = 20;

struct LegPieces {
  Model model;
  MomentumObserver<Model> observer;
  EntanglementDetector<S, kDof> detector;
  JointSensor<S> sensors[kDof];
  PlanarLeg<S> chain;  // the reaction's hip-knee chain (planar: the leg itself)
  // ours_plus with every addition (its ticks cost at least ours's); `caught`
  // measures the costliest tick, a swing that begins stuck: begin_swing, the
  // switch to RETRACT and the contact's placement (kPlusLocalise).
  SwingReaction<S> nominal, retract, extend, caught;
};

SwingInput<S> reaction_input(const LegPieces& leg, int32_t tick, bool stuck, const Model::Vector& q,
                             const Model::Vector& qd) {
  SwingInput<S> in{};
  in.swing = true;
  in.ticks_to_touchdown = 270 - tick;
  in.stuck = stuck;
  in.free_condition = !stuck || tick > 20;  // the retracting leg comes free after 20 ms
  in.unloaded = in.free_condition;
  in.q_rad = Vec2<S>(q(0), q(1));
  in.qd_radps = Vec2<S>(qd(0), qd(1));
  // A catch below the knee pushing against travel (what ours_plus's localise places).
  in.r_Nm = stuck ? Vec2<S>(S(-2.5), S(0.5)) : Vec2<S>(S(0), S(0));
  const auto& hip = leg.chain.params().joints[0].origin_m;
  in.foothold_m = Vec2<S>(hip.x() + S(0.05), hip.z() - S(0.26));
  return in;
}

alignas(Board) uint8_t g_board_storage[sizeof(Board)];
alignas(LegPieces) uint8_t g_leg_storage[sizeof(LegPieces)];
Board::Input g_input;
Board::Output g_output;
volatile int32_t g_sink;  // keeps the results live

void make_input(uint32_t t, link::LinkTransmitter& tx, const link::PlannerCommand& cmd) {
  g_input.tick = t;
  for (int i = 0; i < kLegs; ++i) {
    for (int j = 0; j < kDof; ++j) {
      RawJointSample& s = g_input.joints[i][j];
      // A slow ramp (3 counts/ms = 0.29 rad/s) from a bent-knee pose.
      const int32_t base = j == 0 ? 5000 : 14000;
      s.encoder_counts = base + static_cast<int32_t>(3u * t) * (j == 0 ? 1 : -1);
      s.current_counts = static_cast<int16_t>(j == 0 ? 300 : -450);
      s.sample_tick = t;
    }
  }
  g_input.planner_byte_count = 0;
  if (t % 10u == 0) {
    const link::EncodeResult r = tx.send(cmd, g_input.planner_bytes, kMaxPlannerBytesPerTick);
    g_input.planner_byte_count = static_cast<uint16_t>(r.length);
  }
}

}  // namespace

int main() {
  Board& board = *new (g_board_storage) Board();
  LegPieces& leg = *new (g_leg_storage) LegPieces();
  const BoardConfig<Model, kLegs> cfg = default_planar_board_config<kLegs, S>();
  if (board.configure(cfg) != BoardConfigStatus::kOk) semihost::exit(2);
  leg.observer.attach(leg.model);
  if (leg.model.set_params(cfg.legs[0]) != ParamStatus::kOk ||
      leg.observer.configure(cfg.observer) != ObserverConfigStatus::kOk ||
      leg.detector.configure(cfg.detector, cfg.legs[0], cfg.travel) != DetectorConfigStatus::kOk ||
      !leg.sensors[0].configure(cfg.sensors[0][0]) || !leg.sensors[1].configure(cfg.sensors[0][1]) ||
      leg.chain.set_params(cfg.legs[0]) != ParamStatus::kOk)
    semihost::exit(3);
  ReactionParams<S> rp = cfg.reaction;
  rp.period_s = cfg.observer.period_s;
  rp.plus_parts = kPlusPartsAll;
  const SwingStrategy plus = SwingStrategy::kOursPlus;
  if (leg.nominal.configure(rp, leg.chain, plus, cfg.travel) != ReactionConfigStatus::kOk ||
      leg.retract.configure(rp, leg.chain, plus, cfg.travel) != ReactionConfigStatus::kOk ||
      leg.extend.configure(rp, leg.chain, plus, cfg.travel) != ReactionConfigStatus::kOk ||
      leg.caught.configure(rp, leg.chain, plus, cfg.travel) != ReactionConfigStatus::kOk)
    semihost::exit(4);
  // `extend` runs kExtendLead ticks ahead: stuck at lift-off, retracting for
  // min_switch (100 ms), then in EXTEND-ADVANCE when the measured ticks come.
  constexpr int32_t kExtendLead = 80;
  {
    Model::Vector q0, qd0;
    q0 << S(0.7), S(1.4);
    qd0 << S(0), S(0);
    for (int32_t k = 0; k < kExtendLead; ++k) {
      SwingInput<S> in = reaction_input(leg, k, true, q0, qd0);
      in.r_Nm = Vec2<S>(S(0), S(0));
      leg.extend.update(in);
    }
  }
  leg.observer.start_swing();
  leg.detector.start_swing();

  link::PlannerCommand cmd = link::damped_hold_command();
  cmd.mode = link::BoardMode::kWalk;
  for (int i = 0; i < link::kNumLegs; ++i) {
    cmd.legs[i].mode = i == 0 ? link::LegMode::kSwing : link::LegMode::kStance;
    cmd.legs[i].swing_duration_ms = 270;
    cmd.legs[i].clearance_m = 0.07f;
  }
  link::LinkTransmitter tx;
  link::LinkTransmitter status_tx;
  LoopTiming timing;
  port::Log::line("bench: segments=tick,sensors,observer,detector,reaction,retract,extend,catch,telemetry,empty");

  ReactionState states[3] = {};
  for (uint32_t t = 0; t < kWarmupTicks + kMeasuredTicks; ++t) {
    make_input(t, tx, cmd);
    const bool measure = t >= kWarmupTicks;
    if (measure) bench_begin();
    board.tick(g_input, g_output);
    if (measure) bench_end();

    JointReading<S> r[kDof];
    if (measure) bench_begin();
    for (int j = 0; j < kDof; ++j) r[j] = leg.sensors[j].update(g_input.joints[0][j], t);
    if (measure) bench_end();
    Model::Vector q, qd, tau;
    for (int j = 0; j < kDof; ++j) {
      q(j) = r[j].q_rad;
      qd(j) = r[j].qd_radps;
      tau(j) = r[j].tau_Nm;
    }
    if (measure) bench_begin();
    const uint8_t f = leg.observer.step(q, qd, tau, S(0.001));
    if (measure) bench_end();
    if (measure) bench_begin();
    const DetectorOutput<S, kDof> d = leg.detector.update(leg.observer.residual());
    if (measure) bench_end();
    const int32_t ti = static_cast<int32_t>(t);
    const SwingInput<S> in_nominal = reaction_input(leg, ti, false, q, qd);
    const SwingInput<S> in_retract = reaction_input(leg, ti, true, q, qd);
    SwingInput<S> in_extend = reaction_input(leg, ti + kExtendLead, true, q, qd);
    in_extend.r_Nm = Vec2<S>(S(0), S(0));  // nothing placed: it leaves RETRACT on the dwell, as ours does
    if (measure) bench_begin();
    const SwingOutput<S> ra = leg.nominal.update(in_nominal);
    if (measure) bench_end();
    if (measure) bench_begin();
    const SwingOutput<S> rb = leg.retract.update(in_retract);
    if (measure) bench_end();
    if (measure) bench_begin();
    const SwingOutput<S> rc = leg.extend.update(in_extend);
    if (measure) bench_end();
    leg.caught.reset();  // between swings: the next update begins one
    SwingInput<S> in_caught = in_retract;
    in_caught.ticks_to_touchdown = 270;
    if (measure) bench_begin();
    const SwingOutput<S> rd = leg.caught.update(in_caught);
    if (measure) bench_end();
    if (measure) {
      states[0] = ra.state;
      states[1] = rb.state;
      states[2] = rc.state;
    }
    uint8_t frame[link::kMaxWireFrameSize];
    if (measure) bench_begin();
    const link::BoardStatus st = board.status(timing, port::kCoreClockHz / 1000000u);
    const link::EncodeResult sent = status_tx.send(st, frame, sizeof frame);
    if (measure) bench_end();
    timing.record(t, t, 1000);
    if (measure) {
      bench_begin();
      bench_end();
    }
    g_sink = static_cast<int32_t>(d.opposing_Nm[1] + g_output.core.residual_Nm[0][1]) + f + rd.faults +
             static_cast<int32_t>(sent.length);
  }
  char line[160];
  std::size_t n = semihost::append_str(line, sizeof line, 0, "bench: iterations=");
  n = semihost::append_u32(line, sizeof line, n, kMeasuredTicks);
  n = semihost::append_str(line, sizeof line, n, " swing_leg_in_swing=");
  n = semihost::append_u32(line, sizeof line, n, g_output.core.in_swing[0] ? 1u : 0u);
  n = semihost::append_str(line, sizeof line, n, " observer_faults=");
  n = semihost::append_u32(line, sizeof line, n, g_output.core.observer_faults[0]);
  n = semihost::append_str(line, sizeof line, n, " reaction_states=");
  for (int k = 0; k < 3; ++k) {
    n = semihost::append_u32(line, sizeof line, n, static_cast<uint32_t>(states[k]));
    if (k < 2) n = semihost::append_str(line, sizeof line, n, ",");
  }
  port::Log::line(line);
  return 0;
}
