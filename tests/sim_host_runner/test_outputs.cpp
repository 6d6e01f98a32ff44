// `sim_host run` end to end, in-process: the same scenario and seed give the
// same bytes; trials differ by seed; a refused run writes nothing; files are
// renamed into place (no temporaries left behind).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <cmath>
#include <limits>

#include <unistd.h>

#include "../sim_host/json_reader.hpp"
#include "firmware/replay.hpp"
#include "sim_cli/args.hpp"
#include "sim_cli/cli.hpp"
#include "sim_cli/run_command.hpp"
#include "sim_runner/atomic_file.hpp"
#include "sim_runner/scenario.hpp"

#include <CppUTest/TestHarness.h>

namespace fs = std::filesystem;

namespace {

// A short free walk: 0.3 m of course, reached in about a second.
const char* kShortWalk =
    "robot: spirit40\n"
    "controller: {strategy: default}\n"
    "gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}\n"
    "sensors: {encoder_bits: 16, current_noise: 0.05}\n"
    "sim: {duration: 3.0, seed: 11, course_length: 0.3}\n"
    "obstacles: []\n";

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct RunResult {
  int status;
  std::string out;
  std::string err;
};

RunResult run_sim_host(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = sim_cli::run_cli(args, out, err);
  return {status, out.str(), err.str()};
}

}  // namespace

TEST_GROUP(RunOutputs) {
  fs::path work;
  void setup() override {
    char name[] = "/tmp/sim_runner_test_XXXXXX";
    const char* made = mkdtemp(name);
    CHECK(made != nullptr);
    work = made;
  }
  void teardown() override { fs::remove_all(work); }
  fs::path write_scenario(const std::string& name, const std::string& text) {
    const fs::path p = work / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

TEST(RunOutputs, SameScenarioAndSeedGiveIdenticalBytes) {
  const fs::path scenario = write_scenario("walk.yaml", kShortWalk);
  const fs::path a = work / "a";
  const fs::path b = work / "b";
  const RunResult ra = run_sim_host({"run", scenario.string(), "--out", a.string(), "--trials", "2"});
  const RunResult rb = run_sim_host({"run", scenario.string(), "--out", b.string(), "--trials", "2"});
  LONGS_EQUAL(0, ra.status);
  LONGS_EQUAL(0, rb.status);
  // stderr holds only the progress over the trials, ending in its closing line.
  std::istringstream progress(ra.err);
  std::string line, last;
  for (; std::getline(progress, line); last = line) STRCMP_CONTAINS("run walk: ", line.c_str());
  STRCMP_CONTAINS("run walk: 2/2 done in ", last.c_str());
  // Each CSV with its geometry sidecar (sim_cli/trial_files.hpp).
  const std::vector<std::string> expected = {"summary.json", "trial_0.csv", "trial_0.geometry.json", "trial_1.csv",
                                             "trial_1.geometry.json"};
  CHECK(names_in(a) == expected);  // and no temporaries left
  for (const std::string& f : expected) CHECK(read_bytes(a / f) == read_bytes(b / f));
  // Trials differ by seed (11 and 12): noise and the initial phase.
  CHECK(read_bytes(a / "trial_0.csv") != read_bytes(a / "trial_1.csv"));
  const std::string summary = read_bytes(a / "summary.json");
  STRCMP_CONTAINS("\"base_seed\": 11", summary.c_str());
  STRCMP_CONTAINS("\"seed\": 12", summary.c_str());
  STRCMP_CONTAINS("\"outcome\": \"success\"", summary.c_str());
  STRCMP_CONTAINS("\"P_f_W\":", summary.c_str());
  STRCMP_CONTAINS("\"detection_latency_s\": null", summary.c_str());
  // The table names the trials; the stdout of two runs differs only in the directory.
  STRCMP_CONTAINS("success", ra.out.c_str());
  const std::string csv = read_bytes(a / "trial_0.csv");
  CHECK(csv.rfind("time_s,FL_q_hip,FL_q_knee,FL_qd_hip", 0) == 0);
}

TEST(RunOutputs, SeedOptionOverridesTheFileAndLogNoneWritesNoCsv) {
  const fs::path scenario = write_scenario("walk.yaml", kShortWalk);
  const fs::path a = work / "a";
  const RunResult r = run_sim_host({"run", scenario.string(), "--out", a.string(), "--seed", "40", "--log", "none"});
  LONGS_EQUAL(0, r.status);
  CHECK(names_in(a) == std::vector<std::string>{"summary.json"});
  STRCMP_CONTAINS("\"base_seed\": 40", read_bytes(a / "summary.json").c_str());
}

TEST(RunOutputs, RefusedScenarioWritesNothing) {
  const fs::path scenario = write_scenario("bad.yaml", "controller: {strategy: default}\ngait:\n  perod: 0.54\n");
  const fs::path out = work / "out";
  const RunResult r = run_sim_host({"run", scenario.string(), "--out", out.string()});
  LONGS_EQUAL(2, r.status);
  STRCMP_CONTAINS("bad.yaml:3: gait.perod: unknown key", r.err.c_str());
  STRCMP_EQUAL("", r.out.c_str());
  CHECK(!fs::exists(out));
}

// Every strategy runs: a short free walk with each finishes and writes its summary.
TEST(RunOutputs, EveryStrategyRuns) {
  for (int k = 0; k < untangle::kSwingStrategyCount; ++k) {
    const std::string name = sim_runner::strategy_name(static_cast<sim_runner::Strategy>(k));
    std::string text = kShortWalk;
    const std::string key = "strategy: default";
    text.replace(text.find(key), key.size(), std::string("strategy: ") + name);
    const fs::path scenario = write_scenario("s.yaml", text);
    const fs::path out = work / (std::string("out_") + name);
    const RunResult r = run_sim_host({"run", scenario.string(), "--out", out.string(), "--log", "none"});
    LONGS_EQUAL(0, r.status);
    CHECK(fs::exists(out / "summary.json"));
  }
}

// --record writes one replay file per trial: a valid header (the format's own
// decoder accepts it) with one record per board tick, and the same bytes on a
// second run.
TEST(RunOutputs, RecordWritesADecodableDeterministicReplay) {
  const fs::path scenario = write_scenario("walk.yaml", kShortWalk);
  std::string first;
  for (const char* name : {"out_a", "out_b"}) {
    const fs::path out = work / name;
    const RunResult r = run_sim_host({"run", scenario.string(), "--record", "--log", "none", "--out", out.string()});
    LONGS_EQUAL(0, r.status);
    const std::string bytes = read_bytes(out / "trial_0.replay");
    CHECK(bytes.size() > 1000);
    CHECK(!fs::exists(out / "trial_0.replay.partial"));
    untangle::replay::ReplayHeader h;
    std::size_t consumed = 0;
    CHECK(untangle::replay::decode_header(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), h, consumed) ==
          untangle::replay::ReplayStatus::kOk);
    LONGS_EQUAL(4, h.legs);
    LONGS_EQUAL(2, h.dof);
    CHECK(h.tick_count > 500);  // the short walk runs about a second of 1 kHz ticks
    if (first.empty()) {
      first = bytes;
    } else {
      CHECK(bytes == first);
    }
  }
}

TEST(RunOutputs, BadCommandLines) {
  const fs::path scenario = write_scenario("walk.yaml", kShortWalk);
  LONGS_EQUAL(2, run_sim_host({"run"}).status);
  STRCMP_CONTAINS("--trials: \"two\" is not a whole number", run_sim_host({"run", scenario.string(), "--trials", "two"}).err.c_str());
  STRCMP_CONTAINS("--trials: 0 is out of range", run_sim_host({"run", scenario.string(), "--trials", "0"}).err.c_str());
  STRCMP_CONTAINS("--log: \"json\" is not csv or none", run_sim_host({"run", scenario.string(), "--log", "json"}).err.c_str());
  STRCMP_CONTAINS("--seed: \"-1\" is not a whole number", run_sim_host({"run", scenario.string(), "--seed", "-1"}).err.c_str());
  const RunResult help = run_sim_host({"run", "--help"});
  LONGS_EQUAL(0, help.status);
  STRCMP_CONTAINS("usage: sim_host run SCENARIO.yaml", help.out.c_str());
}

TEST(RunOutputs, AtomicFileLeavesNothingWithoutCommit) {
  const fs::path target = work / "f.txt";
  {
    sim_runner::AtomicFile f(target.string());
    f.write("half");
    CHECK(fs::exists(f.temp_path()));
  }
  CHECK(names_in(work).empty());
  sim_runner::write_file_atomically(target.string(), "whole");
  STRCMP_EQUAL("whole", read_bytes(target).c_str());
  CHECK(names_in(work) == std::vector<std::string>{"f.txt"});
}

// ---- the output directory: one whole run, or the previous one

TEST(RunOutputs, AShorterRerunLeavesNoStaleFilesAndNoTemporaries) {
  const fs::path scenario = write_scenario("walk.yaml", kShortWalk);
  const fs::path out = work / "out";
  LONGS_EQUAL(0, run_sim_host({"run", scenario.string(), "--out", out.string(), "--trials", "3"}).status);
  CHECK(names_in(out) == (std::vector<std::string>{"summary.json", "trial_0.csv", "trial_0.geometry.json", "trial_1.csv",
                                                   "trial_1.geometry.json", "trial_2.csv", "trial_2.geometry.json"}));
  const RunResult r = run_sim_host({"run", scenario.string(), "--out", out.string(), "--seed", "40"});
  LONGS_EQUAL(0, r.status);
  CHECK(names_in(out) == (std::vector<std::string>{"summary.json", "trial_0.csv", "trial_0.geometry.json"}));
  STRCMP_CONTAINS("\"base_seed\": 40", read_bytes(out / "summary.json").c_str());
  CHECK(names_in(work) == (std::vector<std::string>{"out", "walk.yaml"}));  // no hidden sibling left
}

TEST(RunOutputs, AStagedDirectoryAbandonedMidwayLeavesThePreviousOneIntact) {
  const fs::path out = work / "out";
  fs::create_directory(out);
  std::ofstream(out / "summary.json") << "old";
  std::ofstream(out / "trial_0.csv") << "old";
  {
    sim_cli::StagedDirectory staged(out.string());
    CHECK(staged.path().parent_path() == out.parent_path());  // beside it: the rename stays on one file system
    std::ofstream(staged.path() / "trial_0.csv") << "new";
    std::ofstream(staged.path() / "trial_1.csv") << "new";
    // ... and the run fails here: no commit.
  }
  CHECK(names_in(out) == (std::vector<std::string>{"summary.json", "trial_0.csv"}));
  STRCMP_EQUAL("old", read_bytes(out / "trial_0.csv").c_str());
  CHECK(names_in(work) == std::vector<std::string>{"out"});
  {
    sim_cli::StagedDirectory staged(out.string());
    std::ofstream(staged.path() / "summary.json") << "new";
    staged.commit();
  }
  CHECK(names_in(out) == std::vector<std::string>{"summary.json"});
  STRCMP_EQUAL("new", read_bytes(out / "summary.json").c_str());
  CHECK(names_in(work) == std::vector<std::string>{"out"});
  // Absent before: absent after an abandoned run.
  { sim_cli::StagedDirectory staged((work / "fresh").string()); }
  CHECK(!fs::exists(work / "fresh"));
}

TEST(RunOutputs, ADirectoryHoldingOtherFilesIsNotReplaced) {
  const fs::path scenario = write_scenario("walk.yaml", kShortWalk);
  const fs::path out = work / "mine";
  fs::create_directory(out);
  std::ofstream(out / "notes.txt") << "keep";
  const RunResult r = run_sim_host({"run", scenario.string(), "--out", out.string()});
  LONGS_EQUAL(2, r.status);
  STRCMP_CONTAINS("holds \"notes.txt\", which is not an output of sim_host run", r.err.c_str());
  STRCMP_EQUAL("keep", read_bytes(out / "notes.txt").c_str());
  // Nor the directory the user stands in.
  const fs::path here = fs::current_path();
  fs::current_path(work);
  const RunResult dot = run_sim_host({"run", scenario.string(), "--out", "."});
  fs::current_path(here);
  LONGS_EQUAL(2, dot.status);
  STRCMP_CONTAINS(".: is the current directory or holds it", dot.err.c_str());
}

TEST(RunOutputs, AnUnwritableOutIsAClearErrorWithStatus2) {
  const fs::path scenario = write_scenario("walk.yaml", kShortWalk);
  std::ofstream(work / "afile") << "x";
  const RunResult r = run_sim_host({"run", scenario.string(), "--out", (work / "afile" / "out").string()});
  LONGS_EQUAL(2, r.status);
  STRCMP_CONTAINS("afile: cannot create the directory for --out", r.err.c_str());
  STRCMP_CONTAINS(": Not a directory\n", r.err.c_str());
  CHECK(r.err.find("internal error") == std::string::npos);
  LONGS_EQUAL(1, static_cast<long>(std::count(r.err.begin(), r.err.end(), '\n')));
  const RunResult f = run_sim_host({"run", scenario.string(), "--out", (work / "afile").string()});
  LONGS_EQUAL(2, f.status);
  STRCMP_CONTAINS("afile: exists and is not a directory", f.err.c_str());
  if (::geteuid() != 0) {  // root writes anywhere
    fs::create_directory(work / "ro");
    fs::permissions(work / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    const RunResult ro = run_sim_host({"run", scenario.string(), "--out", (work / "ro" / "out").string()});
    fs::permissions(work / "ro", fs::perms::owner_all);
    LONGS_EQUAL(2, ro.status);
    STRCMP_CONTAINS("Permission denied", ro.err.c_str());
  }
  STRCMP_EQUAL("", r.out.c_str());
}

TEST(RunOutputs, ADirectoryGivenAsTheScenarioIsRefused) {
  const RunResult r = run_sim_host({"run", work.string(), "--out", (work / "out").string()});
  LONGS_EQUAL(2, r.status);
  STRCMP_EQUAL(("sim_host run: " + work.string() + ": is a directory, not a scenario file\n").c_str(), r.err.c_str());
  CHECK(!fs::exists(work / "out"));
}

TEST(RunOutputs, ASeedWhoseTrialsWouldWrapIsRefused) {
  const fs::path scenario = write_scenario("walk.yaml", kShortWalk);
  const fs::path out = work / "out";
  const RunResult opt = run_sim_host({"run", scenario.string(), "--out", out.string(), "--seed", "18446744073709551615", "--trials", "2"});
  LONGS_EQUAL(2, opt.status);
  STRCMP_CONTAINS("--seed: 18446744073709551615 would wrap: trial k runs seed + k, and with 2 trial(s) the largest seed is "
                  "18446744073709551614",
                  opt.err.c_str());
  CHECK(!fs::exists(out));
  std::string text = kShortWalk;
  text.replace(text.find("seed: 11"), 8, "seed: 18446744073709551614");
  const fs::path from_file = write_scenario("top.yaml", text);
  const RunResult file = run_sim_host({"run", from_file.string(), "--out", out.string(), "--trials", "3"});
  LONGS_EQUAL(2, file.status);
  STRCMP_CONTAINS("top.yaml:5: sim.seed: 18446744073709551614 would wrap", file.err.c_str());
  STRCMP_CONTAINS("the largest seed is 18446744073709551613", file.err.c_str());
  // The largest seed itself runs.
  const RunResult edge = run_sim_host({"run", from_file.string(), "--out", out.string(), "--trials", "2", "--log", "none"});
  LONGS_EQUAL(0, edge.status);
  STRCMP_CONTAINS("\"seed\": 18446744073709551615", read_bytes(out / "summary.json").c_str());
}

TEST(RunOutputs, LongOptionValuesAreCutInMessages) {
  const fs::path scenario = write_scenario("walk.yaml", kShortWalk);
  const RunResult r = run_sim_host({"run", scenario.string(), "--trials", std::string(100000, 'x')});
  LONGS_EQUAL(2, r.status);
  CHECK(r.err.size() < 200);
}

// ---- sim_fault trials

namespace {

sim_runner::TrialMetrics scored_trial(int k, double distance) {
  sim_runner::TrialMetrics m;
  m.trial = k;
  m.seed = 5 + static_cast<uint64_t>(k);
  m.outcome = "timeout";
  m.obstacles_cleared = 1;
  m.obstacles_total = 2;
  m.distance_m = distance;
  m.duration_s = 3.0;
  m.P_f_W = 50.0;
  m.v_f_mps = 0.4;
  m.retractions = 2;
  m.contact_episodes = 1;
  return m;
}

sim_runner::TrialMetrics faulted_trial(int k) {
  sim_runner::TrialMetrics m = scored_trial(k, 99.0);  // figures a broken plant made up
  m.outcome = "sim_fault";
  m.P_f_W = 1e6;
  m.retractions = 40;
  untangle::sim::SimFault f;
  f.tick = 1234;
  f.plant_step = 3702;
  f.invariant = "energy_balance";
  f.values = "energy gained 12.5 J > 2 J";
  f.contact = "obstacle 0 (bungee) on FL lower, 80 N";
  m.fault = f;
  return m;
}

}  // namespace

TEST(RunOutputs, AFaultedTrialIsWrittenWithNullFiguresAndKeptOutOfTheAggregate) {
  const sim_runner::Scenario s = sim_runner::parse_scenario(kShortWalk, "w.yaml");
  const std::vector<sim_runner::TrialMetrics> trials = {scored_trial(0, 1.5), faulted_trial(1), scored_trial(2, 2.5)};
  const sim_cli_test::JsonValue doc = sim_cli_test::parse_json(sim_cli::summary_json(s, 5, trials));
  const sim_cli_test::JsonValue& agg = doc.at("aggregate");
  DOUBLES_EQUAL(1.0, agg.at("sim_faults").number, 0.0);
  DOUBLES_EQUAL(2.0, agg.at("distance_m").number, 1e-12);  // (1.5 + 2.5) / 2: the fault's 99 is not a figure
  DOUBLES_EQUAL(50.0, agg.at("P_f_W").number, 1e-12);
  DOUBLES_EQUAL(4.0, agg.at("retractions").number, 0.0);
  DOUBLES_EQUAL(2.0, agg.at("obstacles_cleared").number, 0.0);
  DOUBLES_EQUAL(3.0, doc.at("trials").number, 0.0);
  const sim_cli_test::JsonValue& per = doc.at("per_trial");
  LONGS_EQUAL(3, static_cast<long>(per.size()));
  CHECK(per[0].at("fault").type == sim_cli_test::JsonValue::Type::kNull);
  const sim_cli_test::JsonValue& bad = per[1];
  STRCMP_EQUAL("sim_fault", bad.at("outcome").text.c_str());
  CHECK(!bad.at("success").boolean);
  const sim_cli_test::JsonValue& f = bad.at("fault");
  DOUBLES_EQUAL(1234.0, f.at("tick").number, 0.0);
  DOUBLES_EQUAL(3702.0, f.at("plant_step").number, 0.0);
  STRCMP_EQUAL("energy_balance", f.at("invariant").text.c_str());
  STRCMP_EQUAL("energy gained 12.5 J > 2 J", f.at("values").text.c_str());
  STRCMP_EQUAL("obstacle 0 (bungee) on FL lower, 80 N", f.at("contact").text.c_str());
  for (const char* key : {"distance_m", "duration_s", "P_f_W", "P_o_W", "v_f_mps", "v_o_mps", "retractions", "obstacles_cleared",
                          "true_detections", "false_detections", "missed_detections", "contact_episodes", "detection_latency_s",
                          "held_on"})
    CHECK_TEXT(bad.at(key).type == sim_cli_test::JsonValue::Type::kNull, key);
  // The table: a row of dashes and the fault's own line under it.
  const std::string table = sim_cli::summary_table(s, 5, "out/w", trials);
  STRCMP_CONTAINS("sim_fault", table.c_str());
  STRCMP_CONTAINS("trial 1 (seed 6): sim_fault at tick 1234 (plant step 3702): energy_balance: energy gained 12.5 J > 2 J; "
                  "contact: obstacle 0 (bungee) on FL lower, 80 N",
                  table.c_str());
  CHECK(table.find("99.000") == std::string::npos);
  const sim_cli::Aggregate a = sim_cli::aggregate_of(trials);
  LONGS_EQUAL(0, a.successes);
  LONGS_EQUAL(3, a.trials);
  LONGS_EQUAL(1, a.sim_faults);
}

TEST(RunOutputs, ANonFiniteFigureIsANamedErrorNotAJsonWriterFailure) {
  sim_runner::TrialMetrics m = scored_trial(4, 1.0);
  sim_cli::check_figures_finite(m);  // finite: nothing to say
  m.P_o_W = std::numeric_limits<double>::quiet_NaN();
  try {
    sim_cli::check_figures_finite(m);
    FAIL("a NaN figure passed");
  } catch (const std::runtime_error& e) {
    STRCMP_CONTAINS("trial 4 (seed 9): P_o_W is nan, not a figure", e.what());
  }
  m.P_o_W.reset();
  m.latencies_s = {0.1, std::numeric_limits<double>::infinity()};
  try {
    sim_cli::check_figures_finite(m);
    FAIL("an infinite latency passed");
  } catch (const std::runtime_error& e) {
    STRCMP_CONTAINS("latencies_s[1] is +inf", e.what());
  }
  // A sim_fault's figures are never written, so they are not checked.
  sim_runner::TrialMetrics f = faulted_trial(0);
  f.distance_m = std::numeric_limits<double>::quiet_NaN();
  sim_cli::check_figures_finite(f);
  const sim_runner::Scenario s = sim_runner::parse_scenario(kShortWalk, "w.yaml");
  STRCMP_CONTAINS("\"distance_m\": null", sim_cli::summary_json(s, 1, {f}).c_str());
}

TEST(RunOutputs, TheSimFaultExitStatusIsDocumented) {
  LONGS_EQUAL(3, sim_cli::kExitSimFault);
  STRCMP_CONTAINS("3 a trial ended in a\nsim_fault", run_sim_host({"--help"}).out.c_str());
  STRCMP_CONTAINS("3 a trial ended in a sim_fault", run_sim_host({"run", "--help"}).out.c_str());
}

// ---- the CSV's columns and its sidecar

namespace {

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) f.push_back(cell);
  return f;
}

}  // namespace

TEST(RunOutputs, EveryCsvRowHasTheHeadersColumnsAndTheToesStandWhereTheStandingPoseIs) {
  const fs::path scenario = write_scenario(
      "bungee.yaml",
      "controller: {strategy: ours}\nsim: {duration: 0.5, seed: 3, course_length: 2.0}\n"
      "obstacles:\n  - {type: bungee, x: 0.60, height: 0.203}\n");
  const fs::path out = work / "out";
  LONGS_EQUAL(0, run_sim_host({"run", scenario.string(), "--out", out.string()}).status);
  std::ifstream csv(out / "trial_0.csv");
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split_line(line);
  auto column = [&header](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    CHECK_TEXT(it != header.end(), name.c_str());
    return static_cast<std::size_t>(it - header.begin());
  };
  int rows = 0;
  std::vector<std::string> first;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = split_line(line);
    LONGS_EQUAL(header.size(), f.size());
    if (rows++ == 0) first = f;
  }
  LONGS_EQUAL(501, rows);  // the initial state and 500 ticks
  // At t = 0 the robot stands as Simulation::stand_up puts it, a closed form:
  // each toe under its hip (x = +-0.2263 m, the Spirit-40 URDF), its centre one
  // foot radius (0.02 m) above the ground less the sag under a quarter of the
  // weight, 13.300 kg x 9.81 / (4 x 2e4 N/m).
  const double sag_m = 13.300 * 9.81 / (4.0 * 2.0e4);
  for (const char* leg : {"FL", "BL", "FR", "BR"}) {
    const double hip_x = leg[0] == 'F' ? 0.2263 : -0.2263;
    DOUBLES_EQUAL(hip_x, std::stod(first[column(std::string(leg) + "_toe_x_m")]), 1e-6);
    DOUBLES_EQUAL(0.02 - sag_m, std::stod(first[column(std::string(leg) + "_toe_z_m")]), 1e-5);
    STRCMP_EQUAL("-1", first[column(std::string(leg) + "_cord")].c_str());  // nothing held yet
  }
  DOUBLES_EQUAL(0.27, std::stod(first[column("body_z_m")]), 1e-12);
  STRCMP_EQUAL("0", first[column("body_pitch_rad")].c_str());
  // The sidecar names the bungee's strand where the scenario put it.
  const std::string sidecar = read_bytes(out / "trial_0.geometry.json");
  STRCMP_CONTAINS("\"format\": \"untangle.sim_host.trial_geometry\"", sidecar.c_str());
  STRCMP_CONTAINS("[0, 0.59999999999999998, 0.20300000000000001]", sidecar.c_str());
  STRCMP_CONTAINS("\"opposing_sign\": [-1, 1]", sidecar.c_str());  // Spirit walking forward (docs/METHOD.md)
}
