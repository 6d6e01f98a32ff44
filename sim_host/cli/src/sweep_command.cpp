#include "sim_cli/sweep_command.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sim_cli/args.hpp"
#include "sim_cli/json_writer.hpp"
#include "sim_cli/progress.hpp"
#include "sim_cli/python_script.hpp"
#include "sim_cli/run_command.hpp"
#include "sim_runner/atomic_file.hpp"
#include "sim_runner/simulation_setup.hpp"
#include "sim_runner/trial.hpp"

#include "hal/version.hpp"

namespace sim_cli {

using sim_runner::Sweep;
using sim_runner::TrialMetrics;

namespace {

constexpr unsigned kMaxThreads = 1024;
constexpr const char* kShardFile = "shard.txt";
constexpr const char* kShardMagic = "untangle.sim_host.sweep_shard 1";
/// The per-point table is printed up to this many points (a larger sweep prints the totals).
constexpr std::size_t kMaxTablePoints = 100;

uint64_t parse_whole(const std::string& text, const std::string& what, uint64_t lo, uint64_t hi) {
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) throw UsageError(what + ": \"" + sim_runner::shown_value(text) + "\" is not a whole number >= 0");
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE || v < lo || v > hi)
    throw UsageError(what + ": " + sim_runner::shown_value(text) + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return static_cast<uint64_t>(v);
}

/// Takes a flag without a value out of `args`; true if it was there.
bool take_flag(std::vector<std::string>& args, const std::string& flag) {
  bool found = false;
  for (auto it = args.begin(); it != args.end();) {
    if (*it == flag) {
      if (found) throw UsageError(flag + ": given more than once");
      found = true;
      it = args.erase(it);
    } else {
      ++it;
    }
  }
  return found;
}

/// The plots scripts/plot_sweep.py may write, as it declares them (`--outputs`).
std::vector<std::string> sweep_plot_names() {
  std::string listed;
  const ScriptResult r = run_python_script("plot_sweep.py", {"--outputs"}, &listed);
  if (r.status != 0)
    throw std::runtime_error("scripts/plot_sweep.py --outputs failed (exit " + std::to_string(r.status) +
                             "): " + r.last_error_line());
  std::vector<std::string> v;
  std::istringstream in(listed);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) v.push_back(line);
  return v;
}

/// A file a sweep or merge writes into its directory: an existing directory
/// holding only these is a previous sweep's output, which a new one replaces.
/// The plot names are asked of the script once, and only if a file needs them.
StagedDirectory::OwnOutput sweep_output_test() {
  auto plots = std::make_shared<std::optional<std::vector<std::string>>>();
  return [plots](const std::string& name) {
    if (name == "trials.csv" || name == "trials.json" || name == kShardFile) return true;
    if (!*plots) *plots = sweep_plot_names();
    return std::find((*plots)->begin(), (*plots)->end(), name) != (*plots)->end();
  };
}

// ---------------------------------------------------------------- rows

std::string csv_cell(const std::string& text) {
  std::string t = text;
  std::replace(t.begin(), t.end(), '\n', ' ');  // one row, one line: merge splits by line
  std::replace(t.begin(), t.end(), '\r', ' ');
  if (t.find_first_of(",\"") == std::string::npos) return t;
  std::string q = "\"";
  for (char c : t) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_value(const TrialField& f) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return "";
        } else if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, int64_t>) {
          return std::to_string(v);
        } else if constexpr (std::is_same_v<T, double>) {
          return JsonWriter::format_number(v);
        } else {
          return csv_cell(v);
        }
      },
      f.value);
}

/// An axis value in JSON: a number, true/false, or the name as a string.
void write_axis_value(JsonWriter& w, const std::string& text) {
  if (is_decimal_number(text)) {
    w.value(std::strtod(text.c_str(), nullptr));
  } else if (text == "true" || text == "false") {
    w.value(text == "true");
  } else {
    w.value(text);
  }
}

std::optional<std::string> fault_text(const TrialMetrics& m) {
  if (!is_sim_fault(m)) return std::nullopt;
  return m.fault ? m.fault->invariant : std::string("sim_fault");
}

/// One job's row, as a trials.csv line and a trials.json line (both without newline).
struct Row {
  std::size_t job = 0;
  std::string csv;
  std::string json;
  const std::string* dir = nullptr;  ///< merge: the shard directory it came from
};

/// A point's axis values as trials.csv's cells ("0.14,ours").
std::string axis_cells(const std::vector<std::string>& values) {
  std::string t;
  for (std::size_t a = 0; a < values.size(); ++a) t += (a ? "," : "") + csv_cell(values[a]);
  return t;
}

/// The digest of every point's axis cells, in point order: shard.txt carries
/// it, and merge recomputes it from the rows (a tampered axis cell differs).
std::string values_digest(const std::vector<std::string>& cells_per_point) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (const std::string& cells : cells_per_point)
    for (unsigned char c : cells + "\n") {
      h ^= c;
      h *= 1099511628211ull;
    }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

/// A row's JSON object up to and including its axis values.
void write_row_head(JsonWriter& w, const std::vector<std::string>& axis_keys, std::size_t point, int64_t trial, uint64_t seed,
                    const std::vector<std::string>& values) {
  w.key("point").value(point);
  w.key("trial").value(trial);
  w.key("seed").value(seed);
  for (std::size_t a = 0; a < axis_keys.size(); ++a) {
    w.key(axis_keys[a]);
    write_axis_value(w, values[a]);
  }
}

std::vector<std::string> axis_keys_of(const Sweep& sweep) {
  std::vector<std::string> k;
  for (const sim_runner::SweepAxis& a : sweep.axes) k.push_back(a.key);
  return k;
}

Row row_of(const Sweep& sweep, std::size_t job, const TrialMetrics& m) {
  const std::size_t point = job / static_cast<std::size_t>(sweep.trials);
  const std::vector<TrialField> fields = trial_fields(m);
  const std::optional<std::string> fault = fault_text(m);
  Row r;
  r.job = job;
  r.csv = std::to_string(point) + "," + std::to_string(m.trial) + "," + std::to_string(m.seed);
  if (!sweep.points[point].values.empty()) r.csv += "," + axis_cells(sweep.points[point].values);
  for (const TrialField& f : fields) r.csv += "," + csv_value(f);
  r.csv += "," + (fault ? csv_cell(*fault) : std::string());
  JsonWriter w(0);
  w.begin_object(JsonWriter::Layout::kInline);
  write_row_head(w, axis_keys_of(sweep), point, m.trial, m.seed, sweep.points[point].values);
  for (const TrialField& f : fields) write_trial_field(w, f);
  w.key("fault");
  if (fault) {
    w.value(*fault);
  } else {
    w.null_value();
  }
  w.end_object();
  r.json = w.str();
  return r;
}

/// trials.json up to and including its `"rows": [` line: the same for every
/// shard of a sweep and for the whole run (no path, no shard in it).
std::string json_head(const Sweep& sweep) {
  JsonWriter axes(0);
  axes.begin_array(JsonWriter::Layout::kInline);
  for (const sim_runner::SweepAxis& a : sweep.axes) {
    axes.begin_object(JsonWriter::Layout::kInline);
    axes.key("key").value(a.key);
    if (a.sampled) {
      axes.key("sampled").begin_array(JsonWriter::Layout::kInline).value(a.lo).value(a.hi).end_array();
    } else {
      axes.key("values").begin_array(JsonWriter::Layout::kInline);
      for (const std::string& v : a.values) write_axis_value(axes, v);
      axes.end_array();
    }
    axes.end_object();
  }
  axes.end_array();
  JsonWriter columns(0);
  columns.begin_array(JsonWriter::Layout::kInline);
  for (const std::string& c : sweep_columns(sweep)) columns.value(c);
  columns.end_array();
  return "{\"format\": \"untangle.sim_host.sweep\", \"version\": 1,\n"
         " \"sweep\": " + JsonWriter::quote(sweep.name) + ", \"identity\": \"" + sweep.identity + "\",\n" +
         " \"points\": " + std::to_string(sweep.points.size()) + ", \"trials_per_point\": " + std::to_string(sweep.trials) +
         ", \"grid_points\": " + std::to_string(sweep.grid_points) + ", \"samples\": " + std::to_string(sweep.samples) + ",\n" +
         " \"axes\": " + axes.str() + ",\n" + " \"columns\": " + columns.str() + ",\n" + " \"rows\": [\n";
}

constexpr const char* kJsonTail = "]}\n";

std::string csv_header(const Sweep& sweep) {
  std::string h;
  for (const std::string& c : sweep_columns(sweep)) h += (h.empty() ? "" : ",") + csv_cell(c);
  return h + "\n";
}

/// The two files from a header, the rows in job order, and a JSON head.
void write_tables(const std::string& dir, const std::string& header, const std::string& head, const std::vector<const Row*>& rows) {
  std::string csv = header;
  std::string json = head;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    csv += rows[i]->csv + "\n";
    json += rows[i]->json + (i + 1 < rows.size() ? ",\n" : "\n");
  }
  json += kJsonTail;
  sim_runner::write_file_atomically(dir + "/trials.csv", csv);
  sim_runner::write_file_atomically(dir + "/trials.json", json);
}

/// scripts/plot_sweep.py on DIR; false (and one line on err) when it failed.
bool plot(const std::string& dir, const std::string& command, std::ostream& err) {
  return run_plot_script(command, "plot_sweep.py", {dir}, err);
}

std::string default_dir(const Sweep& sweep, const std::optional<ShardSpec>& shard) {
  std::string d = "out/sweep/" + sweep.name;
  // Beside the merged directory, never inside it: a merge replaces its directory whole.
  if (shard) d += "-shard-" + std::to_string(shard->index) + "-of-" + std::to_string(shard->count);
  return d;
}

std::string fmt(const std::optional<double>& v, const char* format) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

/// Per point: success, faults and the mean figures (aggregate_of, as `run` counts them).
std::string point_table(const Sweep& sweep, const std::vector<std::size_t>& jobs, const std::vector<TrialMetrics>& results) {
  std::map<std::size_t, std::vector<TrialMetrics>> by_point;
  for (std::size_t i = 0; i < jobs.size(); ++i) by_point[jobs[i] / static_cast<std::size_t>(sweep.trials)].push_back(results[i]);
  std::string t;
  char line[512];
  std::snprintf(line, sizeof line, "%-6s %-9s %6s %7s %7s %6s %6s  %s\n", "point", "success", "faults", "P_f_W", "P_o_W", "v_f",
                "v_o", "values");
  t += line;
  for (const auto& [point, trials] : by_point) {
    const Aggregate a = aggregate_of(trials);
    std::snprintf(line, sizeof line, "%-6zu %-9s %6d %7s %7s %6s %6s  %s\n", point,
                  (std::to_string(a.successes) + "/" + std::to_string(a.trials)).c_str(), a.sim_faults,
                  fmt(a.P_f_W, "%.1f").c_str(), fmt(a.P_o_W, "%.1f").c_str(), fmt(a.v_f_mps, "%.3f").c_str(),
                  fmt(a.v_o_mps, "%.3f").c_str(), sweep.values_text(point).c_str());
    t += line;
  }
  return t;
}

/// Runs the jobs on `threads` threads; results[i] is jobs[i]'s trial (its
/// contact timeline dropped: rows and the table need only the scalars).
std::vector<TrialMetrics> run_jobs(const Sweep& sweep, const std::vector<std::size_t>& jobs, unsigned threads, Progress& progress) {
  std::vector<TrialMetrics> results(jobs.size());
  std::vector<std::string> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs.size() || failed.load()) return;
      const std::size_t point = jobs[i] / static_cast<std::size_t>(sweep.trials);
      const int trial = static_cast<int>(jobs[i] % static_cast<std::size_t>(sweep.trials));
      try {
        const sim_runner::Scenario s = sweep.scenario(point);
        TrialMetrics m = sim_runner::run_trial(s, trial, sim_runner::trial_seed(sweep.points[point].base_seed, trial), nullptr);
        check_figures_finite(m);
        m.contact_timeline.clear();
        m.contact_timeline.shrink_to_fit();
        results[i] = std::move(m);
      } catch (const std::exception& e) {
        errors[i] = "point " + std::to_string(point) + " (" + sweep.values_text(point) + "), trial " + std::to_string(trial) +
                    ": " + e.what();
        failed.store(true);
      }
      progress.advance();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const std::string& e : errors)
    if (!e.empty()) throw std::runtime_error(e + "; nothing was written");
  return results;
}

}  // namespace

ShardSpec parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw UsageError("--shard: \"" + sim_runner::shown_value(text) + "\" is not K/N (shard K of N, e.g. 2/4)");
  ShardSpec s;
  s.count = parse_whole(text.substr(slash + 1), "--shard: N", 1, kMaxShards);
  s.index = parse_whole(text.substr(0, slash), "--shard: K", 1, kMaxShards);
  if (s.index > s.count)
    throw UsageError("--shard: " + sim_runner::shown_value(text) + ": K must be in [1, N] (shards are numbered 1 to N)");
  return s;
}

std::vector<std::string> sweep_columns(const Sweep& sweep) {
  std::vector<std::string> c = {"point", "trial", "seed"};
  for (const sim_runner::SweepAxis& a : sweep.axes) c.push_back(a.key);
  for (const TrialField& f : trial_fields(TrialMetrics{})) c.push_back(f.key);
  c.push_back("fault");
  return c;
}

const char* sweep_usage() {
  return "usage: sim_host sweep SWEEP.yaml [-j N] [--shard K/N] [--out DIR] [--trials T] [--seed S] [--no-plot]\n"
         "\n"
         "Runs a base scenario at every point of a sweep file (docs/SWEEP.md): the Cartesian product\n"
         "of its axes (each a list of values or a range {from, to, step} of any scenario key, named\n"
         "by its key path, e.g. obstacles[0].height), times its linked keys (equally long lists, one\n"
         "dimension: variant i takes every list's i-th value), times its random samples. Every point is read\n"
         "by the scenario reader before any trial runs; a point it refuses is one error line naming\n"
         "the point and its values, exit status 2, and nothing is written. T trials per point\n"
         "(--trials overrides the file's `trials`); trial k runs seed S + k (--seed, else the file's\n"
         "`seed`, else the point's sim.seed). Jobs run on N threads (default: every core); the files\n"
         "are the same for every N.\n"
         "\n"
         "Writes DIR/trials.csv and DIR/trials.json (one row per trial: point, trial, seed, the axis\n"
         "values, the summary fields of `sim_host run`, fault) and the plots of scripts/plot_sweep.py\n"
         "(DIR default out/sweep/<name>), built in a hidden directory and renamed into place; an\n"
         "existing DIR is replaced only if it holds nothing but a sweep's files (trials.csv,\n"
         "trials.json, shard.txt, the plots plot_sweep.py --outputs lists).\n"
         "--shard K/N runs only the jobs i (i = point x T + trial) with i mod N = K - 1 and writes\n"
         "them with shard.txt (default DIR out/sweep/<name>-shard-K-of-N); `sim_host merge` joins\n"
         "the N shards into the files of the whole run, byte for byte. Progress goes to stderr.\n"
         "\n"
         "exit status: 0 every trial ran; 2 a bad command line, sweep file, point or output directory;\n"
         "3 a trial ended in a sim_fault (its figures are null, it is no success; the files are\n"
         "written); 1 an internal error or a failed plot.\n";
}

const char* merge_usage() {
  return "usage: sim_host merge SHARD_DIR... [--out DIR] [--no-plot]\n"
         "\n"
         "Joins the outputs of `sim_host sweep --shard K/N` (every K from 1 to N, each once, all of\n"
         "one sweep: the same identity in shard.txt) into DIR (default out/sweep/<name>): the same\n"
         "trials.csv, trials.json and plots the unsharded sweep writes, byte for byte. Mixed sweeps,\n"
         "a missing or repeated shard, a shard with rows missing, shards of different sim_host versions\n"
         "and rows whose axis values are not their point's are refused (exit status 2, nothing written).\n"
         "Exit status 3 if a trial ended in a sim_fault, 1 for an internal error or a failed plot.\n";
}

SweepArgs parse_sweep_args(const std::vector<std::string>& args) {
  std::vector<std::string> words = split_jobs_option(args);
  SweepArgs r;
  r.plot = !take_flag(words, "--no-plot");
  const ScannedOptions o = scan_options(words, {"-j", "--jobs", "--shard", "--out", "--trials", "--seed"});
  if (o.help) {
    r.help = true;
    return r;
  }
  if (o.positionals.empty()) throw UsageError("missing the sweep file (sim_host sweep SWEEP.yaml)");
  if (o.positionals.size() > 1)
    throw UsageError("one sweep file at a time (got \"" + sim_runner::shown_value(o.positionals[1]) + "\" too)");
  r.sweep_path = o.positionals.front();
  if (o.values.count("-j") != 0 && o.values.count("--jobs") != 0) throw UsageError("-j and --jobs: give one");
  for (const char* name : {"-j", "--jobs"})
    if (auto it = o.values.find(name); it != o.values.end())
      r.jobs = static_cast<unsigned>(parse_whole(it->second, name, 1, kMaxThreads));
  if (auto it = o.values.find("--shard"); it != o.values.end()) r.shard = parse_shard(it->second);
  if (auto it = o.values.find("--out"); it != o.values.end()) {
    if (it->second.empty()) throw UsageError("--out: empty directory name");
    r.out_dir = it->second;
  }
  if (auto it = o.values.find("--trials"); it != o.values.end())
    r.trials = static_cast<int>(parse_whole(it->second, "--trials", 1, sim_runner::kMaxSweepTrials));
  if (auto it = o.values.find("--seed"); it != o.values.end()) r.seed = parse_whole(it->second, "--seed", 0, UINT64_MAX);
  return r;
}

int run_sweep(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const SweepArgs a = parse_sweep_args(args);
  if (a.help) {
    out << sweep_usage();
    return kExitOk;
  }
  Sweep sweep;
  try {
    sweep = sim_runner::load_sweep(a.sweep_path, {a.trials, a.seed});
  } catch (const sim_runner::ScenarioError& e) {
    throw UsageError(e.what());
  }
  std::vector<std::size_t> jobs;
  for (std::size_t i = 0; i < sweep.jobs(); ++i)
    if (!a.shard || job_in_shard(i, *a.shard)) jobs.push_back(i);
  const std::string dir = a.out_dir.empty() ? default_dir(sweep, a.shard) : a.out_dir;
  unsigned threads = a.jobs != 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, jobs.size())));

  const std::string what = "sweep " + sweep.name + (a.shard ? " shard " + std::to_string(a.shard->index) + "/" +
                                                                  std::to_string(a.shard->count)
                                                            : std::string());
  const auto start = std::chrono::steady_clock::now();
  bool plotted = true;
  std::vector<TrialMetrics> results;
  try {
    // Refused before any trial runs (and before the first line): an output directory it may not replace.
    StagedDirectory staged(dir, sweep_output_test(), "sweep");
    err << what << ": " << sweep.points.size() << " point(s) x " << sweep.trials << " trial(s), " << jobs.size()
        << " job(s) here, on " << threads << " thread(s)\n";
    err.flush();
    {
      Progress progress(err, what, jobs.size(), is_terminal(err));
      results = run_jobs(sweep, jobs, threads, progress);
    }
    std::vector<Row> rows;
    rows.reserve(jobs.size());
    for (std::size_t i = 0; i < jobs.size(); ++i) rows.push_back(row_of(sweep, jobs[i], results[i]));
    std::vector<const Row*> ordered;
    for (const Row& r : rows) ordered.push_back(&r);
    const std::string work = staged.path().string();
    write_tables(work, csv_header(sweep), json_head(sweep), ordered);
    if (a.shard) {
      sim_runner::write_file_atomically(
          work + "/" + kShardFile,
          std::string(kShardMagic) + "\nsweep " + sweep.name + "\nidentity " + sweep.identity + "\nversion " +
              UNTANGLE_VERSION_STRING + "\nvalues " + [&] {
                std::vector<std::string> cells;
                for (const sim_runner::SweepPoint& p : sweep.points) cells.push_back(axis_cells(p.values));
                return values_digest(cells);
              }() + "\nshard " +
              std::to_string(a.shard->index) + " " + std::to_string(a.shard->count) + "\ntrials_per_point " +
              std::to_string(sweep.trials) + "\njobs " + std::to_string(sweep.jobs()) + "\nrows " + std::to_string(rows.size()) + "\n");
    } else if (a.plot) {
      plotted = plot(work, "sweep", err);
    }
    staged.commit();
  } catch (const sim_runner::OutputError& e) {
    throw UsageError(e.what());
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Aggregate total = aggregate_of(results);
  if (sweep.points.size() <= kMaxTablePoints) out << point_table(sweep, jobs, results);
  char line[256];
  std::snprintf(line, sizeof line, ": %d trial(s), %d success(es), %d sim_fault(s), %.1f s wall on %u thread(s) -> ", total.trials,
                total.successes, total.sim_faults, wall_s, threads);
  out << what << line << dir << "\n";
  out << fault_lines(results);
  if (total.sim_faults > 0) return kExitSimFault;
  return plotted ? kExitOk : kExitInternalError;
}

// ---------------------------------------------------------------- merge

namespace {

struct ShardInput {
  std::string dir;
  std::string name, identity, version, values;
  ShardSpec spec;
  uint64_t trials_per_point = 0, jobs = 0, rows = 0;
  std::string csv_header, json_head;
  std::vector<Row> table;
};

std::string shown(const std::string& s) { return sim_runner::shown_value(s, 1024); }

std::string read_file(const std::string& path, const std::string& dir) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(shown(dir) + ": cannot read " + shown(path) + ": not a sweep shard's output (sim_host sweep --shard K/N)");
  std::ostringstream t;
  t << in.rdbuf();
  return t.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

/// shard.txt: "key value..." lines after the magic line.
void read_manifest(ShardInput& s) {
  const std::string path = s.dir + "/" + kShardFile;
  const std::vector<std::string> lines = lines_of(read_file(path, s.dir));
  if (lines.empty() || lines[0] != kShardMagic)
    throw UsageError(shown(path) + ": not a sweep shard manifest (the first line is not \"" + kShardMagic + "\")");
  std::map<std::string, std::string> v;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::size_t sp = lines[i].find(' ');
    if (sp != std::string::npos) v[lines[i].substr(0, sp)] = lines[i].substr(sp + 1);
  }
  auto need = [&](const char* key) {
    const auto it = v.find(key);
    if (it == v.end()) throw UsageError(shown(path) + ": no '" + key + "' line: a damaged shard manifest");
    return it->second;
  };
  s.name = need("sweep");
  s.identity = need("identity");
  // Written by every sim_host since the version joined the identity; an older shard has neither.
  if (v.count("version") == 0 || v.count("values") == 0)
    throw UsageError(shown(path) + ": no 'version' or 'values' line: written by an older sim_host (rerun the shard)");
  s.version = need("version");
  s.values = need("values");
  const std::string shard = need("shard");
  const std::size_t sp = shard.find(' ');
  s.spec.index = parse_whole(shard.substr(0, sp), shown(path) + ": shard K", 1, kMaxShards);
  s.spec.count = parse_whole(sp == std::string::npos ? "" : shard.substr(sp + 1), shown(path) + ": shard N", 1, kMaxShards);
  s.trials_per_point = parse_whole(need("trials_per_point"), shown(path) + ": trials_per_point", 1, sim_runner::kMaxSweepTrials);
  s.jobs = parse_whole(need("jobs"), shown(path) + ": jobs", 1, sim_runner::kMaxSweepJobs);
  s.rows = parse_whole(need("rows"), shown(path) + ": rows", 0, sim_runner::kMaxSweepJobs);
}

/// The shard's rows from its two tables, checked against its manifest.
void read_tables(ShardInput& s) {
  const std::vector<std::string> csv = lines_of(read_file(s.dir + "/trials.csv", s.dir));
  const std::vector<std::string> json = lines_of(read_file(s.dir + "/trials.json", s.dir));
  if (csv.empty()) throw UsageError(shown(s.dir + "/trials.csv") + ": empty");
  s.csv_header = csv[0] + "\n";
  std::size_t rows_at = 0;
  while (rows_at < json.size() && json[rows_at] != " \"rows\": [") ++rows_at;
  if (rows_at == json.size() || json.back() + "\n" != kJsonTail)
    throw UsageError(shown(s.dir + "/trials.json") + ": not a sweep's trials.json (no rows list)");
  for (std::size_t i = 0; i <= rows_at; ++i) s.json_head += json[i] + "\n";
  const std::size_t json_rows = json.size() - rows_at - 2;
  if (csv.size() - 1 != s.rows || json_rows != s.rows)
    throw UsageError(shown(s.dir) + ": shard.txt says " + std::to_string(s.rows) + " rows, trials.csv has " +
                     std::to_string(csv.size() - 1) + " and trials.json " + std::to_string(json_rows) + ": an incomplete shard");
  for (std::size_t i = 0; i < s.rows; ++i) {
    Row r;
    r.csv = csv[i + 1];
    r.json = json[rows_at + 1 + i];
    if (i + 1 < s.rows) {
      if (r.json.empty() || r.json.back() != ',') throw UsageError(shown(s.dir + "/trials.json") + ": a row without its comma");
      r.json.pop_back();
    }
    // point,trial,... -> the job index
    const std::size_t c1 = r.csv.find(',');
    const std::size_t c2 = c1 == std::string::npos ? c1 : r.csv.find(',', c1 + 1);
    if (c2 == std::string::npos) throw UsageError(shown(s.dir + "/trials.csv") + ": row " + std::to_string(i + 1) + " has no point,trial");
    const uint64_t point = parse_whole(r.csv.substr(0, c1), shown(s.dir + "/trials.csv") + ": point", 0, sim_runner::kMaxSweepJobs);
    const uint64_t trial = parse_whole(r.csv.substr(c1 + 1, c2 - c1 - 1), shown(s.dir + "/trials.csv") + ": trial", 0,
                                       s.trials_per_point - 1);
    r.job = static_cast<std::size_t>(point * s.trials_per_point + trial);
    r.dir = &s.dir;
    if (r.job >= s.jobs || !job_in_shard(r.job, s.spec))
      throw UsageError(shown(s.dir + "/trials.csv") + ": row " + std::to_string(i + 1) + " (point " + std::to_string(point) +
                       ", trial " + std::to_string(trial) + ") is not a job of shard " + std::to_string(s.spec.index) + "/" +
                       std::to_string(s.spec.count));
    s.table.push_back(std::move(r));
  }
  std::size_t expected = 0;
  for (std::size_t i = 0; i < s.jobs; ++i) expected += job_in_shard(i, s.spec) ? 1 : 0;
  if (s.rows != expected)
    throw UsageError(shown(s.dir) + ": shard " + std::to_string(s.spec.index) + "/" + std::to_string(s.spec.count) + " of " +
                     std::to_string(s.jobs) + " jobs has " + std::to_string(expected) + " rows, this one " +
                     std::to_string(s.rows) + ": an incomplete shard");
}

/// A trials.csv line split at the commas outside quotes; each cell as written (quotes kept).
std::vector<std::string> split_csv_row(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

/// A cell's text: "a ""b""" -> a "b".
std::string unquoted(const std::string& cell) {
  if (cell.size() < 2 || cell.front() != '"' || cell.back() != '"') return cell;
  std::string t;
  for (std::size_t i = 1; i + 1 < cell.size(); ++i) {
    t += cell[i];
    if (cell[i] == '"' && cell[i + 1] == '"') ++i;
  }
  return t;
}

/// The row's trials.json object begins with the point, trial, seed and axis
/// values its trials.csv line holds (the two tables of a shard agree).
void check_row_json(const Row& r, const std::vector<std::string>& cells, const std::vector<std::string>& axis_keys,
                    const std::string& where) {
  std::vector<std::string> values;
  for (std::size_t a = 0; a < axis_keys.size(); ++a) values.push_back(unquoted(cells[3 + a]));
  const uint64_t point = parse_whole(cells[0], where + ": point", 0, sim_runner::kMaxSweepJobs);
  const uint64_t trial = parse_whole(cells[1], where + ": trial", 0, sim_runner::kMaxSweepTrials);
  const uint64_t seed = parse_whole(cells[2], where + ": seed", 0, UINT64_MAX);
  JsonWriter w(0);
  w.begin_object(JsonWriter::Layout::kInline);
  write_row_head(w, axis_keys, static_cast<std::size_t>(point), static_cast<int64_t>(trial), seed, values);
  w.end_object();
  const std::string head = w.str().substr(0, w.str().size() - 1);
  const bool same = r.json.compare(0, head.size(), head) == 0 && r.json.size() > head.size() &&
                    (r.json[head.size()] == ',' || r.json[head.size()] == '}');
  if (!same)
    throw UsageError(where + ": trials.json's row differs from trials.csv's in point, trial, seed or axis values: a damaged "
                     "or edited shard");
}

std::string shard_name(const ShardSpec& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

/// Every shard of one sweep, each once.
void check_shard_set(const std::vector<ShardInput>& shards) {
  const ShardInput& first = shards.front();
  std::map<uint64_t, const ShardInput*> by_index;
  for (const ShardInput& s : shards) {
    if (s.version != first.version)
      throw UsageError(shown(s.dir) + " was written by sim_host " + s.version + ", " + shown(first.dir) + " by " +
                       first.version + ": shards of different builds do not merge (rerun them with one sim_host)");
    if (s.identity != first.identity || s.name != first.name || s.values != first.values)
      throw UsageError(shown(s.dir) + " is a shard of sweep " + s.name + " (identity " + s.identity + "), " + shown(first.dir) +
                       " of sweep " + first.name + " (identity " + first.identity +
                       "): shards of different sweeps (another file, base scenario, --trials or --seed) do not merge");
    if (s.spec.count != first.spec.count)
      throw UsageError(shown(s.dir) + " is shard " + shard_name(s.spec) + ", " + shown(first.dir) + " shard " +
                       shard_name(first.spec) + ": all shards must be of the same N");
    if (s.csv_header != first.csv_header || s.json_head != first.json_head)
      throw UsageError(shown(s.dir) + ": its tables' heads differ from " + shown(first.dir) + "'s (a damaged shard)");
    const auto [it, fresh] = by_index.emplace(s.spec.index, &s);
    if (!fresh) throw UsageError("shard " + shard_name(s.spec) + " given twice: " + shown(it->second->dir) + " and " + shown(s.dir));
  }
  std::string missing;
  for (uint64_t k = 1; k <= first.spec.count; ++k)
    if (by_index.count(k) == 0) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  if (!missing.empty())
    throw UsageError("shard(s) " + missing + " of " + std::to_string(first.spec.count) + " missing (every shard 1 to " +
                     std::to_string(first.spec.count) + " must be given once)");
}

}  // namespace

int run_merge(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<std::string> words = args;
  const bool with_plot = !take_flag(words, "--no-plot");
  const ScannedOptions o = scan_options(words, {"--out"});
  if (o.help) {
    out << merge_usage();
    return kExitOk;
  }
  if (o.positionals.empty()) throw UsageError("missing the shard directories (sim_host merge SHARD_DIR... --out DIR)");
  std::vector<ShardInput> shards;
  for (const std::string& d : o.positionals) {
    ShardInput s;
    s.dir = d;
    read_manifest(s);
    shards.push_back(std::move(s));
  }
  check_shard_set(shards);
  for (ShardInput& s : shards) read_tables(s);
  std::vector<const Row*> rows;
  for (const ShardInput& s : shards)
    for (const Row& r : s.table) rows.push_back(&r);
  std::sort(rows.begin(), rows.end(), [](const Row* a, const Row* b) { return a->job < b->job; });
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i]->job != i) throw UsageError("the shards hold no row for job " + std::to_string(i) + " (or hold it twice)");

  // The sim_faults, from the outcome column; each row checked against its point.
  const std::vector<std::string> header = split_csv_row(shards.front().csv_header.substr(0, shards.front().csv_header.size() - 1));
  const std::size_t outcome_col = static_cast<std::size_t>(std::find(header.begin(), header.end(), "outcome") - header.begin());
  if (outcome_col >= header.size() || outcome_col < 3)
    throw UsageError(shown(shards.front().dir + "/trials.csv") + ": no outcome column: not a sweep's trials.csv");
  const std::vector<std::string> axis_keys(header.begin() + 3, header.begin() + static_cast<std::ptrdiff_t>(outcome_col));
  const std::size_t points = rows.size() / static_cast<std::size_t>(shards.front().trials_per_point);
  std::vector<std::string> cells_of_point(points);
  int faults = 0, successes = 0;
  for (const Row* r : rows) {
    const std::vector<std::string> cells = split_csv_row(r->csv);
    const std::string where = shown(*r->dir + "/trials.csv") + ": the row of point " + cells[0] + ", trial " + cells[1];
    if (cells.size() != header.size())
      throw UsageError(where + " has " + std::to_string(cells.size()) + " cells, the header " + std::to_string(header.size()));
    check_row_json(*r, cells, axis_keys, where);
    std::string axis_text;
    for (std::size_t a = 0; a < axis_keys.size(); ++a) axis_text += (a ? "," : "") + cells[3 + a];
    std::string& known = cells_of_point[r->job / static_cast<std::size_t>(shards.front().trials_per_point)];
    if (r->job % shards.front().trials_per_point == 0) {
      known = axis_text;
    } else if (axis_text != known) {
      throw UsageError(where + ": its axis values (" + sim_runner::shown_value(axis_text) + ") differ from trial 0's (" +
                       sim_runner::shown_value(known) + "): a damaged or edited shard");
    }
    faults += cells[outcome_col] == "sim_fault" ? 1 : 0;
    successes += cells[outcome_col] == "success" ? 1 : 0;
  }
  const std::string digest = values_digest(cells_of_point);
  if (digest != shards.front().values)
    throw UsageError("the rows' axis values are not the points' the shards were run at (shard.txt's values digest " +
                     shards.front().values + ", the rows give " + digest + "): a damaged or edited trials.csv");

  const std::string dir = o.values.count("--out") != 0 ? o.values.at("--out") : "out/sweep/" + shards.front().name;
  if (dir.empty()) throw UsageError("--out: empty directory name");
  namespace fs = std::filesystem;
  const auto same_place = [](const std::string& a, const std::string& b) {
    std::error_code ec;
    return fs::weakly_canonical(fs::absolute(a), ec) == fs::weakly_canonical(fs::absolute(b), ec);
  };
  for (const ShardInput& s : shards)
    if (same_place(dir, s.dir))
      throw UsageError("--out " + shown(dir) + " is the shard directory " + shown(s.dir) +
                       ": the merge replaces its --out whole; give a directory of its own");
  bool plotted = true;
  try {
    StagedDirectory staged(dir, sweep_output_test(), "merge");
    const std::string work = staged.path().string();
    write_tables(work, shards.front().csv_header, shards.front().json_head, rows);
    if (with_plot) plotted = plot(work, "merge", err);
    staged.commit();
  } catch (const sim_runner::OutputError& e) {
    throw UsageError(e.what());
  }
  out << "merge: sweep " << shards.front().name << " (identity " << shards.front().identity << "), " << shards.size()
      << " shard(s): " << rows.size() << " trial(s), " << successes << " success(es), " << faults << " sim_fault(s) -> " << dir
      << "\n";
  if (faults > 0) return kExitSimFault;
  return plotted ? kExitOk : kExitInternalError;
}

}  // namespace sim_cli
