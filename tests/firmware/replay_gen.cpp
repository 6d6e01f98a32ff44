// Writes a replay file of the scripted scenario (replay_scenario.hpp) with the
// host build of BoardSupervisor<PlanarLeg<float>, 4>. Fails if the scenario did not
// do what it is for (a detection on FL, a link timeout), so the emulation
// check always replays an interesting run.
//   replay_gen OUT [--ticks N] [--corrupt-output TICK] [--flip-stuck TICK]
// --corrupt-output flips the lowest bit of one recorded output (FL's knee
// residual at TICK): the image must then report exactly that mismatch.
// --flip-stuck inverts FL's recorded stuck decision at TICK: the fixed-point
// image, which compares decisions rather than bits, must report it.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "replay_scenario.hpp"
#include "replay_writer.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT [--ticks N] [--corrupt-output TICK]\n", argv[0]);
    return 2;
  }
  const std::string out_path = argv[1];
  uint32_t ticks = 1600;
  long corrupt = -1;
  long flip_stuck = -1;
  for (int k = 2; k + 1 < argc; k += 2) {
    if (std::strcmp(argv[k], "--ticks") == 0) ticks = static_cast<uint32_t>(std::strtoul(argv[k + 1], nullptr, 10));
    else if (std::strcmp(argv[k], "--corrupt-output") == 0) corrupt = std::strtol(argv[k + 1], nullptr, 10);
    else if (std::strcmp(argv[k], "--flip-stuck") == 0) flip_stuck = std::strtol(argv[k + 1], nullptr, 10);
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[k]);
      return 2;
    }
  }
  using namespace untangle;
  replay::ReplayWriter writer;
  const auto cfg = default_planar_board_config<4>();
  if (!writer.open(out_path, replay::make_header(cfg, kDefaultTickRateHz))) {
    std::fprintf(stderr, "replay_gen: %s\n", writer.error().c_str());
    return 1;
  }
  bool ok = true;
  const untangle_test::ScenarioFacts facts =
      untangle_test::run_scenario(ticks, [&](const BoardTickInput<4, 2>& in, replay::RecordedOutput<4, 2> out) {
        if (static_cast<long>(in.tick) == corrupt) {
          uint32_t bits;
          std::memcpy(&bits, &out.core.residual_Nm[0][1], sizeof bits);
          bits ^= 1u;
          std::memcpy(&out.core.residual_Nm[0][1], &bits, sizeof bits);
        }
        if (static_cast<long>(in.tick) == flip_stuck) out.core.stuck[0] = !out.core.stuck[0];
        ok = writer.append(in, out) && ok;
      });
  if (!ok || !writer.close()) {
    std::fprintf(stderr, "replay_gen: %s\n", writer.error().c_str());
    return 1;
  }
  std::printf("replay_gen: %s ticks=%u frames=%u first_stuck_tick=%u stuck_ticks=%u retract_ticks=%u "
              "override_ticks=%u timed_out_ticks=%u\n",
              out_path.c_str(), facts.ticks, facts.frames_sent, facts.first_stuck_tick, facts.stuck_ticks,
              facts.retract_ticks, facts.override_ticks, facts.timed_out_ticks);
  if (ticks >= untangle_test::kDropoutEnd &&
      (facts.first_stuck_tick < untangle_test::kObstacleStart || facts.retract_ticks == 0 || facts.timed_out_ticks == 0)) {
    std::fprintf(stderr, "replay_gen: the scenario lost its point (no detection at the obstacle, no retraction "
                         "or no link timeout)\n");
    return 1;
  }
  return 0;
}
