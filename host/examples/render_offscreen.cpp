// isohull-render-offscreen: how a Vulkan renderer embeds isohull. It creates its own instance
// and device (any, lavapipe included), lets VulkanEmbeddedExtractor write a gyroid's triangles
// into its vertex and index buffers, draws them in the same command buffer into an offscreen
// image, and writes that image as a PNG. Prints a JSON line with the number of lit pixels;
// exits 1 when nothing was drawn. ISOHULL_VULKAN_VALIDATION=1 turns on the validation layer
// (synchronization validation included); any message then fails the run.
//
//   isohull-render-offscreen [OUT.png] [SIZE]
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <stb_image_write.h>
#include <vulkan/vulkan_raii.hpp>

#include <isohull/vulkan/embed.hpp>
#include "spirv/render_mesh_frag.h"
#include "spirv/render_mesh_vert.h"

namespace {

int validation_messages = 0;

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        std::fprintf(stderr, "validation: %s\n", data->pMessage);
        ++validation_messages;
    }
    return VK_FALSE;
}

uint32_t memory_type(const vk::raii::PhysicalDevice& pd, uint32_t bits, vk::MemoryPropertyFlags wanted) {
    const auto m = pd.getMemoryProperties();
    for (uint32_t t = 0; t < m.memoryTypeCount; ++t)
        if ((bits & (1u << t)) && (m.memoryTypes[t].propertyFlags & wanted) == wanted) return t;
    throw std::runtime_error("no suitable memory type");
}

struct BufferWithMemory {
    vk::raii::Buffer buffer{nullptr};
    vk::raii::DeviceMemory memory{nullptr};
};

BufferWithMemory make_buffer(const vk::raii::PhysicalDevice& pd, const vk::raii::Device& device, vk::DeviceSize size,
                             vk::BufferUsageFlags usage, vk::MemoryPropertyFlags flags) {
    BufferWithMemory b;
    b.buffer = vk::raii::Buffer(device, vk::BufferCreateInfo({}, std::max<vk::DeviceSize>(size, 16), usage));
    const auto req = b.buffer.getMemoryRequirements();
    b.memory = vk::raii::DeviceMemory(device, vk::MemoryAllocateInfo(req.size, memory_type(pd, req.memoryTypeBits, flags)));
    b.buffer.bindMemory(*b.memory, 0);
    return b;
}

struct ImageWithMemory {
    vk::raii::Image image{nullptr};
    vk::raii::DeviceMemory memory{nullptr};
    vk::raii::ImageView view{nullptr};
};

ImageWithMemory make_image(const vk::raii::PhysicalDevice& pd, const vk::raii::Device& device, uint32_t size, vk::Format format,
                           vk::ImageUsageFlags usage, vk::ImageAspectFlags aspect) {
    ImageWithMemory im;
    im.image = vk::raii::Image(device, vk::ImageCreateInfo({}, vk::ImageType::e2D, format, vk::Extent3D(size, size, 1), 1, 1,
                                                           vk::SampleCountFlagBits::e1, vk::ImageTiling::eOptimal, usage));
    const auto req = im.image.getMemoryRequirements();
    im.memory = vk::raii::DeviceMemory(device, vk::MemoryAllocateInfo(req.size, memory_type(pd, req.memoryTypeBits, {})));
    im.image.bindMemory(*im.memory, 0);
    im.view = vk::raii::ImageView(device, vk::ImageViewCreateInfo({}, *im.image, vk::ImageViewType::e2D, format, {},
                                                                  vk::ImageSubresourceRange(aspect, 0, 1, 0, 1)));
    return im;
}

// A gyroid with two periods over [-1, 1]^3, the built-in example field.
std::vector<float> gyroid(int n) {
    std::vector<float> v(static_cast<size_t>(n) * n * n);
    const double k = 2 * 3.14159265358979;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double px = -1 + 2.0 * x / (n - 1), py = -1 + 2.0 * y / (n - 1), pz = -1 + 2.0 * z / (n - 1);
                v[(static_cast<size_t>(z) * n + y) * n + x] = static_cast<float>(std::sin(k * px) * std::cos(k * py) + std::sin(k * py) * std::cos(k * pz) +
                                                                                 std::sin(k * pz) * std::cos(k * px));
            }
    return v;
}

// Column-major view-projection: a turn about y and x, then an orthographic box around [-1, 1]^3.
std::array<float, 16> camera() {
    const float a = 0.6f, b = 0.45f, s = 0.55f;
    const float ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    // rows of R = Rx(b) * Ry(a)
    const float r[3][3] = {{ca, 0, sa}, {sb * sa, cb, -sb * ca}, {-cb * sa, sb, cb * ca}};
    std::array<float, 16> m{};
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) m[col * 4 + row] = r[row][col] * (row == 2 ? 0.25f : s);
    m[14] = 0.5f;  // depth in [0, 1]
    m[15] = 1;
    return m;
}

int run(const std::string& out, uint32_t size) {
    const bool validate = std::getenv("ISOHULL_VULKAN_VALIDATION") && std::string(std::getenv("ISOHULL_VULKAN_VALIDATION")) != "0";
    vk::raii::Context loader;
    vk::ApplicationInfo app("isohull-render-offscreen", 1, nullptr, 0, VK_API_VERSION_1_2);
    std::vector<const char*> layers, extensions;
    const vk::ValidationFeatureEnableEXT sync = vk::ValidationFeatureEnableEXT::eSynchronizationValidation;
    vk::ValidationFeaturesEXT features(sync);
    vk::DebugUtilsMessengerCreateInfoEXT messenger_info({}, vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning | vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
                                                        vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral | vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation,
                                                        &on_message);
    vk::InstanceCreateInfo info({}, &app);
    if (validate) {
        layers.push_back("VK_LAYER_KHRONOS_validation");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        features.pNext = &messenger_info;
        info.pNext = &features;
    }
    info.setPEnabledLayerNames(layers);
    info.setPEnabledExtensionNames(extensions);
    vk::raii::Instance instance(loader, info);
    vk::raii::DebugUtilsMessengerEXT messenger = validate ? vk::raii::DebugUtilsMessengerEXT(instance, messenger_info) : vk::raii::DebugUtilsMessengerEXT(nullptr);

    // The first device with a graphics and compute queue.
    vk::raii::PhysicalDevices devices(instance);
    if (devices.empty()) throw std::runtime_error("no Vulkan device");
    vk::raii::PhysicalDevice pd = std::move(devices[0]);
    uint32_t family = 0;
    const auto families = pd.getQueueFamilyProperties();
    while (family < families.size() && !((families[family].queueFlags & vk::QueueFlagBits::eGraphics) && (families[family].queueFlags & vk::QueueFlagBits::eCompute)))
        ++family;
    if (family == families.size()) throw std::runtime_error("no graphics and compute queue");
    const float priority = 1;
    vk::DeviceQueueCreateInfo queue_info({}, family, 1, &priority);
    // The features isohull's shaders need.
    vk::StructureChain<vk::DeviceCreateInfo, vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan11Features, vk::PhysicalDeviceVulkan12Features> chain;
    chain.get<vk::DeviceCreateInfo>().setQueueCreateInfos(queue_info);
    isohull::enable_vulkan_features(chain.get<vk::PhysicalDeviceFeatures2>(), chain.get<vk::PhysicalDeviceVulkan11Features>(),
                                   chain.get<vk::PhysicalDeviceVulkan12Features>());
    vk::raii::Device device(pd, chain.get<vk::DeviceCreateInfo>());
    vk::raii::Queue queue = device.getQueue(family, 0);

    // isohull on this device: sizes first, then buffers of exactly that size.
    constexpr int n = 64;
    const std::vector<float> values = gyroid(n);
    isohull::GridShape shape;
    shape.dim = 3;
    for (int a = 0; a < 3; ++a) {
        shape.size[a] = n;
        shape.origin[a] = -1;
        shape.spacing[a] = 2.0 / (n - 1);
    }
    isohull::VulkanEmbeddedExtractor extractor({*instance, *pd, *device, family, *queue});
    const isohull::VulkanMeshSizes sizes =
        extractor.prepare(isohull::ScalarField::dense(shape, isohull::ScalarType::f32, values.data()), {.isovalue = 0.0});
    auto vertices = make_buffer(pd, device, sizes.position_bytes(), vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eVertexBuffer, {});
    auto indices = make_buffer(pd, device, sizes.index_bytes(), vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eIndexBuffer, {});

    // Offscreen target, render pass, pipeline.
    const vk::Format color_format = vk::Format::eR8G8B8A8Unorm, depth_format = vk::Format::eD32Sfloat;
    auto color = make_image(pd, device, size, color_format, vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferSrc,
                            vk::ImageAspectFlagBits::eColor);
    auto depth = make_image(pd, device, size, depth_format, vk::ImageUsageFlagBits::eDepthStencilAttachment, vk::ImageAspectFlagBits::eDepth);
    const std::array<vk::AttachmentDescription, 2> attachments = {
        vk::AttachmentDescription({}, color_format, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eStore,
                                  vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                  vk::ImageLayout::eTransferSrcOptimal),
        vk::AttachmentDescription({}, depth_format, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eDontCare,
                                  vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                  vk::ImageLayout::eDepthStencilAttachmentOptimal)};
    const vk::AttachmentReference color_ref(0, vk::ImageLayout::eColorAttachmentOptimal), depth_ref(1, vk::ImageLayout::eDepthStencilAttachmentOptimal);
    const vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, color_ref, {}, &depth_ref);
    // The color writes are done before the copy out.
    const vk::SubpassDependency after(0, VK_SUBPASS_EXTERNAL, vk::PipelineStageFlagBits::eColorAttachmentOutput, vk::PipelineStageFlagBits::eTransfer,
                                      vk::AccessFlagBits::eColorAttachmentWrite, vk::AccessFlagBits::eTransferRead);
    vk::raii::RenderPass render_pass(device, vk::RenderPassCreateInfo({}, attachments, subpass, after));
    const std::array<vk::ImageView, 2> views = {*color.view, *depth.view};
    vk::raii::Framebuffer framebuffer(device, vk::FramebufferCreateInfo({}, *render_pass, views, size, size, 1));

    vk::raii::ShaderModule vert(device, vk::ShaderModuleCreateInfo({}, sizeof spirv_render_mesh_vert, spirv_render_mesh_vert));
    vk::raii::ShaderModule frag(device, vk::ShaderModuleCreateInfo({}, sizeof spirv_render_mesh_frag, spirv_render_mesh_frag));
    const std::array<vk::PipelineShaderStageCreateInfo, 2> stages = {
        vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eVertex, *vert, "main"),
        vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eFragment, *frag, "main")};
    const vk::VertexInputBindingDescription binding(0, 3 * sizeof(float));
    const vk::VertexInputAttributeDescription attribute(0, 0, vk::Format::eR32G32B32Sfloat, 0);
    const vk::PipelineVertexInputStateCreateInfo input({}, binding, attribute);
    const vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
    const vk::Viewport viewport(0, 0, static_cast<float>(size), static_cast<float>(size), 0, 1);
    const vk::Rect2D scissor({0, 0}, {size, size});
    const vk::PipelineViewportStateCreateInfo viewport_state({}, viewport, scissor);
    vk::PipelineRasterizationStateCreateInfo raster({}, false, false, vk::PolygonMode::eFill, vk::CullModeFlagBits::eNone);
    raster.lineWidth = 1;
    const vk::PipelineMultisampleStateCreateInfo multisample({}, vk::SampleCountFlagBits::e1);
    const vk::PipelineDepthStencilStateCreateInfo depth_state({}, true, true, vk::CompareOp::eLess);
    vk::PipelineColorBlendAttachmentState blend;
    blend.colorWriteMask = vk::ColorComponentFlagBits::eR | vk::ColorComponentFlagBits::eG | vk::ColorComponentFlagBits::eB | vk::ColorComponentFlagBits::eA;
    const vk::PipelineColorBlendStateCreateInfo blend_state({}, false, vk::LogicOp::eCopy, blend);
    const vk::PushConstantRange push(vk::ShaderStageFlagBits::eVertex, 0, 64);
    vk::raii::PipelineLayout layout(device, vk::PipelineLayoutCreateInfo({}, {}, push));
    vk::raii::Pipeline pipeline(device, nullptr,
                                vk::GraphicsPipelineCreateInfo({}, stages, &input, &assembly, nullptr, &viewport_state, &raster, &multisample,
                                                               &depth_state, &blend_state, nullptr, *layout, *render_pass, 0));

    auto readback = make_buffer(pd, device, static_cast<vk::DeviceSize>(size) * size * 4, vk::BufferUsageFlagBits::eTransferDst,
                                vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent);

    // One command buffer: extraction, then drawing, then the copy out.
    vk::raii::CommandPool pool(device, vk::CommandPoolCreateInfo({}, family));
    vk::raii::CommandBuffers commands(device, vk::CommandBufferAllocateInfo(*pool, vk::CommandBufferLevel::ePrimary, 1));
    auto& cmd = commands[0];
    cmd.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    extractor.record(*cmd, *vertices.buffer, 0, *indices.buffer, 0);
    const std::array<vk::ClearValue, 2> clear = {vk::ClearColorValue(std::array<float, 4>{0.08f, 0.09f, 0.12f, 1.0f}), vk::ClearDepthStencilValue(1.0f, 0)};
    cmd.beginRenderPass(vk::RenderPassBeginInfo(*render_pass, *framebuffer, scissor, clear), vk::SubpassContents::eInline);
    cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline);
    const auto view_projection = camera();
    cmd.pushConstants<float>(*layout, vk::ShaderStageFlagBits::eVertex, 0, view_projection);
    if (sizes.simplices > 0) {
        cmd.bindVertexBuffers(0, *vertices.buffer, vk::DeviceSize(0));
        cmd.bindIndexBuffer(*indices.buffer, 0, vk::IndexType::eUint32);
        cmd.drawIndexed(static_cast<uint32_t>(sizes.simplices * 3), 1, 0, 0, 0);
    }
    cmd.endRenderPass();
    cmd.copyImageToBuffer(*color.image, vk::ImageLayout::eTransferSrcOptimal, *readback.buffer,
                          vk::BufferImageCopy(0, 0, 0, vk::ImageSubresourceLayers(vk::ImageAspectFlagBits::eColor, 0, 0, 1), {0, 0, 0}, {size, size, 1}));
    const vk::MemoryBarrier to_host(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eHostRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {}, to_host, nullptr, nullptr);
    cmd.end();
    vk::raii::Fence fence(device, vk::FenceCreateInfo());
    const vk::CommandBuffer handle = *cmd;
    queue.submit(vk::SubmitInfo({}, {}, handle), *fence);
    if (device.waitForFences(*fence, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess) throw std::runtime_error("waiting for the device failed");

    const auto* pixels = static_cast<const uint8_t*>(readback.memory.mapMemory(0, VK_WHOLE_SIZE));
    uint64_t lit = 0;
    for (uint64_t i = 0; i < static_cast<uint64_t>(size) * size; ++i) lit += pixels[4 * i] > 40;  // the background's red is 20
    const std::string tmp = out + ".tmp";
    if (!stbi_write_png(tmp.c_str(), static_cast<int>(size), static_cast<int>(size), 4, pixels, static_cast<int>(size) * 4) ||
        std::rename(tmp.c_str(), out.c_str()) != 0)
        throw std::runtime_error(out + ": cannot write the PNG");
    readback.memory.unmapMemory();
    std::printf("{\"device\":\"%s\",\"vertices\":%llu,\"triangles\":%llu,\"size\":%u,\"lit_pixels\":%llu,\"nonempty\":%s,\"png\":\"%s\"}\n",
                pd.getProperties().deviceName.data(), static_cast<unsigned long long>(sizes.vertices), static_cast<unsigned long long>(sizes.simplices),
                size, static_cast<unsigned long long>(lit), lit > 0 ? "true" : "false", out.c_str());
    if (validation_messages) {
        std::fprintf(stderr, "isohull-render-offscreen: %d validation messages\n", validation_messages);
        return 1;
    }
    return lit > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string out = argc > 1 ? argv[1] : "isohull-render.png";
        const int size = argc > 2 ? std::atoi(argv[2]) : 512;
        if (size < 16 || size > 8192) throw std::invalid_argument("SIZE must be 16 to 8192");
        return run(out, static_cast<uint32_t>(size));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isohull-render-offscreen: error: %s\n", e.what());
        return 1;
    }
}
