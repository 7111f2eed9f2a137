// Slicing with the backend chosen at run time, as Extractor extracts: the CPU's slice_mesh and
// slice_time (isohull/slice/slice.hpp) or the Vulkan slicer (isohull/vulkan/slice_vulkan.hpp),
// which write the same bytes. A mesh is given once and sliced many times (an animation).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include <isohull/core/grid.hpp>
#include <isohull/extractor.hpp>
#include <isohull/slice/slice.hpp>

namespace isohull {

class MeshSlicer {
public:
    // ExtractorOptions' backend rule (automatic: Vulkan on a GPU that is not a CPU
    // implementation); its CPU options are unused. Throws std::runtime_error when
    // Backend::vulkan was asked for and cannot be had.
    explicit MeshSlicer(const ExtractorOptions& options = {});
    ~MeshSlicer();
    MeshSlicer(MeshSlicer&&) noexcept;
    MeshSlicer& operator=(MeshSlicer&&) noexcept;

    Backend backend() const;                 // cpu or vulkan
    const std::string& device_name() const;  // empty on the CPU

    // The mesh to slice (it must outlive the slices) and the grid it was extracted from, if
    // known (SliceOptions::grid; slice_time needs it). On Vulkan the mesh is uploaded here.
    void set_mesh(const Mesh& mesh, const std::optional<GridShape>& grid = std::nullopt);
    // slice_mesh(mesh, h, {.grid = grid}) into `out`.
    void slice(const Hyperplane& h, Mesh& out);
    // slice_time(mesh, grid, offsets, t) into `out`.
    void slice_time(std::span<const uint64_t> offsets, double t, Mesh& out);
    // On Vulkan: the slices since set_mesh that the GPU left to the CPU (VulkanSlicer::cpu_slices).
    uint64_t cpu_slices() const;
    // Of those, the ones left to the CPU because the device ran out of memory (VulkanSlicer::out_of_memory_slices).
    uint64_t out_of_memory_slices() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace isohull
