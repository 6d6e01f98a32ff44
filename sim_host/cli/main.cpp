// sim_host: the host simulator's command line. All logic is in sim_cli.
#include <iostream>

#include "sim_cli/cli.hpp"

int main(int argc, char** argv) { return sim_cli::run_cli(argc, argv, std::cout, std::cerr); }
