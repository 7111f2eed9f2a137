#include "gpu.hpp"

#include <cstddef>
#include <cstring>
#include <stdexcept>

#include <isohull/vulkan/embed.hpp>

namespace isohull::view {

namespace {

// Whether the device has every feature enable_vulkan_features turns on (the embedded
// extractor's shaders need them all).
bool has_embedding_features(const vk::raii::PhysicalDevice& physical) {
    VkPhysicalDeviceFeatures2 wanted;
    VkPhysicalDeviceVulkan11Features wanted11;
    VkPhysicalDeviceVulkan12Features wanted12;
    std::memset(&wanted, 0, sizeof wanted);  // padding included: compared as words below
    std::memset(&wanted11, 0, sizeof wanted11);
    std::memset(&wanted12, 0, sizeof wanted12);
    enable_vulkan_features(wanted, wanted11, wanted12);
    const auto chain = physical.getFeatures2<vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan11Features, vk::PhysicalDeviceVulkan12Features>();
    const VkPhysicalDeviceFeatures have = chain.get<vk::PhysicalDeviceFeatures2>().features;
    const VkPhysicalDeviceVulkan11Features have11 = chain.get<vk::PhysicalDeviceVulkan11Features>();
    const VkPhysicalDeviceVulkan12Features have12 = chain.get<vk::PhysicalDeviceVulkan12Features>();
    // Each structure is a run of VkBool32 after its header: every one wanted must be had.
    auto covered = [](const auto& w, const auto& h, size_t from) {
        const auto* a = reinterpret_cast<const VkBool32*>(reinterpret_cast<const char*>(&w) + from);
        const auto* b = reinterpret_cast<const VkBool32*>(reinterpret_cast<const char*>(&h) + from);
        for (size_t i = 0; i < (sizeof w - from) / sizeof(VkBool32); ++i)
            if (a[i] && !b[i]) return false;
        return true;
    };
    return covered(wanted.features, have, 0) && covered(wanted11, have11, offsetof(VkPhysicalDeviceVulkan11Features, storageBuffer16BitAccess)) &&
           covered(wanted12, have12, offsetof(VkPhysicalDeviceVulkan12Features, samplerMirrorClampToEdge));
}

}  // namespace

Gpu::Gpu(const Window* window, const std::string& wanted, bool validate)
    : vulkan("isohull-view", validate, window ? Window::instance_extensions() : std::vector<const char*>{}) {
    if (window) surface = window->surface(vulkan.instance);
    vk::raii::PhysicalDevices devices(vulkan.instance);
    std::string names;
    for (size_t i = 0; i < devices.size() && !*physical; ++i) {
        const std::string n = devices[i].getProperties().deviceName.data();
        names += (names.empty() ? "" : ", ") + n;
        if (!wanted.empty() && wanted != std::to_string(i) && n.find(wanted) == std::string::npos) continue;
        const auto families = devices[i].getQueueFamilyProperties();
        for (uint32_t f = 0; f < families.size(); ++f) {
            const vk::QueueFlags flags = families[f].queueFlags;
            if ((flags & vk::QueueFlagBits::eGraphics) && (flags & vk::QueueFlagBits::eCompute) && (!window || devices[i].getSurfaceSupportKHR(f, *surface))) {
                physical = std::move(devices[i]);
                family = f;
                name = n;
                break;
            }
        }
    }
    if (!*physical)
        throw std::runtime_error(std::string(window ? "no Vulkan device that can draw into the window" : "no Vulkan device with graphics") +
                                 (wanted.empty() ? "" : " matches '" + wanted + "'") + " (devices: " + names + ")");
    format = window ? pick_surface_format(physical, surface) : vk::Format::eR8G8B8A8Unorm;
    can_embed = has_embedding_features(physical);
    is_cpu = physical.getProperties().deviceType == vk::PhysicalDeviceType::eCpu;
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    VkPhysicalDeviceVulkan11Features features11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
    VkPhysicalDeviceVulkan12Features features12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    if (can_embed) {
        enable_vulkan_features(features, features11, features12);
        features.pNext = &features11;
        features11.pNext = &features12;
    }
    const float priority = 1;
    const vk::DeviceQueueCreateInfo queue_info({}, family, 1, &priority);
    const char* swapchain = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    vk::DeviceCreateInfo info({}, queue_info, {}, {});
    if (window) info.setPEnabledExtensionNames(swapchain);
    info.pNext = can_embed ? &features : nullptr;
    device = vk::raii::Device(physical, info);
    queue = device.getQueue(family, 0);
}

render::Buffer Gpu::host_buffer(vk::DeviceSize bytes, vk::BufferUsageFlags usage) const {
    return render::Buffer(physical, device, bytes, usage, vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent);
}

render::Buffer Gpu::device_buffer(vk::DeviceSize bytes, vk::BufferUsageFlags usage) const {
    return render::Buffer(physical, device, bytes, usage, vk::MemoryPropertyFlagBits::eDeviceLocal);
}

void Gpu::wait(const vk::raii::Fence& fence, const char* what) const {
    constexpr uint64_t kTimeout = uint64_t(300) * 1000000000;  // as the extractor's (VulkanOptions::timeout_seconds)
    if (device.waitForFences(*fence, VK_TRUE, kTimeout) != vk::Result::eSuccess)
        throw std::runtime_error("Vulkan device " + name + " did not finish " + what + " in 300 s");
}

void Gpu::run_once(const std::function<void(const vk::raii::CommandBuffer&)>& fill) const {
    vk::raii::CommandPool pool(device, vk::CommandPoolCreateInfo({}, family));
    vk::raii::CommandBuffers cmds(device, vk::CommandBufferAllocateInfo(*pool, vk::CommandBufferLevel::ePrimary, 1));
    cmds[0].begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    fill(cmds[0]);
    cmds[0].end();
    vk::raii::Fence fence(device, vk::FenceCreateInfo());
    const vk::CommandBuffer handle = *cmds[0];
    queue.submit(vk::SubmitInfo({}, {}, handle), *fence);
    wait(fence, "an upload");
}

}  // namespace isohull::view
