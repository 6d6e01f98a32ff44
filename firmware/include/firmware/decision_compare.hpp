// Compares two builds of the board core tick by tick on the same inputs: a
// reference (double on the host; on the FPU-less image, the float outputs a
// replay file recorded, which agree with double to ~1e-6 N m) and a candidate
// (the fixed-point build). The rule (issue 6, DESIGN.md section 4):
//   - the estimate r stays within epsilon of the reference;
//   - the decisions (stuck, reaction state, override, ENTRAPPED) make the same
//     transitions in the same order; a transition may move only where the
//     reference's s r came within epsilon of a threshold, and then by at most
//     epsilon / |d(s r)/dt| + 1 ticks (the time the epsilon band takes to
//     cross), the slope taken where the reference was in the band. A
//     transition that follows from an earlier one by a timer (min_switch,
//     t_up) inherits that allowance within the same swing. A blip (one build
//     leaves a value and comes back while the other stays) is the limit of
//     two such moves meeting: allowed when the reference is in the band and
//     the blip is no longer than the allowance;
//   - inputs the builds share exactly (swing phase, link timeout, sensor
//     faults) must agree on every tick.
// Core code: fixed-size, no heap, the same arithmetic in S on every target
// (S = Q20 on the FPU-less board: no float operation, the reference's floats
// are converted through their bits).
#pragma once

#include <cstdint>

#include "firmware/board_core.hpp"
#include "leg_model/scalar_math.hpp"

namespace untangle {

enum class DecisionSignal : uint8_t { kStuck = 0, kReactionState, kOverridesNominal, kEntrapped, kCount };
const char* to_string(DecisionSignal s);

enum class DecisionViolation : uint8_t {
  kNone = 0,
  kResidual,         ///< |r_candidate - r_reference| > epsilon
  kExactInput,       ///< swing phase, link timeout or sensor faults differ
  kTransitionOrder,  ///< the paired transitions go to different values
  kUnpaired,         ///< a transition in one build with none in the other
  kShiftUnexplained, ///< moved although the reference was never near a threshold in this swing
  kShiftTooLarge,    ///< moved more than epsilon / |rdot| + 1 ticks
};
const char* to_string(DecisionViolation v);

template <typename S> struct DecisionLimits {
  S epsilon_Nm = S(0.05);
  S tau_start_Nm = S(2);  ///< the detector's thresholds (start, end)
  S tau_end_Nm = S(2);
};

template <typename S> struct DecisionSummary {
  uint32_t ticks = 0;
  S max_residual_error_Nm = S(0);      ///< over every tick, leg and joint
  S max_swing_residual_error_Nm = S(0);///< over swing ticks only
  uint32_t residual_over_epsilon = 0;  ///< (tick, leg, joint) samples beyond epsilon
  S max_q_des_error_rad = S(0);        ///< joint targets where both builds override the swing
  S max_tau_ff_error_Nm = S(0);
  uint32_t differing_ticks = 0;        ///< ticks where any leg's decisions differ
  uint32_t differing_leg_ticks = 0;
  uint32_t observer_fault_ticks = 0;   ///< ticks where the observer's input flags differ (a bound compare)
  uint32_t transitions = 0;            ///< reference transitions, all signals and legs
  uint32_t shifted = 0;                ///< paired transitions that moved
  int32_t max_shift_ticks = 0;         ///< largest |move|
  uint32_t blips = 0;                  ///< there-and-back transitions in one build only, inside the band
  int32_t max_blip_ticks = 0;
  uint32_t violations = 0;
  DecisionViolation first = DecisionViolation::kNone;
  uint32_t first_tick = 0;
  int8_t first_leg = -1;
  DecisionSignal first_signal = DecisionSignal::kCount;
  bool pass() const { return violations == 0 && ticks > 0; }
};

template <typename S, int NLegs, int Dof> class DecisionComparator {
 public:
  explicit DecisionComparator(const DecisionLimits<S>& limits) : limits_(limits) {}

  /// One tick of both builds. R and C are the scalar types of the two outputs.
  template <typename R, typename C>
  void add(uint32_t tick, const BoardTickOutput<R, NLegs, Dof>& ref, const BoardTickOutput<C, NLegs, Dof>& cand) {
    const bool first = summary_.ticks == 0;
    ++summary_.ticks;
    bool any_differs = false;
    if (ref.link_timed_out != cand.link_timed_out) violate(DecisionViolation::kExactInput, tick, -1, DecisionSignal::kCount);
    for (int i = 0; i < NLegs; ++i) {
      compare_estimates(tick, i, ref, cand);
      if (ref.in_swing[i] != cand.in_swing[i] || ref.sensor_faults[i] != cand.sensor_faults[i])
        violate(DecisionViolation::kExactInput, tick, static_cast<int8_t>(i), DecisionSignal::kCount);
      if (ref.observer_faults[i] != cand.observer_faults[i]) ++observer_fault_diff_;
      track_threshold_band(tick, i, ref);
      const uint8_t rv[kSignals] = {to_u8(ref.stuck[i]), static_cast<uint8_t>(ref.reaction_state[i]),
                                    to_u8(ref.overrides_nominal[i]), to_u8(ref.entrapped[i])};
      const uint8_t cv[kSignals] = {to_u8(cand.stuck[i]), static_cast<uint8_t>(cand.reaction_state[i]),
                                    to_u8(cand.overrides_nominal[i]), to_u8(cand.entrapped[i])};
      bool leg_differs = false;
      for (int s = 0; s < kSignals; ++s) {
        LegSignal& ls = legs_[i].signals[s];
        if (first) {
          ls.ref_value = rv[s];
          ls.cand_value = cv[s];
        }
        if (rv[s] != ls.ref_value) {
          push(ls.ref, ls.cand, Event{tick, rv[s], ls.ref_value}, i, s);
          ++summary_.transitions;
          ls.ref_value = rv[s];
        }
        if (cv[s] != ls.cand_value) {
          push(ls.cand, ls.ref, Event{tick, cv[s], ls.cand_value}, i, s);
          ls.cand_value = cv[s];
        }
        pair_events(i, s);
        leg_differs = leg_differs || rv[s] != cv[s];
      }
      if (leg_differs) ++summary_.differing_leg_ticks;
      any_differs = any_differs || leg_differs;
    }
    if (any_differs) ++summary_.differing_ticks;
    if (observer_fault_diff_ != 0) {
      ++summary_.observer_fault_ticks;
      observer_fault_diff_ = 0;
    }
  }

  /// Transitions still waiting for a partner in the other build are unpaired.
  void finish() {
    for (int i = 0; i < NLegs; ++i)
      for (int s = 0; s < kSignals; ++s) {
        LegSignal& ls = legs_[i].signals[s];
        while (ls.ref.count > 0) violate(DecisionViolation::kUnpaired, pop(ls.ref).tick, static_cast<int8_t>(i), signal(s));
        while (ls.cand.count > 0) violate(DecisionViolation::kUnpaired, pop(ls.cand).tick, static_cast<int8_t>(i), signal(s));
      }
  }

  const DecisionSummary<S>& summary() const { return summary_; }

 private:
  static constexpr int kSignals = static_cast<int>(DecisionSignal::kCount);
  static constexpr int kQueue = 8;  ///< unpaired transitions one build may be ahead by

  struct Event {
    uint32_t tick;
    uint8_t value;  ///< the value from this tick on
    uint8_t from;   ///< the value before
  };
  struct Queue {
    Event events[kQueue];
    int head = 0;
    int count = 0;
  };
  struct LegSignal {
    uint8_t ref_value = 0;
    uint8_t cand_value = 0;
    Queue ref;
    Queue cand;
  };
  struct Leg {
    LegSignal signals[kSignals];
    S previous_opposing[Dof] = {};
    bool was_swing = false;
    uint32_t swing_start_tick = 0;
    bool band_seen = false;           ///< the reference was within epsilon of a threshold in this swing
    uint32_t last_band_tick = 0;      ///< the last tick it was
    int32_t band_bound_ticks = 0;     ///< the largest epsilon / |rdot| + 1 seen in the band this swing
  };

  static uint8_t to_u8(bool b) { return b ? 1u : 0u; }
  static DecisionSignal signal(int s) { return static_cast<DecisionSignal>(s); }

  template <typename R, typename C>
  void compare_estimates(uint32_t tick, int i, const BoardTickOutput<R, NLegs, Dof>& ref,
                         const BoardTickOutput<C, NLegs, Dof>& cand) {
    for (int j = 0; j < Dof; ++j) {
      const S err = abs_value(static_cast<S>(cand.residual_Nm[i][j]) - static_cast<S>(ref.residual_Nm[i][j]));
      summary_.max_residual_error_Nm = max_value(summary_.max_residual_error_Nm, err);
      if (ref.in_swing[i]) summary_.max_swing_residual_error_Nm = max_value(summary_.max_swing_residual_error_Nm, err);
      if (err > limits_.epsilon_Nm) {
        ++summary_.residual_over_epsilon;
        violate(DecisionViolation::kResidual, tick, static_cast<int8_t>(i), DecisionSignal::kCount);
      }
      if (ref.overrides_nominal[i] && cand.overrides_nominal[i]) {
        const S dq = abs_value(static_cast<S>(cand.command[i][j].q_des_rad) - static_cast<S>(ref.command[i][j].q_des_rad));
        const S dt = abs_value(static_cast<S>(cand.command[i][j].tau_ff_Nm) - static_cast<S>(ref.command[i][j].tau_ff_Nm));
        summary_.max_q_des_error_rad = max_value(summary_.max_q_des_error_rad, dq);
        summary_.max_tau_ff_error_Nm = max_value(summary_.max_tau_ff_error_Nm, dt);
      }
    }
  }

  /// Where the reference's s r is within epsilon of a threshold, the
  /// allowance epsilon / |rdot| + 1 ticks (rdot per tick, from the last tick).
  template <typename R> void track_threshold_band(uint32_t tick, int i, const BoardTickOutput<R, NLegs, Dof>& ref) {
    Leg& leg = legs_[i];
    const bool swing = ref.in_swing[i];
    if (swing && !leg.was_swing) {
      leg.swing_start_tick = tick;
      leg.band_seen = false;
      leg.band_bound_ticks = 0;
    }
    for (int j = 0; j < Dof; ++j) {
      const S opposing = static_cast<S>(ref.opposing_Nm[i][j]);
      if (swing && leg.was_swing) {
        const bool near = abs_value(opposing - limits_.tau_start_Nm) <= limits_.epsilon_Nm ||
                          abs_value(opposing - limits_.tau_end_Nm) <= limits_.epsilon_Nm;
        if (near) {
          const S rate = abs_value(opposing - leg.previous_opposing[j]);
          // epsilon / 0 saturates (fixed point) or is capped: a flat crossing may move far.
          const S cap = S(1000);
          const S ticks = rate > limits_.epsilon_Nm / cap ? limits_.epsilon_Nm / rate : cap;
          const int32_t bound = static_cast<int32_t>(ticks) + 1;
          leg.band_seen = true;
          leg.last_band_tick = tick;
          leg.band_bound_ticks = bound > leg.band_bound_ticks ? bound : leg.band_bound_ticks;
        }
      }
      leg.previous_opposing[j] = opposing;
    }
    leg.was_swing = swing;
  }

  /// Queues a transition of one build; `other` is the other build's queue.
  void push(Queue& q, const Queue& other, const Event& e, int leg, int s) {
    if (q.count > 0 && other.count < q.count) {
      // Back to the value before this build's last unpaired transition while
      // the other build has no partner for it: a blip. It counts as two moves
      // meeting only if the reference was in the band while it lasted.
      Event& last = q.events[(q.head + q.count - 1) % kQueue];
      const int32_t length = static_cast<int32_t>(e.tick - last.tick);
      const Leg& l = legs_[leg];
      const bool in_band_meanwhile = l.band_seen && l.last_band_tick + 1 >= last.tick;
      if (e.value == last.from && in_band_meanwhile && length <= l.band_bound_ticks) {
        --q.count;
        ++summary_.blips;
        if (length > summary_.max_blip_ticks) summary_.max_blip_ticks = length;
        return;
      }
    }
    if (q.count == kQueue) {  // one build far ahead of the other: the oldest cannot pair in order
      violate(DecisionViolation::kUnpaired, pop(q).tick, static_cast<int8_t>(leg), signal(s));
    }
    q.events[(q.head + q.count) % kQueue] = e;
    ++q.count;
  }

  static Event pop(Queue& q) {
    const Event e = q.events[q.head];
    q.head = (q.head + 1) % kQueue;
    --q.count;
    return e;
  }

  /// Pairs the oldest waiting transitions of the two builds. A violation is
  /// reported at the earlier of the two (where the builds began to differ).
  void pair_events(int i, int s) {
    LegSignal& ls = legs_[i].signals[s];
    while (ls.ref.count > 0 && ls.cand.count > 0) {
      const Event r = pop(ls.ref);
      const Event c = pop(ls.cand);
      const uint32_t tick = r.tick < c.tick ? r.tick : c.tick;
      if (r.value != c.value) {
        violate(DecisionViolation::kTransitionOrder, tick, static_cast<int8_t>(i), signal(s));
        continue;
      }
      const int64_t delta = static_cast<int64_t>(c.tick) - static_cast<int64_t>(r.tick);
      if (delta == 0) continue;
      const int32_t shift = static_cast<int32_t>(delta < 0 ? -delta : delta);
      ++summary_.shifted;
      if (shift > summary_.max_shift_ticks) summary_.max_shift_ticks = shift;
      const Leg& leg = legs_[i];
      if (!leg.band_seen) {
        violate(DecisionViolation::kShiftUnexplained, tick, static_cast<int8_t>(i), signal(s));
      } else if (shift > leg.band_bound_ticks) {
        violate(DecisionViolation::kShiftTooLarge, tick, static_cast<int8_t>(i), signal(s));
      }
    }
  }

  void violate(DecisionViolation v, uint32_t tick, int8_t leg, DecisionSignal s) {
    if (summary_.violations == 0) {
      summary_.first = v;
      summary_.first_tick = tick;
      summary_.first_leg = leg;
      summary_.first_signal = s;
    }
    if (summary_.violations < UINT32_MAX) ++summary_.violations;
  }

  DecisionLimits<S> limits_;
  DecisionSummary<S> summary_{};
  Leg legs_[NLegs];
  uint32_t observer_fault_diff_ = 0;
};

}  // namespace untangle
