// The two planner-link messages as plain structs in engineering units. These
// are what the firmware and the planner read and write; the wire form (fixed
// point, little-endian) is produced and checked by link_codec.hpp and is
// documented field by field in hal/LINK_PROTOCOL.md.
//
// Floats appear only here. Times are integer milliseconds, never float seconds.
#pragma once

#include <cstdint>

namespace untangle {
namespace link {

constexpr int kNumLegs = 4;          ///< leg order FL, BL, FR, BR
constexpr int kJointsPerLeg = 3;     ///< abad, hip, knee
constexpr int kMaxParamUpdates = 8;  ///< parameter (id, value) slots per command frame

/// What the whole board does. kDampedHold is also the safe mode the board
/// enters on a link timeout (every joint kp = 0, kd > 0).
enum class BoardMode : uint8_t { kDampedHold = 0, kStand = 1, kWalk = 2 };
constexpr uint8_t kBoardModeCount = 3;

/// Swing strategy and reaction state travel as their wire codes (u8): the
/// enums themselves are the reaction layer's (SwingStrategy, ReactionState),
/// above this one; the board maps the two with compile-time checks. The
/// counts bound the codes the decoder accepts.
constexpr uint8_t kStrategyCount =
    6;  ///< 0 ours, 1 default, 2 high_step, 3 knee_forward, 4 always_retract, 5 ours_plus
constexpr uint8_t kReactionStateCount = 4;  ///< 0 nominal, 1 retract, 2 extend-advance, 3 extend-descend

/// What the planner schedules for one leg now.
enum class LegMode : uint8_t { kDampedHold = 0, kStance = 1, kSwing = 2 };
constexpr uint8_t kLegModeCount = 3;

/// Run-time parameters the planner may change (Quad-SDK names). The board
/// validates them again and applies them at the next swing boundary.
/// kNone marks a slot that changes nothing.
enum class ParamId : uint8_t {
  kNone = 0,
  kRetractVel = 1,        ///< rad/s
  kTauPush = 2,           ///< N m
  kTauContactStart = 3,   ///< N m
  kTauContactEnd = 4,     ///< N m
  kMinSwitch = 5,         ///< s (exact to 1 us on the wire)
  kTDown = 6,             ///< s
  kTUp = 7,               ///< s
  kObserverGain = 8,      ///< 1/s (K_O)
  kResetWindow = 9,       ///< s
  kEntrappedSwings = 10,  ///< consecutive stuck swings before ENTRAPPED (a count, sent as a value)
  kGroundClearance = 11,  ///< m
};
constexpr uint8_t kParamIdCount = 12;

/// One joint's command from the planner, run by the board's actuator law:
/// tau = tau_ff + kp (q_des - q) + kd (qd_des - qd), saturated at the joint's
/// limit (hal/actuator.hpp). What Quad-SDK's leg controller sends its motors.
struct JointCommandWire {
  float q_des_rad;     ///< [-3.2767, 3.2767] rad
  float qd_des_radps;  ///< [-32.767, 32.767] rad/s
  float kp_Nmprad;     ///< [0, 655.35] N m/rad
  float kd_Nmsprad;    ///< [0, 65.535] N m s/rad
  float tau_ff_Nm;     ///< [-32.767, 32.767] N m
};

struct LegCommand {
  LegMode mode;
  float gait_phase;               ///< position in the gait cycle, [0, 1]
  uint16_t time_to_liftoff_ms;    ///< until this leg's next planned lift-off, <= 60000
  uint16_t time_to_touchdown_ms;  ///< until its next planned touchdown, <= 60000
  uint16_t swing_duration_ms;     ///< planned duration of its swing, <= 60000
  float foothold_x_m;             ///< planned foothold relative to the hip, body frame, [-1, 1] m
  float foothold_y_m;
  float foothold_z_m;
  float clearance_m;                       ///< swing apex height above ground, [0, 0.5] m
  JointCommandWire joints[kJointsPerLeg];  ///< abad, hip, knee; a planar leg uses the last two
};

/// A parameter value travels, and is stored, as its wire count: an integer
/// number of micro-units (1e-6 of the unit stated at ParamId), so no float
/// rounds it on the way (a float holds 24 bits; the count needs 31).
struct ParamUpdate {
  ParamId id;
  int32_t value_micro;  ///< [-1e9, 1e9] = [-1000, 1000] in the id's unit
};

/// Planner -> board.
struct PlannerCommand {
  BoardMode mode;
  uint8_t strategy;      ///< SwingStrategy wire code, < kStrategyCount
  bool walk_backward;    ///< mirrored posture and detector
  bool level3_accepted;  ///< the planner accepts the escalation response (higher clearance, slower)
  LegCommand legs[kNumLegs];
  uint8_t param_count;  ///< used entries of params, <= kMaxParamUpdates
  ParamUpdate params[kMaxParamUpdates];
};

/// Fault bits of BoardStatus::faults. Bits not listed are reserved and sent as 0.
enum FaultBit : uint32_t {
  kFaultLinkTimeout = 1u << 0,      ///< no good planner frame within the timeout: board is in damped hold
  kFaultEncoder = 1u << 1,          ///< an encoder reading failed its range or rate check
  kFaultCurrentSensor = 1u << 2,    ///< a current (torque) reading failed its check
  kFaultTorqueSaturated = 1u << 3,  ///< a joint command hit its torque limit this reporting period
  kFaultParamRejected = 1u << 4,    ///< a parameter update failed validation and was not applied
  kFaultLoopOverrun = 1u << 5,      ///< a control tick overran its period since the last report
  kFaultWatchdog = 1u << 6,         ///< the board restarted from its watchdog
};
constexpr uint32_t kFaultMask = 0x7Fu;

struct LegStatus {
  bool stuck;                        ///< detector output now
  bool entrapped;                    ///< ENTRAPPED: N consecutive stuck swings (escalation)
  bool touchdown_late;               ///< still in swing past the planned swing duration (cleared at touchdown)
  uint8_t reaction;                  ///< ReactionState wire code, < kReactionStateCount
  uint8_t consecutive_stuck_swings;  ///< saturates at 255
};

/// What the board measured on one joint this tick (for the planner's own
/// control: it has no other view of the joints).
struct JointState {
  float q_rad;     ///< [-3.2767, 3.2767] rad
  float qd_radps;  ///< [-65.534, 65.534] rad/s
  float tau_Nm;    ///< from the phase current, [-32.767, 32.767] N m
};

struct LoopStats {
  uint32_t overruns;       ///< control ticks that overran their period, since boot
  uint32_t worst_tick_us;  ///< longest tick since boot, us (saturates at 65535 on the wire)
  uint32_t tick_counter;   ///< control ticks since boot (wraps)
};

/// Board -> planner.
struct BoardStatus {
  BoardMode mode;                                      ///< the mode actually running (kDampedHold on link timeout)
  uint32_t faults;                                     ///< FaultBit set
  float joint_torque_est_Nm[kNumLegs][kJointsPerLeg];  ///< observer residual r, [-32, 32] N m
  JointState joints[kNumLegs][kJointsPerLeg];          ///< abad, hip, knee; a planar leg fills the last two
  LegStatus legs[kNumLegs];
  LoopStats loop;
  uint16_t last_command_seq;    ///< sequence number of the last accepted planner frame
  uint16_t rx_rejected_frames;  ///< planner frames rejected since boot (saturates)
};

/// The command the board runs when the link times out: every leg held, damped.
PlannerCommand damped_hold_command();

}  // namespace link
}  // namespace untangle
