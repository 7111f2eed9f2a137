// The Vulkan compute extractor: the CPU reference's passes (host/README.md, "The passes") as
// GLSL compute shaders over the same tables, with the same output byte for byte (the design:
// shaders/README.md).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/core/slabs.hpp>
#include <isohull/vulkan/options.hpp>

namespace isohull {

// Whether the Vulkan loader lists a device that is not a CPU implementation such as lavapipe
// (no device is created; the loader is not even asked when the machine has no GPU device node,
// /dev/dri/renderD*, /dev/nvidia0 and the like). False without a loader or driver.
bool vulkan_hardware_device_present();

class VulkanExtractor {
public:
    explicit VulkanExtractor(const VulkanOptions& options = {});
    ~VulkanExtractor();
    VulkanExtractor(const VulkanExtractor&) = delete;
    VulkanExtractor& operator=(const VulkanExtractor&) = delete;

    const std::string& device_name() const;
    bool software_device() const;  // lavapipe and other CPU implementations

    // The same mesh as extract_cpu, dimensions 1 to 6 (5 and 6: the cells' cases are read
    // back, their lazy entries filled on the host and uploaded as a compact table). Buffers
    // and lazy entries are kept and reused between calls. Grids whose buffers would pass one
    // binding are processed in slabs along the slowest axis, with the same output. Throws
    // std::runtime_error when even one layer is too large and, with validation on, when the
    // validation layer reported anything.
    void extract(const ScalarField& field, const ExtractOptions& options, Mesh& out, ExtractStats* stats = nullptr,
                 VulkanPassTimes* times = nullptr);
    // extract() at each isovalue (options.isovalue is not read): out[k] is the mesh of
    // isovalues[k], the same bytes as extract() gives it. Each slab of the field is uploaded
    // once for all of them (times->uploads), and its passes run once an isovalue.
    void extract_batch(const ScalarField& field, std::span<const double> isovalues, const ExtractOptions& options, std::vector<Mesh>& out,
                       std::vector<ExtractStats>* stats = nullptr, VulkanPassTimes* times = nullptr);

    // Starts the upload of `next` to the device on a thread of its own (its copy to device memory
    // on a transfer queue where the device has one), so that it overlaps the extractions the
    // caller runs before that of `next`: the next extract() or extract_batch() of that field
    // (the same data, type, strides and sizes) finds it on the device. A list of fields is
    // pipelined as prefetch(f0), then for each k prefetch(f[k+1]) and extract(f[k]): two field
    // buffers, so two fields can be ahead. A third prefetch, or the extraction of a field not
    // prefetched while two are, waits for the older and takes its buffer. next.data must stay
    // valid and unchanged until its extraction (or its prefetch is dropped). Returns false,
    // starting nothing, for a field of several slabs (each slab is uploaded as its extraction
    // reaches it) or a device without timeline semaphores. The output is the same.
    bool prefetch(const ScalarField& next);
    // Waits for the prefetches still pending (not taken by an extraction) and forgets them:
    // their fields' data may then be freed or changed. A later extraction of such a field
    // uploads it again.
    void drop_prefetches();
    // extract_slab (cpu/slabs.hpp) on this device, the same SlabMesh byte for byte: cell layers
    // [first_cell, end_cell) of the grid `whole` from the held layers (slab_reach's at least),
    // in as many of the engine's slabs as its bindings take, retried smaller when the device
    // runs out of memory. Vertex ids count from the slab's first owned vertex (so a slab of a
    // grid past 2^32 vertices may be extracted here, each slab's mesh within 32-bit ids).
    void extract_slab(const GridShape& whole, const HeldLayers& held, const ExtractOptions& options, int64_t first_cell, int64_t end_cell,
                      SlabMesh& out, ExtractStats* stats = nullptr);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace isohull
