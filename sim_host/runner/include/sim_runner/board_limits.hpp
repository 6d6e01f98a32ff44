// The motor board's own limits on the scenario's controller keys.
//
// The board (firmware/ BoardCore: the observer, detector and reaction
// configure() checks) refuses some values the scenario's physical ranges
// would allow: min_switch and t_down above what the reaction takes, a reset
// window or t_up above what the observer and detector take, an observer gain
// with K_O T >= 1 as the build holds T (float, or Q20's 1049 / 2^20 s tick).
// Those limits are not copied here: each is found by asking the board itself
// (the same SimPort a trial builds, with every other key at its default)
// and bisecting on the value, once per process, so the reader, the
// generator and the messages follow the board if it ever changes.
#pragma once

#include <string>

#include "sim_runner/scenario.hpp"

namespace sim_runner {

/// A controller key the board checks (a number in ControllerSettings).
struct BoardKey {
  const char* key;        ///< "min_switch" (under controller.)
  const char* part;       ///< the board's part that checks it: "reaction", "observer", "detector"
  const char* unit;       ///< "s", "1/s", ...
  double ControllerSettings::*member;
};

/// Every key the board checks, in the order messages look for the culprit.
const BoardKey* board_keys(int& count);
/// The key named `key` ("min_switch"), or nullptr.
const BoardKey* board_key(const std::string& key);

/// The largest value of `key` the board accepts (every other key at its
/// default), for the float board or the Q20 build; +inf when it has no bound
/// up to 1e6.
double board_max(const BoardKey& key, bool q20);

/// "" if the board (the scenario's build) accepts the scenario's controller
/// settings, else the board's refusal ("board: reaction parameters refused").
std::string board_refusal(const Scenario& s);

/// The scenario's first controller key that the board refuses on its own
/// (with every other key at its default), or nullptr.
const BoardKey* board_refused_key(const Scenario& s);

/// `v` as short decimal text that reads back as at most `v` (so "at most
/// <text>" is a value the bound accepts): %.6g, with more digits if needed.
std::string number_at_most(double v);

}  // namespace sim_runner
