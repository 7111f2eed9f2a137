#include <isohull/mesh_slicer.hpp>

#include <stdexcept>

#include "gpu_backend.hpp"

#ifdef ISOHULL_HAVE_VULKAN
#include <isohull/vulkan/slice_vulkan.hpp>
#endif

namespace isohull {

struct MeshSlicer::Impl {
    const Mesh* mesh = nullptr;
    std::optional<GridShape> grid;
    SliceWorkspace workspace;
    std::optional<TimeSlicer> timed;  // for the mesh and the offsets of the last slice_time
    std::string no_device;
#ifdef ISOHULL_HAVE_VULKAN
    std::unique_ptr<VulkanSlicer> gpu;
#endif
    const Mesh& current() const {
        if (!mesh) throw std::logic_error("MeshSlicer: slice before set_mesh");
        return *mesh;
    }
};

MeshSlicer::MeshSlicer(const ExtractorOptions& options) : impl_(std::make_unique<Impl>()) {
#ifdef ISOHULL_HAVE_VULKAN
    impl_->gpu = make_gpu_backend<VulkanSlicer>(options);
#else
    make_gpu_backend<NoGpuBackend>(options);  // throws for Backend::vulkan
#endif
}

MeshSlicer::~MeshSlicer() = default;
MeshSlicer::MeshSlicer(MeshSlicer&&) noexcept = default;
MeshSlicer& MeshSlicer::operator=(MeshSlicer&&) noexcept = default;

Backend MeshSlicer::backend() const {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return Backend::vulkan;
#endif
    return Backend::cpu;
}

const std::string& MeshSlicer::device_name() const {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->gpu->device_name();
#endif
    return impl_->no_device;
}

void MeshSlicer::set_mesh(const Mesh& mesh, const std::optional<GridShape>& grid) {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) impl_->gpu->set_mesh(mesh, grid);
#endif
    impl_->mesh = &mesh;
    impl_->grid = grid;
    impl_->timed.reset();
}

void MeshSlicer::slice(const Hyperplane& h, Mesh& out) {
    const Mesh& m = impl_->current();
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->gpu->slice(h, out);
#endif
    slice_mesh(m, h, {.grid = impl_->grid}, out, impl_->workspace);
}

void MeshSlicer::slice_time(std::span<const uint64_t> offsets, double t, Mesh& out) {
    const Mesh& m = impl_->current();
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->gpu->slice_time(offsets, t, out);
#endif
    if (!impl_->grid) throw std::invalid_argument("slice_time needs the mesh's grid (MeshSlicer::set_mesh)");
    if (!impl_->timed || !impl_->timed->has_offsets(offsets)) impl_->timed.emplace(m, *impl_->grid, offsets);
    impl_->timed->slice(t, out);
}

uint64_t MeshSlicer::cpu_slices() const {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->gpu->cpu_slices();
#endif
    return 0;
}

uint64_t MeshSlicer::out_of_memory_slices() const {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->gpu->out_of_memory_slices();
#endif
    return 0;
}

}  // namespace isohull
