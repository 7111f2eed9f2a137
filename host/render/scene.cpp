#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "spirv/render_normals_comp.h"
#include "spirv/render_surface_frag.h"
#include "spirv/render_surface_vert.h"
#include "spirv/render_volume_frag.h"
#include "spirv/render_volume_vert.h"

namespace isohull::render {

namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) static_cast<std::vector<std::string>*>(user)->emplace_back(data->pMessage ? data->pMessage : "?");
    return VK_FALSE;
}

}  // namespace

Instance::Instance(const char* application, bool validate, std::vector<const char*> extensions) {
    vk::ApplicationInfo app(application, 1, "isohull", 1, VK_API_VERSION_1_2);
    std::vector<const char*> layers;
    const vk::ValidationFeatureEnableEXT sync = vk::ValidationFeatureEnableEXT::eSynchronizationValidation;
    vk::ValidationFeaturesEXT features(sync);
    const vk::DebugUtilsMessengerCreateInfoEXT messenger_info(
        {}, vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning | vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
        vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral | vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation, &on_message, &messages);
    vk::InstanceCreateInfo info({}, &app);
    if (validate) {
        layers.push_back("VK_LAYER_KHRONOS_validation");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        features.pNext = &messenger_info;  // also reports on the instance's creation and destruction
        info.pNext = &features;
    }
    info.setPEnabledLayerNames(layers);
    info.setPEnabledExtensionNames(extensions);
    instance = vk::raii::Instance(loader, info);
    if (validate) messenger = vk::raii::DebugUtilsMessengerEXT(instance, messenger_info);
}

void Instance::throw_on_messages() const {
    if (!messages.empty())
        throw std::runtime_error("Vulkan validation: " + messages.front() + (messages.size() > 1 ? " (and " + std::to_string(messages.size() - 1) + " more)" : ""));
}

uint32_t memory_type(const vk::raii::PhysicalDevice& physical, uint32_t bits, vk::MemoryPropertyFlags wanted) {
    const auto m = physical.getMemoryProperties();
    for (uint32_t t = 0; t < m.memoryTypeCount; ++t)
        if ((bits & (1u << t)) && (m.memoryTypes[t].propertyFlags & wanted) == wanted) return t;
    throw std::runtime_error("Vulkan device " + std::string(physical.getProperties().deviceName.data()) + ": no suitable memory type");
}

Buffer::Buffer(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, vk::DeviceSize size, vk::BufferUsageFlags usage,
               vk::MemoryPropertyFlags flags)
    : bytes(std::max<vk::DeviceSize>(size, 16)) {
    buffer = vk::raii::Buffer(device, vk::BufferCreateInfo({}, bytes, usage));
    const auto req = buffer.getMemoryRequirements();
    memory = vk::raii::DeviceMemory(device, vk::MemoryAllocateInfo(req.size, memory_type(physical, req.memoryTypeBits, flags)));
    buffer.bindMemory(*memory, 0);
}

void Buffer::write(const void* data, size_t size) const {
    if (size == 0) return;
    void* to = memory.mapMemory(0, VK_WHOLE_SIZE);
    std::memcpy(to, data, size);
    memory.unmapMemory();
}

Image::Image(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, uint32_t w, uint32_t h, vk::Format format, vk::ImageUsageFlags usage,
             vk::ImageAspectFlags aspect) {
    image = vk::raii::Image(device, vk::ImageCreateInfo({}, vk::ImageType::e2D, format, vk::Extent3D(w, h, 1), 1, 1, vk::SampleCountFlagBits::e1,
                                                        vk::ImageTiling::eOptimal, usage));
    const auto req = image.getMemoryRequirements();
    memory = vk::raii::DeviceMemory(device, vk::MemoryAllocateInfo(req.size, memory_type(physical, req.memoryTypeBits, {})));
    image.bindMemory(*memory, 0);
    view = vk::raii::ImageView(device, vk::ImageViewCreateInfo({}, *image, vk::ImageViewType::e2D, format, {}, vk::ImageSubresourceRange(aspect, 0, 1, 0, 1)));
}

Box bounds_of(std::span<const float> positions) {
    if (positions.size() < 3) return {};
    Box b{glm::vec3(std::numeric_limits<float>::max()), glm::vec3(-std::numeric_limits<float>::max())};
    for (size_t v = 0; v + 2 < positions.size(); v += 3) {
        b.lo = glm::min(b.lo, glm::make_vec3(&positions[v]));
        b.hi = glm::max(b.hi, glm::make_vec3(&positions[v]));
    }
    return b;
}

Box frame_box(const RenderOptions& o, std::span<const float> positions) {
    if (!o.frame) return bounds_of(positions);
    const auto& f = *o.frame;
    return {glm::vec3(glm::dvec3(f[0], f[1], f[2])), glm::vec3(glm::dvec3(f[3], f[4], f[5]))};
}

View view_of(const Box& box, const Camera& c, uint32_t w, uint32_t h, glm::vec2 pan) {
    const float radius = std::max(0.5f * glm::length(box.hi - box.lo), 1e-6f);
    const double az = glm::radians(c.azimuth), el = glm::radians(c.elevation);
    const glm::vec3 dir(static_cast<float>(std::cos(el) * std::cos(az)), static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)));
    const glm::vec3 up = std::abs(dir.z) > 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
    const glm::vec3 right = glm::normalize(glm::cross(-dir, up)), screen_up = glm::cross(right, -dir);
    const glm::vec3 centre = 0.5f * (box.lo + box.hi) + radius * (pan.x * right + pan.y * screen_up);
    const float dist = static_cast<float>(c.distance) * radius;
    const glm::vec3 eye = centre + dist * dir;
    glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(static_cast<float>(c.fov)), static_cast<float>(w) / static_cast<float>(h), std::max(dist - 1.05f * radius, dist * 1e-3f),
                                           dist + 1.05f * radius);
    proj[1][1] *= -1;
    return {proj * glm::lookAtRH(eye, centre, up), eye, radius};
}

vk::raii::RenderPass make_render_pass(const vk::raii::Device& device, vk::Format color, vk::ImageLayout final_layout) {
    const std::array<vk::AttachmentDescription, 2> attachments = {
        vk::AttachmentDescription({}, color, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eStore,
                                  vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined, final_layout),
        vk::AttachmentDescription({}, kDepth, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear, vk::AttachmentStoreOp::eDontCare,
                                  vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                  vk::ImageLayout::eDepthStencilAttachmentOptimal)};
    const vk::AttachmentReference color_ref(0, vk::ImageLayout::eColorAttachmentOptimal), depth_ref(1, vk::ImageLayout::eDepthStencilAttachmentOptimal);
    const vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, color_ref, {}, &depth_ref);
    // Before: the previous frame's use of the attachments (a window's image comes back from the
    // presentation engine, the depth image from the last frame). After: the colour writes are
    // done before a copy out (the offscreen image, a screenshot).
    const vk::PipelineStageFlags attachment_stages = vk::PipelineStageFlagBits::eColorAttachmentOutput | vk::PipelineStageFlagBits::eEarlyFragmentTests |
                                                     vk::PipelineStageFlagBits::eLateFragmentTests;
    const std::array<vk::SubpassDependency, 2> dependencies = {
        vk::SubpassDependency(VK_SUBPASS_EXTERNAL, 0, attachment_stages, attachment_stages, vk::AccessFlagBits::eDepthStencilAttachmentWrite,
                              vk::AccessFlagBits::eColorAttachmentWrite | vk::AccessFlagBits::eDepthStencilAttachmentRead |
                                  vk::AccessFlagBits::eDepthStencilAttachmentWrite),
        vk::SubpassDependency(0, VK_SUBPASS_EXTERNAL, vk::PipelineStageFlagBits::eColorAttachmentOutput, vk::PipelineStageFlagBits::eTransfer,
                              vk::AccessFlagBits::eColorAttachmentWrite, vk::AccessFlagBits::eTransferRead)};
    return vk::raii::RenderPass(device, vk::RenderPassCreateInfo({}, attachments, subpass, dependencies));
}

namespace {

// The fixed-function state both pipelines share, and what differs: vertex input, culling,
// depth, blending.
struct PipelineState {
    vk::PipelineVertexInputStateCreateInfo input;
    vk::CullModeFlags cull = vk::CullModeFlagBits::eNone;
    bool depth = true, blend = false;
};

Pipeline make_pipeline(const vk::raii::Device& device, const vk::raii::RenderPass& pass, std::span<const uint32_t> vert_spirv, std::span<const uint32_t> frag_spirv,
                       const PipelineState& st) {
    vk::raii::ShaderModule vert(device, vk::ShaderModuleCreateInfo({}, vert_spirv.size_bytes(), vert_spirv.data()));
    vk::raii::ShaderModule frag(device, vk::ShaderModuleCreateInfo({}, frag_spirv.size_bytes(), frag_spirv.data()));
    const std::array<vk::PipelineShaderStageCreateInfo, 2> stages = {vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eVertex, *vert, "main"),
                                                                     vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eFragment, *frag, "main")};
    const vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
    const vk::PipelineViewportStateCreateInfo viewport_state({}, 1, nullptr, 1, nullptr);
    const std::array<vk::DynamicState, 2> dynamic = {vk::DynamicState::eViewport, vk::DynamicState::eScissor};
    const vk::PipelineDynamicStateCreateInfo dynamic_state({}, dynamic);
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
    Pipeline p;
    p.layout = vk::raii::PipelineLayout(device, vk::PipelineLayoutCreateInfo({}, {}, push));
    p.pipeline = vk::raii::Pipeline(device, nullptr, vk::GraphicsPipelineCreateInfo({}, stages, &st.input, &assembly, nullptr, &viewport_state, &raster,
                                                                                     &multisample, &depth, &blend_state, &dynamic_state, *p.layout, *pass, 0));
    return p;
}

}  // namespace

Pipeline surface_pipeline(const vk::raii::Device& device, const vk::raii::RenderPass& pass) {
    const std::array<vk::VertexInputBindingDescription, 2> bindings = {vk::VertexInputBindingDescription(0, 12), vk::VertexInputBindingDescription(1, 12)};
    const std::array<vk::VertexInputAttributeDescription, 2> attributes = {vk::VertexInputAttributeDescription(0, 0, vk::Format::eR32G32B32Sfloat, 0),
                                                                           vk::VertexInputAttributeDescription(1, 1, vk::Format::eR32G32B32Sint, 0)};
    return make_pipeline(device, pass, spirv_render_surface_vert, spirv_render_surface_frag, {.input = vk::PipelineVertexInputStateCreateInfo({}, bindings, attributes)});
}

Pipeline volume_pipeline(const vk::raii::Device& device, const vk::raii::RenderPass& pass) {
    const vk::VertexInputBindingDescription binding(0, 16 * sizeof(float), vk::VertexInputRate::eInstance);
    std::array<vk::VertexInputAttributeDescription, 5> attributes;
    for (uint32_t k = 0; k < 4; ++k) attributes[k] = vk::VertexInputAttributeDescription(k, 0, vk::Format::eR32G32B32Sfloat, 12 * k);
    attributes[4] = vk::VertexInputAttributeDescription(4, 0, vk::Format::eR32G32B32A32Sfloat, 48);
    // One face a cell a pixel: the back faces go (which side is "back" does not matter: the
    // fragment integrates the whole chord through the cell either way).
    return make_pipeline(device, pass, spirv_render_volume_vert, spirv_render_volume_frag,
                         {.input = vk::PipelineVertexInputStateCreateInfo({}, binding, attributes), .cull = vk::CullModeFlagBits::eBack, .depth = false, .blend = true});
}

void set_viewport(const vk::raii::CommandBuffer& cmd, uint32_t w, uint32_t h) {
    cmd.setViewport(0, vk::Viewport(0, 0, static_cast<float>(w), static_cast<float>(h), 0, 1));
    cmd.setScissor(0, vk::Rect2D({0, 0}, {w, h}));
}

void push_camera(const vk::raii::CommandBuffer& cmd, const Pipeline& p, const View& view) {
    std::array<float, 20> push{};
    std::memcpy(push.data(), glm::value_ptr(view.view_projection), 16 * sizeof(float));
    push[16] = view.eye.x, push[17] = view.eye.y, push[18] = view.eye.z;
    cmd.pushConstants<float>(*p.layout, vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment, 0, push);
}

VertexNormals::VertexNormals(const vk::raii::Device& device) : device_(device) {
    std::array<vk::DescriptorSetLayoutBinding, 3> bindings;
    for (uint32_t b = 0; b < 3; ++b) bindings[b] = vk::DescriptorSetLayoutBinding(b, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eCompute);
    set_layout_ = vk::raii::DescriptorSetLayout(device, vk::DescriptorSetLayoutCreateInfo({}, bindings));
    const vk::PushConstantRange push(vk::ShaderStageFlagBits::eCompute, 0, 8);
    const vk::DescriptorSetLayout set_layout = *set_layout_;
    layout_ = vk::raii::PipelineLayout(device, vk::PipelineLayoutCreateInfo({}, set_layout, push));
    vk::raii::ShaderModule module(device, vk::ShaderModuleCreateInfo({}, sizeof spirv_render_normals_comp, spirv_render_normals_comp));
    pipeline_ = vk::raii::Pipeline(device, nullptr,
                                   vk::ComputePipelineCreateInfo({}, vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eCompute, *module, "main"), *layout_));
    const vk::DescriptorPoolSize size(vk::DescriptorType::eStorageBuffer, 3);
    pool_ = vk::raii::DescriptorPool(device, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, size));
    set_ = std::move(vk::raii::DescriptorSets(device, vk::DescriptorSetAllocateInfo(*pool_, set_layout)).front());
}

void VertexNormals::record(const vk::raii::CommandBuffer& cmd, vk::Buffer positions, vk::Buffer indices, vk::Buffer normals, uint64_t vertices, uint64_t triangles,
                           double cell_diagonal) {
    const std::array<vk::DescriptorBufferInfo, 3> infos = {vk::DescriptorBufferInfo(positions, 0, VK_WHOLE_SIZE), vk::DescriptorBufferInfo(indices, 0, VK_WHOLE_SIZE),
                                                           vk::DescriptorBufferInfo(normals, 0, VK_WHOLE_SIZE)};
    std::array<vk::WriteDescriptorSet, 3> writes;
    for (uint32_t b = 0; b < 3; ++b) writes[b] = vk::WriteDescriptorSet(*set_, b, 0, vk::DescriptorType::eStorageBuffer, nullptr, infos[b]);
    device_.updateDescriptorSets(writes, nullptr);
    cmd.fillBuffer(normals, 0, std::max<uint64_t>(vertices * 12, 4), 0);
    const vk::MemoryBarrier ready(vk::AccessFlagBits::eTransferWrite | vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer | vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eComputeShader, {}, ready,
                        nullptr, nullptr);
    if (triangles > 0) {
        cmd.bindPipeline(vk::PipelineBindPoint::eCompute, *pipeline_);
        cmd.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *layout_, 0, *set_, nullptr);
        // 2^22 for a triangle whose edges are both the diagonal: 512 such at one vertex fit in an int32.
        const double diagonal = cell_diagonal > 0 ? cell_diagonal : 1;
        const struct {
            uint32_t triangles;
            float scale;
        } push = {static_cast<uint32_t>(triangles), static_cast<float>(4194304.0 / (diagonal * diagonal))};
        cmd.pushConstants<decltype(push)>(*layout_, vk::ShaderStageFlagBits::eCompute, 0, push);
        const uint64_t groups = (triangles + 63) / 64, x = std::min<uint64_t>(groups, 65535);
        cmd.dispatch(static_cast<uint32_t>(x), static_cast<uint32_t>((groups + x - 1) / x), 1);
    }
    const vk::MemoryBarrier to_draw(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eVertexAttributeRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eVertexInput, {}, to_draw,
                        nullptr, nullptr);
}

double longest_edge(const Mesh& mesh) {
    float longest = 0;
    for (size_t s = 0; s < mesh.num_simplices(); ++s) {
        const uint64_t* t = mesh.simplices.data() + s * 3;
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 a = glm::make_vec3(&mesh.positions[t[k] * 3]), b = glm::make_vec3(&mesh.positions[t[(k + 1) % 3] * 3]);
            longest = std::max(longest, glm::length(b - a));
        }
    }
    return longest;
}

glm::vec3 band_colour(int32_t k, int bands) {
    static const std::array<glm::vec3, 4> stops = {glm::vec3(0.25f, 0.5f, 1.0f), glm::vec3(0.3f, 0.85f, 0.4f), glm::vec3(1.0f, 0.85f, 0.2f), glm::vec3(1.0f, 0.3f, 0.2f)};
    const float x = bands > 1 ? 3.0f * static_cast<float>(k) / static_cast<float>(bands - 1) : 0.0f;
    const int i = std::min(static_cast<int>(x), 2);
    return glm::mix(stops[static_cast<size_t>(i)], stops[static_cast<size_t>(i) + 1], x - static_cast<float>(i));
}

std::vector<float> sorted_cells(const SolidMesh& mesh, int bands, const View& view, double density, std::span<const float> opacity) {
    // Exact for cells that do not overlap in depth order otherwise, as the slivers of one band
    // rarely do; Shirley-Tuchman needs the same order.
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
    const float extinction = static_cast<float>(density) / view.radius;  // density: optical depth through a bounding radius
    std::vector<float> cells;
    cells.reserve(ns * 16);
    for (size_t i = 0; i < ns; ++i) {
        const size_t s = order[i];
        const int32_t band = mesh.band.empty() ? 0 : mesh.band[s];
        const float weight = static_cast<size_t>(band) < opacity.size() ? opacity[static_cast<size_t>(band)] : 1.0f;
        if (weight <= 0) continue;
        const size_t at = cells.size();
        cells.resize(at + 16);
        for (int k = 0; k < 4; ++k) std::memcpy(&cells[at + 3 * k], &mesh.positions[mesh.simplices[s * 4 + k] * 3], 3 * sizeof(float));
        const glm::vec3 rgb = band_colour(band, bands);
        cells[at + 12] = rgb.r, cells[at + 13] = rgb.g, cells[at + 14] = rgb.b, cells[at + 15] = extinction * weight;
    }
    return cells;
}

void check_camera(const Camera& c) {
    if (!(c.distance > 1) || !std::isfinite(c.distance)) throw std::invalid_argument("render: the camera's distance is in bounding radii, more than 1");
    if (!(c.fov > 1 && c.fov < 170)) throw std::invalid_argument("render: the field of view is 1 to 170 degrees");
    if (!std::isfinite(c.azimuth) || !std::isfinite(c.elevation)) throw std::invalid_argument("render: the camera's angles must be finite");
}

}  // namespace isohull::render

namespace isohull {

void scale_positions(std::span<float> positions, const std::array<float, 3>& scale) {
    for (size_t i = 0; i < positions.size(); ++i) positions[i] *= scale[i % 3];
}

std::array<double, 6> grid_frame(const GridShape& grid, const std::array<float, 3>& scale) {
    std::array<double, 6> box{};
    for (int a = 0; a < std::min(grid.dim, 3); ++a) {
        const double first = grid.coordinate(a, 0) * scale[a], last = grid.coordinate(a, grid.size[a] - 1) * scale[a];
        box[a] = std::min(first, last), box[a + 3] = std::max(first, last);
    }
    return box;
}

double cell_diagonal(const GridShape& grid, const std::array<float, 3>& scale) {
    double squares = 0;
    for (int a = 0; a < std::min(grid.dim, 3); ++a) {
        double widest = 0;
        if (grid.coordinates[a].empty()) widest = std::abs(grid.spacing[a]);
        else
            for (size_t i = 1; i < grid.coordinates[a].size(); ++i) widest = std::max(widest, std::abs(grid.coordinates[a][i] - grid.coordinates[a][i - 1]));
        squares += widest * widest * scale[a] * scale[a];
    }
    return std::sqrt(squares);
}

}  // namespace isohull
