// `isohull extract`: isosurfaces of d-dimensional volumes (files or expressions) on the CPU.
#pragma once

#include <CLI/CLI.hpp>

namespace isohull::cli {

void add_extract_command(CLI::App& app);

}  // namespace isohull::cli
