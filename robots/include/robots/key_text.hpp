// The text rules every strict reader of this project shares (robot files here;
// scenarios, sweeps, logs and the command line in sim_host): the one number
// grammar and the "unknown key" message. Host code.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace untangle {
namespace robots {

/// True for a plain decimal number: [+-] digits [. digits] [(e|E) [+-] digits],
/// with a digit before or after the point. YAML's other spellings (.inf, .nan,
/// 0x10, 0o7) and anything strtod would also take (blanks, "nan", trailing
/// junk) are false.
bool is_plain_decimal(std::string_view text);

/// A number for a one-line message: %.6g, enough to tell a user which value
/// is wrong.
std::string message_number(double v);

/// Levenshtein distance, for "did you mean" on a misspelt key.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// "unknown key (did you mean 'period'?); known keys: a, b, c" for `name`
/// among `known`; the suggestion only for a near miss (distance < 3).
std::string unknown_key_rule(const std::string& name, const std::vector<std::string>& known);

}  // namespace robots
}  // namespace untangle
