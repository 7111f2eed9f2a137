// The offscreen renderer (render/render.hpp): one colour and one depth image, one graphics
// pipeline, one command buffer that draws and copies the image out, waited for with a timeout.
#include <isohull/render/render.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <stb_image_write.h>
#include <vulkan/vulkan_raii.hpp>

#include <isohull/support/atomic_write.hpp>

#include "spirv/render_surface_frag.h"
#include "spirv/render_surface_vert.h"

namespace isohull {

namespace {

constexpr std::array<float, 4> kBackground = {0.08f, 0.09f, 0.12f, 0.0f};  // alpha 0: not the surface

struct Messages {
    std::vector<std::string> list;
};

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) static_cast<Messages*>(user)->list.emplace_back(data->pMessage ? data->pMessage : "?");
    return VK_FALSE;
}

struct Gpu {
    Messages messages;  // first: the messenger writes here until it is destroyed, after the device
    vk::raii::Context loader;
    vk::raii::Instance instance{nullptr};
    vk::raii::DebugUtilsMessengerEXT messenger{nullptr};
    vk::raii::PhysicalDevice physical{nullptr};
    uint32_t family = 0;
    vk::raii::Device device{nullptr};
    vk::raii::Queue queue{nullptr};

    Gpu(const std::string& wanted, bool validate) {
        vk::ApplicationInfo app("isohull-render", 1, "isohull", 1, VK_API_VERSION_1_2);
        std::vector<const char*> layers, extensions;
        const vk::ValidationFeatureEnableEXT sync = vk::ValidationFeatureEnableEXT::eSynchronizationValidation;
        vk::ValidationFeaturesEXT features(sync);
        const vk::DebugUtilsMessengerCreateInfoEXT messenger_info(
            {}, vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning | vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
            vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral | vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation, &on_message, &messages);
        vk::InstanceCreateInfo info({}, &app);
        if (validate) {
            layers.push_back("VK_LAYER_KHRONOS_validation");
            extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
            features.pNext = &messenger_info;
            info.pNext = &features;
        }
        info.setPEnabledLayerNames(layers);
        info.setPEnabledExtensionNames(extensions);
        instance = vk::raii::Instance(loader, info);
        if (validate) messenger = vk::raii::DebugUtilsMessengerEXT(instance, messenger_info);
        pick_device(wanted);
        const float priority = 1;
        const vk::DeviceQueueCreateInfo queue_info({}, family, 1, &priority);
        device = vk::raii::Device(physical, vk::DeviceCreateInfo({}, queue_info));
        queue = device.getQueue(family, 0);
    }

    // The first device (or the one named: index or name substring) with a graphics queue.
    void pick_device(const std::string& wanted) {
        vk::raii::PhysicalDevices devices(instance);
        std::string names;
        for (size_t i = 0; i < devices.size(); ++i) {
            const std::string name = devices[i].getProperties().deviceName.data();
            names += (names.empty() ? "" : ", ") + name;
            if (!wanted.empty() && wanted != std::to_string(i) && name.find(wanted) == std::string::npos) continue;
            const auto families = devices[i].getQueueFamilyProperties();
            for (uint32_t f = 0; f < families.size(); ++f)
                if (families[f].queueFlags & vk::QueueFlagBits::eGraphics) {
                    physical = std::move(devices[i]);
                    family = f;
                    return;
                }
        }
        throw std::runtime_error(devices.empty() ? "no Vulkan device" : "no Vulkan device with graphics" + (wanted.empty() ? "" : " matches '" + wanted + "'") + " (devices: " + names + ")");
    }

    uint32_t memory_type(uint32_t bits, vk::MemoryPropertyFlags wanted) const {
        const auto m = physical.getMemoryProperties();
        for (uint32_t t = 0; t < m.memoryTypeCount; ++t)
            if ((bits & (1u << t)) && (m.memoryTypes[t].propertyFlags & wanted) == wanted) return t;
        throw std::runtime_error("Vulkan device " + std::string(physical.getProperties().deviceName.data()) + ": no suitable memory type");
    }
};

struct Memory {
    vk::raii::DeviceMemory memory{nullptr};
};

struct HostBuffer : Memory {
    vk::raii::Buffer buffer{nullptr};
    HostBuffer(const Gpu& g, vk::DeviceSize bytes, vk::BufferUsageFlags usage) {
        buffer = vk::raii::Buffer(g.device, vk::BufferCreateInfo({}, std::max<vk::DeviceSize>(bytes, 16), usage));
        const auto req = buffer.getMemoryRequirements();
        memory = vk::raii::DeviceMemory(
            g.device, vk::MemoryAllocateInfo(req.size, g.memory_type(req.memoryTypeBits, vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent)));
        buffer.bindMemory(*memory, 0);
    }
    void write(const void* data, size_t bytes) const {
        void* to = memory.mapMemory(0, VK_WHOLE_SIZE);
        std::memcpy(to, data, bytes);
        memory.unmapMemory();
    }
};

struct Attachment : Memory {
    vk::raii::Image image{nullptr};
    vk::raii::ImageView view{nullptr};
    Attachment(const Gpu& g, uint32_t w, uint32_t h, vk::Format format, vk::ImageUsageFlags usage, vk::ImageAspectFlags aspect) {
        image = vk::raii::Image(g.device, vk::ImageCreateInfo({}, vk::ImageType::e2D, format, vk::Extent3D(w, h, 1), 1, 1, vk::SampleCountFlagBits::e1,
                                                              vk::ImageTiling::eOptimal, usage));
        const auto req = image.getMemoryRequirements();
        memory = vk::raii::DeviceMemory(g.device, vk::MemoryAllocateInfo(req.size, g.memory_type(req.memoryTypeBits, {})));
        image.bindMemory(*memory, 0);
        view = vk::raii::ImageView(g.device, vk::ImageViewCreateInfo({}, *image, vk::ImageViewType::e2D, format, {}, vk::ImageSubresourceRange(aspect, 0, 1, 0, 1)));
    }
};

constexpr vk::Format kColor = vk::Format::eR8G8B8A8Unorm, kDepth = vk::Format::eD32Sfloat;

vk::raii::RenderPass make_render_pass(const Gpu& g) {
    const std::array<vk::AttachmentDescription, 2> attachments = {
        vk::AttachmentDescription({}, kColor, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eStore,
                                  vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                  vk::ImageLayout::eTransferSrcOptimal),
        vk::AttachmentDescription({}, kDepth, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eDontCare,
                                  vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                  vk::ImageLayout::eDepthStencilAttachmentOptimal)};
    const vk::AttachmentReference color_ref(0, vk::ImageLayout::eColorAttachmentOptimal), depth_ref(1, vk::ImageLayout::eDepthStencilAttachmentOptimal);
    const vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, color_ref, {}, &depth_ref);
    // The colour writes are done before the copy out.
    const vk::SubpassDependency after(0, VK_SUBPASS_EXTERNAL, vk::PipelineStageFlagBits::eColorAttachmentOutput, vk::PipelineStageFlagBits::eTransfer,
                                      vk::AccessFlagBits::eColorAttachmentWrite, vk::AccessFlagBits::eTransferRead);
    return vk::raii::RenderPass(g.device, vk::RenderPassCreateInfo({}, attachments, subpass, after));
}

struct Pipeline {
    vk::raii::PipelineLayout layout{nullptr};
    vk::raii::Pipeline pipeline{nullptr};
    Pipeline(const Gpu& g, const vk::raii::RenderPass& pass, uint32_t w, uint32_t h) {
        vk::raii::ShaderModule vert(g.device, vk::ShaderModuleCreateInfo({}, sizeof spirv_render_surface_vert, spirv_render_surface_vert));
        vk::raii::ShaderModule frag(g.device, vk::ShaderModuleCreateInfo({}, sizeof spirv_render_surface_frag, spirv_render_surface_frag));
        const std::array<vk::PipelineShaderStageCreateInfo, 2> stages = {vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eVertex, *vert, "main"),
                                                                         vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eFragment, *frag, "main")};
        const vk::VertexInputBindingDescription binding(0, 6 * sizeof(float));
        const std::array<vk::VertexInputAttributeDescription, 2> attributes = {vk::VertexInputAttributeDescription(0, 0, vk::Format::eR32G32B32Sfloat, 0),
                                                                               vk::VertexInputAttributeDescription(1, 0, vk::Format::eR32G32B32Sfloat, 12)};
        const vk::PipelineVertexInputStateCreateInfo input({}, binding, attributes);
        const vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
        const vk::Viewport viewport(0, 0, static_cast<float>(w), static_cast<float>(h), 0, 1);
        const vk::Rect2D scissor({0, 0}, {w, h});
        const vk::PipelineViewportStateCreateInfo viewport_state({}, viewport, scissor);
        vk::PipelineRasterizationStateCreateInfo raster({}, false, false, vk::PolygonMode::eFill, vk::CullModeFlagBits::eNone);
        raster.lineWidth = 1;
        const vk::PipelineMultisampleStateCreateInfo multisample({}, vk::SampleCountFlagBits::e1);
        const vk::PipelineDepthStencilStateCreateInfo depth({}, true, true, vk::CompareOp::eLess);
        vk::PipelineColorBlendAttachmentState blend;
        blend.colorWriteMask = vk::ColorComponentFlagBits::eR | vk::ColorComponentFlagBits::eG | vk::ColorComponentFlagBits::eB | vk::ColorComponentFlagBits::eA;
        const vk::PipelineColorBlendStateCreateInfo blend_state({}, false, vk::LogicOp::eCopy, blend);
        const vk::PushConstantRange push(vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment, 0, 80);
        layout = vk::raii::PipelineLayout(g.device, vk::PipelineLayoutCreateInfo({}, {}, push));
        pipeline = vk::raii::Pipeline(g.device, nullptr, vk::GraphicsPipelineCreateInfo({}, stages, &input, &assembly, nullptr, &viewport_state, &raster,
                                                                                         &multisample, &depth, &blend_state, nullptr, *layout, *pass, 0));
    }
};

// Positions and area-weighted vertex normals, interleaved.
std::vector<float> vertex_data(const Mesh& m) {
    const size_t nv = m.num_vertices();
    std::vector<float> n(nv * 3, 0.0f), out(nv * 6);
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        const uint64_t* t = m.simplices.data() + s * 3;
        const glm::vec3 a = glm::make_vec3(&m.positions[t[0] * 3]), b = glm::make_vec3(&m.positions[t[1] * 3]), c = glm::make_vec3(&m.positions[t[2] * 3]);
        const glm::vec3 face = glm::cross(b - a, c - a);  // twice the area, along the normal
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j) n[t[k] * 3 + j] += face[j];
    }
    for (size_t v = 0; v < nv; ++v)
        for (int j = 0; j < 3; ++j) {
            out[v * 6 + j] = m.positions[v * 3 + j];
            out[v * 6 + 3 + j] = n[v * 3 + j];
        }
    return out;
}

// The view-projection matrix (Vulkan clip space: y down, depth 0 to 1) and the eye.
std::pair<glm::mat4, glm::vec3> view_of(const Mesh& m, const Camera& c, uint32_t w, uint32_t h) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (size_t v = 0; v < m.num_vertices(); ++v) {
        lo = glm::min(lo, glm::make_vec3(&m.positions[v * 3]));
        hi = glm::max(hi, glm::make_vec3(&m.positions[v * 3]));
    }
    if (m.num_vertices() == 0) lo = hi = glm::vec3(0);
    const glm::vec3 centre = 0.5f * (lo + hi);
    const float radius = std::max(0.5f * glm::length(hi - lo), 1e-6f);
    const double az = glm::radians(c.azimuth), el = glm::radians(c.elevation);
    const glm::vec3 dir(static_cast<float>(std::cos(el) * std::cos(az)), static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)));
    const glm::vec3 eye = centre + static_cast<float>(c.distance) * radius * dir;
    const glm::vec3 up = std::abs(dir.z) > 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
    const float dist = static_cast<float>(c.distance) * radius;
    glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(static_cast<float>(c.fov)), static_cast<float>(w) / static_cast<float>(h), std::max(dist - 1.05f * radius, dist * 1e-3f),
                                           dist + 1.05f * radius);
    proj[1][1] *= -1;
    return {proj * glm::lookAtRH(eye, centre, up), eye};
}

void check_options(const Mesh& mesh, const RenderOptions& o) {
    if (mesh.dim != 3) throw std::invalid_argument("render: a 3D surface is drawn, not a " + std::to_string(mesh.dim) + "D mesh");
    if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
        throw std::invalid_argument("render: the image is 16 to 8192 pixels a side, not " + std::to_string(o.width) + "x" + std::to_string(o.height));
    const Camera& c = o.camera;
    if (!(c.distance > 1) || !std::isfinite(c.distance)) throw std::invalid_argument("render: the camera's distance is in bounding radii, more than 1");
    if (!(c.fov > 1 && c.fov < 170)) throw std::invalid_argument("render: the field of view is 1 to 170 degrees");
    if (!std::isfinite(c.azimuth) || !std::isfinite(c.elevation)) throw std::invalid_argument("render: the camera's angles must be finite");
    if (mesh.num_vertices() > std::numeric_limits<uint32_t>::max()) throw std::invalid_argument("render: more than 2^32 vertices");
}

}  // namespace

RenderedImage render_mesh(const Mesh& mesh, const RenderOptions& o) {
    check_options(mesh, o);
    Gpu g(o.device, o.validation);
    const uint32_t w = o.width, h = o.height;
    const std::vector<float> vertices = vertex_data(mesh);
    std::vector<uint32_t> indices(mesh.simplices.begin(), mesh.simplices.end());
    const HostBuffer vbuf(g, vertices.size() * sizeof(float), vk::BufferUsageFlagBits::eVertexBuffer);
    const HostBuffer ibuf(g, indices.size() * sizeof(uint32_t), vk::BufferUsageFlagBits::eIndexBuffer);
    vbuf.write(vertices.data(), vertices.size() * sizeof(float));
    ibuf.write(indices.data(), indices.size() * sizeof(uint32_t));
    const HostBuffer readback(g, static_cast<vk::DeviceSize>(w) * h * 4, vk::BufferUsageFlagBits::eTransferDst);
    const Attachment color(g, w, h, kColor, vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferSrc, vk::ImageAspectFlagBits::eColor);
    const Attachment depth(g, w, h, kDepth, vk::ImageUsageFlagBits::eDepthStencilAttachment, vk::ImageAspectFlagBits::eDepth);
    const vk::raii::RenderPass pass = make_render_pass(g);
    const std::array<vk::ImageView, 2> views = {*color.view, *depth.view};
    const vk::raii::Framebuffer framebuffer(g.device, vk::FramebufferCreateInfo({}, *pass, views, w, h, 1));
    const Pipeline pipeline(g, pass, w, h);

    vk::raii::CommandPool pool(g.device, vk::CommandPoolCreateInfo({}, g.family));
    vk::raii::CommandBuffers commands(g.device, vk::CommandBufferAllocateInfo(*pool, vk::CommandBufferLevel::ePrimary, 1));
    const auto& cmd = commands[0];
    cmd.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    const std::array<vk::ClearValue, 2> clear = {vk::ClearColorValue(kBackground), vk::ClearDepthStencilValue(1.0f, 0)};
    cmd.beginRenderPass(vk::RenderPassBeginInfo(*pass, *framebuffer, vk::Rect2D({0, 0}, {w, h}), clear), vk::SubpassContents::eInline);
    cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline.pipeline);
    const auto [view_projection, eye] = view_of(mesh, o.camera, w, h);
    std::array<float, 20> push{};
    std::memcpy(push.data(), glm::value_ptr(view_projection), 16 * sizeof(float));
    push[16] = eye.x, push[17] = eye.y, push[18] = eye.z;
    cmd.pushConstants<float>(*pipeline.layout, vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment, 0, push);
    if (!indices.empty()) {
        cmd.bindVertexBuffers(0, *vbuf.buffer, vk::DeviceSize(0));
        cmd.bindIndexBuffer(*ibuf.buffer, 0, vk::IndexType::eUint32);
        cmd.drawIndexed(static_cast<uint32_t>(indices.size()), 1, 0, 0, 0);
    }
    cmd.endRenderPass();
    cmd.copyImageToBuffer(*color.image, vk::ImageLayout::eTransferSrcOptimal, *readback.buffer,
                          vk::BufferImageCopy(0, 0, 0, vk::ImageSubresourceLayers(vk::ImageAspectFlagBits::eColor, 0, 0, 1), {0, 0, 0}, {w, h, 1}));
    const vk::MemoryBarrier to_host(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eHostRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {}, to_host, nullptr, nullptr);
    cmd.end();
    vk::raii::Fence fence(g.device, vk::FenceCreateInfo());
    const vk::CommandBuffer handle = *cmd;
    g.queue.submit(vk::SubmitInfo({}, {}, handle), *fence);
    constexpr uint64_t kTimeout = uint64_t(300) * 1000000000;  // as the extractor's (VulkanOptions::timeout_seconds)
    if (g.device.waitForFences(*fence, VK_TRUE, kTimeout) != vk::Result::eSuccess)
        throw std::runtime_error("Vulkan device " + std::string(g.physical.getProperties().deviceName.data()) + " did not finish the render in 300 s");

    RenderedImage image{w, h, std::vector<uint8_t>(static_cast<size_t>(w) * h * 4), 0};
    const auto* pixels = static_cast<const uint8_t*>(readback.memory.mapMemory(0, VK_WHOLE_SIZE));
    std::memcpy(image.rgba.data(), pixels, image.rgba.size());
    readback.memory.unmapMemory();
    for (size_t i = 3; i < image.rgba.size(); i += 4) image.surface_pixels += image.rgba[i] == 255;
    if (!g.messages.list.empty())
        throw std::runtime_error("Vulkan validation: " + g.messages.list.front() +
                                 (g.messages.list.size() > 1 ? " (and " + std::to_string(g.messages.list.size() - 1) + " more)" : ""));
    return image;
}

void write_png(const std::string& path, const RenderedImage& image) {
    std::vector<uint8_t> rgb(static_cast<size_t>(image.width) * image.height * 3);
    for (size_t i = 0, j = 0; i < image.rgba.size(); i += 4, j += 3) std::memcpy(&rgb[j], &image.rgba[i], 3);
    write_file_atomically(path, [&](std::ostream& out) {
        const auto put = [](void* context, void* data, int size) { static_cast<std::ostream*>(context)->write(static_cast<const char*>(data), size); };
        if (!stbi_write_png_to_func(put, &out, static_cast<int>(image.width), static_cast<int>(image.height), 3, rgb.data(), static_cast<int>(image.width) * 3))
            throw std::runtime_error(path + ": the PNG could not be encoded");
    });
}

}  // namespace isohull
