// `sim_host paper [--out DIR]`: the paper's experiments in the simulator.
//
// Table I (the 4-bungee course, five strategies x 3 trials) and Table II
// (ours on soft bungee, rope, rigid bar, mixed: 3 trials each; net: 4), the
// figures (Fig. 5: estimates with and without re-initialisation and into a
// wire; Fig. 7: front legs into soft, rope and rigid), and each headline claim
// of docs/METHOD.md section 7 marked HOLDS or DEVIATES with the figures behind it. The
// scenarios are written into DIR/scenarios so any row can be rerun with
// `sim_host run`. make test does not gate on these claims (they are results).
//
// Beyond the paper, beside it: ours_plus as a sixth row of Table I and a
// column of Table II, and its ablation (each addition of
// untangle::kPlusPartNames switched off in turn, all on, all off) on the same
// obstacle sets, with the check that all off is ours bit for bit. The paper's
// rows, columns and claims are unchanged: they are about ours.
#include "sim_cli/paper_command.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <ostream>
#include <sstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_cli/args.hpp"
#include "sim_cli/python_script.hpp"
#include "sim_cli/json_writer.hpp"
#include "sim_cli/progress.hpp"
#include "sim_cli/run_command.hpp"
#include "sim_cli/trial_files.hpp"
#include "sim_runner/atomic_file.hpp"
#include "sim_runner/scenario.hpp"
#include "sim_runner/simulation_setup.hpp"
#include "sim_runner/trial.hpp"
#include "sim_runner/trial_log.hpp"
#include "reaction/swing_reaction.hpp"

namespace sim_cli {

namespace {

using sim_runner::Scenario;
using sim_runner::Strategy;
using sim_runner::TrialMetrics;

// ------------------------------------------------------------ the scenarios
// Common part: Spirit-40 at 0.5 m/s, T = 0.54 s, body 0.27 m (docs/METHOD.md section 7).
const char* kGait = "gait: {period: 0.54, duty: 0.5, speed: 0.5, body_height: 0.27, ground_clearance: 0.07}\n";
const char* kNetGait = "gait: {period: 0.54, duty: 0.5, speed: 0.4, body_height: 0.35, ground_clearance: 0.07}\n";
const char* kVinesGait = "gait: {period: 0.54, duty: 0.5, speed: 0.4, body_height: 0.27, ground_clearance: 0.07}\n";
const char* kSensors = "sensors: {encoder_bits: 16, current_noise: 0.05}\n";

// The board build every scenario of this run names (`--board`): empty for the
// default float board, ", board: q20" for the fixed-point one. Set once by
// run_paper before any scenario is formed.
std::string g_board_key;

std::string scenario_text(const std::string& strategy, const std::string& gait, const std::string& sim,
                          const std::string& obstacles, const std::string& extra_controller = "") {
  return "robot: spirit40\ncontroller: {strategy: " + strategy + extra_controller + g_board_key + "}\n" + gait +
         kSensors + sim + "obstacles:\n" + obstacles;
}

const char* kFourBungees =
    "  - {type: bungee, x: 0.60, height: 0.203}\n"
    "  - {type: bungee, x: 1.03, height: 0.127}\n"
    "  - {type: bungee, x: 1.03, height: 0.229}\n"
    "  - {type: bungee, x: 1.36, height: 0.152}\n";
const char* kCourse = "sim: {duration: 20.0, seed: 1, course_length: 2.2}\n";
const char* kNetSim = "sim: {duration: 20.0, seed: 1, course_length: 2.4}\n";

using Row = PaperScenario;

/// The obstacle sets of Tables I and II (the course, then Table II's columns
/// in the paper's order): one definition for the tables' rows and the
/// ablation's.
struct ObstacleSet {
  const char* name;   ///< in row and file names
  const char* label;  ///< in the tables
  const char* gait;
  const char* sim;
  const char* obstacles;
  int trials;
};
const ObstacleSet kObstacleSets[] = {
    {"course", "course", kGait, kCourse, kFourBungees, 3},
    {"soft", "Soft", kGait, kCourse, "  - {type: soft_bungee, x: 0.60, height: 0.203}\n", 3},
    {"rope", "Rope", kGait, kCourse, "  - {type: rope, x: 0.60, height: 0.203}\n", 3},
    {"rigid", "Rigid", kGait, kCourse, "  - {type: rigid, x: 0.60, height: 0.203}\n", 3},
    {"mixed", "Mixed", kGait, kCourse,
     "  - {type: rigid, x: 0.60, height: 0.203}\n"
     "  - {type: bungee, x: 1.03, height: 0.127}\n"
     "  - {type: bungee, x: 1.03, height: 0.229}\n"
     "  - {type: rope, x: 1.36, height: 0.152}\n",
     3},
    {"net", "Net", kNetGait, kNetSim, "  - {type: net, x: 0.60, length: 1.0, height: 0.076, mesh: 0.14}\n", 4},
};
constexpr std::size_t kObstacleSetCount = sizeof kObstacleSets / sizeof kObstacleSets[0];
const ObstacleSet& table1_set() { return kObstacleSets[0]; }

std::string set_text(const ObstacleSet& set, const std::string& strategy, const std::string& extra_controller = "") {
  return scenario_text(strategy, set.gait, set.sim, set.obstacles, extra_controller);
}

/// The paper's five strategies (Table I's order), then ours_plus beside them.
const char* const kTable1Strategies[] = {"default", "high_step", "knee_forward", "always_retract", "ours", "ours_plus"};

/// Free walking (no obstacles) with each strategy: the paper's P_f and v_f
/// are "walking freely"; on the course the first cord is met about 20 ms
/// after start-up, too short a free walk to average power over.
std::vector<Row> free_rows() {
  std::vector<Row> rows;
  for (const char* s : kTable1Strategies)
    rows.push_back({std::string("free_") + s,
                    scenario_text(s, kGait, "sim: {duration: 8.0, seed: 1, course_length: 3.0}\n", "  []\n"), 3});
  return rows;
}

/// Table II's columns (soft ... net) under one strategy: ours's rows keep the
/// paper's names (table2_soft), ours_plus's add the strategy (table2_soft_ours_plus).
std::vector<Row> table2_rows(const std::string& strategy) {
  std::vector<Row> rows;
  const std::string suffix = strategy == "ours" ? "" : "_" + strategy;
  for (std::size_t i = 1; i < kObstacleSetCount; ++i)
    rows.push_back({std::string("table2_") + kObstacleSets[i].name + suffix, set_text(kObstacleSets[i], strategy),
                    kObstacleSets[i].trials});
  return rows;
}

/// ", plus_<name>: true|false" for every ours_plus addition, from the one table.
std::string plus_keys(uint8_t parts) {
  std::string keys;
  for (const untangle::PlusPartName& part : untangle::kPlusPartNames)
    keys += std::string(", ") + part.key + ((parts & part.part) != 0 ? ": true" : ": false");
  return keys;
}

// ------------------------------------------------------------ the paper's numbers
struct PublishedRow {
  const char* label;
  const char* success;
  const char* cleared;
  const char* P_f;
  const char* P_o;
  const char* v_f;
  const char* v_o;
};
const PublishedRow kPaperTable1[] = {
    {"default", "0/3", "0/12", "87", "133", "0.49", "0"},   {"high_step", "0/3", "2/12", "126", "191", "0.46", "0"},
    {"knee_forward", "0/3", "6/12", "94", "106", "0.43", "0"}, {"always_retract", "3/3", "12/12", "170", "173", "0.41", "0.42"},
    {"ours", "3/3", "12/12", "87", "157", "0.35", "0.17"},
};
const char* kPaperTable2[] = {"3/3", "3/3", "3/3", "3/3", "2/4"};

// ------------------------------------------------------------ running
struct RowResult {
  Row row;
  std::vector<TrialMetrics> trials;
  Aggregate total;
};

Scenario scenario_of(const Row& row) {
  Scenario s = sim_runner::parse_scenario(row.text, "paper/" + row.name + ".yaml");
  sim_runner::check_scenario(s);
  sim_runner::check_runnable(s);
  return s;
}

/// The paper's progress bar (stderr), advanced once per trial; null: none.
Progress* g_progress = nullptr;

RowResult run_row(const Row& row, const std::string& dir, bool log_first) {
  const Scenario s = scenario_of(row);
  RowResult r{row, {}, {}};
  for (int k = 0; k < row.trials; ++k) {
    const uint64_t seed = sim_runner::trial_seed(s.sim.seed, k);
    if (log_first && k == 0) {
      sim_runner::CsvTrialLog log(dir + "/" + row.name + ".csv");
      r.trials.push_back(sim_runner::run_trial(s, k, seed, &log));
      commit_trial_log(log);
    } else {
      r.trials.push_back(sim_runner::run_trial(s, k, seed, nullptr));
    }
    check_figures_finite(r.trials.back());
    if (g_progress != nullptr) g_progress->advance();
  }
  r.total = aggregate_of(r.trials);
  return r;
}

std::string fmt(const std::optional<double>& v, const char* format) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

/// "default: distance 0.41 m, 2 falls, 1 stall of 3" for a reported row.
std::string vines_text(const RowResult& r) {
  std::map<std::string, int> outcomes;
  for (const TrialMetrics& m : r.trials) ++outcomes[m.outcome];
  std::string t = r.row.name.substr(r.row.name.find('_') + 1) + ": mean distance " +
                  (r.total.distance_m ? fmt(*r.total.distance_m, "%.2f") + " m" : std::string("-"));
  for (const auto& [outcome, count] : outcomes) t += ", " + std::to_string(count) + " " + outcome;
  return t + " of " + std::to_string(r.total.trials);
}


std::string ratio(int a, int b) { return std::to_string(a) + "/" + std::to_string(b); }

/// A row beyond the paper has no published numbers.
const PublishedRow kNotPublished = {"", "-", "-", "-", "-", "-", "-"};

std::string table1_text(const std::vector<RowResult>& rows, const std::vector<RowResult>& free) {
  std::string t =
      "Table I: the 4-bungee course (ours, simulated | paper, hardware). Bungee positions and heights assumed\n"
      "(docs/METHOD.md); stiffness 250 N/m below 8 cm, 70 N/m beyond (paper). P_f, v_f: the same strategy\n"
      "walking freely (no obstacles, 3 trials); P_o, v_o: on the course, while in contact. ours_plus: beyond\n"
      "the paper (no published numbers).\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-15s %-11s %-13s %-13s %-13s %-13s %-13s\n", "strategy", "success", "cleared",
                "P_f W", "P_o W", "v_f m/s", "v_o m/s");
  t += line;
  constexpr std::size_t kPublished = sizeof kPaperTable1 / sizeof kPaperTable1[0];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Aggregate& a = rows[i].total;
    const Aggregate& f = free[i].total;
    const PublishedRow& p = i < kPublished ? kPaperTable1[i] : kNotPublished;
    std::snprintf(line, sizeof line, "%-15s %-4s| %-5s %-6s| %-5s %-6s| %-5s %-6s| %-5s %-6s| %-5s %-6s| %-5s\n",
                  kTable1Strategies[i], ratio(a.successes, a.trials).c_str(), p.success, ratio(a.cleared, a.total).c_str(),
                  p.cleared, fmt(f.P_f_W, "%.0f").c_str(), p.P_f, fmt(a.P_o_W, "%.0f").c_str(), p.P_o,
                  fmt(f.v_f_mps, "%.2f").c_str(), p.v_f, fmt(a.v_o_mps, "%.2f").c_str(), p.v_o);
    t += line;
  }
  return t;
}

/// "3/3 (cleared 1/1, mean distance 1.40 m)" of one row.
std::string row_outcome_text(const RowResult& r) {
  return "(cleared " + ratio(r.total.cleared, r.total.total) + ", mean distance " + fmt(r.total.distance_m, "%.2f") + " m)";
}

/// Ours beside the paper, as the paper has it; ours_plus (beyond the paper) after.
std::string table2_text(const std::vector<RowResult>& rows, const std::vector<RowResult>& plus) {
  std::string t = "Table II: ours against obstacles of various stiffness (simulated | paper); ours_plus beside (simulated)\n";
  char line[192];
  int ok = 0, all = 0, plus_ok = 0, plus_all = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::snprintf(line, sizeof line, "  %-6s %-4s| %-4s  %-38s  ours_plus %-4s %s\n", kObstacleSets[i + 1].label,
                  ratio(rows[i].total.successes, rows[i].total.trials).c_str(), kPaperTable2[i],
                  row_outcome_text(rows[i]).c_str(), ratio(plus[i].total.successes, plus[i].total.trials).c_str(),
                  row_outcome_text(plus[i]).c_str());
    t += line;
    ok += rows[i].total.successes;
    all += rows[i].total.trials;
    plus_ok += plus[i].total.successes;
    plus_all += plus[i].total.trials;
  }
  t += "  Total  " + ratio(ok, all) + " | 14/16; ours_plus " + ratio(plus_ok, plus_all) + "\n";
  return t;
}

/// The ablation's results: per variant (plus_variants' order), one row per
/// obstacle set (kObstacleSets' order); then ours's rows on the same sets.
struct AblationResult {
  std::vector<PlusVariant> variants;
  std::vector<std::vector<const RowResult*>> rows;  ///< [variant][set]
  std::vector<const RowResult*> ours;               ///< [set]
};

/// The ablation's rows put together: "all on" is Table I's and Table II's
/// ours_plus rows, the other variants the ablation's rows (in
/// paper_ablation_scenarios' order), "ours" the tables' ours rows.
AblationResult ablation_of(const std::vector<RowResult>& table1, const std::vector<RowResult>& table2,
                           const std::vector<RowResult>& table2_plus, const std::vector<RowResult>& ablation) {
  auto of_strategy = [&table1](const char* strategy) -> const RowResult& {
    for (const RowResult& r : table1)
      if (r.row.name == std::string("table1_") + strategy) return r;
    throw std::logic_error(std::string("paper: no Table I row for ") + strategy);
  };
  AblationResult a;
  a.variants = plus_variants();
  a.ours.push_back(&of_strategy("ours"));
  for (const RowResult& r : table2) a.ours.push_back(&r);
  std::size_t next = 0;
  for (const PlusVariant& v : a.variants) {
    std::vector<const RowResult*> sets;
    if (v.parts == untangle::kPlusPartsAll) {
      sets.push_back(&of_strategy("ours_plus"));
      for (const RowResult& r : table2_plus) sets.push_back(&r);
    } else {
      for (const ObstacleSet& set : kObstacleSets) {
        if (next >= ablation.size() || ablation[next].row.name != "ablation/" + std::string(set.name) + "_" + v.name)
          throw std::logic_error("paper: the ablation's rows and its variants disagree");
        sets.push_back(&ablation[next++]);
      }
    }
    if (sets.size() != kObstacleSetCount) throw std::logic_error("paper: an ablation variant lacks a set");
    a.rows.push_back(sets);
  }
  if (a.ours.size() != kObstacleSetCount || next != ablation.size())
    throw std::logic_error("paper: the ablation's rows and its sets disagree");
  return a;
}

/// Retractions and false detections summed over every set; P_o and v_o on the course.
std::string ablation_line(const std::string& label, const std::vector<const RowResult*>& sets) {
  char cell[64];
  std::snprintf(cell, sizeof cell, "%-22s", label.c_str());
  std::string t = cell;
  int retractions = 0, false_detections = 0;
  for (const RowResult* r : sets) {
    std::snprintf(cell, sizeof cell, " %-11s", (ratio(r->total.successes, r->total.trials) + " (" +
                                                ratio(r->total.cleared, r->total.total) + ")").c_str());
    t += cell;
    retractions += r->total.retractions;
    false_detections += r->total.false_detections;
  }
  std::snprintf(cell, sizeof cell, " %6d %6d %6s %7s\n", retractions, false_detections,
                fmt(sets.front()->total.P_o_W, "%.0f").c_str(), fmt(sets.front()->total.v_o_mps, "%.2f").c_str());
  return t + cell;
}

std::string ablation_text(const AblationResult& a) {
  std::string t =
      "Ablation of ours_plus (beyond the paper): each addition switched off in turn; all off is ours bit for bit.\n"
      "Each cell: success (obstacles cleared), 3 trials (net 4); retr, false: retractions and false detections\n"
      "summed over every set; P_o, v_o: on the 4-bungee course, while in contact.\n";
  char line[192];
  std::snprintf(line, sizeof line, "%-22s", "variant");
  t += line;
  for (const ObstacleSet& set : kObstacleSets) {
    std::snprintf(line, sizeof line, " %-11s", set.name);
    t += line;
  }
  std::snprintf(line, sizeof line, " %6s %6s %6s %7s\n", "retr", "false", "P_o W", "v_o m/s");
  t += line;
  for (std::size_t v = 0; v < a.variants.size(); ++v) t += ablation_line(a.variants[v].label, a.rows[v]);
  t += ablation_line("ours (Tables I, II)", a.ours);
  return t;
}

// ------------------------------------------------------------ claims
struct Claim {
  std::string text;
  bool holds;
  std::string evidence;
};

std::string claims_text(const std::vector<Claim>& claims,
                        const char* heading = "Claims (docs/METHOD.md; the planar simulator reproduces shape, not watts):") {
  std::string t = std::string(heading) + "\n";
  for (const Claim& c : claims) t += std::string("  ") + (c.holds ? "HOLDS    " : "DEVIATES ") + c.text + ": " + c.evidence + "\n";
  return t;
}

double value_or(const std::optional<double>& v, double fallback) { return v ? *v : fallback; }

/// A claim resting on a row with a sim_fault trial does not hold: the fault is
/// a failed reproduction, never a result.
void account_faults(Claim& c, const std::vector<const RowResult*>& rows) {
  std::string faulted;
  int n = 0;
  for (const RowResult* r : rows) {
    if (r->total.sim_faults == 0) continue;
    n += r->total.sim_faults;
    faulted += (faulted.empty() ? "" : ", ") + r->row.name;
  }
  if (n == 0) return;
  c.holds = false;
  c.evidence += "; " + std::to_string(n) + " trial(s) ended in a sim_fault (" + faulted +
                "): a failed reproduction, not a result";
}

/// The first summary field (run's trial_fields, every scalar summary.json
/// writes per trial) in which two trials differ; "" when none does.
std::string first_difference(const TrialMetrics& a, const TrialMetrics& b) {
  const std::vector<TrialField> fa = trial_fields(a);
  const std::vector<TrialField> fb = trial_fields(b);
  if (fa.size() != fb.size()) return "the number of fields";
  for (std::size_t i = 0; i < fa.size(); ++i)
    if (std::string(fa[i].key) != fb[i].key || !(fa[i].value == fb[i].value)) return fa[i].key;
  return "";
}

/// ours_plus with every addition off must be ours, bit for bit (the board's
/// reaction runs the published code path then: reaction_tests.OursPlus), so
/// every trial of the "all off" rows must equal ours's in every field, exactly.
Claim all_off_claim(const AblationResult& a) {
  const std::vector<const RowResult*>& all_off = a.rows.back();
  int same = 0, trials = 0;
  std::string differ;
  for (std::size_t i = 0; i < all_off.size(); ++i) {
    const std::vector<TrialMetrics>& mine = all_off[i]->trials;
    const std::vector<TrialMetrics>& ours = a.ours[i]->trials;
    for (std::size_t k = 0; k < mine.size(); ++k) {
      ++trials;
      const std::string field = k < ours.size() ? first_difference(mine[k], ours[k]) : "the trial count";
      if (field.empty()) {
        ++same;
      } else if (differ.empty()) {
        differ = "; first difference: " + std::string(kObstacleSets[i].name) + " trial " + std::to_string(k) + ", " + field;
      }
    }
  }
  std::string sets;
  for (const ObstacleSet& set : kObstacleSets) sets += std::string(sets.empty() ? "" : ", ") + set.name;
  return {"ours_plus with every addition off is ours, bit for bit", same == trials && trials > 0,
          std::to_string(same) + " of " + std::to_string(trials) + " trials identical to ours's in every summary field (" +
              sets + ")" + differ + " (ablation)"};
}

/// The faulted trials of every row, one line each ("" when there is none).
std::string faults_text(const std::vector<const RowResult*>& rows) {
  std::string t;
  for (const RowResult* r : rows)
    for (const TrialMetrics& m : r->trials)
      if (is_sim_fault(m)) t += "  " + r->row.name + " " + fault_lines({m});
  if (t.empty()) return t;
  return "Sim faults (the plant left physics; each counts as a failed trial of its row, and its figures are left out):\n" + t;
}

/// scripts/plot_paper.py; 0, or 1 with one line on err.
int run_plot(const std::vector<std::string>& args, std::ostream& err) {
  return run_plot_script("paper", "plot_paper.py", args, err) ? 0 : 1;
}

}  // namespace

std::vector<PaperScenario> paper_table1_scenarios() {
  std::vector<PaperScenario> rows;
  for (const char* s : kTable1Strategies) rows.push_back({std::string("table1_") + s, set_text(table1_set(), s), 3});
  return rows;
}

std::vector<PlusVariant> plus_variants() {
  std::vector<PlusVariant> variants{{"all on", "all_on", untangle::kPlusPartsAll}};
  for (const untangle::PlusPartName& part : untangle::kPlusPartNames)
    variants.push_back({std::string("without ") + part.name, std::string("without_") + part.name,
                        static_cast<uint8_t>(untangle::kPlusPartsAll & ~part.part)});
  variants.push_back({"all off (= ours)", "all_off", 0});
  return variants;
}

std::vector<PaperScenario> paper_ablation_scenarios() {
  std::vector<PaperScenario> rows;
  for (const PlusVariant& v : plus_variants()) {
    if (v.parts == untangle::kPlusPartsAll) continue;  // the ours_plus rows of Tables I and II
    for (const ObstacleSet& set : kObstacleSets)
      rows.push_back({"ablation/" + std::string(set.name) + "_" + v.name, set_text(set, "ours_plus", plus_keys(v.parts)),
                      set.trials});
  }
  return rows;
}

const char* paper_usage() {
  return "usage: sim_host paper [--out DIR] [--board float|q20]\n"
         "  Runs Table I (4-bungee course, 5 strategies x 3 trials) and Table II (soft, rope,\n"
         "  rigid, mixed x 3; net x 4), writes DIR/paper.json, DIR/scenarios/*.yaml, the CSV logs\n"
         "  behind the figures and DIR/fig5_reset.png, DIR/fig7_stiffness.png (default DIR: out/paper),\n"
         "  and prints both tables beside the paper's numbers and each claim as HOLDS or DEVIATES.\n"
         "  Beyond the paper: ours_plus beside ours in both tables, and its ablation (each addition\n"
         "  off in turn, all on, all off = ours, on the Table I course and the Table II obstacles;\n"
         "  scenarios in DIR/scenarios/ablation), with the check that all off equals ours exactly.\n"
         "  --board q20 runs every trial with the fixed-point (Q20) board core in the loop.\n"
         "  A trial that ends in a sim_fault (the plant left physics) counts as a failed trial of its\n"
         "  row, its figures are left out, every claim resting on the row DEVIATES, the faults are\n"
         "  listed under the claims, and the exit status is 3.\n";
}

int run_paper(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string dir = "out/paper";
  g_board_key.clear();  // the float board unless this call says otherwise
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      out << paper_usage();
      return kExitOk;
    }
    if (args[i] == "--out") {
      if (i + 1 >= args.size() || args[i + 1].empty()) throw UsageError("--out: missing value");
      dir = args[++i];
    } else if (args[i] == "--board") {
      if (i + 1 >= args.size()) throw UsageError("--board: missing value (float or q20)");
      const std::string build = args[++i];
      if (build != "float" && build != "q20") throw UsageError("--board: unknown board build \"" + sim_runner::shown_value(build) + "\" (float, q20)");
      g_board_key = build == "q20" ? ", board: q20" : "";
    } else {
      throw UsageError("unexpected argument \"" + sim_runner::shown_value(args[i]) + "\"");
    }
  }
  // Check every scenario before anything is written.
  // Table I and the free walks: the paper's five strategies, then ours_plus;
  // Table II: ours, then ours_plus; the ablation: ours_plus's other variants.
  const std::vector<Row> t1 = paper_table1_scenarios();
  const std::vector<Row> t2 = table2_rows("ours");
  const std::vector<Row> t2_plus = table2_rows("ours_plus");
  const std::vector<Row> tf = free_rows();
  const std::vector<Row> ablation = paper_ablation_scenarios();
  for (const std::vector<Row>* rows : {&tf, &t1, &t2, &t2_plus, &ablation})
    for (const Row& r : *rows) scenario_of(r);
  sim_runner::make_directories(dir + "/scenarios/ablation");
  sim_runner::make_directories(dir + "/logs");
  for (const std::vector<Row>* rows : {&t1, &t2, &t2_plus, &tf, &ablation})
    for (const Row& r : *rows) sim_runner::write_file_atomically(dir + "/scenarios/" + r.name + ".yaml", r.text);

  // Figure runs: the FL leg into bungee A with and without re-initialisation
  // (default strategy, so contact lasts), a wire, and free walking for the
  // false-detection claim.
  const std::string logs = dir + "/logs";
  const std::string bungee_a = "  - {type: bungee, x: 0.60, height: 0.203}\n";
  const std::string short_sim = "sim: {duration: 4.0, seed: 1, course_length: 2.2}\n";
  const std::string free_sim = "sim: {duration: 6.0, seed: 1, course_length: 2.8}\n";
  const std::vector<Row> figure_rows = {
      {"fig5_no_reset", scenario_text("default", kGait, short_sim, bungee_a, ", reset_window: 0.0"), 1},
      {"fig5_reset", scenario_text("default", kGait, short_sim, bungee_a), 1},
      {"fig5_wire", scenario_text("ours", kGait, short_sim, "  - {type: wire, x: 0.60, height: 0.12}\n"), 1},
      {"free_no_reset", scenario_text("ours", kGait, free_sim, "  []\n", ", reset_window: 0.0"), 1},
      {"free_reset", scenario_text("ours", kGait, free_sim, "  []\n"), 1}};
  // Escalation (the paper's level 3, not tested there): the net again with
  // the planner's response to ENTRAPPED enabled.
  const Row level3_row{"net_level3",
                       scenario_text("ours", kNetGait, "sim: {duration: 20.0, seed: 1, course_length: 2.4}\n",
                                     "  - {type: net, x: 0.60, length: 1.0, height: 0.076, mesh: 0.14}\n", ", level3: true"),
                       4};
  // Outdoors in vines (the paper: ours advanced 1.65 m in 6.5 s, the default
  // controller 0.33 m before falling): reported, not required. A 2 m tangle
  // of the default density and depth at 0.4 m/s, the time the paper gives.
  std::vector<Row> vines_rows;
  for (const char* strategy : {"default", "ours"})
    vines_rows.push_back(Row{std::string("vines_") + strategy,
                             scenario_text(strategy, kVinesGait, "sim: {duration: 6.5, seed: 1, course_length: 2.8}\n",
                                           "  - {type: vines, x: 0.50, length: 2.0}\n"),
                             3});
  uint64_t total_trials = static_cast<uint64_t>(level3_row.trials);
  for (const std::vector<Row>* rows : std::initializer_list<const std::vector<Row>*>{&t1, &t2, &t2_plus, &tf, &ablation, &figure_rows,
                                                                                  &vines_rows})
    for (const Row& r : *rows) total_trials += static_cast<uint64_t>(r.trials);
  Progress progress(err, "paper", total_trials, is_terminal(err));
  g_progress = &progress;
  struct ProgressReset {
    ~ProgressReset() { g_progress = nullptr; }
  } progress_reset;

  std::vector<RowResult> r1, r2, r2_plus, rf, r_ablation;
  for (const Row& r : tf) rf.push_back(run_row(r, dir + "/logs", false));
  for (const Row& r : t1) r1.push_back(run_row(r, dir + "/logs", true));
  for (const Row& r : t2) r2.push_back(run_row(r, dir + "/logs", true));
  for (const Row& r : t2_plus) r2_plus.push_back(run_row(r, dir + "/logs", true));
  for (const Row& r : ablation) r_ablation.push_back(run_row(r, dir + "/logs", false));
  const RowResult no_reset = run_row(figure_rows[0], logs, true);
  const RowResult reset = run_row(figure_rows[1], logs, true);
  const RowResult wire = run_row(figure_rows[2], logs, true);
  const RowResult free_no_reset = run_row(figure_rows[3], logs, true);
  const RowResult free_reset = run_row(figure_rows[4], logs, true);
  const RowResult net_level3 = run_row(level3_row, logs, false);
  std::vector<RowResult> vines;
  for (const Row& r : vines_rows) vines.push_back(run_row(r, logs, false));
  progress.finish();
  const AblationResult ablated = ablation_of(r1, r2, r2_plus, r_ablation);
  const int fig5 = run_plot(
      {"fig5", dir + "/fig5_reset.png", logs + "/fig5_no_reset.csv", logs + "/fig5_reset.csv", logs + "/fig5_wire.csv"}, err);
  const int fig7 = run_plot(
      {"fig7", dir + "/fig7_stiffness.png", logs + "/table2_soft.csv", logs + "/table2_rope.csv", logs + "/table2_rigid.csv"}, err);

  // The claims.
  std::vector<Claim> claims;
  auto success_text = [](const RowResult& r) { return ratio(r.total.successes, r.total.trials); };
  {
    const bool holds = r1[0].total.successes == 0 && r1[1].total.successes == 0 && r1[2].total.successes == 0;
    claims.push_back({"default, high_step and knee_forward fail the 4-bungee course", holds,
                      "success " + success_text(r1[0]) + ", " + success_text(r1[1]) + ", " + success_text(r1[2]) +
                          " (Table I)"});
  }
  {
    const bool holds = r1[3].total.successes == 3 && r1[4].total.successes == 3;
    claims.push_back({"always_retract and ours succeed 3/3", holds,
                      "always_retract " + success_text(r1[3]) + ", ours " + success_text(r1[4]) + "; ours cleared " +
                          ratio(r1[4].total.cleared, r1[4].total.total) + ", mean distance " +
                          fmt(r1[4].total.distance_m, "%.2f") + " m (Table I)"});
  }
  const double pf_default = value_or(rf[0].total.P_f_W, -1.0);
  {
    const double pf_ours = value_or(rf[4].total.P_f_W, -1.0);
    const bool holds = pf_default > 0.0 && pf_ours > 0.0 && std::fabs(pf_ours - pf_default) <= 0.05 * pf_default;
    claims.push_back({"ours' free-walking power within 5 % of default's", holds,
                      "P_f ours " + fmt(rf[4].total.P_f_W, "%.1f") + " W, default " + fmt(rf[0].total.P_f_W, "%.1f") +
                          " W (free walks, Table I)"});
  }
  {
    const double pf_always = value_or(rf[3].total.P_f_W, -1.0);
    const bool holds = pf_default > 0.0 && pf_always >= 1.5 * pf_default;
    claims.push_back({"always_retract's free-walking power at least 1.5 x default's", holds,
                      "P_f always_retract " + fmt(rf[3].total.P_f_W, "%.1f") + " W = " +
                          fmt(pf_default > 0.0 ? std::optional<double>(pf_always / pf_default) : std::nullopt, "%.2f") +
                          " x default (free walks, Table I)"});
  }
  {
    bool holds = true;
    std::string ev;
    const char* names[] = {"soft", "rope", "rigid", "mixed"};
    for (int i = 0; i < 4; ++i) {
      holds = holds && r2[static_cast<std::size_t>(i)].total.successes == 3;
      ev += std::string(i ? ", " : "") + names[i] + " " + success_text(r2[static_cast<std::size_t>(i)]);
    }
    claims.push_back({"ours 3/3 on soft, rope, rigid and mixed", holds, ev + " (Table II)"});
  }
  claims.push_back({"ours at least 2/4 on the net (reported, not required)", r2[4].total.successes >= 2,
                    "net " + success_text(r2[4]) + " (Table II)"});
  {
    const auto lat = [](const RowResult& r) { return r.total.latency_s; };
    const double soft = value_or(lat(r2[0]), 1e9), rope = value_or(lat(r2[1]), 1e9), rigid = value_or(lat(r2[2]), 1e9);
    const bool wire_never = wire.total.true_detections + wire.total.false_detections == 0;
    const bool all_triggered = lat(r2[0]).has_value() && lat(r2[1]).has_value() && lat(r2[2]).has_value();
    const bool holds = all_triggered && rigid < soft && rigid < rope && wire_never;
    claims.push_back({"trigger latency after first contact: rigid shortest, soft and rope later, wire never", holds,
                      "latency rigid " + fmt(lat(r2[2]), "%.3f") + " s, soft " + fmt(lat(r2[0]), "%.3f") + " s, rope " +
                          fmt(lat(r2[1]), "%.3f") + " s; wire detections " +
                          std::to_string(wire.total.true_detections + wire.total.false_detections) + " (Fig. 7, Table II)"});
  }
  {
    const int with = free_reset.total.false_detections + free_reset.total.true_detections;
    const int without = free_no_reset.total.false_detections + free_no_reset.total.true_detections;
    const bool holds = without > 0 && with == 0;
    claims.push_back({"without re-initialisation, false detections at swing start that disappear with it", holds,
                      "free walk 6 s: " + std::to_string(without) + " detections without, " + std::to_string(with) +
                          " with (Fig. 5)"});
  }

  // A claim on a row with a faulted trial fails (the rows each claim above rests on, in order).
  const std::vector<std::vector<const RowResult*>> claim_rows = {
      {&r1[0], &r1[1], &r1[2]}, {&r1[3], &r1[4]},          {&rf[0], &rf[4]},           {&rf[3], &rf[0]},
      {&r2[0], &r2[1], &r2[2], &r2[3]}, {&r2[4]},          {&r2[0], &r2[1], &r2[2], &wire}, {&free_reset, &free_no_reset}};
  if (claim_rows.size() != claims.size()) throw std::logic_error("paper: the claims and their rows disagree");
  for (std::size_t i = 0; i < claims.size(); ++i) account_faults(claims[i], claim_rows[i]);
  // Beyond the paper (about ours_plus, not the paper's claims).
  std::vector<Claim> beyond_claims = {all_off_claim(ablated)};
  {
    std::vector<const RowResult*> rows(ablated.ours);
    rows.insert(rows.end(), ablated.rows.back().begin(), ablated.rows.back().end());
    account_faults(beyond_claims[0], rows);
  }
  std::vector<const RowResult*> every_row;
  for (const std::vector<RowResult>* rows : {&r1, &rf, &r2, &r2_plus, &r_ablation})
    for (const RowResult& r : *rows) every_row.push_back(&r);
  for (const RowResult* r : std::initializer_list<const RowResult*>{&no_reset, &reset, &wire, &free_no_reset, &free_reset,
                                                                   &net_level3, &vines[0], &vines[1]})
    every_row.push_back(r);
  int sim_faults = 0;
  for (const RowResult* r : every_row) sim_faults += r->total.sim_faults;

  // Report.
  std::string report = table1_text(r1, rf) + "\n" + table2_text(r2, r2_plus) + "\n" + ablation_text(ablated) + "\n" +
                       claims_text(claims) +
                       claims_text(beyond_claims, "Beyond the paper (ours_plus; not the paper's claims):");
  const std::string faults = faults_text(every_row);
  if (!faults.empty()) report += "\n" + faults;
  report += "\nFigures: " + dir + "/fig5_reset.png" + (fig5 == 0 ? "" : " (failed)") + ", " + dir + "/fig7_stiffness.png" +
            (fig7 == 0 ? "" : " (failed)") + "; scenarios in " + dir + "/scenarios, CSV logs in " + logs + "\n";
  report += "Escalation (level 3: on ENTRAPPED, clearance 0.12 m and 0.6 x speed, assumed) on the net: " +
            success_text(net_level3) + " with it, " + success_text(r2[4]) + " without; mean distance " +
            fmt(net_level3.total.distance_m, "%.2f") + " vs " + fmt(r2[4].total.distance_m, "%.2f") + " m\n";
  report += "Vines (reported; paper: ours 1.65 m in 6.5 s, default 0.33 m then a fall): " + vines_text(vines[0]) + "; " +
            vines_text(vines[1]) + "\n";
  report += "Not reproducible in the planar simulator: a net caught sideways.\n";
  JsonWriter w;
  w.begin_object();
  auto write_row = [&w](const RowResult& r) {
    w.key(r.row.name).begin_object();
    w.key("success").value(r.total.successes);
    w.key("trials").value(r.total.trials);
    w.key("sim_faults").value(r.total.sim_faults);
    w.key("obstacles_cleared").value(r.total.cleared);
    w.key("obstacles_total").value(r.total.total);
    if (r.total.P_f_W) w.key("P_f_W").value(*r.total.P_f_W);
    if (r.total.P_o_W) w.key("P_o_W").value(*r.total.P_o_W);
    if (r.total.v_f_mps) w.key("v_f_mps").value(*r.total.v_f_mps);
    if (r.total.v_o_mps) w.key("v_o_mps").value(*r.total.v_o_mps);
    if (r.total.latency_s) w.key("detection_latency_s").value(*r.total.latency_s);
    w.key("retractions").value(r.total.retractions);
    w.key("false_detections").value(r.total.false_detections);
    w.end_object();
  };
  auto write_rows = [&w, &write_row](const char* key, const std::vector<const std::vector<RowResult>*>& parts) {
    w.key(key).begin_object();
    for (const std::vector<RowResult>* rows : parts)
      for (const RowResult& r : *rows) write_row(r);
    w.end_object();
  };
  auto write_claims = [&w](const char* key, const std::vector<Claim>& list) {
    w.key(key).begin_array();
    for (const Claim& c : list) {
      w.begin_object();
      w.key("claim").value(c.text);
      w.key("holds").value(c.holds);
      w.key("evidence").value(c.evidence);
      w.end_object();
    }
    w.end_array();
  };
  write_rows("table1", {&r1});
  write_rows("free_walks", {&rf});
  write_rows("table2", {&r2, &r2_plus});
  write_rows("vines_reported", {&vines});
  // The ablation: per variant, its row on each obstacle set ("all on" names
  // the ours_plus rows of Tables I and II, whose figures they are).
  w.key("ablation").begin_object();
  for (std::size_t v = 0; v < ablated.variants.size(); ++v) {
    w.key(ablated.variants[v].name).begin_object();
    w.key("label").value(ablated.variants[v].label);
    w.key("plus_parts").value(static_cast<int>(ablated.variants[v].parts));
    w.key("rows").begin_object();
    for (const RowResult* r : ablated.rows[v]) write_row(*r);
    w.end_object();
    w.end_object();
  }
  w.end_object();
  write_claims("claims", claims);
  write_claims("beyond_claims", beyond_claims);
  w.end_object();
  sim_runner::write_file_atomically(dir + "/paper.json", w.str());
  sim_runner::write_file_atomically(dir + "/paper.txt", report);
  out << report;
  if (sim_faults > 0) return kExitSimFault;
  return fig5 == 0 && fig7 == 0 ? kExitOk : 1;
}

}  // namespace sim_cli
