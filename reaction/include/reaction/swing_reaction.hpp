// The swing-leg disentanglement reaction (docs/METHOD.md section 4, the paper's
// "retract, extend-advance, extend-descend"), per leg, for the sagittal
// hip-knee chain. Core code: no heap, no exceptions, no libm, bounded work.
//
//   NOMINAL --stuck--> RETRACT --free, min_switch, >= t_down left--> EXTEND_ADVANCE
//   EXTEND_ADVANCE --over the foothold--> EXTEND_DESCEND --(touchdown)--> end of swing
//   RETRACT --less than t_down left--> EXTEND_ADVANCE (extend anyway)
//   EXTEND_ADVANCE --stuck again, min_switch--> RETRACT
// A leg stuck at any time within the last t_down before touchdown is latched:
// its next swing starts in RETRACT (the paper's late hits, Fig. 6).
//
// Directions come from the geometry, not from constants: for a link hanging
// below its joint, turning the joint by +1 rad moves the foot by -a_y along x
// (a the joint axis), so "back" (against travel d) is joint direction d a_y
// for the hip, and "foot forward" about the knee is -d a_y. For Spirit walking
// forward that is -15 rad/s about the hip axis (0,-1,0) and -2 N m about the
// knee axis (0,1,0), as in the reference.
#pragma once

#include <cstdint>

#include "leg_model/planar_ik.hpp"
#include "leg_model/planar_leg.hpp"
#include "observer/entanglement_detector.hpp"
#include "reaction/contact_estimate.hpp"

namespace untangle {

/// The numbering is also the planner link's wire code (the board checks the
/// two agree at compile time).
enum class ReactionState : uint8_t { kNominal = 0, kRetract = 1, kExtendAdvance = 2, kExtendDescend = 3 };
constexpr uint8_t kReactionStateCount = 4;

enum class SwingStrategy : uint8_t {
  kOurs = 0,           ///< detector-triggered reaction
  kDefault = 1,        ///< Quad-SDK swing, no reaction
  kHighStep = 2,       ///< nominal swing with 0.20 m clearance (the planner's change)
  kKneeForward = 3,    ///< nominal swing in the mirrored posture (the planner's change)
  kAlwaysRetract = 4,  ///< the retract-extend motion on every swing
  kOursPlus = 5,       ///< ours with the additions ReactionParams::plus_parts switches on (below)
};
constexpr uint8_t kSwingStrategyCount = 6;  ///< also the planner link's wire codes 0..5

/// The additions of ours_plus to the published method, one bit each in
/// ReactionParams::plus_parts, so each is measured on its own (ours never
/// uses them: it stays the published method).
enum PlusPart : uint8_t {
  /// Retracting, "free" means every |r_j| below tau_contact_end, not only the
  /// part opposing travel: a leg pulled back by a loaded rope while it
  /// retracts has s_j r_j < 0 and read free to the published test.
  kPlusFreeByLoad = 1u << 0,
  /// Advancing, a stuck leg retracts again at once: the detector's stuck
  /// decision alone, without the published min_switch dwell in
  /// EXTEND-ADVANCE (which, with the dwell in RETRACT and t_down, leaves room
  /// for one retraction per 0.27 s swing). The dwell in RETRACT stays: it is
  /// what lifts the leg (ending RETRACT 20 ms after the leg read free, an
  /// earlier version, cut the grid's successes from 184 to 48 of 264 bungee
  /// trials: scenarios/sweeps/beyond/ablation_bungee.yaml).
  kPlusRetractAgain = 1u << 1,
  /// The retraction's height and the advance's from where the leg is
  /// touched (reaction/contact_estimate.hpp), not from the dwell alone:
  /// RETRACT ends only once the toe is above the placed contact plus the
  /// toe's radius and 2 cm (or as high as the soft stops let it go), and the
  /// advance runs no lower than that. (Driving the hip past its soft stop to
  /// the joint limit was measured first: on Spirit-40 it raises the toe by
  /// 6 mm, the folded shin hanging back under the raised knee.)
  kPlusLocalise = 1u << 2,
  /// The planner's part, not the board's: the board ignores this bit. With
  /// it, the planner (which owns the body IMU) estimates the external force
  /// on the body from the whole robot's momentum balance
  /// (observer/body_force_estimator.hpp), and when the body is held raises it
  /// within the legs' reach at level 3 and backs up and retries at level 4
  /// (sim_host's NominalController; README, "Beyond the paper").
  kPlusBodyHold = 1u << 3,
  /// A load the detector's threshold does not reach but that stays: the
  /// knee's estimate opposing travel above kHeldLoadNm (half the published
  /// 2 N m) for min_switch without a break counts as stuck. A cord low on the
  /// shin, caught in stance, pulls back and down along a line near both
  /// joints: 32 N on the shin and 1.3 N m at the knee
  /// (scenarios/sweeps/beyond/low_bungee.yaml).
  kPlusHeldLoad = 1u << 4,
};
constexpr uint8_t kPlusPartsAll = kPlusFreeByLoad | kPlusRetractAgain | kPlusLocalise | kPlusBodyHold | kPlusHeldLoad;
/// kPlusHeldLoad's level: half the published 2 N m detection threshold.
template <typename T> constexpr T kHeldLoadNm = T(1);
/// kPlusLocalise: the toe clears a placed contact by its own radius and this.
template <typename T> constexpr T kContactClearanceMarginM = T(0.02);
/// kPlusLocalise: RETRACT may also end this close below the highest the soft stops lift the toe.
template <typename T> constexpr T kToeAtStopsToleranceM = T(0.01);

/// Each part's name (logs, the ablation tables) and its scenario key.
struct PlusPartName {
  PlusPart part;
  const char* name;
  const char* key;  ///< "plus_" + name
};
constexpr PlusPartName kPlusPartNames[] = {{kPlusFreeByLoad, "free_by_load", "plus_free_by_load"},
                                           {kPlusRetractAgain, "retract_again", "plus_retract_again"},
                                           {kPlusLocalise, "localise", "plus_localise"},
                                           {kPlusBodyHold, "body_hold", "plus_body_hold"},
                                           {kPlusHeldLoad, "held_load", "plus_held_load"}};

/// Quad-SDK names and defaults (robot_driver.yaml), plus what the reference
/// leaves implicit, stated.
template <typename T> struct ReactionParams {
  T retract_vel_radps = T(15);  ///< hip speed while retracting, back and up
  T tau_push_Nm = T(2);         ///< knee torque that swings the foot forward while retracting
  T min_switch_s = T(0.1);      ///< minimum time in a mode before switching
  T t_down_s = T(0.135);        ///< with less than this to touchdown, extend no matter what
  T retract_kd_Nms = T(1);      ///< hip damping while retracting (kp = 0)
  T extend_kp_Nm = T(10);       ///< joint law while extending (as the nominal swing)
  T extend_kd_Nms = T(1);
  T soft_stop_kp_Nm = T(10);           ///< holds a joint at its soft stop
  T hip_soft_stop_rad = T(-0.5);       ///< retraction drives the hip no further than this (Spirit, forward)
  T knee_soft_stop_rad = T(0.3);       ///< tau_push drives the knee no further than this (Spirit, forward)
  T advance_share = T(0.6);            ///< share of the time left that the horizontal advance takes
  T over_foothold_m = T(0.01);         ///< the advance ends this close to the foothold's x
  T reach_margin = T(0.97);            ///< foot targets stay inside this share of the stretched leg
  uint8_t entrapped_after = 3;         ///< consecutive stuck swings that raise ENTRAPPED
  uint8_t plus_parts = kPlusPartsAll;  ///< PlusPart bits ours_plus uses (ours ignores them)
  T period_s = T(0.001);
};

enum class ReactionConfigStatus : uint8_t {
  kOk = 0,
  kBadParam,
  kModelNotConfigured,
  kSoftStopOutsideJointRange,  ///< a soft stop the joint cannot reach (reaction/soft_stops.hpp forms ones it can)
};
const char* to_string(ReactionConfigStatus s);

enum ReactionFault : uint8_t {
  kReactionFaultNone = 0,
  kReactionFaultInput = 1u << 0,       ///< q or qd non-finite or out of range: damped hold this tick
  kReactionFaultFoothold = 1u << 1,    ///< foothold out of reach: moved to the nearest reachable point
  kReactionFaultIk = 1u << 2,          ///< a foot target had no joint solution: last target held
  kReactionFaultNoTimeLeft = 1u << 3,  ///< the swing had no time left: straight to descend
};

template <typename T> struct JointTarget {
  T q_des_rad;
  T qd_des_radps;
  T kp_Nmprad;
  T kd_Nmsprad;
  T tau_ff_Nm;
};

template <typename T> struct SwingInput {
  bool swing;                  ///< the planner has this leg in swing
  int32_t ticks_to_touchdown;  ///< planned; <= 0 once the planned touchdown has passed
  bool stuck;                  ///< detector's latched decision
  bool free_condition;         ///< detector: every s_j r_j below tau_contact_end
  bool unloaded;               ///< detector: every |r_j| below tau_contact_end (ours_plus, kPlusFreeByLoad)
  Vec2<T> r_Nm;                ///< observer residual, hip and knee (ours_plus, kPlusLocalise)
  Vec2<T> q_rad;               ///< hip, knee (measured)
  Vec2<T> qd_radps;
  Vec2<T> foothold_m;  ///< planned touchdown point of the toe centre, base frame (x, z)
};

template <typename T> struct SwingOutput {
  ReactionState state;
  bool overrides_nominal;    ///< false: run the planner's nominal swing (or stance) command
  JointTarget<T> joints[2];  ///< hip, knee; valid when overrides_nominal
  bool entrapped;            ///< ENTRAPPED for the planner (escalation)
  uint8_t consecutive_stuck_swings;
  uint8_t faults;      ///< ReactionFault bits of this tick
  bool stuck_latched;  ///< the next swing will start in RETRACT
};

template <typename T> class SwingReaction {
 public:
  /// Unconfigured (configure). Out of line, for size (set-up code): the
  /// members' initializers.
  UNTANGLE_SETUP SwingReaction() {}

  /// Checks the parameters and the leg, applies them and starts from nothing
  /// (nominal, nothing latched, no stuck swings counted).
  UNTANGLE_SETUP ReactionConfigStatus configure(const ReactionParams<T>& p, const PlanarLeg<T>& leg,
                                                SwingStrategy strategy, TravelDirection travel) {
    if (!leg.configured()) return ReactionConfigStatus::kModelNotConfigured;
    const ReactionConfigStatus status = check(p, leg);
    if (status != ReactionConfigStatus::kOk) return status;
    leg_ = &leg;
    apply(p, strategy, travel);
    reset();
    return ReactionConfigStatus::kOk;
  }

  /// A run-time change (the planner's parameter update, strategy or
  /// direction): checked, and applied only between swings, keeping the latch
  /// and the stuck-swing count. kBadParam (nothing changed) mid-swing too.
  UNTANGLE_SETUP ReactionConfigStatus change_settings(const ReactionParams<T>& p, SwingStrategy strategy,
                                                      TravelDirection travel) {
    if (leg_ == nullptr) return ReactionConfigStatus::kModelNotConfigured;
    if (in_swing_) return ReactionConfigStatus::kBadParam;
    const ReactionConfigStatus status = check(p, *leg_);
    if (status != ReactionConfigStatus::kOk) return status;
    apply(p, strategy, travel);
    return ReactionConfigStatus::kOk;
  }

  /// Each parameter's accepted range (a table: the chain of comparisons it
  /// replaced was 0.5 KB of the float board image).
  struct ParamRange {
    T ReactionParams<T>::*field;
    T lo;
    T hi;
  };
  static constexpr ParamRange kParamRanges[] = {
      {&ReactionParams<T>::retract_vel_radps, T(0), T(100)}, {&ReactionParams<T>::tau_push_Nm, T(0), T(100)},
      {&ReactionParams<T>::min_switch_s, T(0), T(2)},        {&ReactionParams<T>::t_down_s, T(0), T(2)},
      {&ReactionParams<T>::retract_kd_Nms, T(0), T(100)},    {&ReactionParams<T>::extend_kp_Nm, T(0), T(1000)},
      {&ReactionParams<T>::extend_kd_Nms, T(0), T(100)},     {&ReactionParams<T>::soft_stop_kp_Nm, T(0), T(1000)},
      {&ReactionParams<T>::hip_soft_stop_rad, T(-8), T(8)},  {&ReactionParams<T>::knee_soft_stop_rad, T(-8), T(8)},
      {&ReactionParams<T>::advance_share, T(0.05), T(0.95)}, {&ReactionParams<T>::over_foothold_m, T(1e-4), T(0.2)},
      {&ReactionParams<T>::reach_margin, T(0.5), T(1)},      {&ReactionParams<T>::period_s, T(1e-5), T(0.1)}};

  static ReactionConfigStatus check(const ReactionParams<T>& p) {
#pragma GCC unroll 1  // unrolled, the loop is the chain of comparisons again
    for (const ParamRange& range : kParamRanges)
      if (!in_range(p.*range.field, range.lo, range.hi)) return ReactionConfigStatus::kBadParam;
    const bool ok = reciprocal_representable(p.period_s) && (p.plus_parts & ~kPlusPartsAll) == 0;
    return ok ? ReactionConfigStatus::kOk : ReactionConfigStatus::kBadParam;
  }

  /// check(p), and the soft stops inside this leg's joint limits: a stop
  /// beyond a limit is never reached, so the joint would be driven into its
  /// end stop at the full retraction speed or push.
  static UNTANGLE_SETUP ReactionConfigStatus check(const ReactionParams<T>& p, const PlanarLeg<T>& leg) {
    const ReactionConfigStatus status = check(p);
    if (status != ReactionConfigStatus::kOk) return status;
    const auto& j = leg.params().joints;
    const bool inside = in_range(p.hip_soft_stop_rad, j[0].q_min_rad, j[0].q_max_rad) &&
                        in_range(p.knee_soft_stop_rad, j[1].q_min_rad, j[1].q_max_rad);
    return inside ? ReactionConfigStatus::kOk : ReactionConfigStatus::kSoftStopOutsideJointRange;
  }

  /// The planner took up the escalation (its level-3 response): the count
  /// starts again, so ENTRAPPED next means "still stuck under that response".
  void acknowledge_escalation() { consecutive_stuck_ = 0; }

  /// Back to the start: nominal, nothing latched, no stuck swings counted.
  void reset() {
    state_ = ReactionState::kNominal;
    in_swing_ = false;
    latched_ = false;
    stuck_this_swing_ = false;
    consecutive_stuck_ = 0;
    ticks_in_state_ = 0;
    have_contact_ = false;
    held_ticks_ = 0;
  }

  SwingOutput<T> update(const SwingInput<T>& in) {
    // Every field zero, as SwingOutput<T>{} would be, stored field by field:
    // the value-initialisation was a memset call (51 instructions a tick on
    // the Cortex-M3).
    SwingOutput<T> out;
    out.state = ReactionState::kNominal;
    out.overrides_nominal = false;
    for (JointTarget<T>& j : out.joints) j = {T(0), T(0), T(0), T(0), T(0)};
    out.entrapped = false;
    out.consecutive_stuck_swings = 0;
    out.faults = kReactionFaultNone;
    out.stuck_latched = false;
    if (leg_ == nullptr) {
      out.faults = kReactionFaultInput;
      return out;
    }
    if (!in.swing) {
      if (in_swing_) end_swing();
      state_ = ReactionState::kNominal;
      return finish(out, false);
    }
    if (!in_swing_) begin_swing(in, out);
    if (!valid_input(in)) {
      out.faults |= kReactionFaultInput;
      damped_hold(in, out);
      return finish(out, true);
    }
    const bool late = in.ticks_to_touchdown < t_down_ticks_;
    const bool stuck = in.stuck || held_by_load(in);
    if (detects() && stuck) {
      // Any stuck decision makes this a stuck swing (escalation counts it);
      // within the last t_down it also latches the next swing into RETRACT
      // (which then retracts to where this contact was placed).
      stuck_this_swing_ = true;
      if (late && !latched_) {
        latched_ = true;
        note_contact(in);
      }
    }
    // The foothold moved into reach, formed once per tick (a square root):
    // EXTEND-ADVANCE's exit test and every overriding command use it.
    const bool have_goal = state_ != ReactionState::kNominal;
    Vec2<T> goal = have_goal ? foothold(in) : in.foothold_m;
    step_state(in, stuck, late, goal);
    ++ticks_in_state_;
    const bool overrides = state_ != ReactionState::kNominal;
    if (overrides) {
      if (!have_goal) goal = foothold(in);
      command(in, goal, out);
    }
    return finish(out, overrides);
  }

  ReactionState state() const { return state_; }
  uint8_t consecutive_stuck_swings() const { return consecutive_stuck_; }
  bool entrapped() const { return params_.entrapped_after > 0 && consecutive_stuck_ >= params_.entrapped_after; }
  SwingStrategy strategy() const { return strategy_; }
  int8_t hip_back_sign() const { return static_cast<int8_t>(hip_back_sign_); }
  int8_t knee_forward_sign() const { return static_cast<int8_t>(knee_forward_sign_); }
  const ReactionParams<T>& params() const { return params_; }

 private:
  /// The parameters and everything formed from them and the leg (leg_ set).
  UNTANGLE_SETUP void apply(const ReactionParams<T>& p, SwingStrategy strategy, TravelDirection travel) {
    params_ = p;
    strategy_ = strategy;
    const PlanarLeg<T>& leg = *leg_;
    const T d = travel == TravelDirection::kForward ? T(1) : T(-1);
    hip_back_sign_ = sign_of(d * leg.params().joints[0].axis.y());
    knee_forward_sign_ = -sign_of(d * leg.params().joints[1].axis.y());
    travel_sign_ = d;
    min_switch_ticks_ = ticks_of(p.min_switch_s);
    inverse_period_ = T(1) / p.period_s;
    t_down_ticks_ = ticks_of(p.t_down_s);
    planar_reach_limits(leg, reach_min_m_, reach_max_m_);
    ik_ = planar_ik_constants(leg);
    const auto& j = leg.params().joints;
    for (int i = 0; i < 2; ++i) {
      q_low_[i] = j[i].q_min_rad - T(1);
      q_high_[i] = j[i].q_max_rad + T(1);
      qd_bound_[i] = T(3) * j[i].qd_max_radps;
    }
    reach_far_m_ = p.reach_margin * reach_max_m_;
    reach_near_m_ = reach_min_m_ + (T(1) - p.reach_margin) * reach_max_m_;
    // kPlusLocalise: the toe's height with both joints at their soft stops
    // (the most the retraction can lift it), and the clearance kept above a
    // placed contact (the toe's radius and 2 cm).
    toe_height_at_stops_m_ = foot_at(Vec2<T>(p.hip_soft_stop_rad, p.knee_soft_stop_rad)).y();
    contact_clearance_m_ = leg.params().foot_radius_m + kContactClearanceMarginM<T>;
  }

  int32_t ticks_of(T seconds) const { return static_cast<int32_t>(seconds / params_.period_s + T(0.5)); }

  bool valid_input(const SwingInput<T>& in) const {
    for (int i = 0; i < 2; ++i) {
      if (!in_range(in.q_rad(i), q_low_[i], q_high_[i])) return false;
      if (!in_range(in.qd_radps(i), -qd_bound_[i], qd_bound_[i])) return false;
    }
    return in_range(in.foothold_m.x(), T(-4), T(4)) && in_range(in.foothold_m.y(), T(-4), T(4));
  }

  void begin_swing(const SwingInput<T>& in, SwingOutput<T>& out) {
    in_swing_ = true;
    stuck_this_swing_ = false;
    held_ticks_ = 0;
    const bool retract_first = strategy_ == SwingStrategy::kAlwaysRetract || (detects() && latched_);
    if (!(detects() && latched_)) have_contact_ = false;  // a latched swing keeps the late contact's place
    latched_ = false;
    enter(retract_first ? ReactionState::kRetract : ReactionState::kNominal);
    if (in.ticks_to_touchdown <= 0) {
      // No time to swing at all: go straight down to the foothold.
      out.faults |= kReactionFaultNoTimeLeft;
      enter_descend(in);
    }
  }

  void end_swing() {
    in_swing_ = false;
    if (stuck_this_swing_) {
      if (consecutive_stuck_ < 255) ++consecutive_stuck_;
    } else {
      consecutive_stuck_ = 0;
    }
  }

  void enter(ReactionState s) {
    state_ = s;
    ticks_in_state_ = 0;
  }

  /// kPlusHeldLoad: the knee's opposing estimate (s_knee = -knee_forward_sign)
  /// has stayed above kHeldLoadNm for min_switch. Counted only on ticks the
  /// detector does not already say stuck (update() asks it second): a load
  /// the detector lets go of counts from there.
  __attribute__((noinline)) bool held_by_load(const SwingInput<T>& in) {
    if (!uses(kPlusHeldLoad)) return false;
    const bool loaded = -knee_forward_sign_ * in.r_Nm(1) > kHeldLoadNm<T>;
    held_ticks_ = loaded ? (held_ticks_ < min_switch_ticks_ ? held_ticks_ + 1 : held_ticks_) : 0;
    return loaded && held_ticks_ >= min_switch_ticks_;
  }

  /// The strategies whose detector decisions move the state machine.
  bool detects() const { return strategy_ == SwingStrategy::kOurs || strategy_ == SwingStrategy::kOursPlus; }
  /// An ours_plus addition that is switched on (never under ours).
  bool uses(PlusPart part) const { return strategy_ == SwingStrategy::kOursPlus && (params_.plus_parts & part) != 0; }

  /// `goal` is foothold(in), formed by the caller whenever the state is not
  /// NOMINAL.
  /// `stuck`: the detector's decision, or kPlusHeldLoad's.
  void step_state(const SwingInput<T>& in, bool stuck, bool late, const Vec2<T>& goal) {
    const bool ours = detects();
    const bool dwelt = ticks_in_state_ >= min_switch_ticks_;
    const bool retract_again = uses(kPlusRetractAgain);
    switch (state_) {
      case ReactionState::kNominal:
        if (ours && stuck && !late) {
          note_contact(in);
          enter(ReactionState::kRetract);
        }
        break;
      case ReactionState::kRetract: {
        const bool free_now = uses(kPlusFreeByLoad) ? in.unloaded : in.free_condition;
        const bool may_leave = late || (dwelt && (free_now || strategy_ == SwingStrategy::kAlwaysRetract));
        if (!may_leave) break;
        // The toe's position, formed once: the clearance test and the
        // advance's start (a second forward kinematics in this tick, with the
        // advance's inverse kinematics, was 6,139 Q20 instructions per leg
        // against the 6,000 budget).
        const Vec2<T> toe = foot(in);
        if (late) {
          if (ours && !free_now) latched_ = true;
          enter_advance(in, toe);
        } else if (toe_cleared(toe)) {
          enter_advance(in, toe);
        }
        break;
      }
      case ReactionState::kExtendAdvance:
        if (ours && stuck && !late && (dwelt || retract_again)) {
          note_contact(in);
          enter(ReactionState::kRetract);
        } else {
          const Vec2<T> toe = foot(in);
          if (abs_value(toe.x() - goal.x()) <= params_.over_foothold_m || ticks_in_state_ >= segment_ticks_) {
            // Over the foothold, or the advance's share of the time is used
            // up (a foot that lags or is held back): descend, so the leg is
            // down by touchdown whatever happened.
            enter_descend(in, toe);
          }
        }
        break;
      case ReactionState::kExtendDescend: break;  // until the planner ends the swing
    }
  }

  // foot() and reachable() are out of line: each had three inlined copies
  // in update() (about 1 KB of the float board image).
  Vec2<T> foot(const SwingInput<T>& in) const { return foot_at(in.q_rad); }
  __attribute__((noinline)) Vec2<T> foot_at(const Vec2<T>& q) const { return leg_->foot_position(q); }
  Vec2<T> hip() const {
    const auto& o = leg_->params().joints[0].origin_m;
    return Vec2<T>(o.x(), o.z());
  }

  /// The foothold, moved into the reachable annulus if it lies outside.
  Vec2<T> foothold(const SwingInput<T>& in) const { return reachable(in.foothold_m); }

  __attribute__((noinline)) Vec2<T> reachable(const Vec2<T>& target) const {
    const Vec2<T> rel = target - hip();
    const T dist = sqrt_value(rel.squaredNorm());
    const T far = reach_far_m_;
    const T near = reach_near_m_;
    if (dist > far) return hip() + rel * (far / dist);
    if (dist < near) {
      if (dist > T(1e-6)) return hip() + rel * (near / dist);
      return hip() + Vec2<T>(T(0), -near);  // at the hip itself: straight down
    }
    return target;
  }

  /// kPlusLocalise: where the residual places the contact now (kept until
  /// the next swing that is not latched; an unplaced reading keeps the last).
  /// Out of line: three callers.
  __attribute__((noinline)) void note_contact(const SwingInput<T>& in) {
    if (!uses(kPlusLocalise)) return;
    const ContactEstimate<T> e = locate_contact(*leg_, in.q_rad, in.r_Nm, travel_sign_);
    if (e.site == ContactSite::kNone) return;
    contact_height_m_ = e.height_m;
    have_contact_ = true;
  }

  /// The height the toe must clear: the placed contact and the clearance.
  bool contact_goal(T& height_m) const {
    if (!uses(kPlusLocalise) || !have_contact_) return false;
    height_m = contact_height_m_ + contact_clearance_m_;
    return true;
  }

  /// RETRACT may end: without a placed contact always; with one, once the
  /// toe is above its goal height, or within 1 cm of the highest the soft
  /// stops let it go.
  bool toe_cleared(const Vec2<T>& toe) const {
    T goal_m = T(0);
    if (!contact_goal(goal_m)) return true;
    const T reachable_m = toe_height_at_stops_m_ - kToeAtStopsToleranceM<T>;
    return toe.y() >= (goal_m < reachable_m ? goal_m : reachable_m);
  }

  // Out of line: two callers (about 0.2 KB of the float board image).
  __attribute__((noinline)) void enter_advance(const SwingInput<T>& in, const Vec2<T>& toe) {
    enter(ReactionState::kExtendAdvance);
    have_q_des_ = false;  // the tracked path starts here: no speed from an older target
    segment_start_ = toe;
    advance_height_m_ = segment_start_.y();
    T goal_m = T(0);
    if (contact_goal(goal_m) && goal_m > advance_height_m_) advance_height_m_ = goal_m;
    const int32_t left = in.ticks_to_touchdown > 1 ? in.ticks_to_touchdown : 1;
    segment_ticks_ = truncated_count(params_.advance_share, left) + 1;
  }

  void enter_descend(const SwingInput<T>& in) { enter_descend(in, foot(in)); }
  void enter_descend(const SwingInput<T>& in, const Vec2<T>& toe) {
    enter(ReactionState::kExtendDescend);
    segment_start_ = toe;
    segment_ticks_ = in.ticks_to_touchdown > 1 ? in.ticks_to_touchdown : 1;
  }

  /// Smooth 0 -> 1 over the segment (zero speed at both ends).
  T segment_progress() const {
    const T s = clamp_value(ratio_of_counts(ticks_in_state_, segment_ticks_, T(0)), T(0), T(1));
    return s * s * (T(3) - T(2) * s);
  }

  /// `goal` is foothold(in).
  void command(const SwingInput<T>& in, const Vec2<T>& goal, SwingOutput<T>& out) {
    switch (state_) {
      case ReactionState::kRetract: retract(in, out); break;
      case ReactionState::kExtendAdvance: {
        // Horizontal at the height the foot had when the advance began (as
        // high as retraction left it; kPlusLocalise: at least the contact's
        // goal height), lowered only where the leg cannot reach that far at
        // that height.
        const T s = segment_progress();
        const Vec2<T> target(segment_start_.x() + (goal.x() - segment_start_.x()) * s, advance_height_m_);
        track(reachable(target), in, out);
        break;
      }
      case ReactionState::kExtendDescend: {
        const T s = segment_progress();
        track(reachable(segment_start_ + (goal - segment_start_) * s), in, out);
        break;
      }
      case ReactionState::kNominal: break;
    }
    if (!(goal == in.foothold_m)) out.faults |= kReactionFaultFoothold;
  }

  void retract(const SwingInput<T>& in, SwingOutput<T>& out) const {
    JointTarget<T>& hip_cmd = out.joints[0];
    JointTarget<T>& knee_cmd = out.joints[1];
    // Hip: a velocity command back and up (kp = 0, kd only), until its soft stop.
    if (hip_back_sign_ * (in.q_rad(0) - params_.hip_soft_stop_rad) >= T(0)) {
      hip_cmd = {params_.hip_soft_stop_rad, T(0), params_.soft_stop_kp_Nm, params_.retract_kd_Nms, T(0)};
    } else {
      hip_cmd = {in.q_rad(0), hip_back_sign_ * params_.retract_vel_radps, T(0), params_.retract_kd_Nms, T(0)};
    }
    // Knee: a pure feed-forward torque swinging the foot forward (keeps the
    // obstacle on the shin so it slides off the foot), until its soft stop.
    if (knee_forward_sign_ * (in.q_rad(1) - params_.knee_soft_stop_rad) >= T(0)) {
      knee_cmd = {params_.knee_soft_stop_rad, T(0), params_.soft_stop_kp_Nm, params_.extend_kd_Nms, T(0)};
    } else {
      knee_cmd = {in.q_rad(1), T(0), T(0), T(0), knee_forward_sign_ * params_.tau_push_Nm};
    }
  }

  // Out of line: called from both extend states, and inlining it twice costs
  // the board image about 1 KB of its 32 KB text budget.
  __attribute__((noinline)) void track(const Vec2<T>& target, const SwingInput<T>& in, SwingOutput<T>& out) {
    const PlanarIkResult<T> ik = planar_inverse_kinematics(*leg_, ik_, target);
    Vec2<T> qd_des = Vec2<T>::Zero();
    if (ik.status == PlanarIkStatus::kOk) {
      // The target's own speed as the damping reference, so kd does not
      // brake the foot along the path it is meant to travel. A jump of the
      // solution (a branch or a wrap of the angle) is not a speed: then 0;
      // and never faster than the joint can turn.
      if (have_q_des_ && ticks_in_state_ > 0) {
        const Vec2<T> step = ik.q - last_q_des_;
        if (abs_value(step(0)) < kMaxTargetStepRad && abs_value(step(1)) < kMaxTargetStepRad) {
          for (int j = 0; j < 2; ++j) {
            const T limit = leg_->params().joints[j].qd_max_radps;
            qd_des(j) = clamp_value(step(j) * inverse_period_, -limit, limit);
          }
        }
      }
      last_q_des_ = ik.q;
      have_q_des_ = true;
    } else {
      out.faults |= kReactionFaultIk;
      if (!have_q_des_) last_q_des_ = in.q_rad;
    }
    for (int j = 0; j < 2; ++j)
      out.joints[j] = {last_q_des_(j), qd_des(j), params_.extend_kp_Nm, params_.extend_kd_Nms, T(0)};
  }

  void damped_hold(const SwingInput<T>& in, SwingOutput<T>& out) const {
    (void)in;
    for (int j = 0; j < 2; ++j) out.joints[j] = {T(0), T(0), T(0), params_.extend_kd_Nms, T(0)};
  }

  SwingOutput<T>& finish(SwingOutput<T>& out, bool overrides) const {
    out.state = state_;
    out.overrides_nominal = overrides;
    out.consecutive_stuck_swings = consecutive_stuck_;
    out.entrapped = entrapped();
    out.stuck_latched = latched_;
    return out;
  }

  ReactionParams<T> params_{};
  const PlanarLeg<T>* leg_ = nullptr;
  SwingStrategy strategy_ = SwingStrategy::kDefault;
  T hip_back_sign_ = T(-1);
  T knee_forward_sign_ = T(-1);
  T travel_sign_ = T(1);
  /// Larger changes of the IK target in one tick are jumps, not motion.
  static constexpr T kMaxTargetStepRad = T(0.2);
  int32_t min_switch_ticks_ = 100;
  T inverse_period_ = T(1000);
  int32_t t_down_ticks_ = 135;
  T reach_min_m_ = T(0);
  T reach_max_m_ = T(0);
  PlanarIkConstants<T> ik_{};  ///< the leg's inverse-kinematics constants, formed by configure()
  // Formed once by configure(), from the leg's limits and the parameters.
  T q_low_[2] = {T(0), T(0)};  ///< valid_input: q within the joint limits -+ 1 rad
  T q_high_[2] = {T(0), T(0)};
  T qd_bound_[2] = {T(0), T(0)};  ///< |qd| within 3 qd_max
  T reach_far_m_ = T(0);          ///< reachable(): reach_margin of the stretched leg
  T reach_near_m_ = T(0);         ///< and the folded leg's reach plus the rest of it
  ReactionState state_ = ReactionState::kNominal;
  bool in_swing_ = false;
  bool latched_ = false;
  bool stuck_this_swing_ = false;
  uint8_t consecutive_stuck_ = 0;
  int32_t ticks_in_state_ = 0;
  Vec2<T> segment_start_ = Vec2<T>::Zero();
  int32_t segment_ticks_ = 1;
  T advance_height_m_ = T(0);  ///< EXTEND-ADVANCE's foot height
  // kPlusLocalise (formed by apply, then per swing).
  T toe_height_at_stops_m_ = T(0);
  T contact_clearance_m_ = T(0);
  T contact_height_m_ = T(0);  ///< the last placed contact's height, base frame
  bool have_contact_ = false;
  int32_t held_ticks_ = 0;  ///< kPlusHeldLoad: ticks in a row with the knee loaded
  Vec2<T> last_q_des_ = Vec2<T>::Zero();
  bool have_q_des_ = false;
};

}  // namespace untangle
