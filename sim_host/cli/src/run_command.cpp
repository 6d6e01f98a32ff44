#include "sim_cli/run_command.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <cstdlib>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <variant>

#include <signal.h>
#include <unistd.h>

#include "sim_cli/args.hpp"
#include "sim_cli/json_writer.hpp"
#include "sim_cli/progress.hpp"
#include "sim_cli/summary_timeline.hpp"
#include "sim_cli/trial_files.hpp"
#include "sim_runner/atomic_file.hpp"
#include "sim_runner/simulation_setup.hpp"
#include "sim_runner/trial.hpp"
#include "sim_runner/trial_log.hpp"

namespace sim_cli {

using sim_runner::Scenario;
using sim_runner::TrialMetrics;

namespace {

constexpr int kMaxTrials = 10000;

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

uint64_t parse_unsigned(const std::string& text, const std::string& option, uint64_t lo, uint64_t hi) {
  const std::string shown = sim_runner::shown_value(text);
  if (!all_digits(text)) throw UsageError(option + ": \"" + shown + "\" is not a whole number >= 0");
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE || v < lo || v > hi)
    throw UsageError(option + ": " + shown + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<uint64_t>(v);
}

/// The whole check before anything is written: the scenario reads, and runs today.
Scenario checked_scenario(const std::string& path) {
  try {
    Scenario s = sim_runner::load_scenario(path);
    sim_runner::check_runnable(s);
    return s;
  } catch (const sim_runner::ScenarioError& e) {
    throw UsageError(e.what());
  }
}

void write_fault(JsonWriter& w, const std::optional<untangle::sim::SimFault>& f) {
  w.key("fault");
  if (!f) {
    w.null_value();
    return;
  }
  w.begin_object();
  w.key("tick").value(f->tick);
  w.key("plant_step").value(f->plant_step);
  w.key("invariant").value(f->invariant);
  w.key("values").value(f->values);
  w.key("contact").value(f->contact);
  w.end_object();
}

/// The injected faults (fault_injection.hpp's kinds) and what came of them.
void write_fault_report(JsonWriter& w, const std::optional<sim_runner::FaultReport>& f) {
  if (!f) return;
  using untangle::sim::FaultKind;
  w.key("faults").begin_object();
  auto per_kind = [&](const char* key, const std::array<int64_t, untangle::sim::kFaultKindCount>& counts) {
    w.key(key).begin_object();
    for (int k = 0; k < untangle::sim::kFaultKindCount; ++k)
      if (counts[static_cast<std::size_t>(k)] != 0 || f->counts.events[static_cast<std::size_t>(k)] != 0)
        w.key(untangle::sim::fault_kind_name(static_cast<FaultKind>(k))).value(counts[static_cast<std::size_t>(k)]);
    w.end_object();
  };
  per_kind("events", f->counts.events);
  per_kind("injected_ticks", f->counts.injected_ticks);
  per_kind("flagged_in_time", f->counts.flagged);
  w.key("safe_mode_ticks").value(f->counts.safe_mode_ticks);
  w.key("zero_torque_leg_ticks").value(f->counts.zero_torque_leg_ticks);
  w.key("rejected_frames").value(f->counts.rejected_frames);
  w.key("progress_after_m").value(f->progress_after_m);
  w.key("response").value(f->response);
  w.end_object();
}

void write_trial(JsonWriter& w, const TrialMetrics& m) {
  const std::vector<TrialField> fields = trial_fields(m);
  w.begin_object();
  w.key("trial").value(m.trial);
  w.key("seed").value(m.seed);
  // outcome and success, then the fault objects, then the figures: summary.json's order.
  write_trial_field(w, fields[0]);
  write_trial_field(w, fields[1]);
  write_fault(w, m.fault);
  write_fault_report(w, m.faults);
  for (std::size_t i = 2; i < fields.size(); ++i) write_trial_field(w, fields[i]);
  if (!is_sim_fault(m)) write_trial_contacts(w, m);  // a sim_fault's contacts are not figures either
  w.end_object();
}

std::string cell(const std::optional<double>& v, const char* format) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

std::string table_row(const std::string& label, const std::string& seed, const std::string& outcome,
                      const std::string& cleared, const std::optional<double>& distance,
                      const std::optional<double>& duration, const std::optional<double>& pf,
                      const std::optional<double>& po, const std::optional<double>& vf, const std::optional<double>& vo,
                      int retractions, int false_det, int missed, const std::optional<double>& latency) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-6s %6s %-8s %7s %9s %9s %7s %7s %7s %7s %7d %5d %6d %9s\n", label.c_str(),
                seed.c_str(), outcome.c_str(), cleared.c_str(), cell(distance, "%.3f").c_str(),
                cell(duration, "%.3f").c_str(), cell(pf, "%.1f").c_str(), cell(po, "%.1f").c_str(),
                cell(vf, "%.3f").c_str(), cell(vo, "%.3f").c_str(), retractions, false_det, missed,
                cell(latency, "%.3f").c_str());
  return buf;
}

namespace fs = std::filesystem;

std::string shown(const fs::path& p) { return sim_runner::shown_value(p.string(), 1024); }

/// A name a run writes into its directory: summary.json and trial_<k>.*.
bool is_run_output(const std::string& name) { return name == "summary.json" || name.rfind("trial_", 0) == 0; }

}  // namespace

namespace {

/// Removes ".NAME.tmp.PID" and ".NAME.old.PID" beside `final_path` whose PID is
/// no process now (a run killed by a signal cannot remove its own).
void remove_stale_siblings(const fs::path& final_path) {
  const std::string stem = "." + final_path.filename().string() + ".";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(final_path.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(stem, 0) != 0) continue;
    const std::string rest = name.substr(stem.size());
    if (rest.rfind("tmp.", 0) != 0 && rest.rfind("old.", 0) != 0) continue;
    const std::string pid_text = rest.substr(4);
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9) continue;
    const long pid = std::stol(pid_text);
    if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) stale.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

}  // namespace

StagedDirectory::StagedDirectory(const std::string& final_dir, OwnOutput is_own_output, const std::string& command) {
  if (!is_own_output) is_own_output = &is_run_output;
  fs::path p = fs::path(final_dir).lexically_normal();
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec).lexically_normal();
  if (ec) throw UsageError(shown(p) + ": cannot resolve the output directory: " + ec.message());
  if (!abs.has_filename()) abs = abs.parent_path();  // "out/x/" names out/x
  final_ = abs;
  const fs::path cwd = fs::current_path(ec).lexically_normal();
  if (!ec) {
    // The run replaces the whole directory: never the one the user stands in, or an ancestor of it.
    const auto mismatch = std::mismatch(abs.begin(), abs.end(), cwd.begin(), cwd.end());
    if (mismatch.first == abs.end())
      throw UsageError(shown(final_dir) + ": is the current directory or holds it; " + command +
                       " replaces its --out directory whole: give a directory of its own (e.g. out/<name>)");
  }
  const fs::file_status st = fs::status(abs, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw UsageError(shown(final_dir) + ": exists and is not a directory");
    // Only a previous run's output is replaced: anything else in it is the user's.
    for (fs::directory_iterator it(abs, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (!is_own_output(name))
        throw UsageError(shown(final_dir) + ": holds \"" + sim_runner::shown_value(name) +
                         "\", which is not an output of sim_host " + command + "; " + command +
                         " replaces the whole directory: give another --out or move it");
    }
    if (ec) throw UsageError(shown(final_dir) + ": cannot read the existing output directory: " + ec.message());
  }
  const fs::path parent = abs.parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw UsageError(shown(parent) + ": cannot create the directory for --out " + shown(final_dir) + ": " + ec.message());
  remove_stale_siblings(abs);
  const std::string tag = std::to_string(static_cast<long>(::getpid()));
  temp_ = parent / ("." + abs.filename().string() + ".tmp." + tag);
  backup_ = parent / ("." + abs.filename().string() + ".old." + tag);
  fs::remove_all(temp_, ec);  // a crashed run of the same pid
  ec.clear();
  if (!fs::create_directory(temp_, ec) || ec)
    throw UsageError(shown(final_dir) + ": cannot write the output: cannot create " + shown(temp_) + " beside it: " +
                     (ec ? ec.message() : std::string("it exists")));
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(temp_, ec);
}

void StagedDirectory::commit() {
  std::error_code ec;
  const bool had_old = fs::exists(final_, ec);
  if (had_old) {
    fs::remove_all(backup_, ec);
    fs::rename(final_, backup_, ec);
    if (ec) throw UsageError(shown(final_) + ": cannot move the previous output aside: " + ec.message());
  }
  fs::rename(temp_, final_, ec);
  if (ec) {
    std::error_code back;
    if (had_old) fs::rename(backup_, final_, back);
    throw UsageError(shown(final_) + ": cannot move the new output into place: " + ec.message());
  }
  committed_ = true;
  if (had_old) fs::remove_all(backup_, ec);
}

namespace {

std::string trial_csv_path(const std::string& dir, int trial) { return dir + "/trial_" + std::to_string(trial) + ".csv"; }
std::string trial_replay_path(const std::string& dir, int trial) {
  return dir + "/trial_" + std::to_string(trial) + ".replay";
}

}  // namespace

bool is_sim_fault(const TrialMetrics& m) { return m.fault.has_value() || m.outcome == "sim_fault"; }

namespace {

/// What held a stalled or timed-out trial, by surface ("torso", "hip_pod",
/// "lower_link", ...; the leg is in summary.json's held_by): the column a
/// sweep's failures are sorted by. Empty for a trial nothing held.
std::string held_on(const TrialMetrics& m) {
  if (!m.held_by || (m.outcome != "stall" && m.outcome != "timeout")) return "";
  return m.held_by->torso() ? "torso" : untangle::sim::contact_feature_name(m.held_by->feature);
}

}  // namespace

std::vector<TrialField> trial_fields(const TrialMetrics& m) {
  using Value = decltype(TrialField::value);
  auto optional = [](const std::optional<double>& v) { return v ? Value(*v) : Value(); };
  auto count = [](int v) { return Value(static_cast<int64_t>(v)); };
  std::vector<TrialField> f = {{"outcome", Value(m.outcome)},
                               {"success", Value(m.success)},
                               {"obstacles_cleared", count(m.obstacles_cleared)},
                               {"obstacles_total", count(m.obstacles_total)},
                               {"distance_m", Value(m.distance_m)},
                               {"duration_s", Value(m.duration_s)},
                               {"P_f_W", optional(m.P_f_W)},
                               {"P_o_W", optional(m.P_o_W)},
                               {"v_f_mps", optional(m.v_f_mps)},
                               {"v_o_mps", optional(m.v_o_mps)},
                               {"energy_per_m_Jpm", optional(m.energy_per_m_Jpm)},
                               {"retractions", count(m.retractions)},
                               {"true_detections", count(m.true_detections)},
                               {"false_detections", count(m.false_detections)},
                               {"missed_detections", count(m.missed_detections)},
                               {"contact_episodes", count(m.contact_episodes)},
                               {"detection_latency_s", optional(m.detection_latency_s)},
                               {"held_on", held_on(m)}};
  if (is_sim_fault(m)) {
    // Its figures are not figures: every one null, the obstacle count kept.
    for (TrialField& field : f) {
      const std::string key = field.key;
      if (key == "success") field.value = false;
      else if (key != "outcome" && key != "obstacles_total") field.value = Value();
    }
  }
  return f;
}

void write_trial_field(JsonWriter& w, const TrialField& f) {
  w.key(f.key);
  std::visit(
      [&w](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          w.null_value();
        } else {
          w.value(v);
        }
      },
      f.value);
}

void check_figures_finite(const TrialMetrics& m) {
  if (is_sim_fault(m)) return;  // its figures are never written
  const auto figures = sim_runner::trial_figures_of(m);
  auto refuse = [&m](const std::string& key, double v) {
    throw std::runtime_error("trial " + std::to_string(m.trial) + " (seed " + std::to_string(m.seed) + "): " + key + " is " +
                             (std::isnan(v) ? "nan" : v > 0.0 ? "+inf" : "-inf") +
                             ", not a figure, and the simulator reported no sim_fault for it; nothing was written");
  };
  for (const sim_runner::TrialFigure& f : figures)
    if (f.value && !std::isfinite(*f.value)) refuse(f.key, *f.value);
  for (std::size_t i = 0; i < m.latencies_s.size(); ++i)
    if (!std::isfinite(m.latencies_s[i])) refuse("latencies_s[" + std::to_string(i) + "]", m.latencies_s[i]);
}

std::string fault_line(const TrialMetrics& m) {
  std::string line = "trial " + std::to_string(m.trial) + " (seed " + std::to_string(m.seed) + "): sim_fault";
  if (m.fault) {
    const untangle::sim::SimFault& f = *m.fault;
    line += " at tick " + std::to_string(f.tick) + " (plant step " + std::to_string(f.plant_step) + "): " + f.invariant;
    if (!f.values.empty()) line += ": " + f.values;
    line += "; contact: " + (f.contact.empty() ? std::string("none") : f.contact);
  }
  return line + "; not a result, its figures are left out\n";
}

std::string fault_lines(const std::vector<TrialMetrics>& trials) {
  std::string t;
  for (const TrialMetrics& m : trials)
    if (is_sim_fault(m)) t += fault_line(m);
  return t;
}

Aggregate aggregate_of(const std::vector<TrialMetrics>& trials) {
  Aggregate a;
  std::vector<std::optional<double>> distance, duration, pf, po, vf, vo, epm;
  double latency_sum = 0.0;
  std::size_t latency_n = 0;
  for (const TrialMetrics& m : trials) {
    ++a.trials;
    if (is_sim_fault(m)) {
      ++a.sim_faults;  // a fault is never a figure: nothing else of it counts
      continue;
    }
    a.successes += m.success ? 1 : 0;
    a.cleared += m.obstacles_cleared;
    a.total += m.obstacles_total;
    a.retractions += m.retractions;
    a.true_detections += m.true_detections;
    a.false_detections += m.false_detections;
    a.missed += m.missed_detections;
    a.episodes += m.contact_episodes;
    distance.push_back(m.distance_m);
    duration.push_back(m.duration_s);
    pf.push_back(m.P_f_W);
    po.push_back(m.P_o_W);
    vf.push_back(m.v_f_mps);
    vo.push_back(m.v_o_mps);
    epm.push_back(m.energy_per_m_Jpm);
    for (double l : m.latencies_s) latency_sum += l;
    latency_n += m.latencies_s.size();
  }
  a.distance_m = sim_runner::mean_of(distance);
  a.duration_s = sim_runner::mean_of(duration);
  a.P_f_W = sim_runner::mean_of(pf);
  a.P_o_W = sim_runner::mean_of(po);
  a.v_f_mps = sim_runner::mean_of(vf);
  a.v_o_mps = sim_runner::mean_of(vo);
  a.energy_per_m_Jpm = sim_runner::mean_of(epm);
  if (latency_n > 0) a.latency_s = latency_sum / static_cast<double>(latency_n);
  return a;
}

const char* run_usage() {
  return "usage: sim_host run SCENARIO.yaml [--trials N] [--seed S] [--out DIR] [--record] [--log csv|none]\n"
         "\n"
         "Runs N trials (default 1) of the scenario; trial k uses seed S + k (S defaults to sim.seed).\n"
         "Writes DIR/summary.json and, unless --log none, DIR/trial_<k>.csv (DIR defaults to\n"
         "out/<scenario name>), and prints a summary table. --record also writes DIR/trial_<k>.replay:\n"
         "the board's exact inputs and outputs at every tick (firmware/REPLAY_FORMAT.md), which the\n"
         "firmware image replays under QEMU. A bad scenario is one error line naming the file, the\n"
         "line and the rule; exit status 2, and nothing is written.\n"
         "\n"
         "The run is written into a hidden directory beside DIR and renamed to DIR at the end, so DIR\n"
         "holds one whole run or the previous one (DIR may hold only a run's output: summary.json,\n"
         "trial_*). Trial k's seed is S + k, so S may be at most 2^64 - N.\n"
         "\n"
         "exit status: 0 every trial ran (success or not); 2 bad command line, scenario or output\n"
         "directory (unwritable, not a directory, holding other files); 3 a trial ended in a sim_fault\n"
         "(the plant left physics: the trial's figures are null and left out of the aggregate, the fault\n"
         "is in summary.json and under the table; summary.json is still written); 1 internal error.\n";
}

RunArgs parse_run_args(const std::vector<std::string>& args) {
  // --record is the one flag without a value: take it out before the scan.
  RunArgs r;
  std::vector<std::string> rest;
  for (const std::string& a : args) {
    if (a == "--record") {
      if (r.record) throw UsageError("--record: given more than once");
      r.record = true;
    } else {
      rest.push_back(a);
    }
  }
  const ScannedOptions o = scan_options(rest, {"--trials", "--seed", "--out", "--log"});
  if (o.help) {
    r.help = true;
    return r;
  }
  if (o.positionals.empty()) throw UsageError("missing the scenario file (sim_host run SCENARIO.yaml)");
  if (o.positionals.size() > 1) throw UsageError("one scenario file at a time (got \"" + sim_runner::shown_value(o.positionals[1]) + "\" too)");
  r.scenario_path = o.positionals.front();
  if (auto it = o.values.find("--trials"); it != o.values.end())
    r.trials = static_cast<int>(parse_unsigned(it->second, "--trials", 1, kMaxTrials));
  if (auto it = o.values.find("--seed"); it != o.values.end()) r.seed = parse_unsigned(it->second, "--seed", 0, UINT64_MAX);
  if (auto it = o.values.find("--out"); it != o.values.end()) {
    if (it->second.empty()) throw UsageError("--out: empty directory name");
    r.out_dir = it->second;
  }
  if (auto it = o.values.find("--log"); it != o.values.end()) {
    if (it->second == "csv") {
      r.log_csv = true;
    } else if (it->second == "none") {
      r.log_csv = false;
    } else {
      throw UsageError("--log: \"" + sim_runner::shown_value(it->second) + "\" is not csv or none");
    }
  }
  return r;
}

std::string summary_json(const Scenario& s, uint64_t base_seed, const std::vector<TrialMetrics>& trials) {
  const Aggregate a = aggregate_of(trials);
  JsonWriter w;
  w.begin_object();
  w.key("format").value("untangle.sim_host.summary");
  w.key("version").value(1);
  w.key("scenario").value(s.name);
  w.key("scenario_file").value(s.file);
  w.key("strategy").value(sim_runner::strategy_name(s.controller.strategy));
  w.key("base_seed").value(base_seed);
  w.key("trials").value(a.trials);
  w.key("aggregate").begin_object();
  w.key("success").value(a.successes);
  w.key("sim_faults").value(a.sim_faults);
  w.key("obstacles_cleared").value(a.cleared);
  w.key("obstacles_total").value(a.total);
  w.key("distance_m").value(a.distance_m);
  w.key("duration_s").value(a.duration_s);
  w.key("P_f_W").value(a.P_f_W);
  w.key("P_o_W").value(a.P_o_W);
  w.key("v_f_mps").value(a.v_f_mps);
  w.key("v_o_mps").value(a.v_o_mps);
  w.key("energy_per_m_Jpm").value(a.energy_per_m_Jpm);
  w.key("retractions").value(a.retractions);
  w.key("true_detections").value(a.true_detections);
  w.key("false_detections").value(a.false_detections);
  w.key("missed_detections").value(a.missed);
  w.key("contact_episodes").value(a.episodes);
  w.key("detection_latency_s").value(a.latency_s);
  w.end_object();
  w.key("per_trial").begin_array();
  for (const TrialMetrics& m : trials) write_trial(w, m);
  w.end_array();
  w.end_object();
  return w.str() + "\n";
}

std::string summary_table(const Scenario& s, uint64_t base_seed, const std::string& out_dir,
                          const std::vector<TrialMetrics>& trials) {
  std::string t = "scenario " + s.name + " (strategy " + sim_runner::strategy_name(s.controller.strategy) + "), " +
                  std::to_string(trials.size()) + " trial(s) from seed " + std::to_string(base_seed) + " -> " + out_dir +
                  "\n";
  if (!s.obstacles.empty()) {
    t += "contact geometry (" + s.robot + "):";
    for (const std::string& line : sim_runner::contact_geometry_lines(s)) t += " " + line + ";";
    t += "\n";
  }
  char head[256];
  std::snprintf(head, sizeof head, "%-6s %6s %-8s %7s %9s %9s %7s %7s %7s %7s %7s %5s %6s %9s\n", "trial", "seed",
                "outcome", "cleared", "dist_m", "time_s", "P_f_W", "P_o_W", "v_f", "v_o", "retract", "false", "missed",
                "latency_s");
  t += head;
  for (const TrialMetrics& m : trials) {
    if (is_sim_fault(m)) {
      char row[256];
      std::snprintf(row, sizeof row, "%-6s %6s %-8s %7s %9s %9s %7s %7s %7s %7s %7s %5s %6s %9s\n", std::to_string(m.trial).c_str(),
                    std::to_string(m.seed).c_str(), "sim_fault", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-");
      t += row;
      continue;
    }
    t += table_row(std::to_string(m.trial), std::to_string(m.seed), m.outcome,
                   std::to_string(m.obstacles_cleared) + "/" + std::to_string(m.obstacles_total), m.distance_m,
                   m.duration_s, m.P_f_W, m.P_o_W, m.v_f_mps, m.v_o_mps, m.retractions, m.false_detections,
                   m.missed_detections, m.detection_latency_s);
  }
  const Aggregate a = aggregate_of(trials);
  t += table_row("all", "", std::to_string(a.successes) + "/" + std::to_string(a.trials),
                 std::to_string(a.cleared) + "/" + std::to_string(a.total), a.distance_m, a.duration_s, a.P_f_W, a.P_o_W,
                 a.v_f_mps, a.v_o_mps, a.retractions, a.false_detections, a.missed, a.latency_s);
  t += held_by_lines(trials);
  t += fault_lines(trials);
  return t;
}

int run_run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const RunArgs r = parse_run_args(args);
  if (r.help) {
    out << run_usage();
    return kExitOk;
  }
  const Scenario s = checked_scenario(r.scenario_path);
  // A replay file records the float board's outputs as the reference the
  // firmware images check against (firmware/REPLAY_FORMAT.md); a Q20 run's
  // outputs would make the fixed-point image check itself.
  if (r.record && s.controller.fixed_point_board)
    throw UsageError("--record: " + sim_runner::shown_value(r.scenario_path, 1024) +
                     ": controller.board is q20; replay files record the float board (the reference), record with board: float");
  const uint64_t base_seed = r.seed.value_or(s.sim.seed);
  // Trial k runs seed + k: the last trial's seed must not wrap past 2^64 - 1.
  const uint64_t largest_seed = UINT64_MAX - static_cast<uint64_t>(r.trials - 1);
  if (base_seed > largest_seed) {
    const std::string rule = std::to_string(base_seed) + " would wrap: trial k runs seed + k, and with " +
                             std::to_string(r.trials) + " trial(s) the largest seed is " + std::to_string(largest_seed);
    if (r.seed) throw UsageError("--seed: " + rule);
    throw UsageError(s.message("sim.seed", rule));
  }
  const std::string dir = r.out_dir.empty() ? "out/" + s.name : r.out_dir;

  // Everything is checked: only now does anything appear on disk. The run is
  // written whole into a directory beside DIR and renamed into place at the
  // end: a run that fails midway leaves the previous DIR as it was.
  std::vector<TrialMetrics> results;
  try {
    StagedDirectory staged(dir);
    const std::string work = staged.path().string();
    // On stderr, after the output directory is accepted (a refusal stays one line).
    Progress progress(err, "run " + s.name, static_cast<uint64_t>(r.trials), is_terminal(err));
    for (int k = 0; k < r.trials; ++k) {
      const uint64_t seed = sim_runner::trial_seed(base_seed, k);
      std::unique_ptr<sim_runner::CsvTrialLog> csv;
      std::unique_ptr<sim_runner::ReplaySink> replay;
      sim_runner::SinkList sinks;
      if (r.log_csv) sinks.add((csv = std::make_unique<sim_runner::CsvTrialLog>(trial_csv_path(work, k))).get());
      if (r.record) sinks.add((replay = std::make_unique<sim_runner::ReplaySink>(trial_replay_path(work, k))).get());
      results.push_back(sim_runner::run_trial(s, k, seed, sinks.empty() ? nullptr : &sinks));
      check_figures_finite(results.back());
      if (csv) commit_trial_log(*csv);
      if (replay) replay->commit();
      progress.advance();
    }
    progress.finish();
    sim_runner::write_file_atomically(work + "/summary.json", summary_json(s, base_seed, results));
    staged.commit();
  } catch (const sim_runner::OutputError& e) {
    // A disk that refuses the output is the user's to fix, like a bad option.
    throw UsageError(e.what());
  }
  out << summary_table(s, base_seed, dir, results);
  return aggregate_of(results).sim_faults > 0 ? kExitSimFault : kExitOk;
}

}  // namespace sim_cli
