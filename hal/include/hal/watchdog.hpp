// Watchdog. A port's hardware watchdog is a static class:
//
//   struct Watchdog {
//     static void start(uint32_t timeout_ticks);  // arm; the board resets if not kicked in time
//     static void kick();
//     static bool caused_last_reset();            // reported once as kFaultWatchdog
//   };
//
// TickWatchdog is the portable part: the control loop kicks it once per
// completed tick, and a supervisor (a timer interrupt, or the host test) calls
// elapse() per timer tick; expired() says the loop has stalled. Integer ticks only.
#pragma once

#include <cstdint>

namespace untangle {

class TickWatchdog {
 public:
  /// 0 is taken as 1: a watchdog that can never be satisfied is a configuration error.
  explicit TickWatchdog(uint32_t timeout_ticks = 10) : timeout_(timeout_ticks == 0 ? 1u : timeout_ticks) {}

  void kick() { since_kick_ = 0; }
  /// One timer tick has passed; saturates, never wraps.
  void elapse() {
    if (since_kick_ < 0xFFFFFFFFu) ++since_kick_;
  }
  bool expired() const { return since_kick_ > timeout_; }
  uint32_t ticks_since_kick() const { return since_kick_; }
  uint32_t timeout_ticks() const { return timeout_; }

 private:
  uint32_t timeout_;
  uint32_t since_kick_ = 0;
};

}  // namespace untangle
