#include "panel.hpp"

#include <algorithm>
#include <stdexcept>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include "scene.hpp"

namespace isohull::view {

namespace {

void check(VkResult r) {
    if (r != VK_SUCCESS) throw std::runtime_error("Dear ImGui's Vulkan backend: VkResult " + std::to_string(static_cast<int>(r)));
}

}  // namespace

Panel::Panel(const Window& window, const Gpu& gpu, const vk::raii::RenderPass& pass, uint32_t image_count) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window.handle(), true);
    const vk::DescriptorPoolSize size(vk::DescriptorType::eCombinedImageSampler, 1);
    pool_ = vk::raii::DescriptorPool(gpu.device, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, size));
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = *gpu.vulkan.instance;
    info.PhysicalDevice = *gpu.physical;
    info.Device = *gpu.device;
    info.QueueFamily = gpu.family;
    info.Queue = *gpu.queue;
    info.DescriptorPool = *pool_;
    info.MinImageCount = std::max(image_count, 2u);
    info.ImageCount = std::max(image_count, 2u);
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = check;
    ImGui_ImplVulkan_Init(&info, *pass);
    gpu.run_once([](const vk::raii::CommandBuffer& cmd) { ImGui_ImplVulkan_CreateFontsTexture(*cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

Panel::~Panel() {
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

bool Panel::wants_mouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool Panel::wants_keyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

void Panel::build(Controls& c, const PanelFigures& f) {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::Begin("isohull", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::TextUnformatted(f.source.c_str());
    if (c.levels.empty()) {
        ImGui::SliderScalar("isovalue", ImGuiDataType_Double, &c.iso, &c.iso_lo, &c.iso_hi, "%.6g");
    } else {
        // The levels move live on the slider and are extracted on release (an interval volume
        // is many times a surface's work); each stays between its neighbours.
        if (editing_.size() != c.levels.size()) editing_ = c.levels;
        for (size_t k = 0; k < editing_.size(); ++k) {
            const double lo = k ? editing_[k - 1] : c.iso_lo, hi = k + 1 < editing_.size() ? editing_[k + 1] : c.iso_hi;
            ImGui::PushID(static_cast<int>(k));
            ImGui::SliderScalar("level", ImGuiDataType_Double, &editing_[k], &lo, &hi, "%.6g");
            if (ImGui::IsItemDeactivatedAfterEdit() && std::is_sorted(editing_.begin(), editing_.end()) &&
                std::adjacent_find(editing_.begin(), editing_.end()) == editing_.end())
                c.levels = editing_;
            ImGui::PopID();
        }
        const double density_lo = 0.1, density_hi = 40;
        ImGui::SliderScalar("density", ImGuiDataType_Double, &c.density, &density_lo, &density_hi, "%.2f", ImGuiSliderFlags_Logarithmic);
        for (size_t k = 0; k < c.band_visible.size(); ++k) {
            const glm::vec3 rgb = render::band_colour(static_cast<int32_t>(k), static_cast<int>(c.band_visible.size()));
            ImGui::PushID(static_cast<int>(1000 + k));
            ImGui::ColorButton("##colour", ImVec4(rgb.r, rgb.g, rgb.b, 1), ImGuiColorEditFlags_NoTooltip);
            ImGui::SameLine();
            bool on = c.band_visible[k];
            if (ImGui::Checkbox(("band " + std::to_string(k)).c_str(), &on)) c.band_visible[k] = on;
            ImGui::PopID();
        }
    }
    if (c.has_time) {
        ImGui::SliderScalar("time", ImGuiDataType_Double, &c.t, &c.t_first, &c.t_last, "%.6g");
        ImGui::SameLine();
        if (ImGui::Button(c.playing ? "pause" : "play")) c.playing = !c.playing;
    }
    ImGui::Text("%llu vertices, %llu %s", static_cast<unsigned long long>(f.vertices), static_cast<unsigned long long>(f.simplices),
                c.levels.empty() ? "triangles" : "tetrahedra");
    ImGui::Text("extraction %.1f ms, frame %.1f ms", f.extract_ms, f.frame_ms);
    if (ImGui::Button("screenshot (S)")) c.screenshot = true;
    ImGui::TextDisabled("drag: orbit, right drag: pan, wheel: zoom");
    ImGui::TextDisabled("up/down, page up/down: isovalue; left/right: time; space: play");
    ImGui::TextDisabled("H: this panel, R: camera, S: screenshot, Q: quit");
    ImGui::End();
    ImGui::Render();
}

void Panel::record(const vk::raii::CommandBuffer& cmd) const { ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), *cmd); }

}  // namespace isohull::view
