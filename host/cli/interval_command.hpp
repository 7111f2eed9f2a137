// `isohull interval`: the interval volume of a d-dimensional volume between levels (the paper's
// §5.2), as one d-simplicial mesh with a band index per simplex.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace isohull::cli {

// --range A:B or --levels L1,L2,... (exactly one given) as the levels; std::invalid_argument
// naming the option otherwise.
std::vector<double> parse_levels(const std::string& range, const std::string& levels);

void add_interval_command(CLI::App& app);

}  // namespace isohull::cli
