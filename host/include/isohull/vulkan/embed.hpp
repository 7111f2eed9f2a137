// Embedding in a Vulkan renderer: the extraction passes on the caller's device, recorded into
// the caller's command buffer, writing into the caller's buffers (positions usable as a vertex
// buffer, 3D triangles' indices as an index buffer). Example: host/examples/render_offscreen.cpp.
#pragma once

#include <memory>

#include <vulkan/vulkan_core.h>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>

namespace isohull {

// The caller's Vulkan objects, made through the system's loader. The device must have been
// created with shaderInt64, shaderFloat64, shaderInt16, storageBuffer16BitAccess,
// storageBuffer8BitAccess and shaderInt8 enabled, and the queue family must support compute.
struct VulkanDeviceHandles {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    VkQueue queue = VK_NULL_HANDLE;  // prepare() submits its classification here and waits
};

// Turns on, in the feature structures of a device about to be created, the features listed
// above (the caller chains the three into VkDeviceCreateInfo::pNext).
void enable_vulkan_features(VkPhysicalDeviceFeatures2& features, VkPhysicalDeviceVulkan11Features& features11,
                            VkPhysicalDeviceVulkan12Features& features12);

struct VulkanMeshSizes {
    int dim = 0;
    uint64_t vertices = 0;   // positions: vertices * dim floats, tightly packed
    uint64_t simplices = 0;  // indices: simplices * dim uint32 (triangles in 3D)
    uint64_t position_bytes() const { return vertices * static_cast<uint64_t>(dim) * 4; }
    uint64_t index_bytes() const { return simplices * static_cast<uint64_t>(dim) * 4; }
};

class VulkanEmbeddedExtractor {
public:
    explicit VulkanEmbeddedExtractor(const VulkanDeviceHandles& handles);
    ~VulkanEmbeddedExtractor();
    VulkanEmbeddedExtractor(const VulkanEmbeddedExtractor&) = delete;
    VulkanEmbeddedExtractor& operator=(const VulkanEmbeddedExtractor&) = delete;

    // Uploads the field, classifies and scans it on the caller's queue (waiting), and returns
    // the exact output sizes, after making every buffer of its own that record() binds. The
    // grid must fit in one pass (no slabs; std::runtime_error where the binding limit or the
    // device's memory is too small, the extractor staying usable for other grids) and have
    // neither axis coordinates of its own nor decreasing axes (std::invalid_argument).
    VulkanMeshSizes prepare(const ScalarField& field, const ExtractOptions& options);
    // prepare() again at other options (another isovalue, the pure hull) on the field the last
    // successful prepare(field, ...) uploaded, which stays on the device: nothing is uploaded,
    // and the caller's field memory may have changed or gone since. What a renderer dragging an
    // isovalue calls. std::logic_error when no field has been prepared.
    VulkanMeshSizes prepare(const ExtractOptions& options);

    // Records compaction and generation into `cmd` (begun, outside a render pass), writing the
    // positions at vertex_buffer + vertex_offset and the indices at index_buffer + index_offset
    // (the mesh of extract_cpu, the same values), then a barrier to vertex input and index
    // reads. Both buffers need VK_BUFFER_USAGE_STORAGE_BUFFER_BIT (and VERTEX_BUFFER / INDEX_BUFFER
    // to draw), room for prepare()'s sizes, and offsets that are multiples of
    // minStorageBufferOffsetAlignment. This extractor's own buffers (the classification's
    // results, the tables, the uniform block) are read when `cmd` runs, and prepare() rewrites
    // them: call prepare() or record() again only after that command buffer has completed.
    void record(VkCommandBuffer cmd, VkBuffer vertex_buffer, VkDeviceSize vertex_offset, VkBuffer index_buffer, VkDeviceSize index_offset);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace isohull
