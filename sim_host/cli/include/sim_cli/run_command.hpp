// `sim_host run SCENARIO.yaml [--trials N] [--seed S] [--out DIR] [--record] [--log csv|none]`
// (docs/SCENARIO.md): runs the trials of one scenario, writes
// DIR/summary.json and (unless --log none) DIR/trial_<k>.csv, and prints a
// summary table. A bad command line or scenario is one error line and exit
// status 2, and then nothing is written: the scenario is read and checked
// completely, and the run refused or accepted, before DIR is created.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "sim_cli/json_writer.hpp"
#include "sim_runner/metrics.hpp"
#include "sim_runner/scenario.hpp"

namespace sim_cli {

struct RunArgs {
  bool help = false;
  std::string scenario_path;
  int trials = 1;
  std::optional<uint64_t> seed;   ///< overrides sim.seed
  std::string out_dir;            ///< empty: out/<scenario name>
  bool record = false;
  bool log_csv = true;
};

/// Parses the words after "run"; throws UsageError.
RunArgs parse_run_args(const std::vector<std::string>& args);

/// Sums and means over the trials (the rules are in sim_runner/metrics.hpp).
struct Aggregate {
  int trials = 0;
  int successes = 0;
  int cleared = 0;
  int total = 0;
  int retractions = 0;
  int true_detections = 0;
  int false_detections = 0;
  int missed = 0;
  int episodes = 0;
  int sim_faults = 0;  ///< trials that ended in a sim_fault: counted here and in `trials`, in nothing else
  std::optional<double> distance_m, duration_s, P_f_W, P_o_W, v_f_mps, v_o_mps, energy_per_m_Jpm, latency_s;
};
Aggregate aggregate_of(const std::vector<sim_runner::TrialMetrics>& trials);

/// A trial that ended in a sim_fault (outcome "sim_fault" or a fault record):
/// its figures are not figures.
bool is_sim_fault(const sim_runner::TrialMetrics& m);

/// Throws std::runtime_error naming the trial and the key if a figure of a
/// trial that is not a sim_fault is not finite (the simulator should have
/// reported a sim_fault; the JSON writer would refuse the number).
void check_figures_finite(const sim_runner::TrialMetrics& m);

/// One scalar of a trial as summary.json's per_trial writes it, after "trial"
/// and "seed" (besides them only the objects fault, faults and the contact
/// timeline): the one list `run` and the sweep's rows (trials.csv, trials.json)
/// both walk. A sim_fault trial has every figure null (obstacles_total kept).
struct TrialField {
  const char* key;
  std::variant<std::monostate, bool, int64_t, double, std::string> value;  ///< monostate: null
};
std::vector<TrialField> trial_fields(const sim_runner::TrialMetrics& m);
/// `"key": value` into the current object.
void write_trial_field(JsonWriter& w, const TrialField& f);

/// One line per sim_fault trial (tick, plant step, invariant, values, contact).
std::string fault_lines(const std::vector<sim_runner::TrialMetrics>& trials);

/// A run's output directory, built whole beside its final place (a hidden
/// sibling) and renamed into place by commit(); destroyed without commit(),
/// the sibling is removed and the previous directory is untouched. Refuses
/// (UsageError, naming the path and the OS reason) a directory it cannot
/// create, a path that is a file, the current directory or an ancestor of it,
/// and an existing directory that holds anything but a run's output
/// (summary.json, trial_*): the whole directory is replaced. A staging or
/// backup sibling left by a killed run (".NAME.tmp.PID", ".NAME.old.PID" of a
/// process that no longer exists) is removed when the next one starts.
class StagedDirectory {
 public:
  /// `is_own_output(name)`: a file name this command writes, which a new
  /// output may replace (default: a run's, summary.json and trial_*);
  /// `command` names the command in the refusals ("run", "sweep", ...).
  using OwnOutput = std::function<bool(const std::string& name)>;
  explicit StagedDirectory(const std::string& final_dir, OwnOutput is_own_output = {}, const std::string& command = "run");
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  /// Where to write now.
  const std::filesystem::path& path() const { return temp_; }
  void commit();

 private:
  std::filesystem::path final_, temp_, backup_;
  bool committed_ = false;
};

const char* run_usage();

/// summary.json for the trials of one run (per trial and aggregate).
std::string summary_json(const sim_runner::Scenario& s, uint64_t base_seed,
                         const std::vector<sim_runner::TrialMetrics>& trials);

/// The table printed at the end of a run.
std::string summary_table(const sim_runner::Scenario& s, uint64_t base_seed, const std::string& out_dir,
                          const std::vector<sim_runner::TrialMetrics>& trials);

/// The subcommand.
int run_run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace sim_cli
