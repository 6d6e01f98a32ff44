// Property test of the closed-loop simulator: random scenarios over the whole
// scenario schema (sim_runner/random_scenario.hpp), each read by the real
// reader and run for one trial. Whatever the scenario, a trial must end
// without a sim_fault, with every figure finite and plausible for the
// commanded gait (trial_violations: body speeds within 1.5 x |speed| +
// 0.15 m/s, no more progress than that speed walks in the time + 5 cm, a
// success only past the course), and the generator must only write scenarios
// the reader accepts.
//
// 1000 scenarios (seeds 1..1000) of 1-4 simulated seconds; ten groups of 100
// so CTest can run them side by side. Measured on one core: ~24 s for all ten
// (1,400 simulated seconds, while ~45 % of the trials still end early in a
// fall); with every trial running to its end about twice that, and each group
// (100 scenarios) a few seconds. A failure prints the seed, the broken rules
// and the whole YAML: save it as random_<seed>.yaml and rerun it with
// `sim_host run random_<seed>.yaml` (trial 0 uses sim.seed, as here).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <sstream>

#include "sim_cli/cli.hpp"
#include "sim_cli/soak_command.hpp"
#include "sim_runner/random_scenario.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"
#include "sim_runner/trial.hpp"

#include <CppUTest/TestHarness.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>

namespace {

using sim_runner::RandomScenario;
using sim_runner::Scenario;

constexpr uint64_t kFirstSeed = 1;
constexpr int kScenariosPerGroup = 100;
/// FNV-1a of the text of seeds 1..100 (TextIsPinned). It changes with the
/// table of ours_plus parts (a drawn key for each but body_hold): last with
/// localise and held_load.
constexpr const char* kPinnedChecksum = "944d7cd46682080a";

/// Runs seeds [first, first + count) and returns one report per failing scenario.
std::vector<std::string> run_seeds(uint64_t first, int count) {
  std::vector<std::string> reports;
  const auto start = std::chrono::steady_clock::now();
  double simulated_s = 0.0;
  std::map<std::string, int> outcomes;
  for (int i = 0; i < count; ++i) {
    const uint64_t seed = first + static_cast<uint64_t>(i);
    const RandomScenario r = sim_runner::random_scenario(seed);
    std::vector<std::string> broken;
    std::string figures;
    try {
      const Scenario s = sim_runner::parse_random_scenario(r);
      const sim_runner::TrialMetrics m = sim_runner::run_trial(s, 0, s.sim.seed, nullptr);
      simulated_s += m.duration_s;
      ++outcomes[m.outcome];
      broken = sim_runner::trial_violations(s, m);
      figures = sim_runner::trial_figures(m);
    } catch (const sim_runner::ScenarioError& e) {
      broken.push_back(std::string("refused by the reader (a generator bug, or a wrong reader): ") + e.what());
      ++outcomes["refused"];
    } catch (const std::exception& e) {
      broken.push_back(std::string("exception from the runner: ") + e.what());
      ++outcomes["exception"];
    }
    if (broken.empty()) continue;
    std::string report = "---- random scenario seed " + std::to_string(seed) + " (" + r.name + ".yaml)\n";
    for (const std::string& b : broken) report += "  broken: " + b + "\n";
    if (!figures.empty()) report += "  figures: " + figures + "\n";
    report += "  rerun: save the YAML below as " + r.name + ".yaml; sim_host run " + r.name + ".yaml\n" + r.yaml;
    reports.push_back(report);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string tally;
  for (const auto& o : outcomes) tally += " " + o.first + " " + std::to_string(o.second);
  std::fprintf(stderr, "\nproperty seeds %llu..%llu: %d scenarios, %.1f simulated s in %.1f s wall;%s; %zu failing\n",
               static_cast<unsigned long long>(first), static_cast<unsigned long long>(first + static_cast<uint64_t>(count) - 1),
               count, simulated_s, wall_s, tally.c_str(), reports.size());
  return reports;
}

void check_seeds(uint64_t first, int count) {
  const std::vector<std::string> reports = run_seeds(first, count);
  for (const std::string& r : reports) std::fprintf(stderr, "%s\n", r.c_str());
  if (!reports.empty())
    FAIL((std::to_string(reports.size()) + " of " + std::to_string(count) +
          " random scenarios broke a rule (seeds and YAML above)").c_str());
}

}  // namespace

// ---- the simulator's properties: 10 groups of 100 scenarios (seeds 1..1000)

#define PROPERTY_GROUP(name, index)                                                    \
  TEST_GROUP(name){};                                                                  \
  TEST(name, HundredRandomScenarios) {                                                 \
    check_seeds(kFirstSeed + (index) * kScenariosPerGroup, kScenariosPerGroup);        \
  }

PROPERTY_GROUP(RandomScenarioProperty0, 0)
PROPERTY_GROUP(RandomScenarioProperty1, 1)
PROPERTY_GROUP(RandomScenarioProperty2, 2)
PROPERTY_GROUP(RandomScenarioProperty3, 3)
PROPERTY_GROUP(RandomScenarioProperty4, 4)
PROPERTY_GROUP(RandomScenarioProperty5, 5)
PROPERTY_GROUP(RandomScenarioProperty6, 6)
PROPERTY_GROUP(RandomScenarioProperty7, 7)
PROPERTY_GROUP(RandomScenarioProperty8, 8)
PROPERTY_GROUP(RandomScenarioProperty9, 9)

// ---- the generator itself

TEST_GROUP(RandomScenarioGenerator){};

// Same seed, same text; neighbouring seeds differ.
TEST(RandomScenarioGenerator, IsDeterministic) {
  for (uint64_t seed : {0ull, 1ull, 2ull, 12345ull, 0xFFFFFFFFFFFFFFFFull}) {
    STRCMP_EQUAL(sim_runner::random_scenario(seed).yaml.c_str(), sim_runner::random_scenario(seed).yaml.c_str());
    CHECK_TRUE(sim_runner::random_scenario(seed).yaml != sim_runner::random_scenario(seed + 1).yaml);
  }
}

// The text does not depend on the host: integer draws (splitmix64) and
// decimals built from integers. A checksum of the first 100 scenarios pins it
// (FNV-1a of the concatenated text; it changes only when the generator does).
TEST(RandomScenarioGenerator, TextIsPinned) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (uint64_t seed = 1; seed <= 100; ++seed)
    for (unsigned char c : sim_runner::random_scenario(seed).yaml) h = (h ^ c) * 0x100000001b3ull;
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  STRCMP_EQUAL(kPinnedChecksum, buf);
}

// Every scenario the generator writes is one the reader (and check_runnable)
// accepts, and over 3000 seeds every key of the schema, every strategy, every
// obstacle type, both boards, both directions and 0 to 6 obstacles appear.
TEST(RandomScenarioGenerator, AcceptedAndCoversTheSchema) {
  std::set<std::string> keys;
  std::set<std::string> strategies;
  std::set<int> obstacle_counts;
  std::set<int> types;
  bool backward = false, q20 = false, overlap = false;
  std::vector<std::string> refused;
  for (uint64_t seed = 1000; seed < 4000; ++seed) {
    const RandomScenario r = sim_runner::random_scenario(seed);
    try {
      const Scenario s = sim_runner::parse_scenario(r.yaml, r.name + ".yaml");
      sim_runner::check_runnable(s);
      for (const auto& k : s.key_lines) {
        std::string path = k.first;
        // obstacles[3].height -> obstacles[].height
        const size_t open = path.find('[');
        if (open != std::string::npos) path.erase(open + 1, path.find(']') - open - 1);
        keys.insert(path);
      }
      strategies.insert(sim_runner::strategy_name(s.controller.strategy));
      obstacle_counts.insert(static_cast<int>(s.obstacles.size()));
      for (size_t i = 0; i < s.obstacles.size(); ++i) {
        types.insert(static_cast<int>(s.obstacles[i].type));
        for (size_t j = 0; j < i; ++j)
          if (std::fabs(s.obstacles[i].x_m - s.obstacles[j].x_m) < 0.05) overlap = true;
      }
      backward = backward || s.gait.speed_mps < 0.0;
      q20 = q20 || s.controller.fixed_point_board;
    } catch (const sim_runner::ScenarioError& e) {
      if (refused.size() < 10) refused.push_back("seed " + std::to_string(seed) + ": " + e.what() + "\n" + r.yaml);
    }
  }
  for (const std::string& r : refused) std::fprintf(stderr, "refused: %s\n", r.c_str());
  CHECK_TRUE_TEXT(refused.empty(), "the generator wrote scenarios the reader refuses (above)");
  const char* const expected[] = {
      "robot", "controller", "controller.strategy", "controller.retract_vel", "controller.tau_push",
      "controller.tau_contact_start", "controller.tau_contact_end", "controller.min_switch", "controller.t_down",
      "controller.t_up", "controller.observer_gain", "controller.reset_window", "controller.entrapped_after",
      "controller.free_on_knee_only", "controller.board", "controller.level3", "controller.level3_clearance",
      "controller.level3_speed_factor", "gait", "gait.period", "gait.duty", "gait.speed", "gait.body_height",
      "gait.ground_clearance", "sensors", "sensors.encoder_bits", "sensors.current_noise", "sim", "sim.duration",
      "sim.seed", "sim.course_length", "obstacles", "obstacles[].type", "obstacles[].x", "obstacles[].height",
      "obstacles[].length", "obstacles[].depth", "obstacles[].density", "obstacles[].mesh", "obstacles[].slack",
      "obstacles[].break_force", "obstacles[].stiffness", "obstacles[].force_scale", "controller.plus_free_by_load",
      "controller.plus_retract_again"};
  for (const char* k : expected) CHECK_TRUE_TEXT(keys.count(k) == 1, (std::string("never generated: ") + k).c_str());
  LONGS_EQUAL(6, strategies.size());
  LONGS_EQUAL(7, types.size());
  for (int n = 0; n <= 6; ++n) CHECK_TRUE_TEXT(obstacle_counts.count(n) == 1, ("never " + std::to_string(n) + " obstacles").c_str());
  CHECK_TRUE(backward);
  CHECK_TRUE(q20);
  CHECK_TRUE(overlap);
}

// `sim_host soak`: the same counts and findings on one worker as on three.
TEST(RandomScenarioGenerator, SoakResultsDoNotDependOnWorkers) {
  // The workers allocate at once: the leak detector's thread-safe overloads.
  struct ThreadSafeLeakDetector {
    ThreadSafeLeakDetector() { MemoryLeakWarningPlugin::turnOnThreadSafeNewDeleteOverloads(); }
    ~ThreadSafeLeakDetector() { MemoryLeakWarningPlugin::turnOnDefaultNotThreadSafeNewDeleteOverloads(); }
  } guard;
  sim_cli::SoakOptions o;
  o.count = 12;
  o.first_seed = 500;
  o.min_duration_s = 0.5;
  o.max_duration_s = 1.0;
  o.jobs = 1;
  const sim_cli::SoakResult one = sim_cli::run_soak_scenarios(o);
  o.jobs = 3;
  const sim_cli::SoakResult three = sim_cli::run_soak_scenarios(o);
  STRCMP_EQUAL(sim_cli::soak_report(o, one).c_str(), sim_cli::soak_report(o, three).c_str());
  LONGS_EQUAL(one.findings.size(), three.findings.size());
  for (size_t i = 0; i < one.findings.size(); ++i) {
    CHECK_EQUAL(one.findings[i].seed, three.findings[i].seed);
    STRCMP_EQUAL(one.findings[i].yaml.c_str(), three.findings[i].yaml.c_str());
  }
  LONGS_EQUAL(12, one.scenarios);
  LONGS_EQUAL(12, one.trials + one.refused);
}

// `sim_host soak` on a bad command line: one line naming the option, exit 2.
TEST(RandomScenarioGenerator, SoakRefusesABadCommandLine) {
  const std::vector<std::vector<std::string>> bad = {{"soak", "--count", "0"},       {"soak", "--count", "x"},
                                                     {"soak", "-j", "0"},            {"soak", "--duration", "4,1"},
                                                     {"soak", "--duration", "0.01,1"}, {"soak", "extra"},
                                                     {"soak", "--bogus", "1"}};
  for (const auto& args : bad) {
    std::ostringstream out, err;
    LONGS_EQUAL(2, sim_cli::run_cli(args, out, err));
    CHECK_TRUE(err.str().rfind("sim_host soak: ", 0) == 0);
    CHECK_TRUE(out.str().empty());
  }
  std::ostringstream out, err;
  LONGS_EQUAL(0, sim_cli::run_cli({"soak", "--help"}, out, err));
  CHECK_TRUE(out.str().find("usage: sim_host soak") != std::string::npos);
}

// The speed rules' exemption is narrow: only a net or vines whose strands span
// the standing robot (Spirit-40: +-0.281 m of its start), not one ahead, nor a
// cord; and it lifts the speed and progress rules only.
TEST(RandomScenarioGenerator, FieldUnderTheStandingRobotIsOnlyANetOrVinesOverIt) {
  auto field_under = [](const std::string& obstacles) {
    return sim_runner::field_under_standing_robot(
        sim_runner::parse_scenario("obstacles:\n" + obstacles, "field.yaml"));
  };
  CHECK_TRUE(field_under("  - {type: net, x: -0.485, length: 0.686}\n"));   // [-0.485, 0.201]
  CHECK_TRUE(field_under("  - {type: vines, x: -2.0, length: 20}\n"));
  CHECK_FALSE(field_under("  - {type: net, x: 0.35, length: 1.0}\n"));     // ahead
  CHECK_FALSE(field_under("  - {type: net, x: -1.5, length: 1.0}\n"));     // behind: [-1.5, -0.5]
  CHECK_FALSE(field_under("  - {type: bungee, x: 0.1, height: 0.5}\n"));   // a cord is not a field
  DOUBLES_EQUAL(0.2263 + 0.055, sim_runner::standing_reach_m(sim_runner::parse_scenario("", "reach.yaml")), 1e-12);
  const sim_runner::Scenario s = sim_runner::parse_scenario(
      "sim: {course_length: 3.0}\nobstacles:\n  - {type: net, x: -0.485, length: 0.686}\n", "field.yaml");
  sim_runner::TrialMetrics m;
  m.outcome = "success";
  m.success = true;
  m.distance_m = 2.0;  // short of the 3 m course
  m.duration_s = 1.0;
  m.v_f_mps = 5.0;  // far above any speed rule: not reported here
  const std::vector<std::string> v = sim_runner::trial_violations(s, m);
  LONGS_EQUAL(1, v.size());
  STRCMP_CONTAINS("success with distance 2 m short of the course", v[0].c_str());
}
