// Scenario: names, messages and the checks that span several keys. The YAML
// reading itself is in scenario_reader.cpp.
#include "sim_runner/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "sim_runner/simulation_setup.hpp"

namespace sim_runner {

namespace {

struct StrategyName {
  Strategy strategy;
  const char* name;
};
constexpr StrategyName kStrategyNames[] = {{Strategy::kOurs, "ours"},
                                           {Strategy::kDefault, "default"},
                                           {Strategy::kHighStep, "high_step"},
                                           {Strategy::kKneeForward, "knee_forward"},
                                           {Strategy::kAlwaysRetract, "always_retract"}};

/// Short number for messages: %.6g is enough to tell a user which value is wrong.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string file_stem(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  if (dot != std::string::npos && dot > 0) base.resize(dot);
  return base.empty() ? std::string("scenario") : base;
}

}  // namespace

const char* strategy_name(Strategy s) {
  for (const StrategyName& n : kStrategyNames)
    if (n.strategy == s) return n.name;
  return "?";
}

bool parse_strategy(const std::string& name, Strategy& s) {
  for (const StrategyName& n : kStrategyNames) {
    if (name == n.name) {
      s = n.strategy;
      return true;
    }
  }
  return false;
}

int Scenario::line_of(const std::string& key_path) const {
  // Walk up "a.b[2].c" -> "a.b[2]" -> "a.b" -> "a" until a key the file set.
  std::string path = key_path;
  while (!path.empty()) {
    const auto it = key_lines.find(path);
    if (it != key_lines.end()) return it->second;
    const std::size_t cut = path.find_last_of(".[");
    if (cut == std::string::npos) break;
    path.resize(cut);
  }
  return 0;
}

std::string Scenario::message(const std::string& key_path, const std::string& rule) const {
  return file + ":" + std::to_string(line_of(key_path)) + ": " + key_path + ": " + rule;
}

std::string gait_refusal_message(const Scenario& s, untangle::sim::GaitStatus status, double control_period_s) {
  using untangle::sim::GaitStatus;
  const untangle::sim::GaitParams& g = s.gait;
  switch (status) {
    case GaitStatus::kOk: return "";
    case GaitStatus::kPeriodTooShortForJointSpeed: {
      // Point at the period if the file set it, else at the duty that made it too short.
      const bool period_given = s.key_lines.count("gait.period") != 0 || s.key_lines.count("gait.duty") == 0;
      return s.message(period_given ? "gait.period" : "gait.duty",
                       num(g.period_s) + " s is too short: a swing needs at least " + num(untangle::sim::minimum_gait_period_s(g)) +
                           " s at " + num(g.working_joint_speed_radps) + " rad/s (pi / ((1 - duty) period) <= joint speed)");
    }
    case GaitStatus::kPeriodNotWholeTicks:
      return s.message("gait.period", num(g.period_s) + " s at duty " + num(g.duty) +
                                          ": the period and the stance time must be whole control ticks of " +
                                          num(control_period_s * 1e3) + " ms");
    case GaitStatus::kBadDuty: return s.message("gait.duty", num(g.duty) + " is out of range: must be in (0, 1)");
    case GaitStatus::kBadPhaseOffset: return s.message("gait", "phase offsets must be in [0, 1)");
    case GaitStatus::kBadHeight:
      if (!(g.body_height_m > 0.1 && g.body_height_m < 0.40))
        return s.message("gait.body_height", num(g.body_height_m) + " m is out of range: must be in (0.1, 0.4) m (the leg's reach)");
      return s.message("gait.ground_clearance", num(g.ground_clearance_m) +
                                                   " m is out of range: must be > 0 and below body_height - " +
                                                   num(untangle::sim::kMinApexBelowHip_m) + " m (" +
                                                   num(g.body_height_m - untangle::sim::kMinApexBelowHip_m) + " m)");
    case GaitStatus::kBadSpeed: return s.message("gait.speed", num(g.speed_mps) + " m/s is out of range: |speed| <= 2 m/s");
  }
  return s.message("gait", untangle::sim::to_string(status));
}

void check_scenario(const Scenario& s) {
  const double dt = kControlPeriod_s;
  const untangle::sim::GaitStatus gs = untangle::sim::validate_gait(s.gait, dt);
  if (gs != untangle::sim::GaitStatus::kOk) throw ScenarioError(gait_refusal_message(s, gs, dt));
  // A run needs somewhere to go: a walk with no speed never ends in success.
  if (s.gait.speed_mps == 0.0) throw ScenarioError(s.message("gait.speed", "0 m/s: a run needs a non-zero speed"));
  if ((s.sim.course_length_m > 0.0) != (s.gait.speed_mps > 0.0))
    throw ScenarioError(s.message("sim.course_length", num(s.sim.course_length_m) + " m has the wrong sign: with speed " +
                                                           num(s.gait.speed_mps) +
                                                           " m/s the course runs the other way (negative speed: negative course)"));
  const ControllerSettings& c = s.controller;
  if (c.tau_contact_end_Nm > c.tau_contact_start_Nm)
    throw ScenarioError(s.message("controller.tau_contact_end", num(c.tau_contact_end_Nm) +
                                                                    " N m is above tau_contact_start (" +
                                                                    num(c.tau_contact_start_Nm) + " N m): the free threshold must not exceed the stuck threshold"));
  // The observer's discrete update is refused at K_O T >= 1 (DESIGN.md section 2).
  if (c.observer_gain_per_s * dt >= 1.0)
    throw ScenarioError(s.message("controller.observer_gain", num(c.observer_gain_per_s) + " 1/s is too high: K_O T must be < 1 at the " +
                                                                  num(dt * 1e3) + " ms control tick"));
  const double swing_s = (1.0 - s.gait.duty) * s.gait.period_s;
  struct SwingTime {
    const char* key;
    double value_s;
  };
  const SwingTime times[] = {{"controller.t_up", c.t_up_s},
                             {"controller.t_down", c.t_down_s},
                             {"controller.reset_window", c.reset_window_s}};
  for (const SwingTime& t : times)
    if (t.value_s >= swing_s)
      throw ScenarioError(s.message(t.key, num(t.value_s) + " s is not shorter than the swing (" + num(swing_s) + " s)"));
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(path + ": cannot read the scenario file");
  Scenario s = parse_scenario(text.str(), path);
  return s;
}

namespace detail {
std::string scenario_name_of(const std::string& path) { return file_stem(path); }
}  // namespace detail

}  // namespace sim_runner
