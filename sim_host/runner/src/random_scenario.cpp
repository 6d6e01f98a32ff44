// The seeded random scenario generator (random_scenario.hpp).
//
// The schema and its accepted ranges are written out here, key by key, from
// scenario_reader.cpp and check_scenario (scenario.cpp) and validate_gait
// (sim_plant): this file is the generator's own statement of what a valid
// scenario is, checked against the reader by every property test and soak run.
#include "sim_runner/random_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim_runner/board_limits.hpp"
#include "sim_runner/simulation_setup.hpp"

namespace sim_runner {

namespace {

// ---- deterministic draws

class Rng {
 public:
  explicit Rng(uint64_t seed) : seed_(seed) {}
  uint64_t next() { return seeded_value(seed_, ++stream_); }
  /// Uniform in [lo, hi] (inclusive); the modulo bias (< 2^-40 here) does not matter.
  int64_t between(int64_t lo, int64_t hi) {
    if (hi <= lo) return lo;
    const uint64_t span = static_cast<uint64_t>(hi - lo) + 1u;
    return lo + static_cast<int64_t>(next() % span);
  }
  bool chance(int percent) { return between(0, 99) < percent; }
  template <typename T> const T& pick(const std::vector<T>& v) { return v[static_cast<size_t>(between(0, static_cast<int64_t>(v.size()) - 1))]; }

 private:
  uint64_t seed_;
  uint64_t stream_ = 0;
};

// ---- numbers as decimal text built from integers

/// n * 10^q as plain decimal text (or, for exponent_form, "<n>e<q>").
std::string decimal_text(int64_t n, int q, bool exponent_form) {
  const bool negative = n < 0;
  std::string digits = std::to_string(negative ? -n : n);
  std::string out;
  if (exponent_form && q != 0) {
    out = digits + "e" + std::to_string(q);
  } else if (q >= 0) {
    out = digits == "0" ? digits : digits + std::string(static_cast<size_t>(q), '0');
  } else {
    const size_t frac = static_cast<size_t>(-q);
    if (digits.size() <= frac) digits = std::string(frac - digits.size() + 1, '0') + digits;
    std::string int_part = digits.substr(0, digits.size() - frac);
    std::string frac_part = digits.substr(digits.size() - frac);
    while (!frac_part.empty() && frac_part.back() == '0') frac_part.pop_back();
    out = frac_part.empty() ? int_part : int_part + "." + frac_part;
  }
  return negative ? "-" + out : out;
}

double value_of(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

/// 10^q as a double by exact decimal conversion (no libm).
double pow10_of(int q) { return value_of("1e" + std::to_string(q)); }

/// The shortest of %.15g, %.16g, %.17g that reads back as v (for the duty).
std::string shortest_text(double v) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (value_of(buf) == v) break;
  }
  return buf;
}

/// One number key: the range the reader accepts (with the cross-key bounds
/// already folded in), the grid of its uniform draws, where it is
/// interesting, and the decades of its log-uniform draws.
struct NumSpec {
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;
  int q;          ///< grid: whole multiples of 10^q
  double typ_lo;  ///< the range most draws come from (inside [lo, hi])
  double typ_hi;
  int emin;       ///< log-uniform draws: m * 10^e, m in [1, 10), e in [emin, emax]
  int emax;

  bool accepts(double v) const {
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }
};

int64_t grid_index(double v, int q) { return static_cast<int64_t>(std::llround(v / pow10_of(q))); }

/// A number for `spec`: its boundaries, uniform, across decades, or (most
/// often) in its typical range. Text, so the file says exactly what is read.
std::string draw_number(Rng& rng, const NumSpec& spec) {
  for (int attempt = 0; attempt < 32; ++attempt) {
    std::string text;
    const int64_t mode = rng.between(0, 9);
    const bool exp_form = rng.chance(10);
    if (mode == 0) {  // the low boundary (or the smallest grid step above an open one)
      int64_t n = grid_index(spec.lo, spec.q);
      if (spec.lo_open && rng.chance(50)) {
        text = decimal_text(1, spec.emin, exp_form);
        if (!spec.accepts(value_of(text)) || value_of(text) <= spec.lo) text = decimal_text(n + 1, spec.q, exp_form);
      } else {
        text = decimal_text(spec.lo_open ? n + 1 : n, spec.q, exp_form);
      }
    } else if (mode == 1) {  // the high boundary
      const int64_t n = grid_index(spec.hi, spec.q);
      text = decimal_text(spec.hi_open ? n - 1 : n, spec.q, exp_form);
    } else if (mode == 2) {  // uniform over the whole range
      text = decimal_text(rng.between(grid_index(spec.lo, spec.q), grid_index(spec.hi, spec.q)), spec.q, exp_form);
    } else if (mode == 3) {  // log-uniform across the decades
      const int e = static_cast<int>(rng.between(spec.emin, spec.emax));
      text = decimal_text(rng.between(1000, 9999), e - 3, exp_form);
    } else {  // typical
      text = decimal_text(rng.between(grid_index(spec.typ_lo, spec.q), grid_index(spec.typ_hi, spec.q)), spec.q, exp_form);
    }
    if (spec.accepts(value_of(text))) return text;
  }
  // Fall back to the middle of the typical range, on the grid, moved inside.
  int64_t n = grid_index(0.5 * (spec.typ_lo + spec.typ_hi), spec.q);
  for (int k = 0; k < 1000 && !spec.accepts(value_of(decimal_text(n, spec.q, false))); ++k)
    n += value_of(decimal_text(n, spec.q, false)) <= spec.lo ? 1 : -1;
  return decimal_text(n, spec.q, false);
}

// ---- the file, section by section

struct Entry {
  std::string key;
  std::string value;
};

/// A mapping in flow ({a: 1, b: 2}) or block style, at `indent`.
std::string render_map(Rng& rng, const std::vector<Entry>& entries, const std::string& indent, bool& flow_out) {
  const bool flow = entries.empty() || rng.chance(60);
  flow_out = flow;
  std::string out;
  if (flow) {
    out = "{";
    for (size_t i = 0; i < entries.size(); ++i) out += (i ? ", " : "") + entries[i].key + ": " + entries[i].value;
    return out + "}";
  }
  for (const Entry& e : entries) out += "\n" + indent + e.key + ": " + e.value;
  return out;
}

void section(Rng& rng, std::string& yaml, const char* name, const std::vector<Entry>& entries) {
  if (entries.empty() && rng.chance(70)) return;  // a section of defaults is usually left out
  bool flow = true;
  const std::string body = render_map(rng, entries, "  ", flow);
  yaml += std::string(name) + ":" + (flow ? " " : "") + body + "\n";
}

constexpr uint64_t kLaterKeysStream = 0x4c415445ull;  ///< seeded_value stream of later_keys ("LATE")

/// The strategies (codes 0 .. 4) the generator's main stream draws from, as
/// when it was pinned; later ones come from the later keys' stream.
constexpr int64_t kPinnedStrategyCount = 5;

struct ObstacleKind {
  const char* type;
  untangle::sim::ObstacleType kind;
  std::vector<const char*> keys;  ///< besides type and x (scenario_reader.cpp obstacle_keys)
};
const std::vector<ObstacleKind> kObstacleKinds = {
    {"bungee", untangle::sim::ObstacleType::kBungee, {"height", "stiffness"}},
    {"soft_bungee", untangle::sim::ObstacleType::kSoftBungee, {"height", "stiffness"}},
    {"rope", untangle::sim::ObstacleType::kRope, {"height", "slack", "stiffness"}},
    {"rigid", untangle::sim::ObstacleType::kRigid, {"height"}},
    {"wire", untangle::sim::ObstacleType::kWire, {"height", "break_force"}},
    {"net", untangle::sim::ObstacleType::kNet, {"length", "height", "mesh", "stiffness"}},
    {"vines", untangle::sim::ObstacleType::kVines, {"length", "depth", "density"}},
};

NumSpec obstacle_key_spec(const std::string& key) {
  // The reader's ranges (scenario_reader.cpp: kCordHeight, kObstacleExtent,
  // kVinesDepth, kDensity, kNetMesh, kSlack, kBreakForce; the stiffness from
  // 1 N/m to the stiffest contact the plant step integrates).
  if (key == "height") return {0.005, 1.0, false, false, -3, 0.01, 0.40, -2, 0};
  if (key == "length") return {0.05, 20.0, false, false, -3, 0.05, 1.5, -1, 1};
  if (key == "depth") return {0.005, 1.0, false, false, -3, 0.02, 0.30, -2, 0};
  if (key == "density") return {0.1, 200.0, false, false, -2, 1.0, 60.0, -1, 2};
  if (key == "mesh") return {0.02, 1.0, false, false, -3, 0.05, 0.30, -1, -1};
  if (key == "slack") return {0.0, 1.0, false, false, -3, 0.0, 0.30, -3, 0};
  if (key == "break_force") return {0.1, 1e4, false, false, -1, 5.0, 500.0, -1, 4};
  // At most 10 x the law, and so at most 10 x 250 N/m: far inside the stiffness limit.
  if (key == "force_scale") return {0.1, 10.0, false, false, -2, 0.5, 4.0, -1, 0};
  const double k_max = max_contact_stiffness_Npm();
  return {1.0, k_max, false, false, -1, 50.0, std::fmin(30000.0, k_max), 0, 6};
}

/// An obstacle's keys, drawn; rendered once its x is final.
struct ObstacleDraft {
  std::vector<Entry> entries;
  size_t x_entry = 0;
  bool flow = true;
};

std::string render_obstacles(const std::vector<ObstacleDraft>& drafts) {
  if (drafts.empty()) return "";
  std::string out = "obstacles:\n";
  for (const ObstacleDraft& d : drafts) {
    if (d.flow) {
      out += "  - {";
      for (size_t i = 0; i < d.entries.size(); ++i) out += (i ? ", " : "") + d.entries[i].key + ": " + d.entries[i].value;
      out += "}\n";
    } else {
      // Block style: the first key after the dash, the others under it.
      for (size_t i = 0; i < d.entries.size(); ++i)
        out += (i == 0 ? "  - " : "    ") + d.entries[i].key + ": " + d.entries[i].value + "\n";
    }
  }
  return out;
}

/// Obstacles start ahead of the standing robot (its front hip pod reaches
/// 0.28 m along travel). Between or behind its legs a bar or cord is a
/// foothold the legs push off, and the plausible-speed rule (1.5 x the command
/// + 0.15 m/s) does not hold for it: measured, random seed 941 of an earlier
/// generator reached 0.4 m/s at a 0.05 m/s command while its obstacles took
/// 18 J net from the robot (no energy from them: the motors' own push).
constexpr int64_t kFirstObstacleAlong_mm = 300;

/// An obstacle's x. Along travel: mostly on the way (from just ahead of the
/// standing robot to past the course's end), sometimes on top of an earlier
/// one (`along_x`, which this adds to), rarely anywhere ahead within 1000 m.
std::string draw_x(Rng& rng, std::vector<double>& along_x, double course_abs, bool backward) {
  const int64_t where = rng.between(0, 9);
  double along = 0.0;
  if (where == 0) {
    along = value_of(draw_number(rng, {0.3, 999.9, false, false, -3, 0.3, 999.9, -3, 3}));
  } else if (where <= 3 && !along_x.empty()) {
    along = rng.pick(along_x) + static_cast<double>(rng.between(-50, 50)) * 1e-3;
  } else {
    const double far = std::fmin(course_abs + 0.5, 3.0);
    along = static_cast<double>(rng.between(kFirstObstacleAlong_mm, std::max(kFirstObstacleAlong_mm, grid_index(far, -3)))) * 1e-3;
  }
  along = std::clamp(along, static_cast<double>(kFirstObstacleAlong_mm) * 1e-3, 999.9);  // the reader's +-1000 m
  const int64_t n = std::llround(along * 1e3);
  along_x.push_back(static_cast<double>(n) * 1e-3);
  return decimal_text(backward ? -n : n, -3, false);
}

}  // namespace

RandomScenario random_scenario(uint64_t seed, const RandomScenarioOptions& options) {
  Rng rng(seed);
  // Keys added to the schema after the generator was first pinned draw from
  // their own stream, so the main stream's values up to the obstacles stay as
  // they were for every seed. Draws after them (a section's layout, a key
  // order, an obstacle moved off the robot) see the extra keys and can change:
  // of seeds 1-300, 48 differ in more than the new keys, mostly in layout.
  Rng later_keys(seeded_value(seed, kLaterKeysStream));
  RandomScenario out;
  out.seed = seed;
  out.name = "random_" + std::to_string(seed);
  std::string& yaml = out.yaml;
  yaml = "# random scenario " + std::to_string(seed) + " (sim_runner::random_scenario): sim_host run " + out.name +
         ".yaml\n";
  if (rng.chance(50)) yaml += "robot: spirit40\n";

  // The strategy first: high_step swings at 0.20 m whatever ground_clearance
  // says (simulation_setup.cpp), which needs a body higher than 0.25 m.
  bool strategy_given = rng.chance(85);
  const char* strategy = strategy_given ? strategy_name(static_cast<Strategy>(rng.between(0, kPinnedStrategyCount - 1))) : "ours";
  // ours_plus (added after the generator was pinned) from the later keys'
  // stream, in place of ours (written or the default).
  if (std::string(strategy) == "ours" && later_keys.chance(40)) {
    strategy = strategy_name(Strategy::kOursPlus);
    strategy_given = true;
  }
  const bool ours_plus = std::string(strategy) == strategy_name(Strategy::kOursPlus);
  const bool high_step = std::string(strategy) == "high_step";

  // ---- gait next: the swing bounds the controller's times.
  // Period P and stance S in control ticks (1 ms). The trot's legs start half
  // a period apart, so P is even (the half period whole ticks); the stance is
  // whole ticks; the swing (P - S) ticks must allow pi / swing <= 20 rad/s;
  // P at most the reader's kMaxGaitPeriod_s, the duty at least kMinTrotDuty.
  const int64_t max_P = std::llround(kMaxGaitPeriod_s * 1e3);
  std::vector<Entry> gait;
  int64_t P = 540;
  int64_t S = 270;
  const bool period_given = rng.chance(75);
  const bool nice_duty = rng.chance(50);
  if (period_given) {
    const int64_t mode = rng.between(0, 5);
    if (mode == 0) P = nice_duty ? 320 : 316;            // the shortest a swing allows (at duty 0.5)
    else if (mode == 1) P = max_P;                       // the reader's longest
    else if (mode == 2) P = 2 * rng.between(158, max_P / 2);  // uniform over the range
    else P = 2 * rng.between(158, 600);                  // typical: 0.316 .. 1.2 s
    if (nice_duty) P = (P + 19) / 20 * 20;               // duty in 0.05 steps: P a multiple of 20 ticks
    if (P > max_P) P = max_P / 20 * 20;
  }
  std::string duty_text;
  const double pi = 3.14159265358979323846;
  auto swing_ok = [&](int64_t stance) {
    const double period_s = value_of(decimal_text(P, -3, false));
    const double duty = static_cast<double>(stance) / static_cast<double>(P);
    // duty in [kMinTrotDuty, 0.99] (the reader), the swing within the joint speed (validate_gait)
    return stance >= 1 && stance < P && duty >= kMinTrotDuty && duty <= 0.99 && period_s >= pi / ((1.0 - duty) * 20.0);
  };
  // Without a duty the default 0.5 must give a swing the joints can make.
  const bool duty_given = rng.chance(70) || !swing_ok(P / 2);
  if (duty_given) {
    for (int attempt = 0; attempt < 64; ++attempt) {
      if (nice_duty && P % 20 == 0) {
        const int64_t k = rng.chance(20) ? rng.pick(std::vector<int64_t>{10, 19}) : rng.between(10, 19);  // 0.5 .. 0.95
        S = P / 20 * k;
      } else {
        S = rng.chance(15) ? rng.pick(std::vector<int64_t>{P / 2, P - 158}) : rng.between(P / 2, P - 1);
      }
      if (swing_ok(S)) break;
    }
    if (!swing_ok(S)) S = P / 2;
    const double duty = static_cast<double>(S) / static_cast<double>(P);
    duty_text = (nice_duty && P % 20 == 0) ? decimal_text(S * 20 / P * 5, -2, false) : shortest_text(duty);
  } else {
    S = P / 2;  // duty 0.5 (the default): P even makes it whole ticks
  }
  if (period_given || P != 540) gait.push_back({"period", decimal_text(P, -3, false)});
  if (!duty_text.empty()) gait.push_back({"duty", duty_text});
  const double period_s = value_of(decimal_text(P, -3, false));
  const double duty = duty_text.empty() ? 0.5 : value_of(duty_text);
  const double swing_s = (1.0 - duty) * period_s;  // as check_scenario computes it

  const bool backward = rng.chance(35);
  const double sign = backward ? -1.0 : 1.0;
  double speed = 0.5;
  if (backward || rng.chance(75)) {
    const std::string t = draw_number(rng, {0.01, 2.0, false, false, -3, 0.05, 1.0, -2, 0});
    speed = sign * value_of(t);
    gait.push_back({"speed", (backward ? "-" : "") + t});
  }
  double body_height = 0.27;
  if (rng.chance(60) || high_step) {
    const double lo = untangle::sim::kMinBodyHeight_m;
    const double hi = untangle::sim::kMaxBodyHeight_m;
    const std::string t = high_step ? draw_number(rng, {0.25, hi, true, false, -3, 0.26, 0.36, -1, -1})
                                    : draw_number(rng, {lo, hi, false, false, -3, 0.18, 0.36, -1, -1});
    body_height = value_of(t);
    gait.push_back({"body_height", t});
  }
  const double max_clearance = body_height - untangle::sim::kMinApexBelowHip_m;  // exclusive
  if (rng.chance(60) || !(0.07 < max_clearance)) {
    gait.push_back({"ground_clearance", draw_number(rng, {0.01, std::fmin(0.35, max_clearance), false, true, -3, 0.02,
                                                          std::fmin(0.12, max_clearance - 0.001), -2, -1})});
  }

  // ---- controller
  std::vector<Entry> controller;
  if (strategy_given) controller.push_back({"strategy", strategy});
  if (rng.chance(50)) controller.push_back({"retract_vel", draw_number(rng, {0.1, 37.7, false, false, -2, 5.0, 30.0, -1, 1})});
  if (rng.chance(50)) controller.push_back({"tau_push", draw_number(rng, {0.0, 32.0, false, false, -2, 0.0, 6.0, -4, 1})});
  {
    // tau_contact_end <= tau_contact_start (defaults 2 and 2).
    const bool start_given = rng.chance(50);
    const bool end_given = rng.chance(50);
    const NumSpec torque{0.01, 100.0, false, false, -2, 0.5, 8.0, -2, 2};
    std::string start_text = start_given ? draw_number(rng, torque) : "2";
    std::string end_text = end_given ? draw_number(rng, torque) : "2";
    if (value_of(end_text) > value_of(start_text)) {
      if (start_given && end_given) std::swap(start_text, end_text);
      else if (start_given) start_text = draw_number(rng, {2.0, 100.0, false, false, -2, 2.0, 8.0, 0, 1});
      else end_text = draw_number(rng, {0.01, 2.0, false, false, -2, 0.5, 2.0, -2, 0});
    }
    if (start_given) controller.push_back({"tau_contact_start", start_text});
    if (end_given) controller.push_back({"tau_contact_end", end_text});
  }
  // min_switch, t_down, t_up and reset_window: at most the board's own
  // limits (board_limits.hpp, which the reader uses too), on the 1 ms grid.
  auto board_hi = [](const char* key, bool q20) { return board_max(*board_key(key), q20); };
  auto on_grid_below = [](double v, int q) { return std::floor(v * pow10_of(-q) + 1e-9) * pow10_of(q); };
  const double max_min_switch = on_grid_below(board_hi("min_switch", false), -3);
  const double max_t_down = on_grid_below(board_hi("t_down", false), -3);
  const double max_t_up = on_grid_below(board_hi("t_up", false), -3);
  const double max_reset_window = on_grid_below(board_hi("reset_window", false), -3);
  if (rng.chance(50))
    controller.push_back({"min_switch", draw_number(rng, {0.0, max_min_switch, false, false, -3, 0.0, 0.3, -3, 0})});
  // The times must be shorter than the swing (check_scenario).
  const bool swing_below_t_down = swing_s <= max_t_down;
  if (rng.chance(50))
    controller.push_back({"t_down", draw_number(rng, {0.0, swing_below_t_down ? swing_s : max_t_down, false, swing_below_t_down,
                                                      -3, 0.0, std::fmin(0.3, 0.9 * swing_s), -3, 0})});
  const bool swing_below_t_up = swing_s <= max_t_up;
  if (rng.chance(50))
    controller.push_back({"t_up", draw_number(rng, {0.0, swing_below_t_up ? swing_s : max_t_up, false, swing_below_t_up, -3, 0.0,
                                                    std::fmin(0.1, 0.5 * swing_s), -3, 0})});
  // K_O T < 1: at most the board's limit for its build (the Q20 build holds
  // T as 1049 / 2^20 s, so its limit is a little lower), on the 0.1 1/s grid.
  const bool board_given = rng.chance(40);
  const bool q20 = board_given && rng.chance(50);
  if (rng.chance(50))
    controller.push_back({"observer_gain", draw_number(rng, {0.1, on_grid_below(board_hi("observer_gain", q20), -1), false,
                                                             false, -1, 5.0, 100.0, -1, 2})});
  const bool swing_below_reset = swing_s <= max_reset_window;
  if (rng.chance(50))
    controller.push_back({"reset_window", draw_number(rng, {0.0, swing_below_reset ? swing_s : max_reset_window, false,
                                                            swing_below_reset, -3, 0.0, std::fmin(0.06, 0.5 * swing_s), -3, 0})});
  if (rng.chance(40)) {
    const int64_t n = rng.chance(20) ? rng.pick(std::vector<int64_t>{1, 255}) : rng.chance(50) ? rng.between(1, 255) : rng.between(1, 6);
    controller.push_back({"entrapped_after", std::to_string(n)});
  }
  if (rng.chance(40)) controller.push_back({"free_on_knee_only", rng.chance(50) ? "true" : "false"});
  for (const untangle::PlusPartName& part : untangle::kPlusPartNames) {
    // body_hold (the planner's part) is not drawn: it stays on, the default,
    // in every ours_plus scenario, so the soak runs it, and the generator's
    // output for a seed (pinned in test_property) is what it was before it.
    if (part.part == untangle::kPlusBodyHold) continue;
    if (ours_plus && later_keys.chance(30)) controller.push_back({part.key, later_keys.chance(50) ? "true" : "false"});
  }
  if (board_given) controller.push_back({"board", q20 ? "q20" : "float"});
  if (rng.chance(40)) controller.push_back({"level3", rng.chance(50) ? "true" : "false"});
  if (rng.chance(40)) controller.push_back({"level3_clearance", draw_number(rng, {0.01, 0.3, false, false, -3, 0.05, 0.2, -2, -1})});
  if (rng.chance(40)) controller.push_back({"level3_speed_factor", draw_number(rng, {0.05, 1.0, false, false, -3, 0.3, 1.0, -2, 0})});

  // ---- sensors
  std::vector<Entry> sensors;
  if (rng.chance(50)) {
    const int64_t bits = rng.chance(30) ? rng.pick(std::vector<int64_t>{8, 24}) : rng.between(8, 24);
    sensors.push_back({"encoder_bits", std::to_string(bits)});
  }
  if (rng.chance(50)) sensors.push_back({"current_noise", draw_number(rng, {0.0, 10.0, false, false, -3, 0.0, 0.3, -4, 1})});

  // ---- sim
  std::vector<Entry> sim;
  const double dmin = options.min_duration_s, dmax = options.max_duration_s;
  const std::string duration_text =
      decimal_text(rng.between(grid_index(dmin, -2), grid_index(dmax, -2)), -2, false);
  const double duration = value_of(duration_text);
  sim.push_back({"duration", duration_text});
  if (rng.chance(70)) {
    const int64_t mode = rng.between(0, 9);
    uint64_t s = 0;
    if (mode == 0) s = rng.chance(50) ? 0u : UINT64_MAX;
    else if (mode < 5) s = rng.next();
    else s = static_cast<uint64_t>(rng.between(0, 10000));
    sim.push_back({"seed", std::to_string(s)});
  }
  // The course runs the way the robot walks; often within reach in the time.
  double course = 3.0;
  if (backward || rng.chance(85)) {
    const double reach = std::fmax(0.05, std::fabs(speed) * duration * 1.2);
    const std::string t = draw_number(rng, {0.05, 1000.0, false, false, -3, 0.05, std::fmin(reach, 1000.0), -2, 3});
    course = sign * value_of(t);
    sim.push_back({"course_length", (backward ? "-" : "") + t});
  }

  // ---- obstacles: 0 .. max, of every type, overlapping ones on purpose.
  std::vector<ObstacleDraft> drafts;
  const int max_obstacles = options.max_obstacles < 0 ? 0 : (options.max_obstacles > 6 ? 6 : options.max_obstacles);
  const int count = rng.chance(10) ? 0 : static_cast<int>(rng.between(max_obstacles > 0 ? 1 : 0, max_obstacles));
  std::vector<double> along_x;  // along travel, for overlaps
  const double course_abs = std::fabs(course);
  const long strand_cap = std::min<long>(kMaxStrands, options.max_strands);
  long total_strands = 0;
  for (int i = 0; i < count; ++i) {
    const ObstacleKind& kind = rng.pick(kObstacleKinds);
    std::vector<Entry> entries;
    entries.push_back({"type", kind.type});
    // Along travel: mostly on the way (from just behind the start to past the
    // course's end), sometimes on top of an earlier one, rarely anywhere.
    entries.push_back({"x", draw_x(rng, along_x, course_abs, backward)});
    // Nets and vines are built strand by strand: the strands of all obstacles
    // together stay within the reader's kMaxStrands (and options.max_strands).
    const size_t keyed = entries.size();
    long strands = 0;
    for (int attempt = 0; attempt < 8; ++attempt) {
      entries.resize(keyed);
      untangle::sim::ObstacleSpec spec;
      spec.type = kind.kind;
      double stiffness_Npm = 0.0;
      for (const char* key : kind.keys) {
        if (!rng.chance(60)) continue;
        const std::string text = draw_number(rng, obstacle_key_spec(key));
        if (std::string(key) == "stiffness") stiffness_Npm = value_of(text);
        entries.push_back({key, text});
        const std::string k = key;
        if (k == "length") spec.length_m = value_of(text);
        if (k == "mesh") spec.mesh_m = value_of(text);
        if (k == "density") spec.density_per_m = value_of(text);
      }
      // force_scale (bungees) from its own stream (later_keys), so that the
      // scenarios of every seed drawn before it existed stay as they were.
      const bool bungee = kind.kind == untangle::sim::ObstacleType::kBungee ||
                          kind.kind == untangle::sim::ObstacleType::kSoftBungee;
      if (bungee && later_keys.chance(40)) {
        NumSpec scale = obstacle_key_spec("force_scale");
        // A drawn stiffness times the scale must stay within what the plant integrates.
        if (stiffness_Npm > 0.0) scale.hi = std::fmin(scale.hi, 0.999 * max_contact_stiffness_Npm() / stiffness_Npm);
        scale.typ_hi = std::fmin(scale.typ_hi, scale.hi);
        scale.typ_lo = std::fmin(scale.typ_lo, scale.typ_hi);
        if (scale.hi >= scale.lo) entries.push_back({"force_scale", draw_number(later_keys, scale)});
      }
      strands = strand_count(spec);
      if (total_strands + strands <= strand_cap) break;
      strands = -1;
    }
    if (strands < 0) continue;  // no room left for this net or tangle
    total_strands += strands;
    if (rng.chance(30)) {  // the keys in another order than the usual one
      for (size_t k = entries.size(); k > 1; --k)
        std::swap(entries[k - 1], entries[static_cast<size_t>(rng.between(0, static_cast<int64_t>(k) - 1))]);
    }
    ObstacleDraft d;
    d.entries = entries;
    for (size_t k = 0; k < d.entries.size(); ++k)
      if (d.entries[k].key == "x") d.x_entry = k;
    d.flow = rng.chance(60);
    drafts.push_back(d);
  }

  // Sections in the usual order, sometimes another one.
  struct Section {
    const char* name;
    const std::vector<Entry>* entries;
  };
  std::vector<Section> order = {{"controller", &controller}, {"gait", &gait}, {"sensors", &sensors}, {"sim", &sim}};
  if (rng.chance(20)) std::swap(order[static_cast<size_t>(rng.between(0, 3))], order[static_cast<size_t>(rng.between(0, 3))]);
  for (const Section& s : order) section(rng, yaml, s.name, *s.entries);
  // An obstacle must start clear of the standing robot (check_runnable): one
  // that starts inside it is drawn again where it stands, up to
  // kObstacleRedraws times, and then left out. The robot's pose depends only
  // on what is written above, so each redraw is judged on the final file.
  constexpr int kObstacleRedraws = 8;
  const std::string head = yaml;
  for (int round = 0; !drafts.empty(); ++round) {
    yaml = head + render_obstacles(drafts);
    std::vector<ObstacleStartConflict> conflicts;
    try {
      conflicts = obstacles_inside_standing_robot(parse_scenario(yaml, out.name + ".yaml"));
    } catch (const std::exception&) {
      break;  // refused for another reason: left for the tests and the soak to report
    }
    if (conflicts.empty()) break;
    if (round == kObstacleRedraws) {
      for (size_t k = conflicts.size(); k-- > 0;)
        drafts.erase(drafts.begin() + static_cast<std::ptrdiff_t>(conflicts[k].obstacle));
      continue;  // rendered and checked again without them
    }
    for (const ObstacleStartConflict& c : conflicts)
      drafts[c.obstacle].entries[drafts[c.obstacle].x_entry].value = draw_x(rng, along_x, course_abs, backward);
  }
  yaml = head + render_obstacles(drafts);
  if (drafts.empty() && rng.chance(30)) yaml += rng.chance(50) ? "obstacles: []\n" : "obstacles:\n";
  return out;
}

Scenario parse_random_scenario(const RandomScenario& r) {
  Scenario s = parse_scenario(r.yaml, r.name + ".yaml");
  check_runnable(s);
  return s;
}

namespace {

std::string fixed(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string optional_text(const std::optional<double>& v) { return v ? fixed(*v) : std::string("-"); }

}  // namespace

std::string trial_figures(const TrialMetrics& m) {
  std::string out = "trial " + std::to_string(m.trial) + " seed " + std::to_string(m.seed) + ": " + m.outcome +
                    ", distance " + fixed(m.distance_m) + " m in " + fixed(m.duration_s) + " s, v_f " +
                    optional_text(m.v_f_mps) + ", v_o " + optional_text(m.v_o_mps) + " m/s, P_f " +
                    optional_text(m.P_f_W) + ", P_o " + optional_text(m.P_o_W) + " W, cleared " +
                    std::to_string(m.obstacles_cleared) + "/" + std::to_string(m.obstacles_total);
  if (m.fault)
    out += "; fault " + m.fault->invariant + " at tick " + std::to_string(m.fault->tick) + ": " + m.fault->values +
           (m.fault->contact.empty() ? std::string() : " [" + m.fault->contact + "]");
  return out;
}

double standing_reach_m(const Scenario& s) {
  double hip_m = 0.0;
  for (const untangle::LegParams<double, 2>& p : planar_legs(s)) hip_m = std::fmax(hip_m, std::fabs(p.joints[0].origin_m.x()));
  return hip_m + robot_body(s).hip_pod_radius_m;
}

bool field_under_standing_robot(const Scenario& s) {
  const double reach_m = standing_reach_m(s);
  for (const untangle::sim::ObstacleSpec& o : s.obstacles) {
    if (o.type != untangle::sim::ObstacleType::kNet && o.type != untangle::sim::ObstacleType::kVines) continue;
    const double from_m = o.x_m;
    const double to_m = o.x_m + *untangle::sim::obstacle_defaults(o).length_m;  // strands span [x, x + length]
    if (from_m < reach_m && to_m > -reach_m) return true;
  }
  return false;
}

std::vector<std::string> trial_violations(const Scenario& s, const TrialMetrics& m) {
  std::vector<std::string> out;
  const std::string& o = m.outcome;
  if (o == "sim_fault") {
    std::string what = "outcome sim_fault";
    if (m.fault)
      what += ": " + m.fault->invariant + " at tick " + std::to_string(m.fault->tick) + " (" + m.fault->values + ")" +
              (m.fault->contact.empty() ? std::string() : ", contact " + m.fault->contact);
    out.push_back(what);
  } else if (o != "success" && o != "stall" && o != "timeout" && o != "fall") {
    out.push_back("unknown outcome '" + o + "'");
  }
  const auto figures = trial_figures_of(m);
  bool finite = true;
  for (const TrialFigure& f : figures) {
    if (f.value && !std::isfinite(*f.value)) {
      out.push_back(std::string(f.key) + " is not finite (" + fixed(*f.value) + ")");
      finite = false;
    }
  }
  for (double l : m.latencies_s)
    if (!std::isfinite(l)) out.push_back("a detection latency is not finite");
  // A sim_fault's figures are not figures (sim_fault.hpp): finite is all they owe.
  if (!finite || o == "sim_fault") return out;

  const double speed = std::fabs(s.gait.speed_mps);
  const double speed_limit = kSpeedFactor * speed + kSpeedSlack_mps;
  // A net or a tangle under the standing robot: its strands are footholds the
  // legs push off, and the speed and progress rules do not hold (measured:
  // random scenarios of a first version of the later keys' stream, seed 128
  // with a 20 m net of 24.9 kN/m strands, 0.18 m/s at a 0.01 m/s command, and
  // seed 985 with a net over the start, 0.63 m/s at 0.197 m/s; neither broke
  // an invariant, energy balance included, so the motors were the source).
  const bool footholds = field_under_standing_robot(s);
  auto check_speed = [&](const char* name, const std::optional<double>& v) {
    if (footholds) return;
    if (v && std::fabs(*v) > speed_limit)
      out.push_back(std::string(name) + " " + fixed(*v) + " m/s is implausible: above " + fixed(kSpeedFactor) + " x " +
                    fixed(speed) + " + " + fixed(kSpeedSlack_mps) + " = " + fixed(speed_limit) + " m/s");
  };
  check_speed("v_f", m.v_f_mps);
  check_speed("v_o", m.v_o_mps);
  if (m.duration_s > 0.0) check_speed("|distance| / duration", std::fabs(m.distance_m) / m.duration_s);
  const double progress_limit = speed_limit * m.duration_s + kProgressSlack_m;
  if (!footholds && m.distance_m > progress_limit)
    out.push_back("progress " + fixed(m.distance_m) + " m is more than the gait walks in " + fixed(m.duration_s) +
                  " s at its plausible top speed: (" + fixed(kSpeedFactor) + " x |speed| + " + fixed(kSpeedSlack_mps) +
                  " m/s) x duration + " + fixed(kProgressSlack_m) + " m = " + fixed(progress_limit) + " m");
  if (m.success && !(m.distance_m >= std::fabs(s.sim.course_length_m)))
    out.push_back("success with distance " + fixed(m.distance_m) + " m short of the course (" +
                  fixed(std::fabs(s.sim.course_length_m)) + " m)");
  if (!(m.duration_s >= 0.0 && m.duration_s <= s.sim.duration_s + 1e-3 + 1e-9))
    out.push_back("duration " + fixed(m.duration_s) + " s outside [0, sim.duration " + fixed(s.sim.duration_s) + " s]");
  return out;
}

}  // namespace sim_runner
