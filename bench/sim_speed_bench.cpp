// Simulator speed: simulated seconds per wall-clock second for the 4-leg
// robot (plant 1/3 ms steps, 1 kHz board and controller), on one core, with
// per-tick CSV logging off and on. Median of repeated runs in one process
// (the machine is shared: medians and ratios, not single timings).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "sim_runner/scenario.hpp"
#include "sim_runner/trial.hpp"
#include "sim_runner/trial_log.hpp"

namespace {

const char* kHead =
    "robot: spirit40\n"
    "controller: {strategy: ours}\n"
    "gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}\n"
    "sim: {duration: 10.0, seed: 1, course_length: 9.0}\n";
const char* kFreeWalk = "obstacles: []\n";
const char* kTwoBungees =
    "obstacles:\n"
    "  - {type: bungee, x: 0.60, height: 0.203}\n"
    "  - {type: bungee, x: 1.36, height: 0.152}\n";

struct Figures {
  double simulated_s = 0.0;
  double wall_s = 0.0;
};

Figures run_once(const sim_runner::Scenario& s, bool log_csv, const std::string& path) {
  const auto t0 = std::chrono::steady_clock::now();
  sim_runner::TrialMetrics m;
  if (log_csv) {
    sim_runner::CsvTrialLog log(path);
    m = sim_runner::run_trial(s, 0, s.sim.seed, &log);
    log.commit();
  } else {
    m = sim_runner::run_trial(s, 0, s.sim.seed, nullptr);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {m.duration_s, wall};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}


struct Speeds {
  double simulated_s = 0.0;
  double off = 0.0;
  double on = 0.0;
};

Speeds measure(const std::string& text, int repetitions) {
  const sim_runner::Scenario s = sim_runner::parse_scenario(text, "sim_speed_bench.yaml");
  const std::string csv = "/tmp/untangle_sim_speed_bench.csv";
  std::vector<double> off, on;
  Speeds out;
  for (int k = 0; k < repetitions; ++k) {
    const Figures a = run_once(s, false, csv);
    const Figures b = run_once(s, true, csv);
    out.simulated_s = a.simulated_s;
    off.push_back(a.simulated_s / a.wall_s);
    on.push_back(b.simulated_s / b.wall_s);
  }
  std::remove(csv.c_str());
  out.off = median(off);
  out.on = median(on);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const Speeds free_walk = measure(std::string(kHead) + kFreeWalk, repetitions);
  const Speeds bungees = measure(std::string(kHead) + kTwoBungees, repetitions);
  std::printf("sim_speed_bench: simulated seconds per wall second, 4 legs, strategy ours, one core, median of %d\n",
              repetitions);
  std::printf("  %-28s %9s %9s %8s\n", "run", "log off", "CSV log", "ratio");
  std::printf("  %-28s %8.0fx %8.0fx %8.2f\n", "free walk (10 s)", free_walk.off, free_walk.on, free_walk.on / free_walk.off);
  std::printf("  %-28s %8.0fx %8.0fx %8.2f\n", "two bungees (10 s)", bungees.off, bungees.on, bungees.on / bungees.off);
  std::printf("  target >= 300x real time with logging off (free walk): %s\n", free_walk.off >= 300.0 ? "met" : "MISSED");
  return 0;
}
