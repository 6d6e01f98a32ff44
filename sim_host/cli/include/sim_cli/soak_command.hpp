// `sim_host soak [--count N] [--seed S] [-j J] [--trials T] [--duration LO,HI] [--out DIR]`:
// runs N random scenarios (sim_runner/random_scenario.hpp; scenario i has
// seed S + i) on J worker threads, one scenario at a time each, and checks
// every trial by sim_runner::trial_violations (no sim_fault, every figure
// finite and plausible). Prints progress on stderr and, at the end, the
// counts: scenarios, trials, outcomes by kind, implausible trials, refused
// scenarios (a generator bug) and runner errors. The YAML of every scenario
// with a sim_fault, an implausible figure, a refusal or an error is written
// to DIR (default out/soak) as random_<seed>.yaml, the broken rules as
// comments at its top, rerunnable with `sim_host run`; DIR/soak_summary.txt
// holds the counts. The results do not depend on J. Exit status 0 only when
// nothing broke, 1 otherwise, 2 for a bad command line.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace sim_cli {

struct SoakOptions {
  uint64_t count = 10000;
  uint64_t first_seed = 1;
  unsigned jobs = 0;  ///< 0: every core (std::thread::hardware_concurrency)
  int trials = 1;     ///< per scenario; trial k uses sim.seed + k
  double min_duration_s = 1.0;
  double max_duration_s = 10.0;
  std::string out_dir = "out/soak";
};

/// One scenario that broke something.
struct SoakFinding {
  uint64_t seed = 0;
  std::string kind;  ///< "sim_fault", "implausible", "refused" or "error"
  std::vector<std::string> lines;  ///< the broken rules and the trials' figures
  std::string yaml;
};

struct SoakResult {
  uint64_t scenarios = 0;
  uint64_t trials = 0;
  std::map<std::string, uint64_t> outcomes;  ///< success, stall, timeout, fall, sim_fault (and any other)
  uint64_t implausible_trials = 0;  ///< trials (not sim_fault) that broke a plausibility rule
  uint64_t refused = 0;             ///< scenarios the reader refused: generator bugs
  uint64_t errors = 0;              ///< scenarios whose run threw
  std::map<std::string, uint64_t> rules;  ///< broken rule -> trials (the rule's words before its numbers)
  double simulated_s = 0.0;
  /// Over the trials that broke no rule: the largest share of the speed limit
  /// (max of |v_f|, |v_o|, |distance| / duration over 1.5 |speed| + 0.15) and
  /// of the progress limit (|distance| over |speed| T + stride + 5 cm) used,
  /// and the seeds of those trials: how close healthy trials come to the rules.
  double max_speed_share = 0.0;
  double max_progress_share = 0.0;
  uint64_t max_speed_seed = 0;
  uint64_t max_progress_seed = 0;
  std::vector<SoakFinding> findings;  ///< in seed order
  bool passed() const;
};

/// Runs the scenarios (no files written). `progress(done, result_so_far_faults)`
/// is called from a worker now and then; may be empty.
SoakResult run_soak_scenarios(const SoakOptions& options,
                              const std::function<void(uint64_t done, uint64_t broken)>& progress = {});

/// The counts as printed at the end (and written to soak_summary.txt).
std::string soak_report(const SoakOptions& options, const SoakResult& result);

/// Parses the words after "soak"; throws UsageError. Sets help on -h/--help.
SoakOptions parse_soak_args(const std::vector<std::string>& args, bool& help);

const char* soak_usage();

/// The subcommand.
int run_soak(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace sim_cli
