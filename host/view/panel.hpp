// The viewer's control panel (Dear ImGui, drawn in the frame's render pass): the isovalue, the
// time with play and pause, an interval volume's levels, density and bands (its transfer
// function), the counts and times, a screenshot button, the keys.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "controls.hpp"
#include "gpu.hpp"
#include "window.hpp"

namespace isohull::view {

struct PanelFigures {
    std::string source;  // Sources::description
    uint64_t vertices = 0, simplices = 0;
    double extract_ms = 0, frame_ms = 0;
};

class Panel {
public:
    // Installs ImGui's GLFW callbacks, which call the ones installed before.
    Panel(const Window& window, const Gpu& gpu, const vk::raii::RenderPass& pass, uint32_t image_count);
    ~Panel();
    Panel(const Panel&) = delete;
    Panel& operator=(const Panel&) = delete;

    // This frame's widgets, which change the controls; record() draws them.
    void build(Controls& c, const PanelFigures& f);
    void record(const vk::raii::CommandBuffer& cmd) const;  // inside the render pass
    bool wants_mouse() const;
    bool wants_keyboard() const;

private:
    vk::raii::DescriptorPool pool_{nullptr};
    std::vector<double> editing_;  // levels being dragged, committed on release
};

}  // namespace isohull::view
