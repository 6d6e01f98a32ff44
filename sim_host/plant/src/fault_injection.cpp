#include "sim_plant/fault_injection.hpp"

namespace untangle {
namespace sim {

namespace {

constexpr const char* kNames[kFaultKindCount] = {
    "sensor_dropout", "stale_encoder",  "count_jump",    "current_spike", "invalid_raw",  "frame_drop",
    "frame_corrupt",  "frame_duplicate", "frame_reorder", "link_loss",     "late_tick",    "repeated_tick",
};

bool covers(const FaultEvent& e, int64_t tick) { return tick >= e.start_tick && tick < e.start_tick + e.ticks; }

}  // namespace

const char* fault_kind_name(FaultKind k) {
  const int i = static_cast<int>(k);
  return i >= 0 && i < kFaultKindCount ? kNames[i] : "unknown";
}

bool fault_kind_from_name(const std::string& name, FaultKind& out) {
  for (int i = 0; i < kFaultKindCount; ++i) {
    if (name == kNames[i]) {
      out = static_cast<FaultKind>(i);
      return true;
    }
  }
  return false;
}

bool fault_kind_is_sensor(FaultKind k) { return static_cast<int>(k) <= static_cast<int>(FaultKind::kInvalidRaw); }

bool FaultSchedule::active(FaultKind k, int64_t tick) const {
  for (const FaultEvent& e : events)
    if (e.kind == k && covers(e, tick)) return true;
  return false;
}

const FaultEvent* FaultSchedule::sensor_event(FaultKind k, int64_t tick, int leg, int joint) const {
  for (const FaultEvent& e : events)
    if (e.kind == k && e.leg == leg && e.joint == joint && covers(e, tick)) return &e;
  return nullptr;
}

}  // namespace sim
}  // namespace untangle
