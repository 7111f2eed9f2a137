// `isohull view`: the interactive viewer (host/view/viewer.hpp) in a window.
#pragma once

#include <CLI/CLI.hpp>

namespace isohull::cli {

void add_view_command(CLI::App& app);

}  // namespace isohull::cli
