// isohull view: a window (GLFW) drawing an isosurface with Vulkan, the isovalue changed live and
// re-extracted on the GPU into the viewer's own vertex and index buffers (the embedding API), a
// time slider for 4D fields, interval volumes drawn as volumes. Drawn through the offscreen
// renderer's scene (render/scene.hpp): a screenshot is `isohull render`'s picture of the scene.
// Its own target: the library never depends on GLFW or Dear ImGui.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <isohull/core/grid.hpp>
#include <isohull/extractor.hpp>
#include <isohull/render/render.hpp>

namespace isohull::view {

struct ViewOptions {
    double iso = 0;                 // surfaces
    std::vector<double> levels;     // two or more, increasing: a 3D field's interval volume instead
    std::optional<double> t;        // 4D: the time first shown (the last axis's coordinate); default the first
    double density = 4;             // interval volumes: as VolumeStyle::density
    uint32_t width = 960, height = 720;
    Camera camera;
    std::array<float, 3> scale{1, 1, 1};  // the axes' coordinates multiplied before drawing
    // The host path's extractor (4D fields, interval volumes, grids that cannot be embedded,
    // Backend::cpu). A 3D surface with Backend::vulkan, or automatic on a GPU that is not a CPU
    // implementation, is extracted by the embedded extractor on the viewer's own device, into
    // the buffers it draws.
    ExtractorOptions extractor;
    std::string device;             // as RenderOptions::device
    bool validation = false;        // as RenderOptions::validation: any message fails the run
    std::string script;             // commands (controls.hpp), run one a frame
    std::string screenshot_prefix = "isohull-view-";  // key S: PREFIX0001.png, PREFIX0002.png, ...
    bool headless = false;          // no window: frames drawn into an image of --size, the script all the input, its end the close
    bool stats = false;             // a JSON summary on stdout at the end
    bool quiet = false;             // nothing on stderr but errors
};

// Opens the window and runs until it is closed (the window's close button, Q or Escape, the
// script's `close`). Throws std::runtime_error for no display, no Vulkan device that can
// present to it, or a validation message; std::invalid_argument for options that do not fit
// the field.
void run_viewer(const ScalarField& field, const ViewOptions& options);

}  // namespace isohull::view
