// Host port (sim_host, host tests). Thin on purpose: the simulator owns time
// and advances the clock itself, so a simulated run is exactly repeatable
// (ArduPilot's SITL scheduler does the same). Nothing here touches the OS.
#pragma once

#include <cstdint>

#include "hal/fault.hpp"

namespace untangle {
namespace port {

constexpr const char* kName = "host";

struct Clock {
  static uint32_t now_ticks() { return ticks_; }
  static uint32_t ticks_per_second() { return rate_hz_; }
  static uint32_t sub_tick_count() { return 0; }
  static uint32_t sub_ticks_per_tick() { return 1; }
  /// The simulator's side: set the rate once, then advance per control tick.
  static void set_rate_hz(uint32_t hz) { rate_hz_ = hz == 0 ? 1u : hz; }
  static void set_ticks(uint32_t t) { ticks_ = t; }
  static void advance() { ++ticks_; }

 private:
  static inline uint32_t ticks_ = 0;
  static inline uint32_t rate_hz_ = 1000;
};

/// The simulated board never resets; the count of kicks lets a test see the loop ran.
struct Watchdog {
  static void start(uint32_t timeout_ticks) { timeout_ = timeout_ticks; }
  static void kick() { ++kicks_; }
  static bool caused_last_reset() { return false; }
  static uint32_t kicks() { return kicks_; }

 private:
  static inline uint32_t timeout_ = 0;
  static inline uint32_t kicks_ = 0;
};

/// A programming error on the host is recorded for the test or simulator to check.
struct FaultSink {
  static void internal_error(InternalError e) { last_ = e; }
  static InternalError last() { return last_; }

 private:
  static inline InternalError last_ = InternalError::kNone;
};

/// The simulator has its own logging; the port drops lines.
struct Log {
  static void line(const char*) {}
};

}  // namespace port
}  // namespace untangle
