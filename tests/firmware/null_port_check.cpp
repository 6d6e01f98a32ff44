// Build check: the null port satisfies the port contract of hal/ports.hpp.
#include "hal/ports.hpp"

namespace {
static_assert(sizeof(untangle::port::kName) > 0, "port name");
}

uint32_t untangle_null_port_check() {
  untangle::port::Watchdog::start(10);
  untangle::port::Watchdog::kick();
  untangle::port::Log::line("null");
  untangle::port::FaultSink::internal_error(untangle::InternalError::kNone);
  return untangle::port::Clock::now_ticks() + untangle::port::Clock::ticks_per_second();
}
