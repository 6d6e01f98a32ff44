#include "sim_runner/board_limits.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "sim_plant/plant.hpp"
#include "sim_plant/sim_port.hpp"
#include "sim_runner/simulation_setup.hpp"

namespace sim_runner {

namespace {

const BoardKey kKeys[] = {
    {"min_switch", "reaction", "s", &ControllerSettings::min_switch_s},
    {"t_down", "reaction", "s", &ControllerSettings::t_down_s},
    {"retract_vel", "reaction", "rad/s", &ControllerSettings::retract_vel_radps},
    {"tau_push", "reaction", "N m", &ControllerSettings::tau_push_Nm},
    {"observer_gain", "observer", "1/s", &ControllerSettings::observer_gain_per_s},
    {"reset_window", "observer", "s", &ControllerSettings::reset_window_s},
    {"t_up", "detector", "s", &ControllerSettings::t_up_s},
    {"tau_contact_start", "detector", "N m", &ControllerSettings::tau_contact_start_Nm},
    {"tau_contact_end", "detector", "N m", &ControllerSettings::tau_contact_end_Nm},
};
constexpr int kKeyCount = static_cast<int>(sizeof kKeys / sizeof kKeys[0]);

/// The plant whose legs the board is configured with (the four are alike).
const untangle::sim::Plant& reference_plant() {
  static const untangle::sim::Plant plant{untangle::sim::PlantConfig{}};
  return plant;
}

/// The board a trial of `s` builds (simulation_config), on the reference plant.
std::string refusal_of(const Scenario& s) {
  try {
    const untangle::sim::SimulationConfig c = simulation_config(s, s.sim.seed);
    const untangle::sim::SimPort board(c.board, reference_plant(), c.control_period_s, c.faults);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool accepts(const BoardKey& key, bool q20, double value) {
  Scenario s;
  s.controller.fixed_point_board = q20;
  ControllerSettings& c = s.controller;
  c.*key.member = value;
  // The thresholds are also checked against each other (end <= start): the
  // other one follows the probed value where that order would break.
  if (c.tau_contact_end_Nm > c.tau_contact_start_Nm) {
    if (key.member == &ControllerSettings::tau_contact_end_Nm)
      c.tau_contact_start_Nm = value;
    else
      c.tau_contact_end_Nm = value;
  }
  return refusal_of(s).empty();
}

/// Positive doubles order as their bit patterns: bisection on the bits finds
/// the exact largest accepted double.
uint64_t bits_of(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
double double_of(uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

double find_max(const BoardKey& key, bool q20) {
  const double start = Scenario{}.controller.*key.member;  // the default: accepted
  constexpr double kSearchTop = 1e6;
  if (accepts(key, q20, kSearchTop)) return std::numeric_limits<double>::infinity();
  uint64_t good = bits_of(start > 0.0 ? start : 1e-300), bad = bits_of(kSearchTop);
  while (bad - good > 1) {
    const uint64_t mid = good + (bad - good) / 2;
    if (accepts(key, q20, double_of(mid)))
      good = mid;
    else
      bad = mid;
  }
  return double_of(good);
}

struct Maxima {
  double value[2][kKeyCount];
};

const Maxima& maxima() {
  static const Maxima m = [] {
    Maxima out{};
    for (int b = 0; b < 2; ++b)
      for (int k = 0; k < kKeyCount; ++k) out.value[b][k] = find_max(kKeys[k], b == 1);
    return out;
  }();
  return m;
}

}  // namespace

const BoardKey* board_keys(int& count) {
  count = kKeyCount;
  return kKeys;
}

const BoardKey* board_key(const std::string& key) {
  for (const BoardKey& k : kKeys)
    if (key == k.key) return &k;
  return nullptr;
}

double board_max(const BoardKey& key, bool q20) {
  return maxima().value[q20 ? 1 : 0][&key - kKeys];
}

std::string board_refusal(const Scenario& s) { return refusal_of(s); }

const BoardKey* board_refused_key(const Scenario& s) {
  for (const BoardKey& k : kKeys)
    if (!accepts(k, s.controller.fixed_point_board, s.controller.*k.member)) return &k;
  return nullptr;
}

std::string number_at_most(double v) {
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) <= v) return buf;
  }
  return buf;
}

}  // namespace sim_runner
