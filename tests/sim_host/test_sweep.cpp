// Sweeps (sim_runner/sweep.hpp, sim_cli/sweep_command.hpp): the range count
// against the count by hand, the grid's order, key-path edits against the
// scenario the same text reads as, sample determinism and uniformity, the
// errors, the shard rule, the per-trial fields against summary.json, and the
// progress output.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "json_reader.hpp"
#include "sim_cli/args.hpp"
#include "sim_cli/progress.hpp"
#include "sim_cli/run_command.hpp"
#include "sim_cli/sweep_command.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/sweep.hpp"

// CppUTest last: its leak detector redefines `new`.
#include <CppUTest/TestHarness.h>

using sim_runner::ScenarioError;
using sim_runner::Sweep;
using sim_cli::UsageError;

namespace {

const std::string kBase =
    "scenario:\n"
    "  controller: {strategy: ours}\n"
    "  sim: {duration: 2.0, seed: 7, course_length: 1.4}\n"
    "  obstacles:\n"
    "    - {type: bungee, x: 0.60, height: 0.203}\n"
    "    - {type: rope, x: 1.20, height: 0.15}\n";

Sweep sweep_of(const std::string& body) { return sim_runner::parse_sweep(kBase + body, "tests/s.yaml"); }

/// The error text of a sweep the reader refuses ("" if it reads).
std::string refusal(const std::string& text) {
  try {
    sim_runner::parse_sweep(text, "tests/s.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// yaml-cpp builds some tables on first use and keeps them: build them before
// any test, or the leak detector charges them to the first test that emits.
const bool kYamlWarm = !sim_runner::scenario_with_value("a: {b: \"0.5\"}\nc: [1]\n", "d.e", "x").empty();

}  // namespace

TEST_GROUP(SweepAxes){};

TEST(SweepAxes, RangeCountSurvivesRounding) {
  // 0.05 to 0.26 by 0.01: (26 - 5) + 1 = 22 values, counted in hundredths by hand.
  const std::vector<double> v = sim_runner::range_values(0.05, 0.26, 0.01, 1000);
  LONGS_EQUAL(22, v.size());
  DOUBLES_EQUAL(0.05, v.front(), 0.0);
  DOUBLES_EQUAL(0.26, v.back(), 0.0);  // the decimal 0.26 itself, not 0.26000000000000001
  DOUBLES_EQUAL(0.12, v[7], 0.0);      // 0.05 + 7 x 0.01 rounds to 0.12000000000000001 unrounded
  LONGS_EQUAL(11, sim_runner::range_values(0.0, 1.0, 0.1, 1000).size());  // 0.1 x 10 = 0.9999999999999999
  LONGS_EQUAL(5, sim_runner::range_values(1.0, 0.0, -0.25, 1000).size());
  LONGS_EQUAL(1, sim_runner::range_values(0.3, 0.3, 0.1, 1000).size());
  LONGS_EQUAL(3, sim_runner::range_values(0.0, 0.25, 0.1, 1000).size());  // 0, 0.1, 0.2: 'to' not reached
  CHECK_THROWS(std::invalid_argument, sim_runner::range_values(0.0, 1.0, 0.0, 1000));
  CHECK_THROWS(std::invalid_argument, sim_runner::range_values(0.0, 1.0, -0.1, 1000));
  CHECK_THROWS(std::invalid_argument, sim_runner::range_values(0.0, 1.0, 1e-6, 1000));
  // 6 steps of 1e-13 from 1.4 all print as 1.4 at 12 digits: one point 6 times, refused.
  CHECK_THROWS(std::invalid_argument, sim_runner::range_values(1.4, 1.4000000000005, 1e-13, 1000));
  // A step at the resolution is kept: 1.4, 1.40000000001, 1.40000000002 are three values.
  LONGS_EQUAL(3, sim_runner::range_values(1.4, 1.40000000002, 1e-11, 1000).size());
}

TEST(SweepAxes, GridOrderFirstAxisSlowest) {
  const Sweep s = sweep_of(
      "axes:\n"
      "  controller.strategy: [ours, default]\n"
      "  obstacles[0].height: {from: 0.1, to: 0.3, step: 0.1}\n");
  LONGS_EQUAL(6, s.points.size());
  LONGS_EQUAL(6, s.grid_points);
  const char* strategy[] = {"ours", "ours", "ours", "default", "default", "default"};
  const char* height[] = {"0.1", "0.2", "0.3", "0.1", "0.2", "0.3"};
  for (std::size_t p = 0; p < 6; ++p) {
    STRCMP_EQUAL(strategy[p], s.points[p].values[0].c_str());
    STRCMP_EQUAL(height[p], s.points[p].values[1].c_str());
  }
  STRCMP_EQUAL("controller.strategy = default, obstacles[0].height = 0.2", s.values_text(4).c_str());
}

TEST(SweepAxes, KeyPathEditsReachTheScenario) {
  const Sweep s = sweep_of(
      "seed: 11\n"
      "axes:\n"
      "  obstacles[1].height: [0.12, 0.25]\n"
      "  obstacles[0].stiffness: [300]\n"
      "  controller.strategy: [default]\n"
      "  gait.speed: [0.3]\n");  // the base has no gait section: it is created
  LONGS_EQUAL(2, s.points.size());
  for (std::size_t p = 0; p < 2; ++p) {
    const sim_runner::Scenario sc = s.scenario(p);
    // A second path to the same scenario: the base text with the values written in by hand.
    const std::string height = p == 0 ? "0.12" : "0.25";
    const sim_runner::Scenario by_hand = sim_runner::parse_scenario(
        "controller: {strategy: default}\n"
        "gait: {speed: 0.3}\n"
        "sim: {duration: 2.0, seed: 7, course_length: 1.4}\n"
        "obstacles:\n"
        "  - {type: bungee, x: 0.60, height: 0.203, stiffness: 300}\n"
        "  - {type: rope, x: 1.20, height: " + height + "}\n",
        "by_hand.yaml");
    LONGS_EQUAL(2, sc.obstacles.size());
    DOUBLES_EQUAL(*by_hand.obstacles[1].height_m, *sc.obstacles[1].height_m, 0.0);
    DOUBLES_EQUAL(p == 0 ? 0.12 : 0.25, *sc.obstacles[1].height_m, 0.0);
    DOUBLES_EQUAL(0.203, *sc.obstacles[0].height_m, 0.0);  // untouched
    DOUBLES_EQUAL(300.0, *sc.obstacles[0].stiffness_Npm, 0.0);
    CHECK(sc.controller.strategy == by_hand.controller.strategy);
    CHECK(sc.controller.strategy == untangle::SwingStrategy::kDefault);
    DOUBLES_EQUAL(by_hand.gait.speed_mps, sc.gait.speed_mps, 0.0);
    DOUBLES_EQUAL(by_hand.gait.period_s, sc.gait.period_s, 0.0);
    DOUBLES_EQUAL(by_hand.sim.duration_s, sc.sim.duration_s, 0.0);
    LONGS_EQUAL(7, sc.sim.seed);
    LONGS_EQUAL(11, s.points[p].base_seed);  // the sweep's seed wins over sim.seed
  }
  // Without a sweep seed, trials run from each point's own sim.seed (an axis may set it).
  const Sweep own = sweep_of("axes:\n  sim.seed: [40, 50]\n");
  LONGS_EQUAL(40, own.points[0].base_seed);
  LONGS_EQUAL(50, own.points[1].base_seed);
}

TEST(SweepAxes, EmittedPointKeepsQuotesAndFlowStyle) {
  // A quoted number stays quoted: the reader refuses it in a point as in a file.
  const std::string y = sim_runner::scenario_with_value("controller: {strategy: ours}\nname: \"0.5\"\n", "gait.speed", "0.4");
  CHECK(contains(y, "\"0.5\""));
  CHECK(contains(y, "{strategy: ours}"));
  CHECK(contains(y, "speed: 0.4"));
}

TEST(SweepAxes, SamplesAreSeededAndUniform) {
  const std::string body =
      "samples:\n"
      "  count: 2000\n"
      "  seed: 5\n"
      "  keys:\n"
      "    gait.speed: [0.2, 0.6]\n";
  const Sweep a = sweep_of(body);
  const Sweep b = sweep_of(body);
  LONGS_EQUAL(2000, a.points.size());
  double sum = 0.0;
  int low_quarter = 0;
  for (std::size_t p = 0; p < a.points.size(); ++p) {
    STRCMP_EQUAL(a.points[p].values[0].c_str(), b.points[p].values[0].c_str());
    const double v = std::stod(a.points[p].values[0]);
    CHECK(v >= 0.2 && v <= 0.6);
    DOUBLES_EQUAL(v, a.scenario(p).gait.speed_mps, 0.0);
    sum += v;
    low_quarter += v < 0.3 ? 1 : 0;
  }
  // Uniform on [0.2, 0.6]: mean 0.4 (sd of the mean 0.0026), a quarter below 0.3 (sd 0.0097).
  DOUBLES_EQUAL(0.4, sum / 2000.0, 0.012);
  DOUBLES_EQUAL(0.25, low_quarter / 2000.0, 0.04);
  STRCMP_EQUAL(a.identity.c_str(), b.identity.c_str());
  const Sweep c = sweep_of("samples:\n  count: 2000\n  seed: 6\n  keys:\n    gait.speed: [0.2, 0.6]\n");
  CHECK(a.points[0].values[0] != c.points[0].values[0]);
  CHECK(a.identity != c.identity);
}

TEST(SweepAxes, SamplesTimesGrid) {
  const Sweep s = sweep_of(
      "axes:\n  controller.strategy: [ours, default]\n"
      "samples:\n  count: 3\n  keys:\n    gait.speed: [0.2, 0.6]\n");
  LONGS_EQUAL(6, s.points.size());
  // Every strategy meets the same samples.
  for (std::size_t j = 0; j < 3; ++j) STRCMP_EQUAL(s.points[j].values[1].c_str(), s.points[3 + j].values[1].c_str());
  STRCMP_EQUAL("ours", s.points[2].values[0].c_str());
  STRCMP_EQUAL("default", s.points[3].values[0].c_str());
}

// Linked keys are one dimension: point i of it sets every linked key to its
// i-th value (three variants, not the 2 x 2 product), after the axes, before
// the samples; each reaches the point's scenario.
TEST(SweepAxes, LinkedKeysVaryTogether) {
  const Sweep s = sweep_of(
      "axes:\n  controller.strategy: [ours_plus]\n  obstacles[0].height: [0.1, 0.2]\n"
      "linked:\n  controller.plus_localise: [true, false, true]\n"
      "  controller.plus_held_load: [true, true, false]\n");
  LONGS_EQUAL(6, s.points.size());
  const char* localise[] = {"true", "false", "true"};
  const char* held[] = {"true", "true", "false"};
  for (std::size_t p = 0; p < 6; ++p) {
    STRCMP_EQUAL(p < 3 ? "0.1" : "0.2", s.points[p].values[1].c_str());
    STRCMP_EQUAL(localise[p % 3], s.points[p].values[2].c_str());
    STRCMP_EQUAL(held[p % 3], s.points[p].values[3].c_str());
    const uint8_t parts = s.scenario(p).controller.plus_parts;
    CHECK(((parts & untangle::kPlusLocalise) != 0) == (p % 3 != 1));
    CHECK(((parts & untangle::kPlusHeldLoad) != 0) == (p % 3 != 2));
  }
  CHECK(contains(refusal(kBase + "linked:\n  controller.strategy: [ours, default]\n  gait.speed: [0.3]\n"),
                 "tests/s.yaml:9: linked.gait.speed: 1 values where the first linked key has 2: every linked list must be as long"));
  CHECK(contains(refusal(kBase + "axes:\n  gait.speed: [0.3]\nlinked:\n  gait.speed: [0.4]\n"),
                 "linked.gait.speed: also an axis"));
  CHECK(contains(refusal(kBase + "linked:\n  gait.speed: {from: 0.1, to: 0.3, step: 0.1}\n"), "linked.gait.speed: expected a list"));
}

TEST(SweepAxes, IdentityFollowsTrialsAndSeed) {
  const std::string body = "axes:\n  gait.speed: [0.3, 0.4]\n";
  const Sweep a = sweep_of(body);
  const Sweep b = sim_runner::parse_sweep(kBase + body, "tests/s.yaml", {2, std::nullopt});
  const Sweep c = sim_runner::parse_sweep(kBase + body, "tests/s.yaml", {std::nullopt, 99});
  LONGS_EQUAL(16, a.identity.size());
  CHECK(a.identity != b.identity);
  CHECK(a.identity != c.identity);
  LONGS_EQUAL(4, b.jobs());
}

TEST_GROUP(SweepErrors){};

/// The error text of load_sweep(path) ("" if it reads).
std::string file_refusal(const std::string& path) {
  try {
    sim_runner::load_sweep(path);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepErrors, UnreadableFileSaysWhy) {
  // The OS's reason, not ":0:"; a directory is named as one, not "got nothing (null)".
  STRCMP_EQUAL("/no/such/sweep.yaml: cannot read the sweep file: No such file or directory",
               file_refusal("/no/such/sweep.yaml").c_str());
  STRCMP_EQUAL("/tmp: is a directory, not the sweep file (a YAML file)", file_refusal("/tmp").c_str());
}

TEST(SweepErrors, EachNamesWhatIsWrong) {
  const std::string axes = "axes:\n  gait.speed: [0.3]\n";
  CHECK(contains(refusal(kBase + axes + "trails: 3\n"), "tests/s.yaml:9: trails: unknown key; a sweep's keys:"));
  CHECK(contains(refusal(kBase + "axes:\n  obstacles[0].heigth: [0.1]\n"),
                 "tests/s.yaml:8: axes.obstacles[0].heigth: not a key of the scenario: obstacles[0].heigth: unknown key "
                 "(did you mean 'height'?)"));
  CHECK(contains(refusal(kBase + "axes:\n  controller.stratgy: [ours]\n"), "not a key of the scenario"));
  CHECK(contains(refusal(kBase + "axes:\n  obstacles[0].mesh: [0.3]\n"), "does not apply to a bungee obstacle"));
  CHECK(contains(refusal(kBase + "axes:\n  obstacles[5].height: [0.1]\n"), "has 2 entries (indices 0 to 1)"));
  CHECK(contains(refusal(kBase + "axes:\n  gait.speed: []\n"), "axes.gait.speed: an empty list"));
  CHECK(contains(refusal(kBase + "axes: {}\n"), "axes: no axes"));
  CHECK(contains(refusal(kBase), "a sweep needs axes, linked keys, samples, or some of them"));
  CHECK(contains(refusal(kBase + "axes:\n  gait.speed: [0.3, 0.3]\n"), "listed twice"));
  CHECK(contains(refusal(kBase + "axes:\n  gait.speed: {from: 0.4, to: 0.4000000000005, step: 1e-13}\n"),
                 "axes.gait.speed: the step 1e-13 is below the values' resolution (12 significant digits): 0.4 would be "
                 "given twice"));
  CHECK(contains(refusal(kBase + "axes:\n  gait.speed: {from: 0.1, to: 0.5}\n"), "missing step"));
  CHECK(contains(refusal(kBase + "axes:\n  a.b: x\n"), "expected a list of values or a range"));
  CHECK(contains(refusal(kBase + "axes:\n  controller..x: [1]\n"), "not a key path"));
  CHECK(contains(refusal(kBase + "axes:\n  controller.strategy.name: [1]\n"), "is not a mapping in the base scenario"));
  CHECK(contains(refusal(kBase + "axes:\n  obstacles: [1]\n"), "is a list in the base scenario, not a value"));
  CHECK(contains(refusal("axes:\n  gait.speed: [0.3]\n"), "scenario: missing"));
  CHECK(contains(refusal("scenario: no/such/file.yaml\naxes:\n  gait.speed: [0.3]\n"), "tests/s.yaml:1: scenario: tests/no/such/file.yaml: cannot open the scenario file"));
  // Too many points: 1000 x 1000 (the cap is stated).
  CHECK(contains(refusal(kBase + "axes:\n  gait.speed: {from: 0.01, to: 1.0, step: 0.001}\n  sim.duration: {from: 1, to: 100.9, step: 0.1}\n"),
                 "the grid has more than 100000 points"));
  CHECK(contains(refusal(kBase + "trials: 200\naxes:\n  gait.speed: {from: 0.01, to: 1.0, step: 0.001}\n"),
                 "trials in one sweep"));
  // A point the reader refuses: named with its values, the reader's own rule after them.
  const std::string point = refusal(kBase + "axes:\n  controller.strategy: [ours, default]\n  obstacles[0].height: [0.1, 1.5]\n");
  CHECK(contains(point, "tests/s.yaml: point 1 (controller.strategy = ours, obstacles[0].height = 1.5): obstacles[0].height: "
                        "1.5 m is too large: a height must be in [0.005, 1] m"));
  // The base must read on its own (a quoted number is refused there as in a file).
  CHECK(contains(refusal("scenario:\n  gait: {speed: \"0.5\"}\naxes:\n  sim.duration: [1]\n"),
                 "scenario: gait.speed: expected a number"));
}

TEST_GROUP(SweepShards){};

TEST(SweepShards, EveryJobInExactlyOneShard) {
  for (uint64_t n = 1; n <= 5; ++n) {
    std::vector<int> owners(23, 0);
    for (uint64_t k = 1; k <= n; ++k)
      for (std::size_t i = 0; i < owners.size(); ++i) owners[i] += sim_cli::job_in_shard(i, {k, n}) ? 1 : 0;
    for (int o : owners) LONGS_EQUAL(1, o);
  }
  CHECK(sim_cli::job_in_shard(0, {1, 4}));
  CHECK(sim_cli::job_in_shard(5, {2, 4}));  // 5 mod 4 + 1
  const sim_cli::ShardSpec s = sim_cli::parse_shard("3/4");
  LONGS_EQUAL(3, s.index);
  LONGS_EQUAL(4, s.count);
  CHECK_THROWS(UsageError, sim_cli::parse_shard("5/4"));
  CHECK_THROWS(UsageError, sim_cli::parse_shard("0/4"));
  CHECK_THROWS(UsageError, sim_cli::parse_shard("2"));
  CHECK_THROWS(UsageError, sim_cli::parse_shard("a/4"));
}

TEST_GROUP(TrialFields){};

TEST(TrialFields, AreSummaryJsonsPerTrialScalars) {
  sim_runner::TrialMetrics m;
  m.trial = 2;
  m.seed = 9;
  m.outcome = "stall";
  m.obstacles_cleared = 1;
  m.obstacles_total = 3;
  m.distance_m = 1.25;
  m.duration_s = 4.5;
  m.P_f_W = 61.5;
  m.retractions = 4;
  m.detection_latency_s = 0.125;
  sim_runner::Scenario s;
  s.name = "x";
  const sim_cli_test::JsonValue doc = sim_cli_test::parse_json(sim_cli::summary_json(s, 9, {m}));
  const sim_cli_test::JsonValue& trial = doc.at("per_trial").items.at(0);
  const std::vector<sim_cli::TrialField> fields = sim_cli::trial_fields(m);
  LONGS_EQUAL(18, fields.size());
  for (const sim_cli::TrialField& f : fields) CHECK_TEXT(trial.has(f.key), f.key);
  DOUBLES_EQUAL(1.25, trial.at("distance_m").number, 0.0);
  CHECK(trial.at("P_o_W").type == sim_cli_test::JsonValue::Type::kNull);
  // A sim_fault trial: no figure, no success, the obstacle count kept.
  m.outcome = "sim_fault";
  m.success = true;
  for (const sim_cli::TrialField& f : sim_cli::trial_fields(m)) {
    const std::string key = f.key;
    if (key == "outcome" || key == "obstacles_total" || key == "success") continue;
    CHECK_TEXT(std::holds_alternative<std::monostate>(f.value), f.key);
  }
  CHECK(std::get<bool>(sim_cli::trial_fields(m)[1].value) == false);
}

TEST_GROUP(Progress){};

namespace {

/// Lines written by a plain Progress of `total` advanced one by one, `step_s` apart.
std::vector<std::string> plain_lines(uint64_t total, double step_s) {
  std::ostringstream err;
  double t = 0.0;
  {
    sim_cli::Progress p(err, "job", total, false, [&t] { return t; });
    for (uint64_t i = 0; i < total; ++i) {
      t += step_s;
      p.advance();
    }
  }
  std::vector<std::string> lines;
  std::istringstream in(err.str());
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

}  // namespace

TEST(Progress, PlainLinesEveryTenthNotEveryUnit) {
  const std::vector<std::string> lines = plain_lines(100000, 1e-5);
  LONGS_EQUAL(10, lines.size());  // 10 %, ..., 90 %, then the closing line
  STRCMP_EQUAL("job: 10000/100000 (10 %), 100000/s, 00:01 left", lines[0].c_str());
  STRCMP_EQUAL("job: 100000/100000 done in 00:01 (100000/s)", lines.back().c_str());
}

TEST(Progress, PlainLinesEvery30sOfSlowWork) {
  // 20 units of 10 s: the tenths (every 2 units, 20 s) come first; 30 s never passes without one.
  LONGS_EQUAL(10, plain_lines(20, 10.0).size());
  // 5 units of 40 s: every unit is past 30 s and a fifth of the work.
  const std::vector<std::string> lines = plain_lines(5, 40.0);
  LONGS_EQUAL(5, lines.size());
  STRCMP_EQUAL("job: 1/5 (20 %), 0.025/s, 02:40 left", lines[0].c_str());
}

TEST(Progress, TerminalRedrawsInPlace) {
  std::ostringstream err;
  double t = 0.0;
  {
    sim_cli::Progress p(err, "job", 1000, true, [&t] { return t; });
    for (int i = 0; i < 1000; ++i) {
      t += 0.001;  // 1 s in all: about 5 redraws at 0.2 s
      p.advance();
    }
  }
  const std::string text = err.str();
  int redraws = 0;
  for (char c : text) redraws += c == '\r' ? 1 : 0;
  CHECK(redraws >= 5 && redraws <= 8);
  LONGS_EQUAL(1, static_cast<long>(std::count(text.begin(), text.end(), '\n')));
  CHECK(contains(text, "job [########################] 1000/1000"));
  // The closing bar says how long it took, not "00:00 left".
  CHECK(contains(text, "done in 00:01"));
  CHECK(!contains(text.substr(text.rfind('\r')), "left"));
  STRCMP_EQUAL("job [############............] 500/1000  1000/s  00:01 left    ",
               sim_cli::Progress::bar_text("job", 500, 1000, 0.5).c_str());
}
