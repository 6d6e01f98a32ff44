// Emulated board port: QEMU mps2-an386 (Cortex-M4F at 25 MHz).
//   Clock     SysTick from the core clock, one interrupt per control tick
//   Watchdog  the CMSDK APB watchdog at 0x40008000 (resets the board on a second expiry)
//   Log       semihosting SYS_WRITE0
//   FaultSink logs the error and exits the emulation with 100 + code
#pragma once

#include <cstdint>

#include "hal/fault.hpp"
#include "hal_port/semihosting.hpp"

namespace untangle {
namespace port {

constexpr const char* kName = "emulated";
constexpr uint32_t kCoreClockHz = 25000000u;  ///< mps2-an386 SYSCLK

struct Clock {
  /// Starts SysTick at `rate_hz` (1 .. 100 kHz); false if out of range.
  static bool start(uint32_t rate_hz);
  static void stop();
  static uint32_t now_ticks();
  static uint32_t ticks_per_second();
  /// Core-clock cycles since the current tick began.
  static uint32_t sub_tick_count();
  static uint32_t sub_ticks_per_tick();
  /// Sleeps (WFI) until the tick counter moves past `seen`; returns the new count.
  static uint32_t wait_for_tick_after(uint32_t seen);
};

struct Watchdog {
  static void start(uint32_t timeout_ticks);
  static void kick();
  static bool caused_last_reset();
};

struct FaultSink {
  [[noreturn]] static void internal_error(InternalError e);
};

struct Log {
  static void line(const char* text) {
    semihost::write(text);
    semihost::write("\n");
  }
};

}  // namespace port
}  // namespace untangle
