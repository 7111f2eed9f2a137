// The offscreen renderer (render/render.hpp): one colour and one depth image, the scene's
// pipelines (scene.hpp), one command buffer that draws and copies the image out, waited for
// with a timeout.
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

#include "scene.hpp"

namespace isohull {

namespace {

using namespace render;

struct Gpu {
    Instance vulkan;
    vk::raii::PhysicalDevice physical{nullptr};
    uint32_t family = 0;
    vk::raii::Device device{nullptr};
    vk::raii::Queue queue{nullptr};

    Gpu(const std::string& wanted, bool validate) : vulkan("isohull-render", validate) {
        pick_device(wanted);
        const float priority = 1;
        const vk::DeviceQueueCreateInfo queue_info({}, family, 1, &priority);
        device = vk::raii::Device(physical, vk::DeviceCreateInfo({}, queue_info));
        queue = device.getQueue(family, 0);
    }

    // The first device (or the one named: index or name substring) with a graphics and compute
    // queue (the normals are summed by a compute shader).
    void pick_device(const std::string& wanted) {
        vk::raii::PhysicalDevices devices(vulkan.instance);
        std::string names;
        for (size_t i = 0; i < devices.size(); ++i) {
            const std::string name = devices[i].getProperties().deviceName.data();
            names += (names.empty() ? "" : ", ") + name;
            if (!wanted.empty() && wanted != std::to_string(i) && name.find(wanted) == std::string::npos) continue;
            const auto families = devices[i].getQueueFamilyProperties();
            for (uint32_t f = 0; f < families.size(); ++f)
                if ((families[f].queueFlags & vk::QueueFlagBits::eGraphics) && (families[f].queueFlags & vk::QueueFlagBits::eCompute)) {
                    physical = std::move(devices[i]);
                    family = f;
                    return;
                }
        }
        throw std::runtime_error(devices.empty() ? "no Vulkan device" : "no Vulkan device with graphics" + (wanted.empty() ? "" : " matches '" + wanted + "'") + " (devices: " + names + ")");
    }

    Buffer host_buffer(vk::DeviceSize bytes, vk::BufferUsageFlags usage) const {
        return Buffer(physical, device, bytes, usage, vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent);
    }
};

constexpr vk::Format kColor = vk::Format::eR8G8B8A8Unorm;

void check_options(int dim, size_t vertices, const RenderOptions& o) {
    if (dim != 3) throw std::invalid_argument("render: a 3D mesh is drawn, not a " + std::to_string(dim) + "D one");
    if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
        throw std::invalid_argument("render: the image is 16 to 8192 pixels a side, not " + std::to_string(o.width) + "x" + std::to_string(o.height));
    check_camera(o.camera);
    if (vertices > std::numeric_limits<uint32_t>::max()) throw std::invalid_argument("render: more than 2^32 vertices");
}

// One frame: the device, the colour and depth images, the render pass, and a command buffer;
// finish() copies the image out and waits for it (with a timeout).
class Offscreen {
public:
    explicit Offscreen(const RenderOptions& o)
        : g_(o.device, o.validation || env_flag("ISOHULL_VULKAN_VALIDATION")),
          w_(o.width),
          h_(o.height),
          readback_(g_.host_buffer(static_cast<vk::DeviceSize>(w_) * h_ * 4, vk::BufferUsageFlagBits::eTransferDst)),
          color_(g_.physical, g_.device, w_, h_, kColor, vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferSrc,
                 vk::ImageAspectFlagBits::eColor),
          depth_(g_.physical, g_.device, w_, h_, kDepth, vk::ImageUsageFlagBits::eDepthStencilAttachment, vk::ImageAspectFlagBits::eDepth),
          pass_(make_render_pass(g_.device, kColor, vk::ImageLayout::eTransferSrcOptimal)) {
        const std::array<vk::ImageView, 2> views = {*color_.view, *depth_.view};
        framebuffer_ = vk::raii::Framebuffer(g_.device, vk::FramebufferCreateInfo({}, *pass_, views, w_, h_, 1));
        pool_ = vk::raii::CommandPool(g_.device, vk::CommandPoolCreateInfo({}, g_.family));
        commands_ = vk::raii::CommandBuffers(g_.device, vk::CommandBufferAllocateInfo(*pool_, vk::CommandBufferLevel::ePrimary, 1));
        commands_[0].begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    }
    const Gpu& gpu() const { return g_; }
    const vk::raii::RenderPass& pass() const { return pass_; }
    const vk::raii::CommandBuffer& commands() const { return commands_[0]; }

    void begin_pass() const {
        const std::array<vk::ClearValue, 2> clear = {vk::ClearColorValue(kBackground), vk::ClearDepthStencilValue(1.0f, 0)};
        commands().beginRenderPass(vk::RenderPassBeginInfo(*pass_, *framebuffer_, vk::Rect2D({0, 0}, {w_, h_}), clear), vk::SubpassContents::eInline);
        set_viewport(commands(), w_, h_);
    }

    // Alpha at least `covered` counts as drawn.
    RenderedImage finish(uint8_t covered) {
        const auto& cmd = commands();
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
        g_.vulkan.throw_on_messages();
        return image;
    }

private:
    Gpu g_;
    uint32_t w_, h_;
    Buffer readback_;
    Image color_, depth_;
    vk::raii::RenderPass pass_;
    vk::raii::Framebuffer framebuffer_{nullptr};
    vk::raii::CommandPool pool_{nullptr};
    vk::raii::CommandBuffers commands_{nullptr};
};

}  // namespace

RenderedImage render_mesh(const Mesh& mesh, const RenderOptions& o) {
    check_options(mesh.dim, mesh.num_vertices(), o);
    if (mesh.num_simplices() > std::numeric_limits<uint32_t>::max()) throw std::invalid_argument("render: more than 2^32 triangles");
    Offscreen frame(o);
    const Gpu& g = frame.gpu();
    const std::vector<uint32_t> indices(mesh.simplices.begin(), mesh.simplices.end());
    const vk::BufferUsageFlags storage = vk::BufferUsageFlagBits::eStorageBuffer;
    const Buffer positions = g.host_buffer(mesh.positions.size() * sizeof(float), storage | vk::BufferUsageFlagBits::eVertexBuffer);
    const Buffer index = g.host_buffer(indices.size() * sizeof(uint32_t), storage | vk::BufferUsageFlagBits::eIndexBuffer);
    const Buffer normals(g.physical, g.device, mesh.num_vertices() * 12, storage | vk::BufferUsageFlagBits::eVertexBuffer | vk::BufferUsageFlagBits::eTransferDst, {});
    positions.write(mesh.positions.data(), mesh.positions.size() * sizeof(float));
    index.write(indices.data(), indices.size() * sizeof(uint32_t));
    VertexNormals normal_pass(g.device);
    const Pipeline pipeline = surface_pipeline(g.device, frame.pass());
    const auto& cmd = frame.commands();
    normal_pass.record(cmd, *positions.buffer, *index.buffer, *normals.buffer, mesh.num_vertices(), mesh.num_simplices(),
                       o.cell_diagonal > 0 ? o.cell_diagonal : longest_edge(mesh));
    frame.begin_pass();
    cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline.pipeline);
    push_camera(cmd, pipeline, view_of(frame_box(o, mesh.positions), o.camera, o.width, o.height));
    if (!indices.empty()) {
        cmd.bindVertexBuffers(0, {*positions.buffer, *normals.buffer}, {vk::DeviceSize(0), vk::DeviceSize(0)});
        cmd.bindIndexBuffer(*index.buffer, 0, vk::IndexType::eUint32);
        cmd.drawIndexed(static_cast<uint32_t>(indices.size()), 1, 0, 0, 0);
    }
    return frame.finish(255);
}

RenderedImage render_volume(const SolidMesh& mesh, int bands, const VolumeStyle& style, const RenderOptions& o) {
    check_options(mesh.dim, mesh.num_vertices(), o);
    if (bands < 1) throw std::invalid_argument("render: an interval volume has one band or more");
    if (!(style.density > 0) || !std::isfinite(style.density)) throw std::invalid_argument("render: the density must be positive");
    const View view = view_of(frame_box(o, mesh.positions), o.camera, o.width, o.height);
    const std::vector<float> cells = sorted_cells(mesh, bands, view, style.density);
    Offscreen frame(o);
    const Gpu& g = frame.gpu();
    const Buffer buf = g.host_buffer(cells.size() * sizeof(float), vk::BufferUsageFlagBits::eVertexBuffer);
    buf.write(cells.data(), cells.size() * sizeof(float));
    const Pipeline pipeline = volume_pipeline(g.device, frame.pass());
    const auto& cmd = frame.commands();
    frame.begin_pass();
    cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline.pipeline);
    push_camera(cmd, pipeline, view);
    if (!cells.empty()) {
        cmd.bindVertexBuffers(0, *buf.buffer, vk::DeviceSize(0));
        cmd.draw(12, static_cast<uint32_t>(cells.size() / 16), 0, 0);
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
