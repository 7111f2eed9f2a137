#include <isohull/vulkan/slice_vulkan.hpp>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <isohull/support/environment.hpp>

#include "../slice/cut_cases.hpp"
#include "../slice/runs.hpp"
#include "passes.hpp"
#include "slabs.hpp"
#include "slice_passes.hpp"

namespace isohull {

namespace {

// cut_cases(d) in the 64-byte records shaders/slice.glsl reads.
std::vector<uint8_t> packed_cases(int d) {
    const std::vector<slice_detail::CutCase> cases = slice_detail::cut_cases(d);
    std::vector<uint8_t> out(cases.size() * gpu::kCaseBytes, 0);
    for (size_t m = 0; m < cases.size(); ++m) {
        const slice_detail::CutCase& c = cases[m];
        uint8_t* r = out.data() + m * gpu::kCaseBytes;
        r[0] = static_cast<uint8_t>(c.p);
        r[1] = static_cast<uint8_t>(c.q);
        r[2] = c.grouping_sign < 0;
        r[3] = static_cast<uint8_t>(c.num_pieces);
        for (int k = 0; k < 9; ++k) r[4 + 2 * k] = c.cell[k][0], r[5 + 2 * k] = c.cell[k][1];
        for (int p = 0; p < 6; ++p)
            for (int k = 0; k < kMaxGridDim - 1; ++k) r[22 + 5 * p + k] = c.pieces[p][k];
        for (int p = 0; p < 6; ++p) r[52 + p] = c.piece_sign[p] < 0;
    }
    return out;
}

uint64_t at_least(uint64_t bytes) { return std::max<uint64_t>(bytes, 16); }

// The smallest power of two at least 2 n: the crossing table at most half full.
uint64_t table_slots(uint64_t n) {
    uint64_t slots = 16;
    while (slots < 2 * n) slots *= 2;
    return slots;
}

// A scanned run's total: element ceil(count / 1024) of its first level.
uint64_t total_offset(uint64_t count) { return (count + 1023) / 1024 * 8; }

}  // namespace

struct VulkanSlicer::Impl {
    gpu::Context context;
    gpu::SliceKernels kernels;
    gpu::BufferPool buffers;
    bool staged;
    const Mesh* mesh = nullptr;
    std::optional<GridShape> grid;
    SliceWorkspace cpu_workspace;
    uint64_t cpu_slices = 0;
    // Out of device memory, for the mesh (then every slice) or for a slice's buffers: those
    // slices are made on the CPU, the same bytes, and counted here as well as in cpu_slices.
    bool mesh_on_device = false;
    uint64_t out_of_memory_slices = 0;
    double last_ms = 0;

    explicit Impl(const VulkanOptions& o)
        : context(gpu::ContextOptions{o.device, o.validation || env_flag("ISOHULL_VULKAN_VALIDATION"), o.timeout_seconds, o.rank_on_node}),
          kernels(checked(context)),
          buffers(context),
          staged(o.staging || !context.unified_memory()) {}

    static const gpu::Context& checked(const gpu::Context& c) {
        if (!c.int64_atomics()) throw std::runtime_error("Vulkan device " + c.device_name() + " lacks 64-bit buffer atomics, which slicing needs");
        return c;
    }

    uint64_t binding_limit() const { return context.properties().limits.maxStorageBufferRange; }

    void check_binding(uint64_t bytes, const char* what) const {
        if (bytes > binding_limit())
            throw std::runtime_error(std::string("slice too large for ") + context.device_name() + ": " + what + " take " + std::to_string(bytes) +
                                     " bytes, beyond one binding (" + std::to_string(binding_limit()) + ")");
    }

    // The host's copy of `bytes` into the named buffer, staged into `device` where needed.
    template <class Fill>
    void upload(gpu::BufferName host, gpu::BufferName device, uint64_t bytes, Fill fill) {
        gpu::Buffer& h = buffers.get(host, at_least(bytes));
        fill(h.data());
        if (!staged) return;
        gpu::Recorder rec(context, 1, 2);
        rec.copy(h, 0, buffers.get(device, at_least(bytes)), 0, at_least(bytes));
        rec.submit();
    }
    const gpu::Buffer& mesh_buffer(gpu::BufferName host, gpu::BufferName device) { return buffers.at(staged ? device : host); }

    void set_mesh(const Mesh& m, const std::optional<GridShape>& g) {
        mesh = nullptr;  // until the device's copy of this one is whole
        mesh_on_device = false;
        cpu_slices = out_of_memory_slices = 0;
        if (m.dim < 2 || m.dim > kMaxGridDim) throw std::invalid_argument("slicing takes meshes of dimension 2 to 6; this one is " + std::to_string(m.dim) + "D");
        slice_detail::check_slice(m, Hyperplane::axis(m.dim, 0, 0), g);
        if (m.num_vertices() >= std::numeric_limits<uint32_t>::max() || m.edge_of_vertex.size() != m.num_vertices())
            throw std::runtime_error("the Vulkan slicer takes meshes of fewer than 2^32 - 1 vertices, each with its edge");
        const uint64_t d = static_cast<uint64_t>(m.dim);
        for (size_t i = 0; i < m.simplices.size(); ++i)
            if (m.simplices[i] >= m.num_vertices()) throw std::invalid_argument("simplex " + std::to_string(i / d) + " names a missing vertex");
        check_binding(m.positions.size() * 4, "the mesh's positions");
        check_binding(m.edge_of_vertex.size() * 8, "the mesh's vertex edges");
        check_binding(m.simplices.size() * 4, "the mesh's simplices");
        try {
            upload_mesh(m);
            mesh_on_device = true;
        } catch (const gpu::OutOfDeviceMemory&) {
            // The buffers made so far stay in the pool, to be reused or replaced by later meshes.
        }
        mesh = &m;
        grid = g;
    }

    void upload_mesh(const Mesh& m) {
        using gpu::BufferName;
        upload(BufferName::mesh_positions, BufferName::mesh_positions_device, m.positions.size() * 4,
               [&](void* to) { std::memcpy(to, m.positions.data(), m.positions.size() * 4); });
        upload(BufferName::mesh_edge_of_vertex, BufferName::mesh_edge_of_vertex_device, m.edge_of_vertex.size() * 8,
               [&](void* to) { std::memcpy(to, m.edge_of_vertex.data(), m.edge_of_vertex.size() * 8); });
        upload(BufferName::mesh_simplices, BufferName::mesh_simplices_device, m.simplices.size() * 4, [&](void* to) {
            auto* ids = static_cast<uint32_t*>(to);
            for (size_t i = 0; i < m.simplices.size(); ++i) ids[i] = static_cast<uint32_t>(m.simplices[i]);
        });
        const std::vector<uint8_t> cases = packed_cases(m.dim);
        std::memcpy(buffers.get(BufferName::slice_cases, cases.size()).data(), cases.data(), cases.size());
    }

    const Mesh& current_mesh() const {
        if (!mesh) throw std::logic_error("VulkanSlicer: slice before set_mesh");
        return *mesh;
    }

    gpu::SliceParams params_for(const Hyperplane& h, uint64_t begin) const {
        const Mesh& m = *mesh;
        const int d = m.dim;
        gpu::SliceParams p;
        p.dim = static_cast<uint32_t>(d);
        p.axis = h.aligned_axis();
        p.want_sign = slice_detail::wanted_sign(h);
        p.has_grid = grid && p.axis >= 0;
        p.begin = begin;
        const uint64_t align = std::max<uint64_t>(context.properties().limits.minStorageBufferOffsetAlignment / 4, 1);  // in ids
        p.simplex_base = begin * static_cast<uint64_t>(d) / align * align;
        if (p.has_grid) {
            p.edge_limit = static_cast<uint64_t>(grid->num_vertices()) * static_cast<uint64_t>(d);
            for (int j = 0; j < d; ++j) p.size[j] = static_cast<uint64_t>(std::max<int64_t>(grid->size[j], 1));
        }
        for (int j = 0; j < d; ++j) p.normal[j] = h.normal[j];
        p.offset[0] = h.offset;
        const auto frame = slice_frame(h);
        for (int i = 0; i + 1 < d; ++i)
            for (int j = 0; j < d; ++j) p.frame[8 * i + j] = frame[i][j];
        return p;
    }

    // The slice of simplices [begin, end) on the GPU, or false where the CPU must make it.
    bool slice_run(const Hyperplane& h, uint64_t begin, uint64_t end, bool later_above, Mesh& out);
    bool slice_run_on_device(const Hyperplane& h, uint64_t begin, uint64_t end, bool later_above, Mesh& out);

    const gpu::Buffer& write_params(const gpu::SliceParams& p) {
        gpu::Buffer& b = buffers.get(gpu::BufferName::slice_params, std::max(sizeof(gpu::SliceParams), sizeof(gpu::GridParams)));
        std::memcpy(b.data(), &p, sizeof p);
        return b;
    }

    gpu::MeshBindings mesh_bindings(const gpu::SliceParams& p, uint64_t end) {
        using gpu::BufferName;
        const gpu::Buffer& simplices = mesh_buffer(BufferName::mesh_simplices, BufferName::mesh_simplices_device);
        const uint64_t first = p.simplex_base * 4, last = std::max(end * p.dim * 4, first + 4);
        return {mesh_buffer(BufferName::mesh_positions, BufferName::mesh_positions_device), gpu::BufferRef(simplices.handle(), first, last - first),
                buffers.at(BufferName::slice_cases)};
    }

    struct RunTotals {
        uint64_t crossings = 0, pieces = 0;
        uint32_t flags = 0;
    };
    RunTotals classify(const gpu::SliceParams& p, uint64_t n, uint64_t end);
    uint64_t generate(const gpu::SliceParams& p, uint64_t n, uint64_t end, const RunTotals& totals);
    const gpu::Buffer& record_weld(const gpu::SliceTarget& t, const gpu::MeshBindings& mesh_b, uint64_t n, uint64_t c, uint64_t slots);
    void record_outputs(const gpu::SliceTarget& t, const gpu::MeshBindings& mesh_b, uint64_t n, const RunTotals& totals, const gpu::Buffer& vertex_sums);
    void copy_outputs(gpu::Recorder& rec, uint64_t d, const RunTotals& totals);
    static std::array<gpu::BufferName, 3> output_names(bool device);
    static std::array<uint64_t, 3> output_bytes(uint64_t d, const RunTotals& totals);
    void read_slice(uint64_t vertices, uint64_t pieces, Mesh& out);
};

// classify_simplices and both scans, submitted: the run's totals and flags.
VulkanSlicer::Impl::RunTotals VulkanSlicer::Impl::classify(const gpu::SliceParams& p, uint64_t n, uint64_t end) {
    using gpu::BufferName;
    const gpu::Buffer& params = write_params(p);
    gpu::Recorder rec(context, 32, 4);
    const gpu::SliceTarget t{rec, kernels, params, buffers};
    const gpu::Buffer& crossings = buffers.get(BufferName::crossing_counts, n * 4);
    const gpu::Buffer& pieces = buffers.get(BufferName::piece_counts, n * 4);
    const gpu::Buffer& flags = buffers.get(BufferName::slice_flags, 16);
    rec.fill(flags, 0, 16, 0);
    rec.timestamp();
    gpu::ClassifySimplices{.mesh = mesh_bindings(p, end),
                           .edge_of_vertex = mesh_buffer(BufferName::mesh_edge_of_vertex, BufferName::mesh_edge_of_vertex_device),
                           .crossing_counts = crossings,
                           .piece_counts = pieces,
                           .flags = flags,
                           .simplices = n}
        .record(t);
    const gpu::Buffer& crossing_sums = gpu::Scan{crossings, n, BufferName::crossing_scan}.record(rec, kernels.scan, params, buffers);
    const gpu::Buffer& piece_sums = gpu::Scan{pieces, n, BufferName::piece_scan}.record(rec, kernels.scan, params, buffers);
    rec.timestamp();
    const gpu::Buffer& totals = buffers.get(BufferName::slice_totals, 32);
    rec.copy(crossing_sums, total_offset(n), totals, 0, 8);
    rec.copy(piece_sums, total_offset(n), totals, 8, 8);
    rec.copy(flags, 0, totals, 16, 4);
    const std::vector<double> ms = rec.submit();
    last_ms += std::accumulate(ms.begin(), ms.end(), 0.0);
    const auto* v = totals.as<uint64_t>();
    return {v[0], v[1], static_cast<uint32_t>(v[2])};
}

// weld_crossings, mark_vertices and their scan, write_pieces and place_slice_vertices, submitted
// (the slice's vertices sized by the crossings, which they are at most): the vertex count.
uint64_t VulkanSlicer::Impl::generate(const gpu::SliceParams& params_in, uint64_t n, uint64_t end, const RunTotals& totals) {
    const uint64_t c = totals.crossings;
    gpu::SliceParams p = params_in;
    const uint64_t slots = table_slots(c);
    p.table_mask = slots - 1;
    check_binding(slots * 8, "the crossing table's keys");
    check_binding(c * (p.dim - 1) * 4, "the slice's positions");
    const gpu::Buffer& params = write_params(p);
    gpu::Recorder rec(context, 32, 4);
    const gpu::SliceTarget t{rec, kernels, params, buffers};
    const gpu::MeshBindings mesh_b = mesh_bindings(p, end);
    rec.timestamp();
    const gpu::Buffer& vertex_sums = record_weld(t, mesh_b, n, c, slots);
    record_outputs(t, mesh_b, n, totals, vertex_sums);
    rec.timestamp();
    rec.copy(vertex_sums, total_offset(c), buffers.at(gpu::BufferName::slice_totals), 24, 8);
    if (staged) copy_outputs(rec, p.dim, totals);
    const std::vector<double> ms = rec.submit();
    last_ms += std::accumulate(ms.begin(), ms.end(), 0.0);
    return buffers.at(gpu::BufferName::slice_totals).as<uint64_t>()[3];
}

// The crossing table filled and each crossing's vertex id: returns the scanned first-crossing flags.
const gpu::Buffer& VulkanSlicer::Impl::record_weld(const gpu::SliceTarget& t, const gpu::MeshBindings& mesh_b, uint64_t n, uint64_t c, uint64_t slots) {
    using gpu::BufferName;
    const gpu::Buffer &keys = buffers.get(BufferName::crossing_keys, slots * 8), &first = buffers.get(BufferName::crossing_first, slots * 4);
    const gpu::Buffer& slot_of = buffers.get(BufferName::crossing_slot, c * 4);
    const gpu::Buffer& fresh = buffers.get(BufferName::new_vertices, c * 4);
    t.recorder.fill(keys, 0, slots * 8, 0xffffffffu);
    t.recorder.fill(first, 0, slots * 4, 0xffffffffu);
    gpu::WeldCrossings{mesh_b, buffers.at(BufferName::crossing_counts), buffers.at(BufferName::crossing_scan), keys, first, slot_of, n}.record(t);
    gpu::MarkVertices{first, slot_of, fresh, c}.record(t);
    return gpu::Scan{fresh, c, BufferName::new_vertex_scan}.record(t.recorder, kernels.scan, t.params, buffers);
}

// The outputs' names: host buffers where the device writes them itself, device ones to stage.
std::array<gpu::BufferName, 3> VulkanSlicer::Impl::output_names(bool device) {
    using gpu::BufferName;
    if (device) return {BufferName::slice_positions_device, BufferName::slice_edge_of_vertex_device, BufferName::slice_pieces_device};
    return {BufferName::slice_positions, BufferName::slice_edge_of_vertex, BufferName::slice_pieces};
}

std::array<uint64_t, 3> VulkanSlicer::Impl::output_bytes(uint64_t d, const RunTotals& totals) {
    return {at_least(totals.crossings * (d - 1) * 4), at_least(totals.crossings * 8), at_least(totals.pieces * (d - 1) * 4)};
}

void VulkanSlicer::Impl::record_outputs(const gpu::SliceTarget& t, const gpu::MeshBindings& mesh_b, uint64_t n, const RunTotals& totals,
                                        const gpu::Buffer& vertex_sums) {
    using gpu::BufferName;
    const auto names = output_names(staged);
    const auto bytes = output_bytes(t.params.as<gpu::SliceParams>()->dim, totals);
    const gpu::Buffer &positions = buffers.get(names[0], bytes[0]), &edges = buffers.get(names[1], bytes[1]), &pieces = buffers.get(names[2], bytes[2]);
    const gpu::Buffer &first = buffers.at(BufferName::crossing_first), &slot_of = buffers.at(BufferName::crossing_slot);
    const gpu::Buffer& fresh = buffers.at(BufferName::new_vertices);
    gpu::WritePieces{mesh_b, buffers.at(BufferName::crossing_counts), buffers.at(BufferName::crossing_scan), buffers.at(BufferName::piece_counts),
                     buffers.at(BufferName::piece_scan), first, slot_of, fresh, vertex_sums, pieces, n}
        .record(t);
    gpu::PlaceSliceVertices{mesh_b, mesh_buffer(BufferName::mesh_edge_of_vertex, BufferName::mesh_edge_of_vertex_device), buffers.at(BufferName::crossing_keys),
                            first, slot_of, fresh, vertex_sums, positions, edges, totals.crossings}
        .record(t);
}

void VulkanSlicer::Impl::copy_outputs(gpu::Recorder& rec, uint64_t d, const RunTotals& totals) {
    const auto from = output_names(true), to = output_names(false);
    const auto bytes = output_bytes(d, totals);
    for (int k = 0; k < 3; ++k) rec.copy(buffers.at(from[k]), 0, buffers.get(to[k], bytes[k]), 0, bytes[k]);
}

void VulkanSlicer::Impl::read_slice(uint64_t vertices, uint64_t pieces, Mesh& out) {
    using gpu::BufferName;
    const uint64_t n = static_cast<uint64_t>(out.dim);
    out.positions.assign(buffers.at(BufferName::slice_positions).as<float>(), buffers.at(BufferName::slice_positions).as<float>() + vertices * n);
    out.edge_of_vertex.assign(buffers.at(BufferName::slice_edge_of_vertex).as<uint64_t>(),
                              buffers.at(BufferName::slice_edge_of_vertex).as<uint64_t>() + vertices);
    const uint32_t* ids = buffers.at(BufferName::slice_pieces).as<uint32_t>();
    out.simplices.assign(ids, ids + pieces * n);
}

bool VulkanSlicer::Impl::slice_run(const Hyperplane& h, uint64_t begin, uint64_t end, bool later_above, Mesh& out) {
    if (!mesh_on_device) {
        ++out_of_memory_slices;
        return false;
    }
    try {
        return slice_run_on_device(h, begin, end, later_above, out);
    } catch (const gpu::OutOfDeviceMemory&) {
        ++out_of_memory_slices;  // this slice's buffers did not fit; the pool keeps what it made
        return false;
    }
}

bool VulkanSlicer::Impl::slice_run_on_device(const Hyperplane& h, uint64_t begin, uint64_t end, bool later_above, Mesh& out) {
    out.dim = mesh->dim - 1;
    out.positions.clear();
    out.simplices.clear();
    out.edge_of_vertex.clear();
    last_ms = 0;
    const uint64_t n = end - begin;
    if (n == 0) return true;
    check_binding(n * 4, "the run's simplex counts");
    gpu::SliceParams p = params_for(h, begin);
    RunTotals totals = classify(p, n, end);
    if (totals.flags & 4u) return false;  // a vertex on the plane off a grid layer: the CPU welds it
    if (slice_detail::slice_again_from_below(totals.flags & 1u, totals.flags & 2u, later_above)) {
        p.on_above = 1;
        totals = classify(p, n, end);
    }
    if (totals.crossings == 0) return true;
    if (totals.crossings >= std::numeric_limits<uint32_t>::max()) throw std::runtime_error("slice too large for 32-bit crossing ids on the Vulkan backend");
    const uint64_t vertices = generate(p, n, end, totals);
    if (auto messages = context.take_validation_messages(); !messages.empty()) throw std::runtime_error("Vulkan validation: " + messages.front());
    read_slice(vertices, totals.pieces, out);
    return true;
}

VulkanSlicer::VulkanSlicer(const VulkanOptions& options) : impl_(std::make_unique<Impl>(options)) {}
VulkanSlicer::~VulkanSlicer() = default;
const std::string& VulkanSlicer::device_name() const { return impl_->context.device_name(); }
bool VulkanSlicer::software_device() const { return impl_->context.software(); }
uint64_t VulkanSlicer::cpu_slices() const { return impl_->cpu_slices; }
uint64_t VulkanSlicer::out_of_memory_slices() const { return impl_->out_of_memory_slices; }
double VulkanSlicer::last_gpu_ms() const { return impl_->last_ms; }

void VulkanSlicer::set_mesh(const Mesh& mesh, const std::optional<GridShape>& grid) { impl_->set_mesh(mesh, grid); }

void VulkanSlicer::slice(const Hyperplane& h, Mesh& out) {
    const Mesh& m = impl_->current_mesh();
    check_hyperplane(h);
    slice_detail::check_slice(m, h, impl_->grid);
    if (impl_->slice_run(h, 0, m.num_simplices(), false, out)) return;
    ++impl_->cpu_slices;
    slice_mesh(m, h, {.grid = impl_->grid}, out, impl_->cpu_workspace);
}

void VulkanSlicer::slice_time(std::span<const uint64_t> offsets, double t, Mesh& out) {
    const Mesh& m = impl_->current_mesh();
    if (!impl_->grid) throw std::invalid_argument("slice_time needs the mesh's grid (VulkanSlicer::set_mesh)");
    const slice_detail::TimeRun run = slice_detail::time_run(m, *impl_->grid, offsets, t);
    slice_detail::check_slice(m, run.plane, impl_->grid);
    if (impl_->slice_run(run.plane, run.begin, run.empty ? run.begin : run.end, run.later_above, out)) return;
    ++impl_->cpu_slices;
    isohull::slice_time(m, *impl_->grid, offsets, t, out, impl_->cpu_workspace);
}

}  // namespace isohull
