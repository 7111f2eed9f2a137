#include <isohull/extractor.hpp>

#include <stdexcept>
#include <string>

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

Extractor::Extractor(const ExtractorOptions& options) : impl_(std::make_unique<Impl>()) {
    impl_->cpu = options.cpu;
    if (options.backend == Backend::cpu) return;
#ifdef ISOHULL_HAVE_VULKAN
    // auto creates no device (and compiles no pipeline) unless the loader lists a real GPU.
    if (options.backend == Backend::automatic && !vulkan_hardware_device_present()) return;
    try {
        impl_->gpu = std::make_unique<VulkanExtractor>(options.vulkan);
    } catch (const std::exception& e) {
        if (options.backend == Backend::vulkan) throw std::runtime_error(std::string("Vulkan backend: ") + e.what());
        return;
    }
    if (options.backend == Backend::automatic && impl_->gpu->software_device()) impl_->gpu.reset();
#else
    if (options.backend == Backend::vulkan) throw std::runtime_error("Vulkan backend: this isohull was built without it");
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
    if (impl_->gpu) return impl_->gpu->extract(field, options, out, stats, &impl_->times);
#endif
    extract_cpu(field, options, impl_->cpu, out, impl_->workspace, stats);
}

Mesh Extractor::extract(const ScalarField& field, const ExtractOptions& options, ExtractStats* stats) {
    Mesh mesh;
    extract(field, options, mesh, stats);
    return mesh;
}

std::optional<VulkanPassTimes> Extractor::last_pass_times() const {
#ifdef ISOHULL_HAVE_VULKAN
    if (impl_->gpu) return impl_->times;
#endif
    return std::nullopt;
}

}  // namespace isohull
