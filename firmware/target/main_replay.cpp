// Replay-check image: configures the board from a replay file's header, runs
// the fixed-rate loop (SysTick at the recorded rate) over every recorded
// record (every call of the board's tick, a repeated tick included), feeds the
// recorded HAL inputs to a BoardSupervisor (core + actuator policy) and
// compares every output field of the supervisor (the core's, the torque
// commands, the actuator, tick and board faults) bit for bit with what the
// host's build of the same supervisor produced. One summary line;
// exit status 0 only if every tick matched.
//
//   qemu-system-arm -M mps2-an386 -nographic -semihosting-config
//     enable=on,target=native,arg=untangle_replay,arg=FILE -kernel untangle_replay.elf
//
// Semihosting (file reads, the log) is used before the loop, between ticks
// (fetching the next record, outside the timed part) and after it, never
// inside a tick's computation.
#include <cstddef>
#include <cstdint>
#include <cassert>
#include <new>

#include "firmware/board_supervisor.hpp"
#include "firmware/replay.hpp"
#include "hal/link/link_codec.hpp"
#include "hal/ports.hpp"
#include "leg_model/planar_leg.hpp"
#include "replay_image.hpp"

namespace {

using namespace untangle;
using Model = PlanarLeg<float>;
constexpr int kLegs = 4;
using Board = BoardSupervisor<Model, kLegs>;
constexpr int kDof = Board::kDof;

// Statics without constructors (zero-initialised .bss); the board is built in
// place by main, so the image has no static constructors or destructors.
alignas(Board) uint8_t g_board_storage[sizeof(Board)];
Board* g_board = nullptr;
// One record of this image's shape; the header is read into set-up's frame.
uint8_t g_buffer[replay::record_size(kLegs, kDof, kMaxPlannerBytesPerTick)];
Board::Input g_input;
Board::Output g_output;
replay::RecordedOutput<kLegs, kDof> g_expected;
replay::RecordedOutput<kLegs, kDof> g_replayed;  // g_output as recorded (after the timed part)
LoopTiming g_timing;
// Telemetry: one BoardStatus frame every kStatusEveryTicks ticks. On a real
// board a UART DMA would send g_tx; here the frame is built and counted.
constexpr uint32_t kStatusEveryTicks = 10;
alignas(link::LinkTransmitter) uint8_t g_tx_storage[sizeof(link::LinkTransmitter)];
link::LinkTransmitter* g_tx = nullptr;
uint8_t g_tx_frame[link::kMaxWireFrameSize];
uint32_t g_tx_frames = 0;
uint32_t g_tx_bytes = 0;

using replay_image::fail;

/// Reads and applies the header; the (large) config lives on this frame only.
__attribute__((noinline)) uint32_t configure_from_header(int32_t fd, uint32_t& rate_hz) {
  uint8_t bytes[replay::header_size(kLegs, kDof)];
  Board::Config cfg;
  const replay::ReplayHeader header = replay_image::configure_board_from_header(fd, bytes, sizeof bytes, *g_board, cfg);
  rate_hz = header.tick_rate_hz;
  return header.tick_count;
}

/// One control tick: the work the fixed-rate loop does (board tick, and every
/// kStatusEveryTicks the status frame), and the root of the stack bound
/// (tools/stack_bound.py).
__attribute__((noinline)) void control_tick() {
  const std::size_t sent = replay_image::tick_with_status(*g_board, g_input, g_output, g_timing, kStatusEveryTicks,
                                                          *g_tx, g_tx_frame, sizeof g_tx_frame);
  if (sent > 0) {
    g_tx_bytes += static_cast<uint32_t>(sent);
    ++g_tx_frames;
  }
}

[[noreturn]] void assert_self_test() {
  // Exercise the failed-assert path as a real assert would, even with NDEBUG.
  __assert_func(__FILE__, __LINE__, __func__, "self-test: an assert fails");
}

}  // namespace

int main() {
  g_board = new (g_board_storage) Board();
  g_tx = new (g_tx_storage) link::LinkTransmitter();
  port::Log::line("untangle replay check: mps2-an386, BoardSupervisor<PlanarLeg<float>, 4>");
  char cmd[192];
  const char* path = "replay.bin";
  bool assert_test = false;
  if (semihost::command_line(cmd, sizeof cmd))
    replay_image::parse_command_line(cmd, path, "--assert-self-test", assert_test);
  if (assert_test) assert_self_test();

  const int32_t fd = semihost::open_read(path);
  if (fd < 0) fail("replay: cannot open ", path);
  uint32_t rate_hz = 0;
  const uint32_t expected_ticks = configure_from_header(fd, rate_hz);
  if (!port::Clock::start(rate_hz)) fail("replay: ", "tick rate out of range");
  port::Watchdog::start(100);

  uint32_t mismatching_ticks = 0;
  uint32_t first_tick = 0;
  replay::OutputDiff first{0, replay::OutputField::kNone, -1, -1};
  const uint32_t ticks = replay_image::run_fixed_rate_loop(
      fd, expected_ticks, g_buffer, g_input, g_expected, g_timing, [] { control_tick(); },
      [&mismatching_ticks, &first, &first_tick] {
        replay::to_recorded(g_output, g_replayed);
        const replay::OutputDiff d = replay::compare_outputs(g_replayed, g_expected);
        if (d.differing_fields == 0) return;
        if (mismatching_ticks == 0) {
          first = d;
          first_tick = g_input.tick;
        }
        ++mismatching_ticks;
      });
  port::Clock::stop();
  uint8_t extra = 0;
  const bool trailing = semihost::read(fd, &extra, 1) > 0;
  semihost::close(fd);

  char line[256];
  std::size_t n = semihost::append_str(line, sizeof line, 0, "replay-check: ticks=");
  n = semihost::append_u32(line, sizeof line, n, ticks);
  n = semihost::append_str(line, sizeof line, n, "/");
  n = semihost::append_u32(line, sizeof line, n, expected_ticks);
  n = semihost::append_str(line, sizeof line, n, " mismatches=");
  n = semihost::append_u32(line, sizeof line, n, mismatching_ticks);
  n = semihost::append_str(line, sizeof line, n, " first_mismatch=");
  if (mismatching_ticks == 0) {
    n = semihost::append_str(line, sizeof line, n, "none");
  } else {
    n = semihost::append_str(line, sizeof line, n, "tick:");
    n = semihost::append_u32(line, sizeof line, n, first_tick);
    n = semihost::append_str(line, sizeof line, n, ",");
    n = semihost::append_str(line, sizeof line, n, replay::to_string(first.first));
    n = semihost::append_str(line, sizeof line, n, "[");
    n = semihost::append_i32(line, sizeof line, n, first.leg);
    n = semihost::append_str(line, sizeof line, n, "][");
    n = semihost::append_i32(line, sizeof line, n, first.joint);
    n = semihost::append_str(line, sizeof line, n, "]");
  }
  n = semihost::append_str(line, sizeof line, n, " overruns=");
  n = semihost::append_u32(line, sizeof line, n, g_timing.overruns);
  n = semihost::append_str(line, sizeof line, n, " worst_tick_cycles=");
  n = semihost::append_u32(line, sizeof line, n, g_timing.worst_sub_ticks);
  n = semihost::append_str(line, sizeof line, n, " link_accepted=");
  n = semihost::append_u32(line, sizeof line, n, g_board->core().link_stats().frames_accepted);
  n = semihost::append_str(line, sizeof line, n, " link_rejected=");
  n = semihost::append_u32(line, sizeof line, n, g_board->core().link_stats().rejected_total());
  n = semihost::append_str(line, sizeof line, n, " status_frames=");
  n = semihost::append_u32(line, sizeof line, n, g_tx_frames);
  n = semihost::append_str(line, sizeof line, n, " status_bytes=");
  semihost::append_u32(line, sizeof line, n, g_tx_bytes);
  port::Log::line(line);
  if (trailing) port::Log::line("replay-check: bytes after the last record");
  const bool pass = mismatching_ticks == 0 && ticks == expected_ticks && ticks > 0 && !trailing;
  return pass ? 0 : 1;
}
