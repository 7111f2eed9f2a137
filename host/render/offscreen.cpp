// The offscreen renderer (render/render.hpp): one colour and one depth image, one graphics
// pipeline, one command buffer that draws and copies the image out, waited for with a timeout.
#include <isohull/render/render.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <stb_image_write.h>
#include <vulkan/vulkan_raii.hpp>

#include <isohull/support/atomic_write.hpp>
#include <isohull/support/environment.hpp>

#include "spirv/render_surface_frag.h"
#include "spirv/render_surface_vert.h"
#include "spirv/render_volume_frag.h"
#include "spirv/render_volume_vert.h"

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

// The fixed-function state both pipelines share, and what differs: vertex input, culling,
// depth, blending.
struct PipelineState {
    vk::PipelineVertexInputStateCreateInfo input;
    vk::CullModeFlags cull = vk::CullModeFlagBits::eNone;
    bool depth = true, blend = false;
};

struct Pipeline {
    vk::raii::PipelineLayout layout{nullptr};
    vk::raii::Pipeline pipeline{nullptr};
    Pipeline(const Gpu& g, const vk::raii::RenderPass& pass, uint32_t w, uint32_t h, std::span<const uint32_t> vert_spirv, std::span<const uint32_t> frag_spirv,
             const PipelineState& st) {
        vk::raii::ShaderModule vert(g.device, vk::ShaderModuleCreateInfo({}, vert_spirv.size_bytes(), vert_spirv.data()));
        vk::raii::ShaderModule frag(g.device, vk::ShaderModuleCreateInfo({}, frag_spirv.size_bytes(), frag_spirv.data()));
        const std::array<vk::PipelineShaderStageCreateInfo, 2> stages = {vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eVertex, *vert, "main"),
                                                                         vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eFragment, *frag, "main")};
        const vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
        const vk::Viewport viewport(0, 0, static_cast<float>(w), static_cast<float>(h), 0, 1);
        const vk::Rect2D scissor({0, 0}, {w, h});
        const vk::PipelineViewportStateCreateInfo viewport_state({}, viewport, scissor);
        vk::PipelineRasterizationStateCreateInfo raster({}, false, false, vk::PolygonMode::eFill, st.cull);
        raster.lineWidth = 1;
        const vk::PipelineMultisampleStateCreateInfo multisample({}, vk::SampleCountFlagBits::e1);
        const vk::PipelineDepthStencilStateCreateInfo depth({}, st.depth, st.depth, vk::CompareOp::eLess);
        vk::PipelineColorBlendAttachmentState blend;
        blend.colorWriteMask = vk::ColorComponentFlagBits::eR | vk::ColorComponentFlagBits::eG | vk::ColorComponentFlagBits::eB | vk::ColorComponentFlagBits::eA;
        if (st.blend) {  // premultiplied "over", back to front
            blend.blendEnable = true;
            blend.srcColorBlendFactor = blend.srcAlphaBlendFactor = vk::BlendFactor::eOne;
            blend.dstColorBlendFactor = blend.dstAlphaBlendFactor = vk::BlendFactor::eOneMinusSrcAlpha;
        }
        const vk::PipelineColorBlendStateCreateInfo blend_state({}, false, vk::LogicOp::eCopy, blend);
        const vk::PushConstantRange push(vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment, 0, 80);
        layout = vk::raii::PipelineLayout(g.device, vk::PipelineLayoutCreateInfo({}, {}, push));
        pipeline = vk::raii::Pipeline(g.device, nullptr, vk::GraphicsPipelineCreateInfo({}, stages, &st.input, &assembly, nullptr, &viewport_state, &raster,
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

// The camera (Vulkan clip space: y down, depth 0 to 1) for points of 3 floats.
struct View {
    glm::mat4 view_projection;
    glm::vec3 eye;
    float radius;  // of the bounding sphere
};

View view_of(std::span<const float> positions, const Camera& c, uint32_t w, uint32_t h) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (size_t v = 0; v + 2 < positions.size(); v += 3) {
        lo = glm::min(lo, glm::make_vec3(&positions[v]));
        hi = glm::max(hi, glm::make_vec3(&positions[v]));
    }
    if (positions.empty()) lo = hi = glm::vec3(0);
    const glm::vec3 centre = 0.5f * (lo + hi);
    const float radius = std::max(0.5f * glm::length(hi - lo), 1e-6f);
    const double az = glm::radians(c.azimuth), el = glm::radians(c.elevation);
    const glm::vec3 dir(static_cast<float>(std::cos(el) * std::cos(az)), static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)));
    const float dist = static_cast<float>(c.distance) * radius;
    const glm::vec3 eye = centre + dist * dir;
    const glm::vec3 up = std::abs(dir.z) > 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
    glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(static_cast<float>(c.fov)), static_cast<float>(w) / static_cast<float>(h), std::max(dist - 1.05f * radius, dist * 1e-3f),
                                           dist + 1.05f * radius);
    proj[1][1] *= -1;
    return {proj * glm::lookAtRH(eye, centre, up), eye, radius};
}

void check_options(int dim, size_t vertices, const RenderOptions& o) {
    if (dim != 3) throw std::invalid_argument("render: a 3D mesh is drawn, not a " + std::to_string(dim) + "D one");
    if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
        throw std::invalid_argument("render: the image is 16 to 8192 pixels a side, not " + std::to_string(o.width) + "x" + std::to_string(o.height));
    const Camera& c = o.camera;
    if (!(c.distance > 1) || !std::isfinite(c.distance)) throw std::invalid_argument("render: the camera's distance is in bounding radii, more than 1");
    if (!(c.fov > 1 && c.fov < 170)) throw std::invalid_argument("render: the field of view is 1 to 170 degrees");
    if (!std::isfinite(c.azimuth) || !std::isfinite(c.elevation)) throw std::invalid_argument("render: the camera's angles must be finite");
    if (vertices > std::numeric_limits<uint32_t>::max()) throw std::invalid_argument("render: more than 2^32 vertices");
}

// One frame: the device, the colour and depth images, the render pass, and a command buffer
// begun inside it; finish() copies the image out and waits for it (with a timeout).
class Offscreen {
public:
    explicit Offscreen(const RenderOptions& o)
        : g_(o.device, o.validation || env_flag("ISOHULL_VULKAN_VALIDATION")),
          w_(o.width),
          h_(o.height),
          readback_(g_, static_cast<vk::DeviceSize>(w_) * h_ * 4, vk::BufferUsageFlagBits::eTransferDst),
          color_(g_, w_, h_, kColor, vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferSrc, vk::ImageAspectFlagBits::eColor),
          depth_(g_, w_, h_, kDepth, vk::ImageUsageFlagBits::eDepthStencilAttachment, vk::ImageAspectFlagBits::eDepth),
          pass_(make_render_pass(g_)) {
        const std::array<vk::ImageView, 2> views = {*color_.view, *depth_.view};
        framebuffer_ = vk::raii::Framebuffer(g_.device, vk::FramebufferCreateInfo({}, *pass_, views, w_, h_, 1));
        pool_ = vk::raii::CommandPool(g_.device, vk::CommandPoolCreateInfo({}, g_.family));
        commands_ = vk::raii::CommandBuffers(g_.device, vk::CommandBufferAllocateInfo(*pool_, vk::CommandBufferLevel::ePrimary, 1));
    }
    const Gpu& gpu() const { return g_; }
    const vk::raii::RenderPass& pass() const { return pass_; }

    const vk::raii::CommandBuffer& begin() {
        const auto& cmd = commands_[0];
        cmd.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
        const std::array<vk::ClearValue, 2> clear = {vk::ClearColorValue(kBackground), vk::ClearDepthStencilValue(1.0f, 0)};
        cmd.beginRenderPass(vk::RenderPassBeginInfo(*pass_, *framebuffer_, vk::Rect2D({0, 0}, {w_, h_}), clear), vk::SubpassContents::eInline);
        return cmd;
    }

    // Alpha at least `covered` counts as drawn.
    RenderedImage finish(uint8_t covered) {
        const auto& cmd = commands_[0];
        cmd.endRenderPass();
        cmd.copyImageToBuffer(*color_.image, vk::ImageLayout::eTransferSrcOptimal, *readback_.buffer,
                              vk::BufferImageCopy(0, 0, 0, vk::ImageSubresourceLayers(vk::ImageAspectFlagBits::eColor, 0, 0, 1), {0, 0, 0}, {w_, h_, 1}));
        const vk::MemoryBarrier to_host(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eHostRead);
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {}, to_host, nullptr, nullptr);
        cmd.end();
        vk::raii::Fence fence(g_.device, vk::FenceCreateInfo());
        const vk::CommandBuffer handle = *cmd;
        g_.queue.submit(vk::SubmitInfo({}, {}, handle), *fence);
        constexpr uint64_t kTimeout = uint64_t(300) * 1000000000;  // as the extractor's (VulkanOptions::timeout_seconds)
        if (g_.device.waitForFences(*fence, VK_TRUE, kTimeout) != vk::Result::eSuccess)
            throw std::runtime_error("Vulkan device " + std::string(g_.physical.getProperties().deviceName.data()) + " did not finish the render in 300 s");
        RenderedImage image{w_, h_, std::vector<uint8_t>(static_cast<size_t>(w_) * h_ * 4), 0};
        const auto* pixels = static_cast<const uint8_t*>(readback_.memory.mapMemory(0, VK_WHOLE_SIZE));
        std::memcpy(image.rgba.data(), pixels, image.rgba.size());
        readback_.memory.unmapMemory();
        for (size_t i = 3; i < image.rgba.size(); i += 4) image.surface_pixels += image.rgba[i] >= covered;
        if (!g_.messages.list.empty())
            throw std::runtime_error("Vulkan validation: " + g_.messages.list.front() +
                                     (g_.messages.list.size() > 1 ? " (and " + std::to_string(g_.messages.list.size() - 1) + " more)" : ""));
        return image;
    }

private:
    Gpu g_;
    uint32_t w_, h_;
    HostBuffer readback_;
    Attachment color_, depth_;
    vk::raii::RenderPass pass_;
    vk::raii::Framebuffer framebuffer_{nullptr};
    vk::raii::CommandPool pool_{nullptr};
    vk::raii::CommandBuffers commands_{nullptr};
};

void push_camera(const vk::raii::CommandBuffer& cmd, const Pipeline& p, const View& view) {
    std::array<float, 20> push{};
    std::memcpy(push.data(), glm::value_ptr(view.view_projection), 16 * sizeof(float));
    push[16] = view.eye.x, push[17] = view.eye.y, push[18] = view.eye.z;
    cmd.pushConstants<float>(*p.layout, vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment, 0, push);
}

// Band k's colour, a ramp from blue through green and yellow to red over the bands.
glm::vec3 band_colour(int32_t k, int bands) {
    static const std::array<glm::vec3, 4> stops = {glm::vec3(0.25f, 0.5f, 1.0f), glm::vec3(0.3f, 0.85f, 0.4f), glm::vec3(1.0f, 0.85f, 0.2f), glm::vec3(1.0f, 0.3f, 0.2f)};
    const float x = bands > 1 ? 3.0f * static_cast<float>(k) / static_cast<float>(bands - 1) : 0.0f;
    const int i = std::min(static_cast<int>(x), 2);
    return glm::mix(stops[static_cast<size_t>(i)], stops[static_cast<size_t>(i) + 1], x - static_cast<float>(i));
}

}  // namespace

RenderedImage render_mesh(const Mesh& mesh, const RenderOptions& o) {
    check_options(mesh.dim, mesh.num_vertices(), o);
    Offscreen frame(o);
    const Gpu& g = frame.gpu();
    const std::vector<float> vertices = vertex_data(mesh);
    const std::vector<uint32_t> indices(mesh.simplices.begin(), mesh.simplices.end());
    const HostBuffer vbuf(g, vertices.size() * sizeof(float), vk::BufferUsageFlagBits::eVertexBuffer);
    const HostBuffer ibuf(g, indices.size() * sizeof(uint32_t), vk::BufferUsageFlagBits::eIndexBuffer);
    vbuf.write(vertices.data(), vertices.size() * sizeof(float));
    ibuf.write(indices.data(), indices.size() * sizeof(uint32_t));
    const vk::VertexInputBindingDescription binding(0, 6 * sizeof(float));
    const std::array<vk::VertexInputAttributeDescription, 2> attributes = {vk::VertexInputAttributeDescription(0, 0, vk::Format::eR32G32B32Sfloat, 0),
                                                                           vk::VertexInputAttributeDescription(1, 0, vk::Format::eR32G32B32Sfloat, 12)};
    const Pipeline pipeline(g, frame.pass(), o.width, o.height, spirv_render_surface_vert, spirv_render_surface_frag,
                            {.input = vk::PipelineVertexInputStateCreateInfo({}, binding, attributes)});
    const auto& cmd = frame.begin();
    cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline.pipeline);
    push_camera(cmd, pipeline, view_of(mesh.positions, o.camera, o.width, o.height));
    if (!indices.empty()) {
        cmd.bindVertexBuffers(0, *vbuf.buffer, vk::DeviceSize(0));
        cmd.bindIndexBuffer(*ibuf.buffer, 0, vk::IndexType::eUint32);
        cmd.drawIndexed(static_cast<uint32_t>(indices.size()), 1, 0, 0, 0);
    }
    return frame.finish(255);
}

RenderedImage render_volume(const SolidMesh& mesh, int bands, const VolumeStyle& style, const RenderOptions& o) {
    check_options(mesh.dim, mesh.num_vertices(), o);
    if (bands < 1) throw std::invalid_argument("render: an interval volume has one band or more");
    if (!(style.density > 0) || !std::isfinite(style.density)) throw std::invalid_argument("render: the density must be positive");
    const View view = view_of(mesh.positions, o.camera, o.width, o.height);
    // Back to front by the distance of each cell's centroid (ties by index: the same picture on
    // every run). Exact for cells that do not overlap in depth order otherwise, as the slivers
    // of one band rarely do; Shirley-Tuchman needs the same order.
    const size_t ns = mesh.num_simplices();
    std::vector<float> distance(ns);
    for (size_t s = 0; s < ns; ++s) {
        glm::vec3 c(0);
        for (int k = 0; k < 4; ++k) c += glm::make_vec3(&mesh.positions[mesh.simplices[s * 4 + k] * 3]);
        distance[s] = glm::length(0.25f * c - view.eye);
    }
    std::vector<uint32_t> order(ns);
    for (size_t s = 0; s < ns; ++s) order[s] = static_cast<uint32_t>(s);
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return distance[a] != distance[b] ? distance[a] > distance[b] : a < b; });
    const float extinction = static_cast<float>(style.density) / view.radius;  // density: optical depth through a bounding radius
    std::vector<float> cells(ns * 16);
    for (size_t i = 0; i < ns; ++i) {
        const size_t s = order[i];
        for (int k = 0; k < 4; ++k) std::memcpy(&cells[i * 16 + 3 * k], &mesh.positions[mesh.simplices[s * 4 + k] * 3], 3 * sizeof(float));
        const glm::vec3 rgb = band_colour(mesh.band.empty() ? 0 : mesh.band[s], bands);
        cells[i * 16 + 12] = rgb.r, cells[i * 16 + 13] = rgb.g, cells[i * 16 + 14] = rgb.b, cells[i * 16 + 15] = extinction;
    }
    Offscreen frame(o);
    const Gpu& g = frame.gpu();
    const HostBuffer buf(g, cells.size() * sizeof(float), vk::BufferUsageFlagBits::eVertexBuffer);
    buf.write(cells.data(), cells.size() * sizeof(float));
    const vk::VertexInputBindingDescription binding(0, 16 * sizeof(float), vk::VertexInputRate::eInstance);
    std::array<vk::VertexInputAttributeDescription, 5> attributes;
    for (uint32_t k = 0; k < 4; ++k) attributes[k] = vk::VertexInputAttributeDescription(k, 0, vk::Format::eR32G32B32Sfloat, 12 * k);
    attributes[4] = vk::VertexInputAttributeDescription(4, 0, vk::Format::eR32G32B32A32Sfloat, 48);
    // One face a cell a pixel: the back faces go (which side is "back" does not matter: the
    // fragment integrates the whole chord through the cell either way).
    const Pipeline pipeline(g, frame.pass(), o.width, o.height, spirv_render_volume_vert, spirv_render_volume_frag,
                            {.input = vk::PipelineVertexInputStateCreateInfo({}, binding, attributes), .cull = vk::CullModeFlagBits::eBack, .depth = false, .blend = true});
    const auto& cmd = frame.begin();
    cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline.pipeline);
    push_camera(cmd, pipeline, view);
    if (ns > 0) {
        cmd.bindVertexBuffers(0, *buf.buffer, vk::DeviceSize(0));
        cmd.draw(12, static_cast<uint32_t>(ns), 0, 0);
    }
    return frame.finish(1);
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
