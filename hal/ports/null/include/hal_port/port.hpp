// Null port: every operation does nothing and time stands still. It builds
// anywhere; copy this file to start a real board's port (hal/ports/README.md).
#pragma once

#include <cstdint>

#include "hal/fault.hpp"

namespace untangle {
namespace port {

constexpr const char* kName = "null";

struct Clock {
  static uint32_t now_ticks() { return 0; }
  static uint32_t ticks_per_second() { return 1000; }
  static uint32_t sub_tick_count() { return 0; }
  static uint32_t sub_ticks_per_tick() { return 1; }
};

struct Watchdog {
  static void start(uint32_t) {}
  static void kick() {}
  static bool caused_last_reset() { return false; }
};

struct FaultSink {
  static void internal_error(InternalError) {}
};

struct Log {
  static void line(const char*) {}
};

}  // namespace port
}  // namespace untangle
