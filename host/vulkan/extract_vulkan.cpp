#include <isohull/vulkan/extract_vulkan.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <isohull/core/axis_coordinates.hpp>
#include <isohull/core/slabs.hpp>
#include <isohull/support/environment.hpp>

#include "engine.hpp"

namespace isohull {

namespace {

// `count` values of type From (the shaders' 32-bit indices) appended to a mesh array.
template <class From, class Vector>
void append(Vector& to, const gpu::Buffer& from, uint64_t count) {
    const size_t at = to.size();
    to.resize(at + count);
    std::copy_n(from.as<From>(), count, to.data() + at);
}

}  // namespace

struct VulkanExtractor::Impl {
    gpu::Engine engine;
    explicit Impl(const VulkanOptions& o)
        : engine(gpu::ContextOptions{o.device, o.validation || env_flag("ISOHULL_VULKAN_VALIDATION"), o.timeout_seconds, o.rank_on_node}, o.max_binding_bytes,
                 o.staging) {}

    // Generation for the slab of `totals`, submitted; its outputs appended to the mesh.
    void generate(const gpu::SlabTotals& totals, Mesh& mesh, VulkanPassTimes& times) {
        gpu::Recorder rec(engine.context(), 8, 4);
        engine.record_generation_for_host(rec, totals);
        const std::vector<double> ms = rec.submit();  // compact, generate
        times.compact += ms.size() > 0 ? ms[0] : 0;
        times.generate += ms.size() > 1 ? ms[1] : 0;
        append_generated(totals, mesh);
    }

    // The pool's host buffers, as a generation for `totals` left them, appended to the mesh.
    void append_generated(const gpu::SlabTotals& totals, Mesh& mesh) {
        engine.throw_validation_messages();
        gpu::BufferPool& b = engine.buffers();
        const uint64_t d = static_cast<uint64_t>(totals.dim);
        append<float>(mesh.positions, b.at(gpu::BufferName::positions), totals.vertices * d);
        append<uint64_t>(mesh.edge_of_vertex, b.at(gpu::BufferName::edge_of_vertex), totals.vertices);
        append<uint32_t>(mesh.simplices, b.at(gpu::BufferName::simplices), totals.simplices * d);
    }

    // Out of device memory: `run` again in slabs half as large, down to the thinnest slab, then
    // the last failure's message and what was tried.
    template <class Run>
    void retrying_smaller_slabs(const ScalarField& f, Run run) {
        for (;;) {
            try {
                return run();
            } catch (const gpu::OutOfDeviceMemory& e) {
                if (!engine.shrink_slabs(f))
                    throw std::runtime_error(std::string(e.what()) + ", even in slabs of " + std::to_string(engine.slab_binding_bytes()) +
                                             " bytes a binding; --backend cpu gives the same output");
            }
        }
    }

    void extract(const ScalarField& f, const ExtractOptions& options, Mesh& mesh, ExtractStats* stats, VulkanPassTimes* times) {
        Mesh* const meshes[1] = {&mesh};
        extract_batch(f, std::span(&options.isovalue, 1), options, meshes, stats ? std::span(stats, 1) : std::span<ExtractStats>{}, times);
    }

    void extract_batch(const ScalarField& f, std::span<const double> isovalues, const ExtractOptions& options, std::span<Mesh* const> meshes,
                       std::span<ExtractStats> stats, VulkanPassTimes* times) {
        // The shaders label against one isovalue; Extractor gives them a layered field's signs.
        if (!options.layer_levels.empty()) throw std::invalid_argument("VulkanExtractor takes one isovalue, not layer levels: use Extractor");
        retrying_smaller_slabs(f, [&] { extract_in_slabs(f, isovalues, options, meshes, stats, times); });
    }

    void extract_slab(const GridShape& whole, const HeldLayers& held, const ExtractOptions& options, int64_t first_cell, int64_t end_cell,
                      SlabMesh& out, ExtractStats* stats) {
        if (!options.layer_levels.empty() || needs_world_finish(whole, options))
            throw std::invalid_argument("slabs are extracted by table lookup, with one isovalue, on uniform increasing axes");
        check_grid_shape(whole);
        const SlabReach reach = slab_reach(whole, first_cell, end_cell);
        if (first_cell < end_cell) layer_field(whole, held, reach.first, reach.last);  // throws unless they are held
        // The whole grid, its data from the held layers on (copy_slab_values reads the slabs' alone).
        ScalarField f = held.samples;
        f.shape = whole;
        retrying_smaller_slabs(f, [&] { extract_rank_slab(f, held.first, options, first_cell, end_cell, out, stats); });
    }

    // Cell layers [first_cell, end_cell) in the engine's slabs (as many as its bindings take),
    // their vertex ids counting from the first owned vertex; the last slab also places the next
    // slab's first vertices, the positions its top cells name (SlabMesh::shared_positions).
    void extract_rank_slab(const ScalarField& f, int64_t data_first_layer, const ExtractOptions& options, int64_t first_cell, int64_t end_cell,
                           SlabMesh& out, ExtractStats* stats) {
        const GridShape& whole = f.shape;
        const int d = whole.dim;
        const gpu::SlabPlan plan = engine.plan(f, false);
        Mesh& mesh = out.mesh;
        mesh.dim = d;
        mesh.positions.clear(), mesh.edge_of_vertex.clear(), mesh.simplices.clear();
        out.owned_vertices = 0;
        out.shared_positions.clear();
        // The slab at the top of the grid owns the top vertex layer, which has no cells.
        const int64_t owned_end = end_cell == whole.size[d - 1] - 1 ? whole.size[d - 1] : end_cell;
        uint64_t owned = 0, active = 0;
        VulkanPassTimes sum;
        for (int64_t z0 = first_cell; z0 < owned_end && first_cell < end_cell; z0 += plan.owned_per_slab) {
            const gpu::Slab slab = plan.slab(whole, z0, owned_end);
            gpu::SlabTotals totals = engine.classify(f, options, plan, slab, owned, sum, data_first_layer);
            const uint64_t own = totals.vertices;
            const bool last = slab.owned_end == owned_end;
            if (last) totals.vertices = totals.counted;
            generate(totals, mesh, sum);
            owned += own;
            active += totals.active;
        }
        out.owned_vertices = owned;
        uint64_t named_end = owned;  // past the last of the next slab's vertices named
        for (const uint64_t v : mesh.simplices) named_end = std::max<uint64_t>(named_end, v + 1);
        const auto dd = static_cast<size_t>(d);
        out.shared_positions.assign(mesh.positions.begin() + static_cast<int64_t>(owned * dd), mesh.positions.begin() + static_cast<int64_t>(named_end * dd));
        mesh.positions.resize(owned * dd);
        mesh.edge_of_vertex.resize(owned);
        if (stats) *stats = {.cells = (end_cell - first_cell) * (whole.num_cells() / std::max<int64_t>(whole.size[d - 1] - 1, 1)),
                             .active_cells = static_cast<int64_t>(active)};
    }

    // Slab by slab, each slab's field uploaded once for all the isovalues: mesh k, of
    // isovalues[k], grows by its part of every slab in turn.
    void extract_in_slabs(const ScalarField& f, std::span<const double> isovalues, const ExtractOptions& options, std::span<Mesh* const> meshes,
                          std::span<ExtractStats> stats, VulkanPassTimes* times) {
        const gpu::SlabPlan plan = engine.plan(f);
        VulkanPassTimes sum;
        const uint64_t submitted = engine.context().submissions();
        const bool prefetched = plan.slabs == 1 && engine.take_prefetch(f, sum);
        const size_t n = isovalues.size();
        for (Mesh* mesh : meshes) {
            mesh->dim = f.shape.dim;
            mesh->positions.clear();
            mesh->edge_of_vertex.clear();
            mesh->simplices.clear();
        }
        std::vector<uint64_t> vertex_base(n), active(n);
        ExtractOptions o = options;
        for (int64_t z0 = 0; z0 < plan.layers; z0 += plan.owned_per_slab) {
            const gpu::Slab slab = plan.slab(f.shape, z0);
            // Up to 4D each isovalue's generation shares a submission with the next one's
            // classification; 5D and 6D classify in two, around the host's table lookup.
            const bool share = f.shape.dim <= CellTable::kMaxFullDim;
            std::optional<gpu::SlabTotals> last;  // classified, not yet generated: isovalue k - 1's
            for (size_t k = 0; k < n; ++k) {
                o.isovalue = isovalues[k];
                const bool resident = prefetched || k > 0;
                if (last && !share) generate(*last, *meshes[k - 1], sum), last.reset();
                const gpu::SlabTotals totals = engine.classify(f, o, plan, slab, vertex_base[k], sum, 0, resident, last ? &*last : nullptr);
                if (last) append_generated(*last, *meshes[k - 1]);
                last = totals;
                vertex_base[k] += totals.vertices;
                active[k] += totals.active;
            }
            if (last) generate(*last, *meshes[n - 1], sum);
            ++sum.slabs;
        }
        const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        for (size_t k = 0; k < n; ++k) {
            o.isovalue = isovalues[k];
            finish_in_world(f, o, *meshes[k], threads);
            if (k < stats.size()) stats[k] = {.cells = f.shape.num_cells(), .active_cells = static_cast<int64_t>(active[k])};
        }
        sum.submissions = static_cast<int>(engine.context().submissions() - submitted);
        if (times) *times = sum;
    }
};

namespace {

// A hardware Vulkan driver on Linux talks to its GPU through one of these device nodes. Without
// any, there is no device to find, and asking the loader would only load the software drivers
// (lavapipe brings LLVM: tens of milliseconds of a one-shot run).
bool gpu_device_node_present() {
    std::error_code ec;
    for (const char* node : {"/dev/nvidia0", "/dev/nvidiactl", "/dev/dxg", "/dev/kgsl-3d0", "/dev/mali0"})
        if (std::filesystem::exists(node, ec)) return true;
    for (const auto& entry : std::filesystem::directory_iterator("/dev/dri", ec))
        if (entry.path().filename().string().rfind("renderD", 0) == 0) return true;
    return false;
}

}  // namespace

bool vulkan_hardware_device_present() {
    if (!gpu_device_node_present()) return false;
    try {
        for (const auto& d : gpu::list_devices())
            if (d.type != vk::PhysicalDeviceType::eCpu) return true;
    } catch (const std::exception&) {
    }
    return false;
}

VulkanExtractor::VulkanExtractor(const VulkanOptions& options) : impl_(std::make_unique<Impl>(options)) {}
VulkanExtractor::~VulkanExtractor() = default;
const std::string& VulkanExtractor::device_name() const { return impl_->engine.context().device_name(); }
bool VulkanExtractor::software_device() const { return impl_->engine.context().software(); }

void VulkanExtractor::extract(const ScalarField& field, const ExtractOptions& options, Mesh& out, ExtractStats* stats, VulkanPassTimes* times) {
    impl_->extract(field, options, out, stats, times);
}

void VulkanExtractor::extract_batch(const ScalarField& field, std::span<const double> isovalues, const ExtractOptions& options, std::vector<Mesh>& out,
                                    std::vector<ExtractStats>* stats, VulkanPassTimes* times) {
    out.resize(isovalues.size());
    std::vector<Mesh*> meshes;
    for (Mesh& m : out) meshes.push_back(&m);
    if (stats) stats->assign(isovalues.size(), ExtractStats{});
    impl_->extract_batch(field, isovalues, options, meshes, stats ? std::span(*stats) : std::span<ExtractStats>{}, times);
}

bool VulkanExtractor::prefetch(const ScalarField& next) { return impl_->engine.prefetch(next); }

void VulkanExtractor::drop_prefetches() { impl_->engine.drop_prefetches(); }

void VulkanExtractor::extract_slab(const GridShape& whole, const HeldLayers& held, const ExtractOptions& options, int64_t first_cell, int64_t end_cell,
                                   SlabMesh& out, ExtractStats* stats) {
    impl_->extract_slab(whole, held, options, first_cell, end_cell, out, stats);
}

}  // namespace isohull
