#include <isohull/extractor.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

#include <isohull/core/axis_coordinates.hpp>
#include <isohull/cpu/slabs.hpp>

#include "gpu_backend.hpp"
#include "layer_signs.hpp"

#ifdef ISOHULL_HAVE_VULKAN
#include <isohull/vulkan/extract_vulkan.hpp>
#endif

namespace isohull {

std::string_view backend_name(Backend b) {
    switch (b) {
        case Backend::cpu: return "cpu";
        case Backend::vulkan: return "vulkan";
        case Backend::automatic: return "auto";
    }
    return "?";
}

Backend parse_backend(std::string_view name) {
    if (name == "cpu") return Backend::cpu;
    if (name == "vulkan") return Backend::vulkan;
    if (name == "auto") return Backend::automatic;
    throw std::invalid_argument("backend must be cpu, vulkan or auto, not '" + std::string(name) + "'");
}

bool vulkan_backend_built() {
#ifdef ISOHULL_HAVE_VULKAN
    return true;
#else
    return false;
#endif
}

struct Extractor::Impl {
    CpuOptions cpu;
    ExtractWorkspace workspace;
    std::string no_device;
#ifdef ISOHULL_HAVE_VULKAN
    std::unique_ptr<VulkanExtractor> gpu;
    VulkanPassTimes times;
#endif
};

Extractor::Extractor(const ExtractorOptions& given) : impl_(std::make_unique<Impl>()) {
    // The direct construction exists on the CPU alone: automatic picks it, vulkan is refused.
    if (given.cpu.direct && given.backend == Backend::vulkan)
        throw std::invalid_argument("CpuOptions::direct (the direct construction) runs on the CPU backend only");
    ExtractorOptions options = given;
    if (options.cpu.direct) options.backend = Backend::cpu;
    impl_->cpu = options.cpu;
#ifdef ISOHULL_HAVE_VULKAN
    impl_->gpu = make_gpu_backend<VulkanExtractor>(options);
#else
    make_gpu_backend<NoGpuBackend>(options);  // throws for Backend::vulkan
#endif
}

Extractor::~Extractor() = default;
Extractor::Extractor(Extractor&&) noexcept = default;
Extractor& Extractor::operator=(Extractor&&) noexcept = default;

Backend Extractor::backend() const {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return Backend::vulkan;
#endif
    return Backend::cpu;
}

const std::string& Extractor::device_name() const {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->gpu->device_name();
#endif
    return impl_->no_device;
}

void Extractor::extract(const ScalarField& field, const ExtractOptions& options, Mesh& out, ExtractStats* stats) {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu && options.layer_levels.empty()) return impl_->gpu->extract(field, options, out, stats, &impl_->times);
    if (impl_->gpu) {
        // The shaders label against one isovalue: they get the layered signs, at 0, and the
        // host places the vertices from their edges, with the CPU extractor's formula.
        check_grid_shape(field.shape);
        check_layer_levels(field.shape, options);
        const int threads = std::max(1, impl_->cpu.threads);
        const extractor_detail::LayerSigns signs = extractor_detail::layer_signs(field, options, threads);
        impl_->gpu->extract(signs.field(field.shape), {.isovalue = 0, .pure_hull = options.pure_hull}, out, stats, &impl_->times);
        return place_layered_vertices(field, options.layer_levels, out, threads);
    }
#endif
    extract_cpu(field, options, impl_->cpu, out, impl_->workspace, stats);
}

void Extractor::extract_slab(const GridShape& whole, const HeldLayers& held, const ExtractOptions& options, int64_t first_cell, int64_t end_cell,
                             SlabMesh& out, ExtractStats* stats) {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->gpu->extract_slab(whole, held, options, first_cell, end_cell, out, stats);
#endif
    isohull::extract_slab(whole, held, options, impl_->cpu, first_cell, end_cell, out, impl_->workspace, stats);
}

void Extractor::extract_batch(const ScalarField& field, std::span<const double> isovalues, const ExtractOptions& options, std::vector<Mesh>& out,
                              std::vector<ExtractStats>* stats) {
    if (!options.layer_levels.empty()) throw std::invalid_argument("extract_batch: one isovalue a mesh, not layer levels");
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->gpu->extract_batch(field, isovalues, options, out, stats, &impl_->times);
#endif
    out.resize(isovalues.size());
    if (stats) stats->assign(isovalues.size(), ExtractStats{});
    ExtractOptions o = options;
    for (size_t k = 0; k < isovalues.size(); ++k) {
        o.isovalue = isovalues[k];
        extract_cpu(field, o, impl_->cpu, out[k], impl_->workspace, stats ? &(*stats)[k] : nullptr);
    }
}

Mesh Extractor::extract(const ScalarField& field, const ExtractOptions& options, ExtractStats* stats) {
    Mesh mesh;
    extract(field, options, mesh, stats);
    return mesh;
}

bool Extractor::prefetch(const ScalarField& next) {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->gpu->prefetch(next);
#endif
    (void)next;
    return false;
}

void Extractor::drop_prefetches() {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) impl_->gpu->drop_prefetches();
#endif
}

std::optional<VulkanPassTimes> Extractor::last_pass_times() const {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->times;
#endif
    return std::nullopt;
}

}  // namespace isohull
