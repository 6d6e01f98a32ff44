// The board image: what a motor board runs, without the replay harness.
// Configures four planar Spirit-40 legs from the compiled-in defaults, then
// runs the fixed-rate loop (SysTick, 1 kHz by default) through BoardLoop, the
// board's one per-tick entry (the simulator's port calls the same): read
// sensors, tick the board (link receiver; observer, detector, reaction per
// leg; the supervisor's actuator policy), write the saturated torque
// commands, and every 10th tick send the status frame. Its size is the one
// the text and RAM budgets are about.
//
// The emulated board has no encoders, ADC or planner UART: the stub drivers
// below report a still pose sampled this tick and no planner bytes, so the
// link times out and the board holds in its safe mode (damped hold), which
// is what a board without a planner must do. After UNTANGLE_BOARD_RUN_TICKS
// ticks the run ends with the loop statistics and exit status 0.
//
// Built in float for the Cortex-M4F (untangle_board, mps2-an386) and, with
// UNTANGLE_FIXED_POINT_IMAGE, in Q20 for the FPU-less Cortex-M3
// (untangle_board_q20, mps2-an385): the same loop, the defaults formed in
// fixed point, and the torque registers taking Q20 counts.
#include <cstddef>
#include <cstdint>
#include <new>

#include "firmware/board_defaults.hpp"
#include "firmware/board_loop.hpp"
#include "hal/link/link_codec.hpp"
#include "hal/ports.hpp"
#ifdef UNTANGLE_FIXED_POINT_IMAGE
#include "leg_model/fixed_point.hpp"
#endif

#ifndef UNTANGLE_BOARD_RUN_TICKS
#define UNTANGLE_BOARD_RUN_TICKS 500
#endif

namespace {

using namespace untangle;
#ifdef UNTANGLE_FIXED_POINT_IMAGE
using S = Q20;
using MotorRegister = int32_t;  // a fixed-point motor driver takes N m in Q20 counts
MotorRegister to_register(S tau_Nm) { return tau_Nm.raw(); }
constexpr const char* kBanner = "untangle board: mps2-an385, four planar legs in Q20, 1 kHz";
#else
using S = float;
using MotorRegister = float;
MotorRegister to_register(S tau_Nm) { return tau_Nm; }
constexpr const char* kBanner = "untangle board: mps2-an386, four planar legs, 1 kHz";
#endif
using Model = PlanarLeg<S>;
constexpr int kLegs = 4;
using Board = BoardSupervisor<Model, kLegs>;
constexpr int kDof = Board::kDof;
constexpr uint32_t kStatusEveryTicks = 10;

/// The emulated board's drivers: no encoders, ADC or planner UART.
struct StubDrivers {
  /// A still mid-range pose, sampled this tick.
  void read_joints(uint32_t tick, RawJointSample (&joints)[kLegs][kDof]) {
    for (int i = 0; i < kLegs; ++i) {
      for (int j = 0; j < kDof; ++j) {
        const bool back = i == 1 || i == 3;
        joints[i][j].encoder_counts = j == 0 ? (back ? -6259 : 7301) : 14602;  // hip -0.6/0.7, knee 1.4 rad
        joints[i][j].current_counts = 0;
        joints[i][j].sample_tick = tick;
      }
    }
  }
  uint16_t read_planner(uint8_t*, uint16_t) { return 0; }
  void write_torques(const S (&tau_Nm)[kLegs][kDof]);
  void send_status(const uint8_t*, std::size_t) {}  // a UART DMA would start here
};
using Loop = BoardLoop<Board, StubDrivers>;

alignas(Board) uint8_t g_board_storage[sizeof(Board)];
alignas(Loop) uint8_t g_loop_storage[sizeof(Loop)];
Loop* g_loop = nullptr;
StubDrivers g_drivers;
LoopTiming g_timing;
volatile MotorRegister g_motor_torque_Nm[kLegs][kDof];  // the stub motor driver's registers

void StubDrivers::write_torques(const S (&tau_Nm)[kLegs][kDof]) {
  for (int i = 0; i < kLegs; ++i)
    for (int j = 0; j < kDof; ++j) g_motor_torque_Nm[i][j] = to_register(tau_Nm[i][j]);
}

/// One control tick: the loop's work and the root of its stack bound.
__attribute__((noinline)) void control_tick(uint32_t tick) { g_loop->tick(tick, g_timing); }

/// Set-up, in its own frame: the (large) configuration is gone before the loop starts.
UNTANGLE_SETUP void set_up() {
  Board* board = new (g_board_storage) Board();
  const Board::Config cfg = default_planar_board_config<kLegs, S>();
  if (board->configure(cfg) != BoardConfigStatus::kOk) port::FaultSink::internal_error(InternalError::kNotConfigured);
  if (port::Watchdog::caused_last_reset()) board->note_watchdog_reset();
  g_loop = new (g_loop_storage) Loop(*board, g_drivers, kStatusEveryTicks, port::kCoreClockHz / 1000000u);
}

}  // namespace

int main() {
  set_up();
  port::Log::line(kBanner);
  if (!port::Clock::start(kDefaultTickRateHz)) port::FaultSink::internal_error(InternalError::kNotConfigured);
  port::Watchdog::start(100);
  const uint32_t cycles_per_tick = port::Clock::sub_ticks_per_tick();
  uint32_t seen = port::Clock::now_ticks();
  for (uint32_t k = 0; k < UNTANGLE_BOARD_RUN_TICKS; ++k) {
    seen = port::Clock::wait_for_tick_after(seen);
    const uint32_t start_sub = port::Clock::sub_tick_count();
    control_tick(k);
    const uint32_t end_sub = port::Clock::sub_tick_count();
    const uint32_t end_tick = port::Clock::now_ticks();
    g_timing.record(seen, end_tick, (end_tick - seen) * cycles_per_tick + end_sub - start_sub);
    port::Watchdog::kick();
    seen = end_tick;
  }
  port::Clock::stop();
  char line[160];
  std::size_t n = semihost::append_str(line, sizeof line, 0, "board: ticks=");
  n = semihost::append_u32(line, sizeof line, n, g_timing.ticks);
  n = semihost::append_str(line, sizeof line, n, " overruns=");
  n = semihost::append_u32(line, sizeof line, n, g_timing.overruns);
  n = semihost::append_str(line, sizeof line, n, " worst_tick_cycles=");
  n = semihost::append_u32(line, sizeof line, n, g_timing.worst_sub_ticks);
  n = semihost::append_str(line, sizeof line, n, " link_timed_out=");
  n = semihost::append_u32(line, sizeof line, n, g_loop->output().core.link_timed_out ? 1u : 0u);
  n = semihost::append_str(line, sizeof line, n, " status_frames=");
  semihost::append_u32(line, sizeof line, n, g_loop->status_frames());
  port::Log::line(line);
  return 0;
}
