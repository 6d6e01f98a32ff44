// The HAL port this build was configured with (CMake: UNTANGLE_HAL_PORT =
// host | emulated | null). Each port folder (hal/ports/<name>/include) holds a
// hal_port/port.hpp that defines, in namespace untangle::port:
//
//   struct Clock;      // hal/clock.hpp contract
//   struct Watchdog;   // hal/watchdog.hpp contract
//   struct FaultSink;  // hal/fault.hpp contract
//   struct Log { static void line(const char* text); };   // outside the loop only
//   constexpr const char* kName;
//
// The choice is made by the include path the hal_port target puts first, not
// by #if in sources. Code that must run on any port takes these as template
// parameters (modm style), so tests can pass their own.
#pragma once

#include "hal/actuator.hpp"
#include "hal/clock.hpp"
#include "hal/fault.hpp"
#include "hal/watchdog.hpp"
#include "hal_port/port.hpp"
