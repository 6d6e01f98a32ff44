// `sim_host paper`'s ablation of ours_plus (sim_cli/paper_command.hpp): the
// variants follow untangle::kPlusPartNames (all on, each entry off in turn,
// all off), each "without <name>" scenario reads back (through the scenario
// reader, a second path) with exactly that part off and every other on, and
// the "all off" scenario runs the same trial as ours, tick for tick: its CSV
// log is byte-identical to ours's (an independent fact: reaction_tests.OursPlus
// proves ours_plus with no parts is ours on the board's reaction).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "reaction/swing_reaction.hpp"
#include "sim_cli/paper_command.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"
#include "sim_runner/sweep.hpp"
#include "sim_runner/trial.hpp"
#include "sim_runner/trial_log.hpp"

// CppUTest last: its leak detector redefines `new`.
#include <CppUTest/TestHarness.h>

using sim_cli::PaperScenario;
using sim_cli::PlusVariant;

namespace {

constexpr std::size_t kPartCount = sizeof untangle::kPlusPartNames / sizeof untangle::kPlusPartNames[0];
constexpr std::size_t kObstacleSets = 6;  // the Table I course; Table II's soft, rope, rigid, mixed, net

sim_runner::Scenario read(const PaperScenario& row) {
  sim_runner::Scenario s = sim_runner::parse_scenario(row.text, row.name + ".yaml");
  sim_runner::check_runnable(s);
  return s;
}

const PaperScenario& named(const std::vector<PaperScenario>& rows, const std::string& name) {
  for (const PaperScenario& r : rows)
    if (r.name == name) return r;
  FAIL(("no scenario " + name).c_str());
  return rows.front();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string file_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// Trial 0 of `row`, cut to `duration_s`, logged to a CSV; returns the CSV's bytes.
std::string logged_trial(const PaperScenario& row, const std::string& duration_s, const std::string& path) {
  PaperScenario shortened = row;
  shortened.text = sim_runner::scenario_with_value(row.text, "sim.duration", duration_s);
  const sim_runner::Scenario s = read(shortened);
  {
    sim_runner::CsvTrialLog log(path);
    sim_runner::run_trial(s, 0, sim_runner::trial_seed(s.sim.seed, 0), &log);
    log.commit();
  }
  std::string text = file_text(path);
  std::filesystem::remove(path);
  return text;
}

}  // namespace

TEST_GROUP(PaperAblation){};

TEST(PaperAblation, VariantsAreAllOnEachPartOffInTurnAllOff) {
  const std::vector<PlusVariant> v = sim_cli::plus_variants();
  CHECK_EQUAL(kPartCount + 2, v.size());
  CHECK_EQUAL(untangle::kPlusPartsAll, v.front().parts);
  STRCMP_EQUAL("all_on", v.front().name.c_str());
  CHECK_EQUAL(0, v.back().parts);
  STRCMP_EQUAL("all_off", v.back().name.c_str());
  for (std::size_t i = 0; i < kPartCount; ++i) {
    const untangle::PlusPartName& part = untangle::kPlusPartNames[i];
    const PlusVariant& mine = v[i + 1];
    STRCMP_EQUAL((std::string("without ") + part.name).c_str(), mine.label.c_str());
    // Exactly this bit off: the others (every other entry of the table) on.
    CHECK_EQUAL(0, mine.parts & part.part);
    for (const untangle::PlusPartName& other : untangle::kPlusPartNames)
      if (other.part != part.part) CHECK((mine.parts & other.part) != 0);
  }
}

TEST(PaperAblation, EachScenarioReadsBackWithExactlyItsPartsOff) {
  const std::vector<PaperScenario> rows = sim_cli::paper_ablation_scenarios();
  const std::vector<PlusVariant> variants = sim_cli::plus_variants();
  // Every variant but "all on" (Tables I and II's ours_plus rows) on every set.
  CHECK_EQUAL((variants.size() - 1) * kObstacleSets, rows.size());
  std::set<std::string> names;
  for (const PaperScenario& r : rows) {
    CHECK(names.insert(r.name).second);
    CHECK(r.trials == 3 || (r.trials == 4 && contains(r.name, "net_")));
  }
  for (const char* set : {"course", "soft", "rope", "rigid", "mixed", "net"}) {
    for (std::size_t i = 0; i < kPartCount; ++i) {
      const untangle::PlusPartName& part = untangle::kPlusPartNames[i];
      const PaperScenario& row = named(rows, std::string("ablation/") + set + "_without_" + part.name);
      const sim_runner::Scenario s = read(row);
      CHECK(s.controller.strategy == sim_runner::Strategy::kOursPlus);
      // What the reader made of the file: the one part off, the rest on.
      CHECK_EQUAL(static_cast<int>(untangle::kPlusPartsAll & ~part.part), static_cast<int>(s.controller.plus_parts));
      // And the file says so itself, every key written out.
      for (const untangle::PlusPartName& other : untangle::kPlusPartNames)
        CHECK(contains(row.text, std::string(other.key) + (other.part == part.part ? ": false" : ": true")));
    }
    const sim_runner::Scenario off = read(named(rows, std::string("ablation/") + set + "_all_off"));
    CHECK(off.controller.strategy == sim_runner::Strategy::kOursPlus);
    CHECK_EQUAL(0, static_cast<int>(off.controller.plus_parts));
  }
}

TEST(PaperAblation, AllOffRunsOursTickForTick) {
  const std::vector<PaperScenario> table1 = sim_cli::paper_table1_scenarios();
  const PaperScenario& ours = named(table1, "table1_ours");
  const PaperScenario& plus = named(table1, "table1_ours_plus");
  const std::vector<PaperScenario> ablation = sim_cli::paper_ablation_scenarios();
  const PaperScenario& all_off = named(ablation, "ablation/course_all_off");
  // The same course: the texts differ only in the controller line.
  CHECK(read(ours).obstacles.size() == read(all_off).obstacles.size());
  const std::string dir = std::filesystem::temp_directory_path().string() + "/paper_ablation_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  // 6 s: the course is met at about 1 s and ours has stalled by 5.5 s, so both react many times.
  const std::string ours_csv = logged_trial(ours, "6.0", dir + "/ours.csv");
  const std::string off_csv = logged_trial(all_off, "6.0", dir + "/all_off.csv");
  const std::string plus_csv = logged_trial(plus, "6.0", dir + "/plus.csv");
  std::filesystem::remove_all(dir);
  CHECK(ours_csv.size() > 100000);
  CHECK(ours_csv == off_csv);
  // The comparison can see a difference: with every addition on the trial differs.
  CHECK(ours_csv != plus_csv);
}
