// `isohull render`: an isosurface drawn offscreen to a PNG (render/render.hpp), with no window.
#pragma once

#include <CLI/CLI.hpp>

namespace isohull::cli {

void add_render_command(CLI::App& app);

}  // namespace isohull::cli
