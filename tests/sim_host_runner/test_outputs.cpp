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

#include "firmware/replay.hpp"
#include "sim_cli/cli.hpp"
#include "sim_runner/atomic_file.hpp"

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
  STRCMP_EQUAL("", ra.err.c_str());
  const std::vector<std::string> expected = {"summary.json", "trial_0.csv", "trial_1.csv"};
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
  for (const char* name : {"ours", "default", "high_step", "knee_forward", "always_retract"}) {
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
