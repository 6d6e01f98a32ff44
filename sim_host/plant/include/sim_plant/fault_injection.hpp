// Faults a scenario injects into the simulated board's inputs (the `faults:`
// section; schema in the README). Each event acts on the ticks
// [start_tick, start_tick + ticks): the sensor kinds on one joint's raw
// sample, the frame kinds on the planner's frames to the board, link loss on
// both directions, the tick kinds on the board's clock. What the board must
// do about each is stated at FaultKind and checked by the closed-loop tests.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace untangle {
namespace sim {

enum class FaultKind : uint8_t {
  kSensorDropout = 0,   ///< no sample: the driver's buffer keeps its last tick stamp -> stale, flagged in the tick
  kStaleEncoder,        ///< the last sample delivered again, old stamp and all -> stale, flagged in the tick
  kCountJump,           ///< encoder count offset by `counts` -> encoder jump, flagged in the tick
  kCurrentSpike,        ///< phase current at the ADC rail -> current range, flagged in the tick
  kInvalidRaw,          ///< the drivers' invalid-value codes (INT32_MIN counts, INT16_MIN current) -> flagged in the tick
  kFrameDrop,           ///< the planner's frames lost: the board runs the last good one (not flagged until the timeout)
  kFrameCorrupt,        ///< one byte of each frame flipped -> CRC reject, counted in the tick
  kFrameDuplicate,      ///< each frame delivered twice -> the copy rejected as a duplicate, counted in the tick
  kFrameReorder,        ///< each frame held back behind the next -> the late one rejected as stale
  kLinkLoss,            ///< nothing either way -> after the link timeout, LINK_TIMEOUT and the damped hold
  kLateTick,            ///< the board misses ticks: torques held, then a tick gap -> kTickLate, flagged in the tick
  kRepeatedTick,        ///< a tick number delivered twice -> kTickRepeated: core not run, zero torque that tick
};
constexpr int kFaultKindCount = 12;

/// The scenario's name of each kind (its `kind:` value).
const char* fault_kind_name(FaultKind k);
/// False when `name` names no kind.
bool fault_kind_from_name(const std::string& name, FaultKind& out);
/// Sensor kinds act on one joint (leg and joint required).
bool fault_kind_is_sensor(FaultKind k);

struct FaultEvent {
  FaultKind kind = FaultKind::kSensorDropout;
  int64_t start_tick = 0;
  int64_t ticks = 1;        ///< how long it lasts (>= 1)
  int leg = 0;              ///< sensor kinds
  int joint = 0;            ///< sensor kinds: 0 hip, 1 knee
  int32_t counts = 1000;    ///< kCountJump's offset
};

struct FaultSchedule {
  std::vector<FaultEvent> events;
  bool active(FaultKind k, int64_t tick) const;
  /// The active sensor event of this kind on (leg, joint), or nullptr.
  const FaultEvent* sensor_event(FaultKind k, int64_t tick, int leg, int joint) const;
};

/// What the injection did and what the board did about it, for summary.json.
struct FaultCounts {
  std::array<int64_t, kFaultKindCount> injected_ticks{};  ///< ticks each kind acted on
  std::array<int64_t, kFaultKindCount> events{};          ///< events of each kind that started
  std::array<int64_t, kFaultKindCount> flagged{};         ///< events the board flagged in their first tick
  int64_t safe_mode_ticks = 0;      ///< board ticks in the damped hold of a timed-out link
  int64_t zero_torque_leg_ticks = 0;  ///< leg-ticks a sensor fault put at zero torque
  int64_t rejected_frames = 0;      ///< planner frames the board's receiver rejected
};

}  // namespace sim
}  // namespace untangle
