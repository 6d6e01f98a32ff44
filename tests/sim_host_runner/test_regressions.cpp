// Every scenario in tests/data/regressions/ once broke the simulator (the
// README there says how). Each runs as `sim_host run FILE --trials 3` does
// (trial k with seed sim.seed + k) and must end with no sim_fault and every
// figure finite and plausible (sim_runner::trial_violations, the rules of the
// property test), and its summary.json must be writable; or, for a value the
// plant cannot integrate or a rule the file breaks, be refused by the reader
// with a message naming the key and the rule. Every file in the directory
// must have its row below.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "sim_cli/cli.hpp"
#include "sim_cli/run_command.hpp"
#include "sim_runner/random_scenario.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"
#include "sim_runner/trial.hpp"

#include <CppUTest/TestHarness.h>

namespace {

constexpr int kTrials = 3;

struct Regression {
  const char* file;
  /// Refused files: the key path the message names, and words of its rule
  /// (all must appear). Null key: the file must run.
  const char* key;
  std::vector<const char*> rule_words;
};

const std::vector<Regression> kRegressions = {
    {"launch_fine_net_seed21.yaml", nullptr, {}},
    {"nan_vines_seed7.yaml", nullptr, {}},
    {"nan_distance_internal_error.yaml", nullptr, {}},
    {"r10303.yaml", nullptr, {}},
    {"r10093.yaml", nullptr, {}},
    // Vines drawn over x -0.74 .. 0.60 m, through the standing robot's legs
    // (it once came out at v_f 7.7 m/s): now refused, the tangle must start clear.
    {"r10153.yaml", "obstacles[0]", {"vines", "inside the standing robot", "start it at x <="}},
    // A 1e8 N/m bungee: the 1/3 ms plant step cannot integrate it.
    {"stiff_bungee_1e8.yaml", "obstacles[0].stiffness", {"1e+08 N/m", "stiffest", "plant step"}},
    // A 575-tick trot at duty 0.4: refused for the duty now (a flight phase);
    // the half-period rule itself is ScenarioRejects.OddPeriodNamesTheTrotsHalfPeriod.
    {"oddperiod.yaml", "gait.duty", {"0.4", "[0.5, 0.99]", "flight phase"}},
};

std::string path_of(const char* file) { return std::string(REGRESSIONS_DIR) + "/" + file; }

/// Runs the file as `sim_host run FILE --trials 3` and checks every trial.
void check_runs(const char* file) {
  const std::string path = path_of(file);
  sim_runner::Scenario s;
  try {
    s = sim_runner::load_scenario(path);
    sim_runner::check_runnable(s);
  } catch (const sim_runner::ScenarioError& e) {
    FAIL((std::string(file) + " is refused but must run: " + e.what()).c_str());
  }
  std::vector<sim_runner::TrialMetrics> results;
  std::string report;
  for (int k = 0; k < kTrials; ++k) {
    const uint64_t seed = sim_runner::trial_seed(s.sim.seed, k);
    const sim_runner::TrialMetrics m = sim_runner::run_trial(s, k, seed, nullptr);
    results.push_back(m);
    const std::vector<std::string> broken = sim_runner::trial_violations(s, m);
    std::fprintf(stderr, "\n%s %s%s", file, sim_runner::trial_figures(m).c_str(), broken.empty() ? "" : "\n");
    for (const std::string& b : broken) report += std::string(file) + " trial " + std::to_string(k) + ": " + b + "\n";
  }
  // The summary must be writable (a non-finite figure once made it an internal error).
  std::string summary;
  try {
    summary = sim_cli::summary_json(s, s.sim.seed, results);
  } catch (const std::exception& e) {
    report += std::string(file) + ": summary.json: " + e.what() + "\n";
  }
  if (!report.empty()) {
    std::fprintf(stderr, "%s", report.c_str());
    FAIL(report.c_str());
  }
}

/// The reader must refuse the file, naming `key` and every word of the rule;
/// and `sim_host run` must exit 2 with that one line.
void check_refused(const Regression& r) {
  const std::string path = path_of(r.file);
  std::string message;
  try {
    const sim_runner::Scenario s = sim_runner::load_scenario(path);
    sim_runner::check_runnable(s);
  } catch (const sim_runner::ScenarioError& e) {
    message = e.what();
  }
  std::fprintf(stderr, "\n%s: %s\n", r.file, message.empty() ? "(accepted)" : message.c_str());
  CHECK_TRUE_TEXT(!message.empty(), (std::string(r.file) + " must be refused by the reader").c_str());
  // "<file>:<line>: <key>: <rule>"
  const std::string key_part = std::string(": ") + r.key + ": ";
  CHECK_TRUE_TEXT(message.find(key_part) != std::string::npos,
                  (std::string("the message does not name ") + r.key + ": " + message).c_str());
  CHECK_TRUE_TEXT(message.rfind(path, 0) == 0, ("the message does not start with the file: " + message).c_str());
  for (const char* w : r.rule_words)
    CHECK_TRUE_TEXT(message.find(w) != std::string::npos,
                    (std::string("the message does not say \"") + w + "\": " + message).c_str());
  std::ostringstream out, err;
  const int status = sim_cli::run_cli({"run", path, "--trials", "3", "--out", "regressions_refused_out", "--log", "none"}, out, err);
  LONGS_EQUAL(2, status);
  CHECK_TRUE_TEXT(err.str().find(r.key) != std::string::npos, err.str().c_str());
  CHECK_FALSE(std::filesystem::exists("regressions_refused_out"));
}

const Regression& row(const char* file) {
  for (const Regression& r : kRegressions)
    if (std::string(r.file) == file) return r;
  FAIL((std::string("no row for ") + file).c_str());
  return kRegressions.front();
}

void check(const char* file) {
  const Regression& r = row(file);
  if (r.key == nullptr) {
    check_runs(file);
  } else {
    check_refused(r);
  }
}

}  // namespace

TEST_GROUP(RegressionFiles){};

// Every file in the directory has a row (and so a test), and every row a file.
TEST(RegressionFiles, EveryFileHasATest) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(REGRESSIONS_DIR))
    if (e.path().extension() == ".yaml") files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  std::vector<std::string> rows;
  for (const Regression& r : kRegressions) rows.push_back(r.file);
  std::sort(rows.begin(), rows.end());
  std::string a, b;
  for (const std::string& f : files) a += f + " ";
  for (const std::string& f : rows) b += f + " ";
  STRCMP_EQUAL(a.c_str(), b.c_str());
}

// One group per file, so CTest names the one that broke and runs them side by side.
TEST_GROUP(RegressionLaunchFineNet){};
TEST(RegressionLaunchFineNet, RunsFiniteAndPlausible) { check("launch_fine_net_seed21.yaml"); }

TEST_GROUP(RegressionNanVines){};
TEST(RegressionNanVines, RunsFiniteAndPlausible) { check("nan_vines_seed7.yaml"); }

TEST_GROUP(RegressionNanDistance){};
TEST(RegressionNanDistance, RunsFiniteAndPlausible) { check("nan_distance_internal_error.yaml"); }

TEST_GROUP(RegressionR10303){};
TEST(RegressionR10303, RunsFiniteAndPlausible) { check("r10303.yaml"); }

TEST_GROUP(RegressionR10093){};
TEST(RegressionR10093, RunsFiniteAndPlausible) { check("r10093.yaml"); }

TEST_GROUP(RegressionR10153){};
TEST(RegressionR10153, RefusedVinesInsideTheStandingRobot) { check("r10153.yaml"); }

TEST_GROUP(RegressionStiffBungee){};
TEST(RegressionStiffBungee, RefusedNamingTheStiffness) { check("stiff_bungee_1e8.yaml"); }

TEST_GROUP(RegressionOddPeriod){};
TEST(RegressionOddPeriod, RefusedNamingTheDuty) { check("oddperiod.yaml"); }
