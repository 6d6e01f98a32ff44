// `sim_host paper`: the paper's Tables I and II, Figs. 5 and 7 and its
// headline claims, reproduced in the simulator (see paper_command.cpp), with
// ours_plus beside ours and its ablation (beyond the paper).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace sim_cli {

const char* paper_usage();
int run_paper(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// One scenario the paper run runs: its name (also its file's, under
/// DIR/scenarios, without ".yaml"), its YAML text and how many trials.
struct PaperScenario {
  std::string name;
  std::string text;
  int trials = 0;
};

/// Table I's rows on the 4-bungee course, "table1_<strategy>": the paper's
/// five strategies in the paper's order, then ours_plus.
std::vector<PaperScenario> paper_table1_scenarios();

/// One configuration of ours_plus in the ablation: its label in the table
/// ("all on", "without <name>", "all off"), its name in file names and JSON
/// ("all_on", "without_<name>", "all_off") and the PlusPart bits it keeps on.
struct PlusVariant {
  std::string label;
  std::string name;
  uint8_t parts = 0;
};

/// All on, then each entry of untangle::kPlusPartNames switched off in turn
/// (in the table's order), then all off (= ours, bit for bit).
std::vector<PlusVariant> plus_variants();

/// The ablation's scenarios: ours_plus under every variant but "all on" (its
/// rows are the ours_plus rows of Tables I and II) on every obstacle set of
/// the tables (the Table I course, then Table II's soft, rope, rigid, mixed,
/// net), named "ablation/<set>_<variant>", variant-major. Every plus_ key is
/// written out, true or false.
std::vector<PaperScenario> paper_ablation_scenarios();

}  // namespace sim_cli
