// The backend rule of ExtractorOptions, written once for the Extractor and the MeshSlicer.
// Internal to host/extractor.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include <isohull/extractor.hpp>

#ifdef ISOHULL_HAVE_VULKAN
#include <isohull/vulkan/extract_vulkan.hpp>
#endif

namespace isohull {

struct NoGpuBackend {};  // the type to ask for in a build without Vulkan

// Gpu's object (made from VulkanOptions) when the options pick Vulkan, else null: automatic
// creates no device (and compiles no pipeline) unless the loader lists a real GPU, and keeps
// none that is a CPU implementation. Throws std::runtime_error when Backend::vulkan cannot be had.
template <class Gpu>
std::unique_ptr<Gpu> make_gpu_backend(const ExtractorOptions& options) {
    if (options.backend == Backend::cpu) return nullptr;
#ifdef ISOHULL_HAVE_VULKAN
    if (options.backend == Backend::automatic && !vulkan_hardware_device_present()) return nullptr;
    std::unique_ptr<Gpu> gpu;
    try {
        gpu = std::make_unique<Gpu>(options.vulkan);
    } catch (const std::exception& e) {
        if (options.backend == Backend::vulkan) throw std::runtime_error(std::string("Vulkan backend: ") + e.what());
        return nullptr;
    }
    if (options.backend == Backend::automatic && gpu->software_device()) gpu.reset();
    return gpu;
#else
    if (options.backend == Backend::vulkan) throw std::runtime_error("Vulkan backend: this isohull was built without it");
    return nullptr;
#endif
}

}  // namespace isohull
