// The portable HAL pieces (loop timing, watchdog, fault set) and the host port.
#include <cstdint>

#include "hal/ports.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;

TEST_GROUP(HalPorts){};

TEST(HalPorts, HostPortIsTheOneSelected) { STRCMP_EQUAL("host", port::kName); }

TEST(HalPorts, HostClockIsOwnedByTheSimulator) {
  port::Clock::set_rate_hz(500);
  port::Clock::set_ticks(0xFFFFFFFFu);
  LONGS_EQUAL(500, port::Clock::ticks_per_second());
  port::Clock::advance();
  LONGS_EQUAL(0, port::Clock::now_ticks());  // wraps
  LONGS_EQUAL(1, ticks_between(0xFFFFFFFFu, port::Clock::now_ticks()));
  port::Clock::set_rate_hz(1000);
}

TEST(HalPorts, LoopTimingCountsOverrunsAndWorstTick) {
  LoopTiming t;
  t.record(10, 10, 900);
  t.record(11, 11, 2500);
  t.record(12, 15, 80000);  // spanned three ticks: one overrun, two missed
  t.record(16, 16, 100);
  LONGS_EQUAL(4, t.ticks);
  LONGS_EQUAL(1, t.overruns);
  LONGS_EQUAL(2, t.missed_ticks);
  LONGS_EQUAL(80000, t.worst_sub_ticks);
  LONGS_EQUAL(100, t.last_sub_ticks);
}

TEST(HalPorts, TickWatchdogExpiresOnlyWithoutKicks) {
  TickWatchdog w(3);
  for (int k = 0; k < 10; ++k) {
    w.elapse();
    w.kick();
    CHECK_FALSE(w.expired());
  }
  for (int k = 0; k < 3; ++k) w.elapse();
  CHECK_FALSE(w.expired());
  w.elapse();
  CHECK(w.expired());
  w.kick();
  CHECK_FALSE(w.expired());
  LONGS_EQUAL(1, TickWatchdog(0).timeout_ticks());
}

TEST(HalPorts, FaultSetLatchesUntilReported) {
  FaultSet f;
  f.update(link::kFaultEncoder);
  f.update(0);  // gone after one tick
  LONGS_EQUAL(0, f.active);
  LONGS_EQUAL(link::kFaultEncoder, f.take_report());  // still reported once
  LONGS_EQUAL(0, f.take_report());
  f.update(link::kFaultLinkTimeout | 0x80000000u);  // reserved bits dropped
  LONGS_EQUAL(link::kFaultLinkTimeout, f.active);
  LONGS_EQUAL(2, f.raised_count);
}

TEST(HalPorts, HostFaultSinkRecordsInternalErrors) {
  port::FaultSink::internal_error(InternalError::kNotConfigured);
  CHECK(port::FaultSink::last() == InternalError::kNotConfigured);
}
