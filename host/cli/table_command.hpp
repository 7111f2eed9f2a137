// `isohull table` and `isohull table-info`: generate, inspect and export lookup tables.
#pragma once

#include <CLI/CLI.hpp>

namespace isohull::cli {

void add_table_commands(CLI::App& app);

}  // namespace isohull::cli
