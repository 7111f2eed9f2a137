// The viewer's Vulkan device: one queue for graphics, compute (the extractor's and the
// normals' passes) and presentation to the window, with the features the embedded extractor
// needs where the device has them.
#pragma once

#include <functional>
#include <string>

#include <vulkan/vulkan_raii.hpp>

#include "scene.hpp"
#include "window.hpp"

namespace isohull::view {

struct Gpu {
    render::Instance vulkan;
    vk::raii::SurfaceKHR surface{nullptr};
    vk::raii::PhysicalDevice physical{nullptr};
    uint32_t family = 0;
    vk::raii::Device device{nullptr};
    vk::raii::Queue queue{nullptr};
    vk::Format format = vk::Format::eUndefined;  // the swapchain's (headless: R8G8B8A8, the offscreen renderer's)
    bool can_embed = false;                      // the features VulkanEmbeddedExtractor needs are on
    bool is_cpu = false;                         // a CPU implementation (lavapipe): the CPU extracts faster
    std::string name;

    // The first device (or the one named: index or name substring) that can present to the
    // window (no window: with graphics and compute). Throws std::runtime_error naming the
    // devices when none can.
    Gpu(const Window* window, const std::string& wanted, bool validate);

    render::Buffer host_buffer(vk::DeviceSize bytes, vk::BufferUsageFlags usage) const;
    render::Buffer device_buffer(vk::DeviceSize bytes, vk::BufferUsageFlags usage) const;
    // Records with `fill`, submits and waits (with a timeout).
    void run_once(const std::function<void(const vk::raii::CommandBuffer&)>& fill) const;
    void wait(const vk::raii::Fence& fence, const char* what) const;  // 300 s, then std::runtime_error
};

}  // namespace isohull::view
