// SysTick, the CMSDK watchdog and the fault sink of the mps2-an386 port.
// Register addresses: ARMv7-M ARM (SysTick, SCB) and the CMSDK APB
// watchdog's TRM; QEMU models both on this board.
#include "hal_port/port.hpp"

namespace untangle {
namespace port {
namespace {

struct SysTickRegs {
  volatile uint32_t csr;
  volatile uint32_t rvr;
  volatile uint32_t cvr;
  volatile uint32_t calib;
};
SysTickRegs& systick() { return *reinterpret_cast<SysTickRegs*>(0xE000E010u); }
constexpr uint32_t kCsrEnable = 1u << 0;
constexpr uint32_t kCsrTickInt = 1u << 1;
constexpr uint32_t kCsrCoreClock = 1u << 2;

struct WatchdogRegs {
  volatile uint32_t load;     // 0x000
  volatile uint32_t value;    // 0x004
  volatile uint32_t control;  // 0x008: bit 0 INTEN, bit 1 RESEN
  volatile uint32_t intclr;   // 0x00C
};
WatchdogRegs& watchdog() { return *reinterpret_cast<WatchdogRegs*>(0x40008000u); }
volatile uint32_t& watchdog_lock() { return *reinterpret_cast<volatile uint32_t*>(0x40008C00u); }
constexpr uint32_t kWatchdogUnlock = 0x1ACCE551u;

volatile uint32_t g_ticks = 0;
uint32_t g_rate_hz = 0;
uint32_t g_reload = 1;
uint32_t g_watchdog_load = 0;

}  // namespace

bool Clock::start(uint32_t rate_hz) {
  if (rate_hz < 1 || rate_hz > 100000) return false;
  g_rate_hz = rate_hz;
  g_reload = kCoreClockHz / rate_hz;  // cycles per tick (SysTick's 24-bit counter holds 25 MHz / 2 Hz)
  if (g_reload > 0x1000000u) return false;
  SysTickRegs& s = systick();
  s.csr = 0;
  s.rvr = g_reload - 1u;
  s.cvr = 0;
  g_ticks = 0;
  s.csr = kCsrEnable | kCsrTickInt | kCsrCoreClock;
  return true;
}

void Clock::stop() { systick().csr = 0; }

uint32_t Clock::now_ticks() { return g_ticks; }
uint32_t Clock::ticks_per_second() { return g_rate_hz; }
uint32_t Clock::sub_ticks_per_tick() { return g_reload; }
uint32_t Clock::sub_tick_count() {
  // SysTick counts down from rvr to 0.
  return (g_reload - 1u) - (systick().cvr & 0x00FFFFFFu);
}

uint32_t Clock::wait_for_tick_after(uint32_t seen) {
  // Bounded by the timer: SysTick is running, so the count moves within one period.
  while (g_ticks == seen) asm volatile("wfi");
  return g_ticks;
}

void Watchdog::start(uint32_t timeout_ticks) {
  const uint32_t per_tick = g_reload > 1 ? g_reload : kCoreClockHz / 1000u;
  g_watchdog_load = timeout_ticks * per_tick;
  watchdog_lock() = kWatchdogUnlock;
  watchdog().load = g_watchdog_load;
  watchdog().control = 0x3u;  // interrupt on the first expiry, reset on the second
  watchdog_lock() = 0;
}

void Watchdog::kick() {
  watchdog_lock() = kWatchdogUnlock;
  watchdog().load = g_watchdog_load;  // writing LOAD restarts the count
  watchdog_lock() = 0;
}

bool Watchdog::caused_last_reset() { return false; }  // QEMU does not model the reset cause register

void FaultSink::internal_error(InternalError e) {
  char line[48];
  std::size_t n = semihost::append_str(line, sizeof line, 0, "internal error ");
  semihost::append_u32(line, sizeof line, n, static_cast<uint32_t>(e));
  Log::line(line);
  semihost::exit(100 + static_cast<int32_t>(e));
}

}  // namespace port
}  // namespace untangle

// The vector table (firmware/target/startup.cpp) points here.
extern "C" void SysTick_Handler() { untangle::port::g_ticks = untangle::port::g_ticks + 1u; }
