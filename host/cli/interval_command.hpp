// `isohull interval`: the interval volume of a d-dimensional volume between levels (the paper's
// §5.2), as one d-simplicial mesh with a band index per simplex.
#pragma once

#include <CLI/CLI.hpp>

namespace isohull::cli {

void add_interval_command(CLI::App& app);

}  // namespace isohull::cli
