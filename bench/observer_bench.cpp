// observer_bench: ns per momentum-observer step for one leg, against Orocos
// KDL's generic ChainDynParam on the same Spirit-40 leg, in the same run.
//
// Our step is dynamics() (M, G, C qd, C^T qd in closed form) + input checks +
// friction + the trapezoidal update. The KDL figure is JntToMass +
// JntToCoriolis + JntToGravity: less than our step computes (KDL has no
// C^T qd), so the ratio is conservative.
//
// Inputs cycle through a table of 1024 (q, qd, tau_m) samples along a
// periodic swing-like trajectory, so nothing constant-folds and every call
// sees a new state. Before any timing, our M, G and C qd are checked against
// KDL's at a few states: a ratio against a different model would be
// meaningless, so a disagreement above 1e-9 stops the program.
//
// By default each benchmark is repeated 9 times, repetitions interleaved in
// random order (so slow phases of a shared machine hit every benchmark
// alike), and medians are reported; any --benchmark_* flag given on the
// command line replaces the corresponding default.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "kdl_reference.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "observer/momentum_observer.hpp"

namespace {

using untangle::Corner;
using untangle::MomentumObserver;
using untangle::PlanarLeg;
using untangle::Spirit3Leg;

constexpr int kSamples = 1024;  // power of two: the index wraps with a mask
constexpr double kPeriod = 0.001;
constexpr double kPi = 3.14159265358979323846;
constexpr Corner kCorner = Corner::kFrontLeft;

// ------------------------------------------------------------ sample table
// A periodic swing-like trajectory of the FL leg over 1.024 s (so the table
// cycles without a jump): ab/ad sways by about 0.15 rad, hip and knee swing
// about the stand pose (0, 0.76, 1.52) at about 4 Hz with a faster harmonic,
// peak speeds of about 17 (hip) and 23 rad/s (knee); torques are smooth
// sinusoids inside the limits. Angles and speeds are exact derivatives of
// each other.
struct Sample3 {
  double q[3], qd[3], tau[3];
};

const std::vector<Sample3>& master_table() {
  static const std::vector<Sample3> table = [] {
    std::vector<Sample3> t(kSamples);
    const double w = 2.0 * kPi / (kSamples * kPeriod);  // rad/s of the table's fundamental
    for (int k = 0; k < kSamples; ++k) {
      const double ph = 2.0 * kPi * k / kSamples;
      Sample3& s = t[static_cast<size_t>(k)];
      s.q[0] = 0.10 * std::sin(ph) + 0.05 * std::sin(3 * ph + 0.4);
      s.qd[0] = w * (0.10 * std::cos(ph) + 0.15 * std::cos(3 * ph + 0.4));
      s.q[1] = 0.76 + 0.45 * std::sin(4 * ph) + 0.10 * std::sin(9 * ph + 1.0);
      s.qd[1] = w * (1.80 * std::cos(4 * ph) + 0.90 * std::cos(9 * ph + 1.0));
      s.q[2] = 1.52 + 0.60 * std::sin(4 * ph + 0.8) + 0.12 * std::sin(11 * ph + 0.2);
      s.qd[2] = w * (2.40 * std::cos(4 * ph + 0.8) + 1.32 * std::cos(11 * ph + 0.2));
      s.tau[0] = 2.0 * std::sin(5 * ph);
      s.tau[1] = 1.0 + 5.0 * std::sin(5 * ph + 1.0);
      s.tau[2] = 2.0 + 8.0 * std::sin(5 * ph + 2.0);
    }
    return t;
  }();
  return table;
}

template <typename Model> struct Table {
  using V = typename Model::Vector;
  std::vector<V> q, qd, tau;
};

/// The master table in the model's scalar type and joint set (planar: hip, knee).
template <typename Model> const Table<Model>& table() {
  static const Table<Model> t = [] {
    using T = typename Model::Scalar;
    constexpr int n = Model::kDof;
    constexpr int first = 3 - n;  // planar drops ab/ad
    Table<Model> out;
    for (const Sample3& s : master_table()) {
      typename Model::Vector q, qd, tau;
      for (int i = 0; i < n; ++i) {
        q(i) = static_cast<T>(s.q[first + i]);
        qd(i) = static_cast<T>(s.qd[first + i]);
        tau(i) = static_cast<T>(s.tau[first + i]);
      }
      out.q.push_back(q);
      out.qd.push_back(qd);
      out.tau.push_back(tau);
    }
    return out;
  }();
  return t;
}

template <typename Model> typename Model::Params model_params() {
  using T = typename Model::Scalar;
  if constexpr (Model::kDof == 3) {
    return untangle::spirit40_leg_params<T>(kCorner);
  } else {
    return untangle::spirit40_planar_params<T>(kCorner);
  }
}

template <typename Model> bool make_model(Model& model) {
  return model.set_params(model_params<Model>()) == untangle::ParamStatus::kOk;
}

// ------------------------------------------------------------ our benchmarks
template <typename Model> void BM_ObserverStep(benchmark::State& state) {
  using T = typename Model::Scalar;
  Model model;
  if (!make_model(model)) {
    state.SkipWithError("model parameters refused");
    return;
  }
  MomentumObserver<Model> obs(model);
  if (obs.configure(typename MomentumObserver<Model>::Config{}) != untangle::ObserverConfigStatus::kOk) {
    state.SkipWithError("observer configuration refused");
    return;
  }
  const Table<Model>& tab = table<Model>();
  const T dt = static_cast<T>(kPeriod);
  uint32_t faults = 0;
  uint32_t i = 0;
  for (auto _ : state) {
    faults |= obs.step(tab.q[i], tab.qd[i], tab.tau[i], dt);
    benchmark::DoNotOptimize(obs.residual());
    i = (i + 1) & (kSamples - 1);
  }
  // A faulted sample returns early and would make the step look cheap.
  if (faults != 0) state.SkipWithError("the observer flagged a sample: the timing is not of a full step");
}

template <typename Model> void BM_Dynamics(benchmark::State& state) {
  Model model;
  if (!make_model(model)) {
    state.SkipWithError("model parameters refused");
    return;
  }
  const Table<Model>& tab = table<Model>();
  typename Model::Dynamics dyn;
  uint32_t i = 0;
  for (auto _ : state) {
    model.dynamics(tab.q[i], tab.qd[i], dyn);
    benchmark::DoNotOptimize(dyn);
    i = (i + 1) & (kSamples - 1);
  }
}

template <typename T> void BM_SinCos(benchmark::State& state) {
  std::vector<T> angles(kSamples);
  for (int k = 0; k < kSamples; ++k) angles[static_cast<size_t>(k)] = static_cast<T>(-3.0 + 6.0 * k / kSamples);
  uint32_t i = 0;
  for (auto _ : state) {
    const untangle::SinCos<T> r = untangle::sin_cos(angles[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kSamples - 1);
  }
}

// ------------------------------------------------------------ KDL
template <int N> kdl_ref::ChainSpec chain_spec(const untangle::LegParams<double, N>& p) {
  kdl_ref::ChainSpec s;
  s.dof = N;
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < 3; ++k) {
      s.origin[i][k] = p.joints[i].origin_m(k);
      s.axis[i][k] = p.joints[i].axis(k);
      s.com[i][k] = p.links[i].com_m(k);
      s.inertia[i][k] = p.links[i].inertia_diag_kgm2(k);
      s.gravity[k] = p.gravity_mps2(k);
    }
    s.rotor_inertia[i] = p.joints[i].rotor_inertia_kgm2;
    s.mass[i] = p.links[i].mass_kg;
  }
  return s;
}

/// Set by the start-up check: whether KDL adds a Joint's inertia to M's
/// diagonal. If it does, the KDL chain carries the rotors and computes the
/// same M as ours; if not, it is compared without them.
bool g_kdl_with_rotor = false;

void BM_KdlSpirit3(benchmark::State& state, int which) {
  kdl_ref::Solver solver(chain_spec(untangle::spirit40_leg_params<double>(kCorner)), g_kdl_with_rotor);
  const std::vector<Sample3>& tab = master_table();
  int errors = 0;
  uint32_t i = 0;
  for (auto _ : state) {
    const Sample3& s = tab[i];
    switch (which) {
      case 0: errors |= solver.all_three(s.q, s.qd); break;
      case 1: errors |= solver.mass_only(s.q); break;
      case 2: errors |= solver.coriolis_only(s.q, s.qd); break;
      default: errors |= solver.gravity_only(s.q); break;
    }
    benchmark::DoNotOptimize(solver.result_token());
    benchmark::ClobberMemory();
    i = (i + 1) & (kSamples - 1);
  }
  if (errors != 0) state.SkipWithError("KDL returned an error");
}

// ------------------------------------------------------------ agreement check
struct Agreement {
  double mass = 0, gravity = 0, coriolis = 0;
  double max() const { return std::max(mass, std::max(gravity, coriolis)); }
};

/// Max |ours - KDL| over a set of states. Ours in double. If `with_rotor` is
/// false the rotor diagonal is taken out of our M before comparing.
template <typename Model>
Agreement compare_with_kdl(const Model& model, kdl_ref::Solver& kdl, bool with_rotor,
                           const std::vector<Sample3>& states) {
  constexpr int n = Model::kDof;
  constexpr int first = 3 - n;
  Agreement a;
  for (const Sample3& s : states) {
    typename Model::Vector q, qd;
    for (int i = 0; i < n; ++i) {
      q(i) = s.q[first + i];
      qd(i) = s.qd[first + i];
    }
    typename Model::Dynamics ours;
    model.dynamics(q, qd, ours);
    if (!with_rotor)
      for (int i = 0; i < n; ++i) ours.mass(i, i) -= model.params().joints[i].rotor_inertia_kgm2;
    kdl.all_three(q.data(), qd.data());
    double m[kdl_ref::kMaxDof * kdl_ref::kMaxDof], c[kdl_ref::kMaxDof], g[kdl_ref::kMaxDof];
    kdl.mass(m);
    kdl.coriolis(c);
    kdl.gravity(g);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a.mass = std::max(a.mass, std::fabs(ours.mass(i, j) - m[i * n + j]));
      a.gravity = std::max(a.gravity, std::fabs(ours.gravity(i) - g[i]));
      a.coriolis = std::max(a.coriolis, std::fabs(ours.coriolis(i) - c[i]));
    }
  }
  return a;
}

/// Table samples, plus a few off-trajectory states with large ab/ad speed
/// and both signs of every angle.
std::vector<Sample3> check_states() {
  std::vector<Sample3> v;
  for (int k = 0; k < kSamples; k += 128) v.push_back(master_table()[static_cast<size_t>(k)]);
  v.push_back({{0.6, -1.2, 0.3}, {-20.0, 15.0, -25.0}, {0, 0, 0}});
  v.push_back({{-0.5, 2.5, 2.9}, {12.0, -30.0, 20.0}, {0, 0, 0}});
  v.push_back({{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, {0, 0, 0}});
  return v;
}

constexpr double kAgreementTolerance = 1e-9;

bool check_against_kdl() {
  std::printf("KDL agreement (our double model vs KDL::ChainDynParam, Spirit-40 FL, max |diff| over %zu states):\n",
              check_states().size());
  const std::vector<Sample3> states = check_states();
  bool ok = true;

  Spirit3Leg<double> s3;
  PlanarLeg<double> pl;
  if (!make_model(s3) || !make_model(pl)) {
    std::printf("  model parameters refused\n");
    return false;
  }

  // Does KDL add Joint::inertia to M's diagonal? Build the chain both ways.
  {
    const kdl_ref::ChainSpec spec = chain_spec(s3.params());
    kdl_ref::Solver bare(spec, false), rotor(spec, true);
    const Sample3& s = states.front();
    bare.all_three(s.q, s.qd);
    rotor.all_three(s.q, s.qd);
    double mb[9], mr[9];
    bare.mass(mb);
    rotor.mass(mr);
    double worst = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        worst = std::max(worst, std::fabs(mr[i * 3 + j] - mb[i * 3 + j] - (i == j ? spec.rotor_inertia[i] : 0.0)));
    g_kdl_with_rotor = worst < kAgreementTolerance;
    std::printf("  KDL honours Joint inertia (rotor N^2 J on M's diagonal): %s (max |M_rotor - M_bare - diag| %.2e)\n",
                g_kdl_with_rotor ? "yes, rotors included in the KDL chain" : "no, rotors taken out of our M",
                worst);
  }

  auto report = [&ok](const char* name, const Agreement& a) {
    const bool good = a.max() <= kAgreementTolerance;
    ok = ok && good;
    std::printf("  %-8s M %.2e   G %.2e   C*qd %.2e   %s\n", name, a.mass, a.gravity, a.coriolis,
                good ? "ok (<= 1e-9)" : "DISAGREE (> 1e-9)");
  };
  {
    kdl_ref::Solver kdl(chain_spec(s3.params()), g_kdl_with_rotor);
    report("spirit3", compare_with_kdl(s3, kdl, g_kdl_with_rotor, states));
  }
  {
    kdl_ref::Solver kdl(chain_spec(pl.params()), g_kdl_with_rotor);
    report("planar", compare_with_kdl(pl, kdl, g_kdl_with_rotor, states));
  }
  return ok;
}

// ------------------------------------------------------------ reporting
/// The console reporter, which also keeps each benchmark's median CPU time
/// per iteration (or the single run's, without repetitions).
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  explicit MedianReporter(bool color) : ConsoleReporter(color ? OO_ColorTabular : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const std::string name = r.run_name.str();
      if (r.run_type == Run::RT_Aggregate) {
        if (r.aggregate_name == "median") medians_[name] = {r.GetAdjustedCPUTime(), r.repetitions};
      } else if (r.repetitions <= 1) {
        medians_[name] = {r.GetAdjustedCPUTime(), 1};
      }
    }
  }
  struct Entry {
    double ns;
    int64_t repetitions;
  };
  const Entry* find(const std::string& name) const {
    const auto it = medians_.find(name);
    return it == medians_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, Entry> medians_;
};

struct Registered {
  const char* name;
  const char* what;
};

const Registered kBenchmarks[] = {
    {"ObserverStep/planar/float", "observer step, planar, float"},
    {"ObserverStep/planar/double", "observer step, planar, double"},
    {"ObserverStep/spirit3/float", "observer step, spirit3, float"},
    {"ObserverStep/spirit3/double", "observer step, spirit3, double"},
    {"Dynamics/planar/float", "dynamics() alone, planar, float"},
    {"Dynamics/planar/double", "dynamics() alone, planar, double"},
    {"Dynamics/spirit3/float", "dynamics() alone, spirit3, float"},
    {"Dynamics/spirit3/double", "dynamics() alone, spirit3, double"},
    {"SinCos/float", "sin_cos, float"},
    {"SinCos/double", "sin_cos, double"},
    {"KdlSpirit3/all_three", "KDL JntToMass+JntToCoriolis+JntToGravity"},
    {"KdlSpirit3/JntToMass", "KDL JntToMass alone"},
    {"KdlSpirit3/JntToCoriolis", "KDL JntToCoriolis alone"},
    {"KdlSpirit3/JntToGravity", "KDL JntToGravity alone"},
};

void register_all() {
  auto ns = [](benchmark::internal::Benchmark* b) { b->Unit(benchmark::kNanosecond); };
  ns(benchmark::RegisterBenchmark(kBenchmarks[0].name, BM_ObserverStep<PlanarLeg<float>>));
  ns(benchmark::RegisterBenchmark(kBenchmarks[1].name, BM_ObserverStep<PlanarLeg<double>>));
  ns(benchmark::RegisterBenchmark(kBenchmarks[2].name, BM_ObserverStep<Spirit3Leg<float>>));
  ns(benchmark::RegisterBenchmark(kBenchmarks[3].name, BM_ObserverStep<Spirit3Leg<double>>));
  ns(benchmark::RegisterBenchmark(kBenchmarks[4].name, BM_Dynamics<PlanarLeg<float>>));
  ns(benchmark::RegisterBenchmark(kBenchmarks[5].name, BM_Dynamics<PlanarLeg<double>>));
  ns(benchmark::RegisterBenchmark(kBenchmarks[6].name, BM_Dynamics<Spirit3Leg<float>>));
  ns(benchmark::RegisterBenchmark(kBenchmarks[7].name, BM_Dynamics<Spirit3Leg<double>>));
  ns(benchmark::RegisterBenchmark(kBenchmarks[8].name, BM_SinCos<float>));
  ns(benchmark::RegisterBenchmark(kBenchmarks[9].name, BM_SinCos<double>));
  for (int w = 0; w < 4; ++w)
    ns(benchmark::RegisterBenchmark(kBenchmarks[10 + w].name, BM_KdlSpirit3, w));
}

constexpr double kTargetRatio = 20.0;

void print_summary(const MedianReporter& rep) {
  std::printf("\nSummary: median CPU time per call (ns), this run\n");
  int64_t reps = 0;
  for (const Registered& b : kBenchmarks) {
    const MedianReporter::Entry* e = rep.find(b.name);
    if (e == nullptr) continue;
    reps = std::max(reps, e->repetitions);
    std::printf("  %-44s %9.1f\n", b.what, e->ns);
  }
  std::printf("  (median of %lld repetitions)\n", static_cast<long long>(reps));

  const MedianReporter::Entry* kdl = rep.find("KdlSpirit3/all_three");
  const char* ours[2] = {"ObserverStep/spirit3/float", "ObserverStep/spirit3/double"};
  const char* label[2] = {"float", "double"};
  if (kdl == nullptr) return;
  std::printf("\nKDL three calls / our whole spirit3 observer step (target >= %.0fx):\n", kTargetRatio);
  for (int k = 0; k < 2; ++k) {
    const MedianReporter::Entry* o = rep.find(ours[k]);
    if (o == nullptr || !(o->ns > 0)) continue;
    const double ratio = kdl->ns / o->ns;
    std::printf("  %-7s %8.1f ns / %6.1f ns = %6.1fx   %s\n", label[k], kdl->ns, o->ns, ratio,
                ratio >= kTargetRatio ? "target met" : "TARGET MISSED");
  }
}

/// The value of --flag=value (or "" if absent).
std::string flag_value(const std::vector<char*>& args, const char* flag) {
  const size_t n = std::strlen(flag);
  for (size_t i = 1; i < args.size(); ++i)
    if (std::strncmp(args[i], flag, n) == 0 && args[i][n] == '=') return args[i] + n + 1;
  return "";
}

/// --benchmark_color as the library reads it: true/yes/1, false/no/0, or
/// auto (the default), which colours only a terminal.
bool use_color(const std::vector<char*>& args) {
  const std::string v = flag_value(args, "--benchmark_color");
  if (v == "true" || v == "yes" || v == "1") return true;
  if (v == "false" || v == "no" || v == "0") return false;
  const char* term = std::getenv("TERM");
  return isatty(fileno(stdout)) != 0 && term != nullptr && std::strcmp(term, "dumb") != 0;
}

bool has_flag(const std::vector<char*>& args, const char* flag) {
  const size_t n = std::strlen(flag);
  for (size_t i = 1; i < args.size(); ++i)
    if (std::strncmp(args[i], flag, n) == 0 && (args[i][n] == '=' || args[i][n] == '\0')) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (!check_against_kdl()) {
    std::printf("our model and KDL's disagree: the comparison would be against a different model; not timing.\n");
    return 1;
  }
  std::printf("\n");

  // Defaults for a noisy shared machine, each replaced by the user's own flag.
  static char rep_flag[] = "--benchmark_repetitions=9";
  static char agg_flag[] = "--benchmark_report_aggregates_only=true";
  static char mix_flag[] = "--benchmark_enable_random_interleaving=true";
  std::vector<char*> args(argv, argv + argc);
  std::vector<char*> defaults;
  if (!has_flag(args, "--benchmark_repetitions")) defaults.push_back(rep_flag);
  if (!has_flag(args, "--benchmark_report_aggregates_only") && !has_flag(args, "--benchmark_display_aggregates_only"))
    defaults.push_back(agg_flag);
  if (!has_flag(args, "--benchmark_enable_random_interleaving")) defaults.push_back(mix_flag);
  args.insert(args.begin() + 1, defaults.begin(), defaults.end());
  const bool color = use_color(args);
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);

  register_all();
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  std::fflush(stdout);
  MedianReporter reporter(color);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  print_summary(reporter);
  return 0;
}
