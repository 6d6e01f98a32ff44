// Simulator speed: simulated seconds per wall-clock second for the 4-leg
// robot (plant 0.25 ms steps, 1 kHz board and controller), on one core, with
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

const char* kScenario =
    "robot: spirit40\n"
    "controller: {strategy: ours}\n"
    "gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}\n"
    "sim: {duration: 10.0, seed: 1, course_length: 9.0}\n"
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

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const sim_runner::Scenario s = sim_runner::parse_scenario(kScenario, "sim_speed_bench.yaml");
  const std::string csv = "/tmp/untangle_sim_speed_bench.csv";
  std::vector<double> off, on;
  double simulated = 0.0;
  for (int k = 0; k < repetitions; ++k) {
    const Figures a = run_once(s, false, csv);
    const Figures b = run_once(s, true, csv);
    simulated = a.simulated_s;
    off.push_back(a.simulated_s / a.wall_s);
    on.push_back(b.simulated_s / b.wall_s);
  }
  std::remove(csv.c_str());
  std::printf("sim_speed_bench: %.1f s simulated per run (4 legs, 2 bungees, strategy ours), %d repetitions\n",
              simulated, repetitions);
  std::printf("  logging off: %7.0f x real time (median)\n", median(off));
  std::printf("  CSV logging: %7.0f x real time (median), %.2f of the speed without\n", median(on),
              median(on) / median(off));
  std::printf("  target >= 300 x real time with logging off: %s\n", median(off) >= 300.0 ? "met" : "MISSED");
  return 0;
}
