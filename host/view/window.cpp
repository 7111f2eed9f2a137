#include "window.hpp"

#include <algorithm>
#include <stdexcept>

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

namespace isohull::view {

namespace {

std::string last_glfw_error;

void on_glfw_error(int, const char* description) {
    last_glfw_error = description ? description : "unknown error";
    while (!last_glfw_error.empty() && last_glfw_error.back() == ' ') last_glfw_error.pop_back();
}

std::string glfw_failure(const std::string& what) {
    return what + (last_glfw_error.empty() ? "" : ": " + last_glfw_error) + " (isohull render draws without a window)";
}

}  // namespace

Window::Window(uint32_t width, uint32_t height, const std::string& title) {
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) throw std::runtime_error(glfw_failure("no window"));
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        throw std::runtime_error(glfw_failure("no window: GLFW finds no Vulkan loader"));
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    window_ = glfwCreateWindow(static_cast<int>(width), static_cast<int>(height), title.c_str(), nullptr, nullptr);
    if (!window_) {
        glfwTerminate();
        throw std::runtime_error(glfw_failure("no window"));
    }
}

Window::~Window() {
    glfwDestroyWindow(window_);
    glfwTerminate();
}

std::vector<const char*> Window::instance_extensions() {
    uint32_t n = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&n);
    if (!names) throw std::runtime_error(glfw_failure("no window: Vulkan cannot present to this display"));
    return std::vector<const char*>(names, names + n);
}

vk::raii::SurfaceKHR Window::surface(const vk::raii::Instance& instance) const {
    VkSurfaceKHR raw = VK_NULL_HANDLE;
    if (glfwCreateWindowSurface(*instance, window_, nullptr, &raw) != VK_SUCCESS) throw std::runtime_error(glfw_failure("no Vulkan surface for the window"));
    return vk::raii::SurfaceKHR(instance, raw);
}

vk::Extent2D Window::framebuffer_size() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return {static_cast<uint32_t>(std::max(w, 0)), static_cast<uint32_t>(std::max(h, 0))};
}

vk::Format pick_surface_format(const vk::raii::PhysicalDevice& physical, const vk::raii::SurfaceKHR& surface) {
    for (const vk::SurfaceFormatKHR& f : physical.getSurfaceFormatsKHR(*surface))
        if ((f.format == vk::Format::eB8G8R8A8Unorm || f.format == vk::Format::eR8G8B8A8Unorm) && f.colorSpace == vk::ColorSpaceKHR::eSrgbNonlinear) return f.format;
    throw std::runtime_error("the window's surface offers no B8G8R8A8 or R8G8B8A8 UNORM format");
}

Swapchain make_swapchain(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, const vk::raii::SurfaceKHR& surface, vk::Format format,
                         vk::Extent2D extent, const vk::raii::RenderPass& pass, Swapchain* old) {
    const vk::SurfaceCapabilitiesKHR caps = physical.getSurfaceCapabilitiesKHR(*surface);
    const vk::ImageUsageFlags usage = vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferSrc;
    if ((caps.supportedUsageFlags & usage) != usage) throw std::runtime_error("the window's swapchain images cannot be copied from (screenshots)");
    Swapchain s;
    s.format = format;
    s.extent = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : extent;
    s.extent.width = std::clamp(s.extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    s.extent.height = std::clamp(s.extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    uint32_t count = std::max(caps.minImageCount + 1, 2u);
    if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);
    vk::SwapchainCreateInfoKHR info({}, *surface, count, format, vk::ColorSpaceKHR::eSrgbNonlinear, s.extent, 1, usage, vk::SharingMode::eExclusive, {},
                                    caps.currentTransform, vk::CompositeAlphaFlagBitsKHR::eOpaque, vk::PresentModeKHR::eFifo, true,
                                    old ? *old->swapchain : vk::SwapchainKHR());
    if (!(caps.supportedCompositeAlpha & vk::CompositeAlphaFlagBitsKHR::eOpaque)) info.compositeAlpha = vk::CompositeAlphaFlagBitsKHR::eInherit;
    s.swapchain = vk::raii::SwapchainKHR(device, info);
    for (VkImage image : s.swapchain.getImages()) s.images.emplace_back(image);
    s.depth = render::Image(physical, device, s.extent.width, s.extent.height, render::kDepth, vk::ImageUsageFlagBits::eDepthStencilAttachment,
                            vk::ImageAspectFlagBits::eDepth);
    for (vk::Image image : s.images) {
        s.views.emplace_back(device, vk::ImageViewCreateInfo({}, image, vk::ImageViewType::e2D, format, {},
                                                             vk::ImageSubresourceRange(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1)));
        const std::array<vk::ImageView, 2> attachments = {*s.views.back(), *s.depth.view};
        s.framebuffers.emplace_back(device, vk::FramebufferCreateInfo({}, *pass, attachments, s.extent.width, s.extent.height, 1));
        s.rendered.emplace_back(device, vk::SemaphoreCreateInfo());
    }
    return s;
}

Swapchain make_offscreen_target(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, vk::Format format, vk::Extent2D extent,
                                const vk::raii::RenderPass& pass) {
    Swapchain s;
    s.format = format;
    s.extent = extent;
    s.own = render::Image(physical, device, extent.width, extent.height, format, vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferSrc,
                          vk::ImageAspectFlagBits::eColor);
    s.images.push_back(*s.own.image);
    s.depth = render::Image(physical, device, extent.width, extent.height, render::kDepth, vk::ImageUsageFlagBits::eDepthStencilAttachment,
                            vk::ImageAspectFlagBits::eDepth);
    const std::array<vk::ImageView, 2> attachments = {*s.own.view, *s.depth.view};
    s.framebuffers.emplace_back(device, vk::FramebufferCreateInfo({}, *pass, attachments, extent.width, extent.height, 1));
    return s;
}

}  // namespace isohull::view
