// The library's entry point for extraction: one object whatever the backend, chosen at run
// time. Every backend writes the same bytes (the CPU extractor's), so the choice is one of
// speed only.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/cpu/extract.hpp>
#include <isohull/core/slabs.hpp>
#include <isohull/vulkan/options.hpp>

namespace isohull {

// automatic: Vulkan when this build has it and the loader lists a GPU that is not a CPU
// implementation (lavapipe runs the shaders on the CPU, slower than the CPU backend itself);
// the CPU otherwise, also when no Vulkan loader or driver is there.
enum class Backend { cpu, vulkan, automatic };

std::string_view backend_name(Backend b);  // "cpu", "vulkan", "auto"
// "cpu", "vulkan" or "auto"; std::invalid_argument otherwise.
Backend parse_backend(std::string_view name);
// Whether this build has the Vulkan backend.
bool vulkan_backend_built();

struct ExtractorOptions {
    Backend backend = Backend::automatic;
    CpuOptions cpu;        // used by the CPU backend
    VulkanOptions vulkan;  // used by the Vulkan backend
};

class Extractor {
public:
    // Creates the backend (for Vulkan: the device and its pipelines). Throws std::runtime_error
    // when Backend::vulkan was asked for and cannot be had (not built, no device, no match).
    // With cpu.direct the backend is the CPU (Backend::automatic) or std::invalid_argument
    // (Backend::vulkan): the direct construction has no GPU version.
    explicit Extractor(const ExtractorOptions& options = {});
    ~Extractor();
    Extractor(Extractor&&) noexcept;
    Extractor& operator=(Extractor&&) noexcept;

    Backend backend() const;                 // the one in use: cpu or vulkan
    const std::string& device_name() const;  // the Vulkan device; empty on the CPU

    // The mesh of extract_cpu, on the backend in use. Scratch buffers (and, on Vulkan, device
    // buffers and lazy table entries) are kept for the next call; `out` is reused.
    void extract(const ScalarField& field, const ExtractOptions& options, Mesh& out, ExtractStats* stats = nullptr);
    Mesh extract(const ScalarField& field, const ExtractOptions& options, ExtractStats* stats = nullptr);

    // The meshes of several isovalues of one field: out[k] (resized to their number) is the
    // mesh extract() gives with options.isovalue = isovalues[k], byte for byte, and (*stats)[k]
    // its counts. On Vulkan the field goes to the device once, not once an isovalue (its
    // slabs: once each); on the CPU the isovalues share the scratch buffers. One isovalue a
    // mesh: options.layer_levels must be empty (std::invalid_argument).
    void extract_batch(const ScalarField& field, std::span<const double> isovalues, const ExtractOptions& options, std::vector<Mesh>& out,
                       std::vector<ExtractStats>* stats = nullptr);

    // A list of fields pipelined: prefetch(f0), then for each k prefetch(f[k+1]) and
    // extract(f[k]), so that the upload of f[k+1] overlaps the passes over f[k]
    // (VulkanExtractor::prefetch). Each extraction is the same, byte for byte; a field's data
    // must stay valid and unchanged from its prefetch to its extraction. False where nothing is
    // started: on the CPU (which reads the field where it is) and where VulkanExtractor::prefetch
    // says.
    bool prefetch(const ScalarField& next);
    // VulkanExtractor::drop_prefetches: after it no prefetch reads a field's data any more
    // (for a list abandoned before its last extraction). Nothing to do on the CPU.
    void drop_prefetches();

    // Cell layers [first_cell, end_cell) of the grid `whole`, from the held layers, as
    // extract_slab (cpu/slabs.hpp) gives them, on the backend in use: an MPI rank's part of the
    // mesh (host/mpi/). Uniform increasing axes, one isovalue, table lookup.
    void extract_slab(const GridShape& whole, const HeldLayers& held, const ExtractOptions& options, int64_t first_cell, int64_t end_cell,
                      SlabMesh& out, ExtractStats* stats = nullptr);

    // The GPU pass times of the last extraction on the Vulkan backend; empty on the CPU.
    std::optional<VulkanPassTimes> last_pass_times() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace isohull
