// The sim_host dispatcher. Each subcommand is one function with the signature
// below, listed once in the table in cli.cpp; the dispatcher gives all of them
// the same help and error handling:
//   UsageError       -> "sim_host <name>: <message>" on stderr, exit 2
//   other exceptions -> "sim_host <name>: internal error: <message>", exit 1
// A subcommand that must print nothing on failure builds its output first.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace sim_cli {

using SubcommandFn = int (*)(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

struct Subcommand {
  const char* name;
  const char* summary;  ///< one line for `sim_host --help`
  SubcommandFn run;     ///< gets the words after the subcommand's name
};

/// A view of the constant table (no heap: nothing for a leak checker to see).
struct SubcommandList {
  const Subcommand* first;
  std::size_t count;
  const Subcommand* begin() const { return first; }
  const Subcommand* end() const { return first + count; }
};

/// The subcommands that exist, in the order `sim_host --help` lists them.
SubcommandList subcommands();

/// The top-level usage text (generated from the table).
std::string top_usage();

/// `sim_host --version`: "sim_host (untangle) X.Y.Z", then the link protocol
/// and replay format versions, one line each.
std::string version_text();

/// Runs one subcommand under the error policy above (exposed for tests).
int run_subcommand(const Subcommand& s, const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Runs sim_host on `args` (the words after the program name); returns the exit status.
int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// main()'s entry: argv[0] is skipped.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace sim_cli
