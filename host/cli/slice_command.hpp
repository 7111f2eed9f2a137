// `isohull slice`: a sliceable mesh (.ihmesh, from `isohull extract --out X.ihmesh`) cut by a
// hyperplane: a time, an axis coordinate or any plane.
#pragma once

#include <CLI/CLI.hpp>

namespace isohull::cli {

void add_slice_command(CLI::App& app);

}  // namespace isohull::cli
