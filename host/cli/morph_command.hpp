// `isohull morph`: the isosurface of one field turned into another's (the paper's §5.3), as
// time slices of the isosurface of their blend.
#pragma once

#include <CLI/CLI.hpp>

namespace isohull::cli {

void add_morph_command(CLI::App& app);

}  // namespace isohull::cli
