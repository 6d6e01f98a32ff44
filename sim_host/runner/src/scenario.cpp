// Scenario: names, messages and the checks that span several keys. The YAML
// reading itself is in scenario_reader.cpp.
#include "sim_runner/scenario.hpp"

#include "robots/key_text.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "leg_model/spirit40_params.hpp"
#include "sim_obstacles/force_law.hpp"
#include "sim_plant/plant.hpp"
#include "sim_runner/board_limits.hpp"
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
                                           {Strategy::kAlwaysRetract, "always_retract"},
                                           {Strategy::kOursPlus, "ours_plus"}};

std::string num(double v) { return untangle::robots::message_number(v); }

std::string file_stem(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  if (dot != std::string::npos && dot > 0) base.resize(dot);
  return base.empty() ? std::string("scenario") : base;
}

/// Whole ticks in `seconds`, or -1: the same rule (and tolerance) as sim_plant's validate_gait.
int64_t whole_ticks(double seconds, double dt) {
  const double n = std::round(seconds / dt);
  if (std::fabs(n * dt - seconds) > 1e-9) return -1;
  return static_cast<int64_t>(n);
}

constexpr const char* kLegNames[untangle::sim::kLegCount] = {"FL", "BL", "FR", "BR"};

/// Which of validate_gait's whole-tick rules the gait breaks, said with its numbers.
std::string whole_ticks_message(const Scenario& s, double dt) {
  using untangle::sim::GaitParams;
  const GaitParams& g = s.gait;
  const std::string tick = num(dt * 1e3) + " ms control ticks";
  const int64_t period = whole_ticks(g.period_s, dt);
  if (period <= 0)
    return s.message("gait.period", num(g.period_s) + " s is not a whole number of " + tick + " (nearest: " +
                                        num(std::max(1.0, std::round(g.period_s / dt)) * dt) + " s)");
  const double stance_s = g.duty * g.period_s;
  if (whole_ticks(stance_s, dt) <= 0) {
    const bool duty_given = s.key_lines.count("gait.duty") != 0;
    return s.message(duty_given ? "gait.duty" : "gait.period",
                     "the stance time duty x period = " + num(g.duty) + " x " + num(g.period_s) + " s = " + num(stance_s) +
                         " s must be a whole number (at least 1) of " + tick);
  }
  for (std::size_t leg = 0; leg < g.phase_offset.size(); ++leg) {
    const double o = g.phase_offset[leg];
    if (whole_ticks(o * g.period_s, dt) >= 0) continue;
    // Name every leg that shares this offset: the trot's BL/FR pair at half a period.
    std::string legs;
    for (std::size_t k = 0; k < g.phase_offset.size(); ++k)
      if (g.phase_offset[k] == o) legs += (legs.empty() ? "" : "/") + std::string(kLegNames[k]);
    const bool half = o == 0.5;
    std::string rule = num(g.period_s) + " s (" + std::to_string(period) + " ticks): the " + legs + " pair is offset by " +
                       (half ? std::string("half a period") : num(o) + " of a period") + ", so " +
                       (half ? std::string("the trot's half period") : num(o) + " x period") + " (" +
                       num(o * g.period_s) + " s) must be a whole number of " + tick;
    if (half) {
      // The nearest periods below and above that keep every rule at this duty.
      auto fits = [&](int64_t n) {
        GaitParams t = g;
        t.period_s = static_cast<double>(n) * dt;
        return n > 0 && untangle::sim::validate_gait(t, dt) == untangle::sim::GaitStatus::kOk;
      };
      int64_t below = -1, above = -1;
      for (int64_t d = 1; d <= 1000 && (below < 0 || above < 0); ++d) {
        if (below < 0 && fits(period - d)) below = period - d;
        if (above < 0 && fits(period + d)) above = period + d;
      }
      rule += ": the period must be an even number of ticks";
      if (below > 0 && above > 0)
        rule += " (at duty " + num(g.duty) + ": e.g. " + num(static_cast<double>(below) * dt) + " or " +
                num(static_cast<double>(above) * dt) + " s)";
      else if (above > 0)
        rule += " (at duty " + num(g.duty) + ": e.g. " + num(static_cast<double>(above) * dt) + " s)";
    }
    return s.message("gait.period", rule);
  }
  return s.message("gait.period", num(g.period_s) + " s at duty " + num(g.duty) + ": " +
                                      untangle::sim::to_string(untangle::sim::GaitStatus::kPeriodNotWholeTicks));
}

}  // namespace

const char* strategy_name(Strategy s) {
  for (const StrategyName& n : kStrategyNames)
    if (n.strategy == s) return n.name;
  return "?";
}

std::string strategy_names() {
  std::string out;
  for (const StrategyName& n : kStrategyNames) out += (out.empty() ? "" : ", ") + std::string(n.name);
  return out;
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
  return shown_value(file, 1024) + ":" + std::to_string(line_of(key_path)) + ": " + key_path + ": " + rule;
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
    case GaitStatus::kPeriodNotWholeTicks: return whole_ticks_message(s, control_period_s);
    case GaitStatus::kBadDuty: return s.message("gait.duty", num(g.duty) + " is out of range: must be in (0, 1)");
    case GaitStatus::kBadPhaseOffset: return s.message("gait", "phase offsets must be in [0, 1)");
    case GaitStatus::kBadHeight:
      if (!(g.body_height_m >= untangle::sim::kMinBodyHeight_m && g.body_height_m <= untangle::sim::kMaxBodyHeight_m))
        return s.message("gait.body_height", num(g.body_height_m) + " m is out of range: must be in [" +
                                                 num(untangle::sim::kMinBodyHeight_m) + ", " +
                                                 num(untangle::sim::kMaxBodyHeight_m) +
                                                 "] m (at most 0.9 of the stretched leg, the knee folded less than 145 deg)");
      return s.message("gait.ground_clearance", num(g.ground_clearance_m) +
                                                   " m is out of range: must be > 0 and below body_height - " +
                                                   num(untangle::sim::kMinApexBelowHip_m) + " m (" +
                                                   num(g.body_height_m - untangle::sim::kMinApexBelowHip_m) + " m)");
    case GaitStatus::kBadSpeed: return s.message("gait.speed", num(g.speed_mps) + " m/s is out of range: |speed| <= 2 m/s");
  }
  return s.message("gait", untangle::sim::to_string(status));
}

long strand_count(const untangle::sim::ObstacleSpec& o) {
  using untangle::sim::ObstacleType;
  if (o.type == ObstacleType::kNet) {
    const double length = o.length_m.value_or(untangle::sim::kNetLength_m);
    const double mesh = o.mesh_m.value_or(untangle::sim::kNetMesh_m);
    return static_cast<long>(std::floor(length / mesh + 1e-9)) + 1;  // as ObstacleField builds it
  }
  if (o.type == ObstacleType::kVines) {
    const double length = o.length_m.value_or(untangle::sim::kVinesLength_m);
    const double density = o.density_per_m.value_or(untangle::sim::kVinesDensity_per_m);
    return static_cast<long>(std::lround(density * length));
  }
  return 1;
}

std::array<untangle::LegParams<double, 2>, 4> planar_legs(const Scenario& s) {
  if (s.robot_description == nullptr) return untangle::sim::spirit40_planar_legs();
  std::array<untangle::LegParams<double, 2>, 4> legs{};
  for (std::size_t i = 0; i < legs.size(); ++i) legs[i] = untangle::sagittal_leg_params(s.robot_description->legs[i]);
  return legs;
}

untangle::robots::RobotBody robot_body(const Scenario& s) {
  return s.robot_description == nullptr ? untangle::robots::RobotBody{} : s.robot_description->body;
}

double lightest_contact_mass_kg(const std::array<untangle::LegParams<double, 2>, 4>& legs) {
  // The planar leg is (hip, knee); the knee is joint 1, the lower link (with
  // the toe folded in) link 1, and the leg turns about y, so the inertia about
  // the knee is I_yy + m (x^2 + z^2).
  double lightest = std::numeric_limits<double>::infinity();
  for (const untangle::LegParams<double, 2>& p : legs) {
    const untangle::LinkParams<double>& lower = p.links[1];
    const double com_sq = lower.com_m.x() * lower.com_m.x() + lower.com_m.z() * lower.com_m.z();
    const double inertia_about_knee = lower.inertia_diag_kgm2.y() + lower.mass_kg * com_sq;
    const double rotor = p.joints[1].rotor_inertia_kgm2;  // already N^2 J
    const double lever = std::sqrt(p.foot_m.x() * p.foot_m.x() + p.foot_m.z() * p.foot_m.z()) + p.foot_radius_m;
    lightest = std::min(lightest, (rotor + inertia_about_knee) / (lever * lever));
  }
  return lightest;
}

double lightest_contact_mass_kg() { return lightest_contact_mass_kg(untangle::sim::spirit40_planar_legs()); }

double max_contact_stiffness_Npm(double plant_step_s, double mass_kg, double omega_dt) {
  return mass_kg * omega_dt * omega_dt / (plant_step_s * plant_step_s);
}

double plant_step_s() { return untangle::sim::PlantConfig{}.step_s; }

double max_contact_stiffness_Npm(const std::array<untangle::LegParams<double, 2>, 4>& legs) {
  return max_contact_stiffness_Npm(plant_step_s(), lightest_contact_mass_kg(legs), kContactOmegaDt);
}

double max_contact_stiffness_Npm() { return max_contact_stiffness_Npm(untangle::sim::spirit40_planar_legs()); }

std::string shown_value(const std::string& text, std::size_t max_chars) {
  const std::size_t kShown = max_chars;
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    std::string piece;
    if (c >= 0x20 && c < 0x7f) {
      piece = std::string(1, static_cast<char>(c));
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(c));
      piece = buf;
    }
    if (out.size() + piece.size() > kShown) return out + "\xE2\x80\xA6";  // "..." (U+2026)
    out += piece;
  }
  return out;
}

namespace {

/// The rule kMaxBodyHeight_m is for Spirit-40 (0.9 of the stretched leg: a
/// stance leg keeps knee travel for the stride and the height law), on the
/// robot's own legs: a robot with shorter legs cannot walk as high.
void check_height_within_reach(const Scenario& s) {
  for (const untangle::LegParams<double, 2>& p : planar_legs(s)) {
    const double thigh_m = std::hypot(p.joints[1].origin_m.x(), p.joints[1].origin_m.z());
    const double shin_m = std::hypot(p.foot_m.x(), p.foot_m.z());
    const double limit_m = 0.9 * (thigh_m + shin_m);
    if (s.gait.body_height_m > limit_m)
      throw ScenarioError(s.message("gait.body_height", num(s.gait.body_height_m) + " m is above 0.9 of the " + s.robot +
                                                            " leg's stretched " + num(thigh_m + shin_m) + " m (" +
                                                            num(limit_m) + " m): no knee travel is left for the stride"));
  }
}

}  // namespace

void check_scenario(const Scenario& s) {
  const double dt = kControlPeriod_s;
  for (std::size_t k = 0; k < s.faults.size(); ++k) {
    const std::string key = "faults[" + std::to_string(k) + "].at";
    if (s.faults[k].at_s >= s.sim.duration_s)
      throw ScenarioError(s.message(key, "starts at " + num(s.faults[k].at_s) + " s, at or after the trial's end (sim.duration " +
                                             num(s.sim.duration_s) + " s): it would never act"));
  }
  const untangle::sim::GaitStatus gs = untangle::sim::validate_gait(s.gait, dt);
  if (gs != untangle::sim::GaitStatus::kOk) throw ScenarioError(gait_refusal_message(s, gs, dt));
  check_height_within_reach(s);
  // high_step swings at its own clearance whatever ground_clearance says: the
  // same height rule (validate_gait's), with that clearance, names the strategy.
  if (s.controller.strategy == Strategy::kHighStep) {
    untangle::sim::GaitParams high = s.gait;
    high.ground_clearance_m = kHighStepClearance_m;
    if (untangle::sim::validate_gait(high, dt) == untangle::sim::GaitStatus::kBadHeight)
      throw ScenarioError(s.message(
          "controller.strategy", "high_step swings " + num(kHighStepClearance_m) + " m high, which needs gait.body_height > " +
                                     num(kHighStepClearance_m + untangle::sim::kMinApexBelowHip_m) + " m (the swing apex " +
                                     num(untangle::sim::kMinApexBelowHip_m) + " m below the hips); gait.body_height is " +
                                     num(s.gait.body_height_m) + " m"));
  }
  // A run needs somewhere to go: a walk with no speed never ends in success.
  if (s.gait.speed_mps == 0.0) throw ScenarioError(s.message("gait.speed", "0 m/s: a run needs a non-zero speed"));
  if ((s.sim.course_length_m > 0.0) != (s.gait.speed_mps > 0.0))
    throw ScenarioError(s.message("sim.course_length", num(s.sim.course_length_m) + " m has the wrong sign: with speed " +
                                                           num(s.gait.speed_mps) +
                                                           " m/s the course runs the other way (negative speed: negative course)"));
  const ControllerSettings& c = s.controller;
  // ours_plus's switches do nothing under another strategy: a file that sets
  // one there means something the run would not do.
  for (const untangle::PlusPartName& part : untangle::kPlusPartNames) {
    const std::string key = std::string("controller.") + part.key;
    if (c.strategy != Strategy::kOursPlus && s.key_lines.count(key) != 0)
      throw ScenarioError(s.message(key, std::string("applies to strategy ours_plus only; the strategy is ") +
                                             strategy_name(c.strategy)));
  }
  if (c.tau_contact_end_Nm > c.tau_contact_start_Nm)
    throw ScenarioError(s.message("controller.tau_contact_end", num(c.tau_contact_end_Nm) +
                                                                    " N m is above tau_contact_start (" +
                                                                    num(c.tau_contact_start_Nm) + " N m): the free threshold must not exceed the stuck threshold"));
  // The board's own limits for the build in the loop (the reader holds each
  // key to the float board's; the Q20 build holds the tick as 1049 / 2^20 s,
  // so K_O T reaches 1 below 1000 1/s there).
  if (c.fixed_point_board) {
    int count = 0;
    const BoardKey* keys = board_keys(count);
    for (int k = 0; k < count; ++k) {
      const double v = c.*keys[k].member;
      const double hi = board_max(keys[k], true);
      if (v > hi)
        throw ScenarioError(s.message(std::string("controller.") + keys[k].key,
                                      num(v) + " " + keys[k].unit + " is above " + number_at_most(hi) + " " + keys[k].unit +
                                          ", the most the Q20 board (board: q20) " + keys[k].part + " accepts" +
                                          (std::string(keys[k].key) == "observer_gain"
                                               ? " (K_O T < 1 with the 1 ms tick as Q20 holds it, 1049 / 2^20 s)"
                                               : "")));
    }
  }
  // The observer's discrete update is refused at K_O T >= 1 (docs/METHOD.md section 2).
  if (c.observer_gain_per_s * dt >= 1.0)
    throw ScenarioError(s.message("controller.observer_gain", num(c.observer_gain_per_s) + " 1/s is too high: K_O T must be < 1 at the " +
                                                                  num(dt * 1e3) + " ms control tick"));
  // The obstacle count is bounded as the list is read; the strands here.
  long strands = 0;
  for (const untangle::sim::ObstacleSpec& o : s.obstacles) strands += strand_count(o);
  if (strands > kMaxStrands) {
    std::string each;
    for (std::size_t i = 0; i < s.obstacles.size() && each.size() < 120; ++i) {
      const long n = strand_count(s.obstacles[i]);
      if (n > 1) each += (each.empty() ? "" : ", ") + std::string("[") + std::to_string(i) + "] " + std::to_string(n);
    }
    throw ScenarioError(s.message("obstacles", std::to_string(strands) + " strands in all is above " +
                                                   std::to_string(kMaxStrands) +
                                                   " (a net has length/mesh + 1 strands, vines density x length; " + each +
                                                   "): every strand is checked against every leg at each " +
                                                   num(plant_step_s() * 1e3) + " ms plant step"));
  }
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
  std::error_code ec;
  // An ifstream opens a directory on Linux and reads nothing: every default.
  if (std::filesystem::is_directory(path, ec)) throw ScenarioError(shown_value(path, 1024) + ": is a directory, not a scenario file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(shown_value(path, 1024) + ": cannot open the scenario file: " + std::strerror(errno));
  // Read at most kMaxScenarioBytes (+1 to tell): /dev/zero or a runaway pipe is not a scenario.
  constexpr std::size_t kMaxScenarioBytes = 16u << 20;
  std::string text;
  char block[65536];
  while (in && text.size() <= kMaxScenarioBytes) {
    in.read(block, sizeof block);
    text.append(block, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw ScenarioError(shown_value(path, 1024) + ": cannot read the scenario file");
  if (text.size() > kMaxScenarioBytes)
    throw ScenarioError(shown_value(path, 1024) + ": larger than 16 MB, not a scenario file");
  Scenario s = parse_scenario(text, path);
  return s;
}

namespace detail {
std::string scenario_name_of(const std::string& path) { return file_stem(path); }
}  // namespace detail

}  // namespace sim_runner
