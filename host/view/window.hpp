// The viewer's window (GLFW) and what Vulkan presents into it: the surface, the swapchain with
// a depth image and a framebuffer per image, remade when the window's size changes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "scene.hpp"

struct GLFWwindow;

namespace isohull::view {

// GLFW, initialised for the lifetime of the object. Throws std::runtime_error with GLFW's own
// reason ("no window: X11: The DISPLAY environment variable is missing") when there is no
// display, or when GLFW finds no Vulkan loader.
class Window {
public:
    Window(uint32_t width, uint32_t height, const std::string& title);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    GLFWwindow* handle() const { return window_; }
    static std::vector<const char*> instance_extensions();  // what the surface needs
    vk::raii::SurfaceKHR surface(const vk::raii::Instance& instance) const;
    vk::Extent2D framebuffer_size() const;

private:
    GLFWwindow* window_ = nullptr;
};

// The images frames are drawn into: a swapchain's, or one image of the viewer's own (headless).
struct Swapchain {
    vk::Format format = vk::Format::eUndefined;
    vk::Extent2D extent;
    vk::raii::SwapchainKHR swapchain{nullptr};
    std::vector<vk::Image> images;
    std::vector<vk::raii::ImageView> views;
    render::Image depth;
    std::vector<vk::raii::Framebuffer> framebuffers;
    std::vector<vk::raii::Semaphore> rendered;  // one an image: presentation waits on its own
    render::Image own;                          // headless: the image
};

// The UNORM colour format the offscreen renderer uses (B8G8R8A8 or R8G8B8A8), so that a
// screenshot has the offscreen picture's values; std::runtime_error when the surface has none.
vk::Format pick_surface_format(const vk::raii::PhysicalDevice& physical, const vk::raii::SurfaceKHR& surface);

// A swapchain of `extent` (clamped to what the surface allows), its images usable as colour
// attachments and copy sources (screenshots), FIFO presentation; `old` is retired.
Swapchain make_swapchain(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, const vk::raii::SurfaceKHR& surface, vk::Format format,
                         vk::Extent2D extent, const vk::raii::RenderPass& pass, Swapchain* old);

// Headless: one colour image of `extent` (a colour attachment and copy source) with its depth
// image and framebuffer, in the same struct.
Swapchain make_offscreen_target(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, vk::Format format, vk::Extent2D extent,
                                const vk::raii::RenderPass& pass);

}  // namespace isohull::view
