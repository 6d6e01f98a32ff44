// `sim_host paper`: the paper's Tables I and II, Figs. 5 and 7 and its
// headline claims, reproduced in the simulator (see paper_command.cpp).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace sim_cli {

const char* paper_usage();
int run_paper(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace sim_cli
