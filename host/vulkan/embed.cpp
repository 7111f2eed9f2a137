#include <isohull/vulkan/embed.hpp>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>

#include <isohull/core/axis_coordinates.hpp>

#include "engine.hpp"

namespace isohull {

struct VulkanEmbeddedExtractor::Impl {
    gpu::Engine engine;
    std::optional<gpu::SlabTotals> prepared;  // what prepare() classified, until record() generates it
    std::optional<gpu::Recorder> recording;   // its descriptor sets live until the next call
    std::optional<ScalarField> resident;      // the field on the device (its shape and type; no data)

    VulkanMeshSizes classify(const ScalarField& field, const ExtractOptions& options, bool field_resident);
    explicit Impl(const VulkanDeviceHandles& h)
        : engine(gpu::Context::Borrowed{h.instance, h.physical_device, h.device, h.queue_family, h.queue}) {}
};

VulkanEmbeddedExtractor::VulkanEmbeddedExtractor(const VulkanDeviceHandles& handles) : impl_(std::make_unique<Impl>(handles)) {}
VulkanEmbeddedExtractor::~VulkanEmbeddedExtractor() = default;

VulkanMeshSizes VulkanEmbeddedExtractor::Impl::classify(const ScalarField& field, const ExtractOptions& options, bool field_resident) {
    recording.reset();
    prepared.reset();
    if (!field_resident) resident.reset();  // the upload replaces it
    // The mesh goes straight into the caller's buffers, where the host cannot finish it
    // (core/axis_coordinates.hpp).
    if (!options.layer_levels.empty()) throw std::invalid_argument("layer levels cannot be embedded: use Extractor or extract_cpu");
    if (needs_world_finish(field.shape))
        throw std::invalid_argument("grids with axis coordinates or decreasing axes cannot be embedded: use VulkanExtractor or extract_cpu");
    const gpu::SlabPlan plan = engine.plan(field);
    if (plan.slabs != 1)
        throw std::runtime_error("grid too large to embed: it needs " + std::to_string(plan.slabs) + " slabs on " + engine.context().device_name());
    VulkanPassTimes times;
    try {
        const gpu::SlabTotals s = engine.classify(field, options, plan, plan.slab(field.shape, 0), 0, times, 0, field_resident);
        // The scratch buffers record() binds besides the caller's, made now: recording allocates nothing.
        engine.buffers().get(gpu::BufferName::edge_of_vertex, s.vertices * 8);
        engine.buffers().get(gpu::BufferName::active_cells, s.active * 8);
        prepared = s;
    } catch (const gpu::OutOfDeviceMemory& oom) {
        // One pass, into the caller's buffers: no smaller slabs to retry in.
        throw std::runtime_error(std::string(oom.what()) + "; an embedded extraction runs in one pass: embed a smaller grid, or extract it in slabs (VulkanExtractor)");
    }
    if (!field_resident) {
        resident = field;
        resident->data = nullptr;  // the values are on the device now
    }
    return {field.shape.dim, prepared->vertices, prepared->simplices};
}

VulkanMeshSizes VulkanEmbeddedExtractor::prepare(const ScalarField& field, const ExtractOptions& options) { return impl_->classify(field, options, false); }

VulkanMeshSizes VulkanEmbeddedExtractor::prepare(const ExtractOptions& options) {
    if (!impl_->resident) throw std::logic_error("VulkanEmbeddedExtractor::prepare(options) before a field was prepared");
    return impl_->classify(*impl_->resident, options, true);
}

void VulkanEmbeddedExtractor::record(VkCommandBuffer cmd, VkBuffer vertex_buffer, VkDeviceSize vertex_offset, VkBuffer index_buffer,
                                     VkDeviceSize index_offset) {
    gpu::Engine& e = impl_->engine;
    if (!impl_->prepared) throw std::logic_error("VulkanEmbeddedExtractor::record before prepare");
    const uint64_t align = e.context().properties().limits.minStorageBufferOffsetAlignment;
    if (vertex_offset % align || index_offset % align)
        throw std::invalid_argument("buffer offsets must be multiples of minStorageBufferOffsetAlignment (" + std::to_string(align) + ")");
    const gpu::SlabTotals s = *impl_->prepared;
    const uint64_t d = static_cast<uint64_t>(s.dim), vertex_bytes = s.vertices * d * 4, index_bytes = s.simplices * d * 4;
    const gpu::Buffer& edge_of_vertex = e.buffers().at(gpu::BufferName::edge_of_vertex);  // not asked for: scratch, made by prepare()
    impl_->recording.reset();
    impl_->recording.emplace(e.context(), vk::CommandBuffer(cmd), 8);
    e.record_generation(*impl_->recording, s,
                        {gpu::BufferRef(vertex_buffer, vertex_offset, std::max<uint64_t>(vertex_bytes, 4)), edge_of_vertex,
                         gpu::BufferRef(index_buffer, index_offset, std::max<uint64_t>(index_bytes, 4))});
    impl_->recording->finish_for_drawing();
    impl_->prepared.reset();
}

}  // namespace isohull
