// The Vulkan compute extractor: the CPU reference's passes (classify, scan, compact, generate)
// as GLSL compute shaders over the same tables, with the same output byte for byte.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "../core/grid.hpp"
#include "../cpu/extract.hpp"

namespace isohull {

struct VulkanOptions {
    std::string device;       // name substring or index (see `isohull extract --help`)
    bool validation = false;  // also with ISOHULL_VULKAN_VALIDATION=1 in the environment
    // Largest grid-sized buffer (field, per-vertex and per-cell arrays) to use, in bytes (0: the
    // device's maxStorageBufferRange). Grids beyond it are processed in slabs; the tests lower
    // it to cross slab boundaries.
    uint64_t max_binding_bytes = 0;
    // Copy the field into device memory and the outputs out of it even where host and device
    // share memory (they are copied anyway where they do not); for tests of that path.
    bool staging = false;
};

// GPU times of the passes, in milliseconds (device timestamps).
struct VulkanPassTimes {
    double classify = 0, scan = 0, compact = 0, generate = 0;  // summed over slabs
    int slabs = 0;
};

// Whether the Vulkan loader lists a device that is not a CPU implementation such as lavapipe
// (cheap: no device is created). False without a loader or driver.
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

private:
    friend class VulkanEmbeddedExtractor;  // the same passes on a caller's device (embed.hpp)
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace isohull
