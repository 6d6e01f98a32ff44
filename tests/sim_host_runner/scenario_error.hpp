// The scenario reader's refusal of a text, for the reader tests.
#pragma once

#include <string>

#include "sim_runner/scenario.hpp"

namespace sim_runner_test {

/// The error message parse_scenario gives for `text`, or "" if it accepts it.
inline std::string parse_error(const std::string& text) {
  try {
    sim_runner::parse_scenario(text, "scenarios/x.yaml");
  } catch (const sim_runner::ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace sim_runner_test
