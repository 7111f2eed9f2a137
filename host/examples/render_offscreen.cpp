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

#include <isohull/support/environment.hpp>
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

// The debug messenger's settings: warnings and errors, counted by on_message.
vk::DebugUtilsMessengerCreateInfoEXT messenger_info() {
    return vk::DebugUtilsMessengerCreateInfoEXT({}, vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning | vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
                                                vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral | vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation,
                                                &on_message);
}

// The renderer's instance, with the validation layer (synchronization validation included)
// when asked for.
struct Instance {
    vk::raii::Context loader;
    vk::raii::Instance instance{nullptr};
    vk::raii::DebugUtilsMessengerEXT messenger{nullptr};

    explicit Instance(bool validate) {
        vk::ApplicationInfo app("isohull-render-offscreen", 1, nullptr, 0, VK_API_VERSION_1_2);
        std::vector<const char*> layers, extensions;
        const vk::ValidationFeatureEnableEXT sync = vk::ValidationFeatureEnableEXT::eSynchronizationValidation;
        vk::ValidationFeaturesEXT features(sync);
        const vk::DebugUtilsMessengerCreateInfoEXT messages = messenger_info();
        vk::InstanceCreateInfo info({}, &app);
        if (validate) {
            layers.push_back("VK_LAYER_KHRONOS_validation");
            extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
            features.pNext = &messages;  // also reports on the instance's creation and destruction
            info.pNext = &features;
        }
        info.setPEnabledLayerNames(layers);
        info.setPEnabledExtensionNames(extensions);
        instance = vk::raii::Instance(loader, info);
        if (validate) messenger = vk::raii::DebugUtilsMessengerEXT(instance, messages);
    }
};

// The first physical device, with a graphics and compute queue and the features isohull's
// shaders need.
struct Device {
    vk::raii::PhysicalDevice physical{nullptr};
    uint32_t family = 0;
    vk::raii::Device device{nullptr};
    vk::raii::Queue queue{nullptr};

    explicit Device(const vk::raii::Instance& instance) {
        vk::raii::PhysicalDevices devices(instance);
        if (devices.empty()) throw std::runtime_error("no Vulkan device");
        physical = std::move(devices[0]);
        const auto families = physical.getQueueFamilyProperties();
        const auto wanted = vk::QueueFlagBits::eGraphics | vk::QueueFlagBits::eCompute;
        while (family < families.size() && (families[family].queueFlags & wanted) != wanted) ++family;
        if (family == families.size()) throw std::runtime_error("no graphics and compute queue");
        const float priority = 1;
        vk::DeviceQueueCreateInfo queue_info({}, family, 1, &priority);
        vk::StructureChain<vk::DeviceCreateInfo, vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan11Features, vk::PhysicalDeviceVulkan12Features> chain;
        chain.get<vk::DeviceCreateInfo>().setQueueCreateInfos(queue_info);
        isohull::enable_vulkan_features(chain.get<vk::PhysicalDeviceFeatures2>(), chain.get<vk::PhysicalDeviceVulkan11Features>(),
                                       chain.get<vk::PhysicalDeviceVulkan12Features>());
        device = vk::raii::Device(physical, chain.get<vk::DeviceCreateInfo>());
        queue = device.getQueue(family, 0);
    }
    BufferWithMemory buffer(vk::DeviceSize size, vk::BufferUsageFlags usage, vk::MemoryPropertyFlags flags = {}) const {
        return make_buffer(physical, device, size, usage, flags);
    }
};

// The gyroid on an n^3 grid over [-1, 1]^3 (values kept by the caller).
isohull::ScalarField gyroid_field(const std::vector<float>& values, int n) {
    isohull::GridShape shape;
    shape.dim = 3;
    for (int a = 0; a < 3; ++a) {
        shape.size[a] = n;
        shape.origin[a] = -1;
        shape.spacing[a] = 2.0 / (n - 1);
    }
    return isohull::ScalarField::dense(shape, isohull::ScalarType::f32, values.data());
}

// The offscreen color and depth images, one render pass that leaves the color image ready for
// the copy out, and its framebuffer.
struct Target {
    static constexpr vk::Format kColor = vk::Format::eR8G8B8A8Unorm, kDepth = vk::Format::eD32Sfloat;
    uint32_t size;
    ImageWithMemory color, depth;
    vk::raii::RenderPass render_pass{nullptr};
    vk::raii::Framebuffer framebuffer{nullptr};

    Target(const Device& d, uint32_t side)
        : size(side),
          color(make_image(d.physical, d.device, side, kColor, vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferSrc,
                           vk::ImageAspectFlagBits::eColor)),
          depth(make_image(d.physical, d.device, side, kDepth, vk::ImageUsageFlagBits::eDepthStencilAttachment, vk::ImageAspectFlagBits::eDepth)) {
        const std::array<vk::AttachmentDescription, 2> attachments = {
            vk::AttachmentDescription({}, kColor, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eStore,
                                      vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                      vk::ImageLayout::eTransferSrcOptimal),
            vk::AttachmentDescription({}, kDepth, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eDontCare,
                                      vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                      vk::ImageLayout::eDepthStencilAttachmentOptimal)};
        const vk::AttachmentReference color_ref(0, vk::ImageLayout::eColorAttachmentOptimal), depth_ref(1, vk::ImageLayout::eDepthStencilAttachmentOptimal);
        const vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, color_ref, {}, &depth_ref);
        // The color writes are done before the copy out.
        const vk::SubpassDependency after(0, VK_SUBPASS_EXTERNAL, vk::PipelineStageFlagBits::eColorAttachmentOutput, vk::PipelineStageFlagBits::eTransfer,
                                          vk::AccessFlagBits::eColorAttachmentWrite, vk::AccessFlagBits::eTransferRead);
        render_pass = vk::raii::RenderPass(d.device, vk::RenderPassCreateInfo({}, attachments, subpass, after));
        const std::array<vk::ImageView, 2> views = {*color.view, *depth.view};
        framebuffer = vk::raii::Framebuffer(d.device, vk::FramebufferCreateInfo({}, *render_pass, views, size, size, 1));
    }
    vk::Rect2D area() const { return vk::Rect2D({0, 0}, {size, size}); }
};

// Triangles from a vertex buffer of 3 floats a vertex, shaded with depth test, the
// view-projection matrix as a push constant.
struct MeshPipeline {
    vk::raii::PipelineLayout layout{nullptr};
    vk::raii::Pipeline pipeline{nullptr};

    MeshPipeline(const Device& d, const Target& target) {
        vk::raii::ShaderModule vert(d.device, vk::ShaderModuleCreateInfo({}, sizeof spirv_render_mesh_vert, spirv_render_mesh_vert));
        vk::raii::ShaderModule frag(d.device, vk::ShaderModuleCreateInfo({}, sizeof spirv_render_mesh_frag, spirv_render_mesh_frag));
        const std::array<vk::PipelineShaderStageCreateInfo, 2> stages = {
            vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eVertex, *vert, "main"),
            vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eFragment, *frag, "main")};
        const vk::VertexInputBindingDescription binding(0, 3 * sizeof(float));
        const vk::VertexInputAttributeDescription attribute(0, 0, vk::Format::eR32G32B32Sfloat, 0);
        const vk::PipelineVertexInputStateCreateInfo input({}, binding, attribute);
        const vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
        const vk::Viewport viewport(0, 0, static_cast<float>(target.size), static_cast<float>(target.size), 0, 1);
        const vk::Rect2D scissor = target.area();
        const vk::PipelineViewportStateCreateInfo viewport_state({}, viewport, scissor);
        vk::PipelineRasterizationStateCreateInfo raster({}, false, false, vk::PolygonMode::eFill, vk::CullModeFlagBits::eNone);
        raster.lineWidth = 1;
        const vk::PipelineMultisampleStateCreateInfo multisample({}, vk::SampleCountFlagBits::e1);
        const vk::PipelineDepthStencilStateCreateInfo depth_state({}, true, true, vk::CompareOp::eLess);
        vk::PipelineColorBlendAttachmentState blend;
        blend.colorWriteMask = vk::ColorComponentFlagBits::eR | vk::ColorComponentFlagBits::eG | vk::ColorComponentFlagBits::eB | vk::ColorComponentFlagBits::eA;
        const vk::PipelineColorBlendStateCreateInfo blend_state({}, false, vk::LogicOp::eCopy, blend);
        const vk::PushConstantRange push(vk::ShaderStageFlagBits::eVertex, 0, 64);
        layout = vk::raii::PipelineLayout(d.device, vk::PipelineLayoutCreateInfo({}, {}, push));
        pipeline = vk::raii::Pipeline(d.device, nullptr,
                                      vk::GraphicsPipelineCreateInfo({}, stages, &input, &assembly, nullptr, &viewport_state, &raster, &multisample,
                                                                     &depth_state, &blend_state, nullptr, *layout, *target.render_pass, 0));
    }
};

// The mesh drawn into the target and the image copied into `readback`.
void record_drawing(const vk::raii::CommandBuffer& cmd, const Target& target, const MeshPipeline& mesh, const isohull::VulkanMeshSizes& sizes,
                    const BufferWithMemory& vertices, const BufferWithMemory& indices, const BufferWithMemory& readback) {
    const std::array<vk::ClearValue, 2> clear = {vk::ClearColorValue(std::array<float, 4>{0.08f, 0.09f, 0.12f, 1.0f}), vk::ClearDepthStencilValue(1.0f, 0)};
    cmd.beginRenderPass(vk::RenderPassBeginInfo(*target.render_pass, *target.framebuffer, target.area(), clear), vk::SubpassContents::eInline);
    cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *mesh.pipeline);
    const auto view_projection = camera();
    cmd.pushConstants<float>(*mesh.layout, vk::ShaderStageFlagBits::eVertex, 0, view_projection);
    if (sizes.simplices > 0) {
        cmd.bindVertexBuffers(0, *vertices.buffer, vk::DeviceSize(0));
        cmd.bindIndexBuffer(*indices.buffer, 0, vk::IndexType::eUint32);
        cmd.drawIndexed(static_cast<uint32_t>(sizes.simplices * 3), 1, 0, 0, 0);
    }
    cmd.endRenderPass();
    const uint32_t size = target.size;
    cmd.copyImageToBuffer(*target.color.image, vk::ImageLayout::eTransferSrcOptimal, *readback.buffer,
                          vk::BufferImageCopy(0, 0, 0, vk::ImageSubresourceLayers(vk::ImageAspectFlagBits::eColor, 0, 0, 1), {0, 0, 0}, {size, size, 1}));
    const vk::MemoryBarrier to_host(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eHostRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {}, to_host, nullptr, nullptr);
}

void submit_and_wait(const Device& d, const vk::raii::CommandBuffer& cmd) {
    vk::raii::Fence fence(d.device, vk::FenceCreateInfo());
    const vk::CommandBuffer handle = *cmd;
    d.queue.submit(vk::SubmitInfo({}, {}, handle), *fence);
    if (d.device.waitForFences(*fence, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess) throw std::runtime_error("waiting for the device failed");
}

// The image as a PNG at `out` (written beside it, then renamed: no half-written file); returns
// the number of lit pixels.
uint64_t write_png(const BufferWithMemory& readback, uint32_t size, const std::string& out) {
    const auto* pixels = static_cast<const uint8_t*>(readback.memory.mapMemory(0, VK_WHOLE_SIZE));
    uint64_t lit = 0;
    for (uint64_t i = 0; i < static_cast<uint64_t>(size) * size; ++i) lit += pixels[4 * i] > 40;  // the background's red is 20
    const std::string tmp = out + ".tmp";
    const bool written = stbi_write_png(tmp.c_str(), static_cast<int>(size), static_cast<int>(size), 4, pixels, static_cast<int>(size) * 4) &&
                         std::rename(tmp.c_str(), out.c_str()) == 0;
    readback.memory.unmapMemory();
    if (!written) throw std::runtime_error(out + ": cannot write the PNG");
    return lit;
}

int run(const std::string& out, uint32_t size) {
    const bool validate = isohull::env_flag("ISOHULL_VULKAN_VALIDATION");
    const Instance instance(validate);
    const Device d(instance.instance);

    // isohull on this device: sizes first, then buffers of exactly that size.
    constexpr int n = 64;
    const std::vector<float> values = gyroid(n);
    isohull::VulkanEmbeddedExtractor extractor({*instance.instance, *d.physical, *d.device, d.family, *d.queue});
    const isohull::VulkanMeshSizes sizes = extractor.prepare(gyroid_field(values, n), {.isovalue = 0.0});
    const auto vertices = d.buffer(sizes.position_bytes(), vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eVertexBuffer);
    const auto indices = d.buffer(sizes.index_bytes(), vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eIndexBuffer);

    const Target target(d, size);
    const MeshPipeline mesh(d, target);
    const auto readback = d.buffer(static_cast<vk::DeviceSize>(size) * size * 4, vk::BufferUsageFlagBits::eTransferDst,
                                   vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent);

    // One command buffer: extraction, then drawing, then the copy out.
    vk::raii::CommandPool pool(d.device, vk::CommandPoolCreateInfo({}, d.family));
    vk::raii::CommandBuffers commands(d.device, vk::CommandBufferAllocateInfo(*pool, vk::CommandBufferLevel::ePrimary, 1));
    const auto& cmd = commands[0];
    cmd.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    extractor.record(*cmd, *vertices.buffer, 0, *indices.buffer, 0);
    record_drawing(cmd, target, mesh, sizes, vertices, indices, readback);
    cmd.end();
    submit_and_wait(d, cmd);

    const uint64_t lit = write_png(readback, size, out);
    std::printf("{\"device\":\"%s\",\"vertices\":%llu,\"triangles\":%llu,\"size\":%u,\"lit_pixels\":%llu,\"nonempty\":%s,\"png\":\"%s\"}\n",
                d.physical.getProperties().deviceName.data(), static_cast<unsigned long long>(sizes.vertices),
                static_cast<unsigned long long>(sizes.simplices), size, static_cast<unsigned long long>(lit), lit > 0 ? "true" : "false", out.c_str());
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
