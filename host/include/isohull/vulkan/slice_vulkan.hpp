// Slices on the GPU: slice_mesh and slice_time (isohull/slice/slice.hpp) as Vulkan compute
// passes over a mesh uploaded once, with the CPU's output byte for byte (the passes:
// shaders/README.md, "Slicing"). An animation through time uploads the 4D mesh once and
// slices it at each frame's time.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include <isohull/core/grid.hpp>
#include <isohull/slice/slice.hpp>
#include <isohull/vulkan/options.hpp>

namespace isohull {

class VulkanSlicer {
public:
    // Creates a device and the slicing pipelines. Throws std::runtime_error when there is no
    // Vulkan device with the extractor's features and 64-bit buffer atomics.
    explicit VulkanSlicer(const VulkanOptions& options = {});
    ~VulkanSlicer();
    VulkanSlicer(const VulkanSlicer&) = delete;
    VulkanSlicer& operator=(const VulkanSlicer&) = delete;

    const std::string& device_name() const;
    bool software_device() const;  // lavapipe and other CPU implementations

    // Uploads `mesh` (dimension 2 to 6, ids and every binding within the device's limits) for
    // the slices below; `grid`, the grid it was extracted from, gives axis slices their grid
    // faces (SliceOptions::grid) and slice_time its layers. The mesh must outlive the slices:
    // a slice the passes do not make is made from it on the CPU. Throws std::invalid_argument
    // for a mesh of dimension below 2 or a grid of another dimension, std::runtime_error for a
    // mesh too large for the device.
    void set_mesh(const Mesh& mesh, const std::optional<GridShape>& grid = std::nullopt);

    // slice_mesh(mesh, h, {.grid = grid}), byte for byte.
    void slice(const Hyperplane& h, Mesh& out);
    // slice_time(mesh, grid, offsets, t), byte for byte (set_mesh needs the grid).
    void slice_time(std::span<const uint64_t> offsets, double t, Mesh& out);

    // The slices since set_mesh made on the CPU: those with a mesh vertex exactly on the plane
    // that is not on a grid edge inside it (the plane is not a grid layer of the mesh's grid),
    // whose crossings the CPU welds sheet by sheet (slice.hpp).
    uint64_t cpu_slices() const;
    // Of those, the slices made on the CPU because the device ran out of memory, for the mesh or
    // for the slice's own buffers: the same bytes, without the GPU's speed.
    uint64_t out_of_memory_slices() const;
    // GPU time of the last slice made on the GPU, in milliseconds (device timestamps).
    double last_gpu_ms() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace isohull
