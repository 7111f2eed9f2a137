#include <isohull/vulkan/extract_vulkan.hpp>

#include <isohull/vulkan/embed.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include "context.hpp"
#include <isohull/core/cell_table.hpp>
#include <isohull/core/threshold.hpp>
#include <isohull/tables/polytope.hpp>
#include <isohull/tables/table.hpp>

// SPIR-V of shaders/*.comp, compiled at build time (one module per scalar type where the
// shader reads the field).
#include "spirv/count_edges_and_simplices.h"
#include "spirv/busy_rows.h"
#include "spirv/count_edges_and_simplices_busy.h"
#include "spirv/count_edges_and_simplices_lazy.h"
#include "spirv/count_edges_and_simplices_lazy_busy.h"
#include "spirv/compact_rows.h"
#include "spirv/summarize_rows.h"
#include "spirv/compact_cells.h"
#include "spirv/lookup_cells.h"
#include "spirv/write_simplices.h"
#include "spirv/scan_add64.h"
#include "spirv/scan_local32.h"
#include "spirv/scan_local32_packed.h"
#include "spirv/scan_local64.h"
#include "spirv/classify_vertices_0.h"
#include "spirv/classify_vertices_1.h"
#include "spirv/classify_vertices_2.h"
#include "spirv/classify_vertices_3.h"
#include "spirv/classify_vertices_4.h"
#include "spirv/classify_vertices_5.h"
#include "spirv/classify_vertices_6.h"
#include "spirv/classify_vertices_7.h"
#include "spirv/place_vertices_0.h"
#include "spirv/place_vertices_1.h"
#include "spirv/place_vertices_2.h"
#include "spirv/place_vertices_3.h"
#include "spirv/place_vertices_4.h"
#include "spirv/place_vertices_5.h"
#include "spirv/place_vertices_6.h"
#include "spirv/place_vertices_7.h"

namespace isohull {

namespace {

using gpu::Buffer;
using gpu::Kernel;

// shaders/common.glsl's uniform block Grid, std140.
struct alignas(16) GridParams {
    uint32_t dim;
    uint32_t pad;
    int64_t int_threshold;
    float float_threshold;
    float iso;
    double double_iso;
    uint32_t size[8];
    float origin[8];
    float spacing[8];
    uint32_t vstride[8];
    uint32_t cstride[8];
    uint32_t corner_offset[64];
    uint64_t vertex_base;   // the slab's first vertex id
    uint64_t linear_base;   // the slab's first grid vertex, as a linear index of the whole grid
    uint32_t z_offset;      // the slab's first layer on the slowest axis
    uint32_t owned_begin, owned_end;  // the layers whose vertices and cells the slab emits
    uint32_t counted_end;   // vertices in layers [owned_begin, counted_end) are counted
};
static_assert(offsetof(GridParams, size) == 32 && offsetof(GridParams, origin) == 64 && offsetof(GridParams, spacing) == 96 &&
              offsetof(GridParams, vstride) == 128 && offsetof(GridParams, cstride) == 160 && offsetof(GridParams, corner_offset) == 192 &&
              offsetof(GridParams, vertex_base) == 448 && sizeof(GridParams) == 480);

// shaders/write_simplices.comp's CubeEdge.
struct CubeEdge {
    int64_t offset;
    uint32_t below;
    uint32_t pad;
};

template <size_t N>
std::span<const uint32_t> code(const uint32_t (&words)[N]) {
    return {words, N};
}

bool env_flag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::string(v) != "0";
}

}  // namespace

struct VulkanExtractor::Impl {
    gpu::Context context;
    // Row kernels by rows per workgroup (1, 2, 4, 8: rows of 256 down to 32).
    std::vector<Kernel> count_edges_and_simplices, count_edges_and_simplices_lazy, count_edges_and_simplices_busy, count_edges_and_simplices_lazy_busy;
    Kernel summarize_rows, busy_rows_kernel, compact_rows, compact_cells, write_simplices, lookup_cells, scan_add64, scan_local32, scan_local32_packed,
        scan_local64;
    std::vector<Kernel> classify_vertices, place_vertices;  // by ScalarType

    // Buffers reused between calls, grown when too small.
    enum Slot { uniforms, field, signs, flags, masks, vertex_local, cell_codes, cell_local, active_cells, edges,
                table_offsets, table_edges, positions, edge_of_vertex, simplices, cell_codes64, cases, readback, cell_codes64_host,
                field_device, positions_device, edge_of_vertex_device, simplices_device, row_states, busy_flags, busy_local, busy_rows,
                readback_rows, kSlots };
    // Scratch arrays only the passes touch live in device memory; the rest is the host's.
    static gpu::Memory memory_of(Slot s) {
        switch (s) {
            case signs: case flags: case masks: case vertex_local: case cell_codes: case cell_local: case active_cells: case cell_codes64:
            case field_device: case positions_device: case edge_of_vertex_device: case simplices_device:
            case row_states: case busy_flags: case busy_local: case busy_rows:
                return gpu::Memory::device;
            default: return gpu::Memory::host;
        }
    }
    std::vector<std::optional<Buffer>> buffers = std::vector<std::optional<Buffer>>(kSlots);
    // Scan levels, per scanned array (vertex counts, packed cell values).
    std::vector<std::optional<Buffer>> levels[3];  // and the busy rows' flags
    int table_dim = 0;  // the full table in table_offsets / table_edges (0: a compact one)
    bool table_pure = false;
    std::map<std::pair<int, bool>, std::unique_ptr<CellTable>> cell_tables;  // lazy entries (5D, 6D) kept between calls
    const CellTable& cell_table(int dim, bool pure) {
        auto& t = cell_tables[{dim, pure}];
        if (!t) t = std::make_unique<CellTable>(dim, pure);
        return *t;
    }

    explicit Impl(const VulkanOptions& o) : Impl(gpu::ContextOptions{o.device, o.validation || env_flag("ISOHULL_VULKAN_VALIDATION")}, o.max_binding_bytes) {
        staged = staged || o.staging;
    }
    explicit Impl(const VulkanDeviceHandles& h)
        : Impl(gpu::Context::Borrowed{h.instance, h.physical_device, h.device, h.queue_family, h.queue}, 0) {}
    template <class ContextArgument>
    Impl(const ContextArgument& c, uint64_t max_binding)
        : context(c),
          summarize_rows(context, code(spirv_summarize_rows), 2),
          busy_rows_kernel(context, code(spirv_busy_rows), 3),
          compact_rows(context, code(spirv_compact_rows), 4),
          compact_cells(context, code(spirv_compact_cells), 5),
          write_simplices(context, code(spirv_write_simplices), 11),
          lookup_cells(context, code(spirv_lookup_cells), 5),
          scan_add64(context, code(spirv_scan_add64), 2),
          scan_local32(context, code(spirv_scan_local32), 2),
          scan_local32_packed(context, code(spirv_scan_local32_packed), 2),
          scan_local64(context, code(spirv_scan_local64), 2),
          max_binding_bytes(max_binding),
          staged(!context.unified_memory()) {
        const std::span<const uint32_t> cv[] = {code(spirv_classify_vertices_0), code(spirv_classify_vertices_1), code(spirv_classify_vertices_2),
                                                code(spirv_classify_vertices_3), code(spirv_classify_vertices_4), code(spirv_classify_vertices_5),
                                                code(spirv_classify_vertices_6), code(spirv_classify_vertices_7)};
        const std::span<const uint32_t> gv[] = {code(spirv_place_vertices_0), code(spirv_place_vertices_1), code(spirv_place_vertices_2),
                                                code(spirv_place_vertices_3), code(spirv_place_vertices_4), code(spirv_place_vertices_5),
                                                code(spirv_place_vertices_6), code(spirv_place_vertices_7)};
        for (const auto& c : cv) classify_vertices.emplace_back(context, c, 3);
        for (uint32_t per : {1u, 2u, 4u, 8u}) {
            count_edges_and_simplices.emplace_back(context, code(spirv_count_edges_and_simplices), 7, per);
            count_edges_and_simplices_lazy.emplace_back(context, code(spirv_count_edges_and_simplices_lazy), 5, per);
            count_edges_and_simplices_busy.emplace_back(context, code(spirv_count_edges_and_simplices_busy), 8, per);
            count_edges_and_simplices_lazy_busy.emplace_back(context, code(spirv_count_edges_and_simplices_lazy_busy), 6, per);
        }
        for (const auto& c : gv) place_vertices.emplace_back(context, c, 6);
    }

    uint64_t max_binding_bytes = 0;  // VulkanOptions::max_binding_bytes
    // Staged: the field is copied into device memory before the passes and the outputs out of
    // it after them (without unified memory, or when asked for: VulkanOptions::staging).
    bool staged = false;
    Buffer* field_for_passes = nullptr;
    uint64_t binding_limit() const {
        const uint64_t device = context.properties().limits.maxStorageBufferRange;
        return max_binding_bytes ? std::min(device, max_binding_bytes) : device;
    }

    Buffer& buffer(std::optional<Buffer>& slot, uint64_t bytes, gpu::Memory memory = gpu::Memory::host) {
        const uint64_t limit = context.properties().limits.maxStorageBufferRange;
        if (bytes > limit)
            throw std::runtime_error("grid too large for one pass on " + context.device_name() + ": a buffer of " + std::to_string(bytes) +
                                     " bytes exceeds the binding limit (" + std::to_string(limit) + ") even in slabs");
        if (!slot || slot->size() < bytes) {
            slot.reset();
            slot.emplace(context, bytes, memory);
        }
        return *slot;
    }
    Buffer& buffer(Slot s, uint64_t bytes) { return buffer(buffers[s], bytes, memory_of(s)); }

    // The row kernel variant for rows of n vertices: the narrowest of 256, 128, 64, 32 lanes
    // that holds a row, the other lanes taking the next rows.
    static size_t row_shape(int64_t n) { return n > 128 ? 0 : n > 64 ? 1 : n > 32 ? 2 : 3; }

    // Records the scan of n 32-bit values in `values` (in place, exclusive within blocks of
    // 1024) and returns the first level of block sums: a value's prefix sum is its local one
    // plus sums[index / 1024], and sums[ceil(n / 1024)] is the total.
    Buffer& record_scan(gpu::Recorder& rec, const Buffer& grid, Buffer& values, uint64_t n, int which, bool packed = false) {
        auto& lv = levels[which];
        std::vector<uint64_t> counts;  // elements per level, each with one extra for the total
        for (uint64_t m = n; counts.empty() || m > 1024;) {
            m = (m + 1023) / 1024 + 1;
            counts.push_back(m);
        }
        counts.push_back(1);
        if (lv.size() < counts.size()) lv.resize(counts.size());
        std::vector<Buffer*> level;
        for (size_t k = 0; k < counts.size(); ++k) {
            level.push_back(&buffer(lv[k], counts[k] * 8, gpu::Memory::device));
            if (counts[k] > 1) rec.fill(*level.back(), (counts[k] - 1) * 8, 8, 0);  // the extra element's count
        }
        const gpu::BufferRef up[] = {&values, level[0]};
        rec.dispatch(packed ? scan_local32_packed : scan_local32, grid, up, n, 1024);
        for (size_t k = 0; k + 1 < counts.size(); ++k) {
            const gpu::BufferRef b[] = {level[k], level[k + 1]};
            rec.dispatch(scan_local64, grid, b, counts[k], 1024);
        }
        for (size_t k = counts.size() - 1; k-- > 1;) {
            const gpu::BufferRef b[] = {level[k - 1], level[k]};
            rec.dispatch(scan_add64, grid, b, counts[k - 1]);
        }
        return *level[0];
    }

    void ensure_table(int dim, bool pure) {
        if (table_dim == dim && table_pure == pure) return;
        const tables::Table& t = *cell_table(dim, pure).full();
        const auto offsets = t.offsets();
        Buffer& o = buffer(table_offsets, offsets.size_bytes());
        std::memcpy(o.data(), offsets.data(), offsets.size_bytes());
        const size_t index_bytes = t.num_simplices() * static_cast<size_t>(dim) * t.header().index_bytes;
        Buffer& e = buffer(table_edges, index_bytes);
        std::memcpy(e.data(), t.index_data(), index_bytes);
        table_dim = dim;
        table_pure = pure;
    }

    // 5D and 6D: the distinct cases of the grid's cells (read back from cell_code64), their
    // lazy entries as a compact table (sorted case list, offsets, edge indices) on the device.
    // Returns the number of cases.
    uint64_t upload_compact_table(int dim, bool pure, uint64_t cells) {
        const CellTable& table = cell_table(dim, pure);
        const uint64_t* codes = buffers[cell_codes64_host]->as<uint64_t>();
        std::vector<uint64_t> distinct(codes, codes + cells);
        std::sort(distinct.begin(), distinct.end());
        distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
        if (!distinct.empty() && distinct.front() == 0) distinct.erase(distinct.begin());
        std::vector<uint32_t> offsets{0, 0};  // entry 0: the empty one, for case 0 (see lookup_cells)
        std::vector<uint8_t> edge_indices;
        for (uint64_t c : distinct) {
            const tables::Patch& p = table.lazy_entry(c);
            for (uint32_t e : p.edges) {
                if (e > 255) throw std::logic_error("vulkan: cube edge index beyond a byte");
                edge_indices.push_back(static_cast<uint8_t>(e));
            }
            offsets.push_back(offsets.back() + static_cast<uint32_t>(p.size()));
        }
        Buffer& k = buffer(cases, distinct.size() * 8);
        std::memcpy(k.data(), distinct.data(), distinct.size() * 8);
        Buffer& o = buffer(table_offsets, offsets.size() * 4);
        std::memcpy(o.data(), offsets.data(), offsets.size() * 4);
        Buffer& e = buffer(table_edges, edge_indices.size());
        std::memcpy(e.data(), edge_indices.data(), edge_indices.size());
        table_dim = 0;
        return distinct.size();
    }

    struct SlabPlan {
        int top = 0;                  // the slowest axis
        int64_t layers = 0, layer_vertices = 1, owned_per_slab = 0;
        int slabs = 0;
    };
    // The slab phase 1 last classified: its grid, and the totals phase 2 needs.
    struct SlabState {
        GridShape shape;
        uint64_t grid_vertices = 0, cells = 0;
        uint64_t vertices = 0, simplices = 0, active = 0;  // the slab's own mesh vertices, its simplices and active cells
    } slab;

    SlabPlan plan_slabs(const ScalarField& f) const;
    void check_grid(const ScalarField& f) const;
    void classify_slab(const ScalarField& f, const ExtractOptions& options, const SlabPlan& plan, int64_t z0, uint64_t vertex_base,
                       VulkanPassTimes& sum);
    void record_generation(gpu::Recorder& rec, ScalarType type, gpu::BufferRef pos, gpu::BufferRef eov, gpu::BufferRef simp);
    void throw_validation_messages();
    void extract(const ScalarField& field, const ExtractOptions& options, Mesh& mesh, ExtractStats* stats, VulkanPassTimes* times);
};

// How a grid is cut into slabs along its slowest axis: each slab owns layers [z0, z1) (their
// vertices and the cells above them) and also holds the layer below (for the missing-data
// test of the cells there) and two above (layer z1's vertex ids, which the top cells use,
// need z1's full edge masks). Layers per slab: as many as keep every grid-sized buffer within
// one binding.
VulkanExtractor::Impl::SlabPlan VulkanExtractor::Impl::plan_slabs(const ScalarField& f) const {
    const GridShape& shape = f.shape;
    const int d = shape.dim;
    const size_t scalar = scalar_type_size(f.type);
    SlabPlan plan;
    plan.top = d - 1;
    const int top = plan.top;
    plan.layers = shape.size[top];
    int64_t layer_cells = 1;
    for (int a = 0; a < top; ++a) {
        plan.layer_vertices *= shape.size[a];
        layer_cells *= std::max<int64_t>(shape.size[a] - 1, 0);
    }
    const uint64_t binding = binding_limit();
    const uint64_t per_layer = static_cast<uint64_t>(plan.layer_vertices) * std::max<uint64_t>(scalar, 4);
    const uint64_t per_cell_layer = static_cast<uint64_t>(layer_cells) * (d <= 4 ? 4 : 8);
    const int64_t fit = static_cast<int64_t>(binding / std::max<uint64_t>({per_layer, per_cell_layer, 1}));
    if (fit < 4 && plan.layers > fit)
        throw std::runtime_error("grid too large for " + context.device_name() + ": one layer along axis " + std::to_string(top) +
                                 " does not fit in a binding (" + std::to_string(binding) + " bytes)");
    plan.owned_per_slab = std::max<int64_t>(1, fit - 3);
    plan.slabs = static_cast<int>((plan.layers + plan.owned_per_slab - 1) / plan.owned_per_slab);
    return plan;
}

// Phase 1 for the slab that owns layers [z0, z1): upload, classify, scan (one or two
// submissions, waited for); the totals size its outputs exactly.
void VulkanExtractor::Impl::classify_slab(const ScalarField& f, const ExtractOptions& options, const SlabPlan& plan, int64_t z0,
                                          uint64_t vertex_base, VulkanPassTimes& sum) {
    const GridShape& shape = f.shape;
    const int d = shape.dim, top = plan.top;
    const int64_t layers = plan.layers, layer_vertices = plan.layer_vertices;
    const size_t scalar = scalar_type_size(f.type);
    if (d <= CellTable::kMaxFullDim) ensure_table(d, options.pure_hull);
    const tables::Polytope cube = tables::make_cube(d);
    const int64_t z1 = std::min(layers, z0 + plan.owned_per_slab);
    const int64_t zs = std::max<int64_t>(z0 - 1, 0), ze = std::min(layers - 1, z1 + 1);  // held: [zs, ze]
    GridShape sub = shape;
    sub.size[top] = ze - zs + 1;
    const uint64_t snv = static_cast<uint64_t>(sub.num_vertices()), snc = static_cast<uint64_t>(sub.num_cells());

    Buffer& grid = buffer(uniforms, sizeof(GridParams));
    GridParams p{};
    p.dim = static_cast<uint32_t>(d);
    p.int_threshold = widened_integer_threshold(options.isovalue);
    p.float_threshold = Threshold<float>(options.isovalue).value;
    p.iso = static_cast<float>(options.isovalue);
    p.double_iso = options.isovalue;
    int64_t vs = 1, cs = 1;
    for (int a = 0; a < d; ++a) {
        p.size[a] = static_cast<uint32_t>(sub.size[a]);
        p.origin[a] = static_cast<float>(shape.origin[a]);
        p.spacing[a] = static_cast<float>(shape.spacing[a]);
        p.vstride[a] = static_cast<uint32_t>(vs);
        p.cstride[a] = static_cast<uint32_t>(cs);
        vs *= sub.size[a];
        cs *= std::max<int64_t>(sub.size[a] - 1, 1);
    }
    for (uint32_t u = 0; u < (1u << d); ++u)
        for (int a = 0; a < d; ++a) p.corner_offset[u] += ((u >> a) & 1) * p.vstride[a];
    p.vertex_base = vertex_base;
    p.linear_base = static_cast<uint64_t>(zs * layer_vertices);
    p.z_offset = static_cast<uint32_t>(zs);
    p.owned_begin = static_cast<uint32_t>(z0 - zs);
    p.owned_end = static_cast<uint32_t>(z1 - zs);
    p.counted_end = static_cast<uint32_t>(std::min(z1 + 1, layers) - zs);
    std::memcpy(grid.data(), &p, sizeof p);

    // The slab's field, dense with axis 0 fastest (a gather for strided views).
    Buffer& values = buffer(field, snv * scalar);
    {
        auto* out = static_cast<std::byte*>(values.data());
        const auto* in = static_cast<const std::byte*>(f.data);
        bool dense = true;
        for (int a = 0, st = 1; a < d; st *= static_cast<int>(shape.size[a]), ++a) dense = dense && f.stride[a] == st;
        if (dense) {
            std::memcpy(out, in + static_cast<uint64_t>(zs * layer_vertices) * scalar, snv * scalar);
        } else {
            std::array<int64_t, kMaxGridDim> c{};
            c[top] = zs;
            for (uint64_t v = 0; v < snv; ++v) {
                int64_t off = 0;
                for (int a = 0; a < d; ++a) off += c[a] * f.stride[a];
                std::memcpy(out + v * scalar, in + off * static_cast<int64_t>(scalar), scalar);
                for (int a = 0; a < d && ++c[a] == (a == top ? ze + 1 : shape.size[a]); ++a) c[a] = a == top ? zs : 0;
            }
        }
    }
    Buffer& sign = buffer(signs, snv);
    Buffer& flag = buffer(flags, 16);

    Buffer& mask = buffer(masks, (snv + 3) / 4 * 4);  // whole words: trimming zero-fills it
    Buffer& vlocal = buffer(vertex_local, snv * 4);
    Buffer& codes = buffer(cell_codes, snc * 4);
    Buffer& clocal = buffer(cell_local, snc * 4);  // packed simplex counts and active flags, then their scan
    Buffer& edge_info = buffer(edges, cube.edges.size() * sizeof(CubeEdge));
    for (size_t e = 0; e < cube.edges.size(); ++e) {
        auto [u, w] = cube.edges[e];
        edge_info.as<CubeEdge>()[e] = CubeEdge{p.corner_offset[u], (1u << std::countr_zero(u ^ w)) - 1, 0};
    }

    // Phase 1: classify, scan; the totals size every output exactly.
    gpu::Recorder first(context, 64, 8);
    first.fill(flag, 0, 4, 0);
    field_for_passes = &values;
    if (staged) {
        field_for_passes = &buffer(field_device, snv * scalar);
        first.copy(values, 0, *field_for_passes, 0, snv * scalar);
    }
    first.timestamp();
    {
        const gpu::BufferRef b[] = {field_for_passes, &sign, &flag};
        first.dispatch(classify_vertices[static_cast<int>(f.type)], grid, b, snv);
    }
    std::vector<double> ms1;
    gpu::Recorder* rec = &first;
    std::optional<gpu::Recorder> trimmed, lookup;
    // Trimming: rows that share one uniform sign with the rows their cells reach have no mesh
    // vertex and no active cell; only the busy rows are classified, the rest is zero-filled.
    // (Rows up to 65,535 vertices: a row is summed up by one invocation's loop.)
    const uint64_t rows = snv / sub.size[0];
    const bool trim = sub.size[0] <= 65535;
    uint64_t busy_count = rows;
    if (trim) {
        Buffer& states = buffer(row_states, rows * 4);
        Buffer& busy = buffer(busy_flags, rows * 4);
        Buffer& busy_scan = buffer(busy_local, rows * 4);
        Buffer& list = buffer(busy_rows, rows * 4);
        {
            const gpu::BufferRef b[] = {&sign, &states};
            first.dispatch(summarize_rows, grid, b, rows);
        }
        {
            const gpu::BufferRef b[] = {&states, &busy, &busy_scan};
            first.dispatch(busy_rows_kernel, grid, b, rows);
        }
        Buffer& busy_sums = record_scan(first, grid, busy_scan, rows, 2);
        {
            const gpu::BufferRef b[] = {&busy, &busy_scan, &busy_sums, &list};
            first.dispatch(compact_rows, grid, b, rows);
        }
        Buffer& count = buffer(readback_rows, 16);
        first.copy(busy_sums, (rows + 1023) / 1024 * 8, count, 0, 8);
        first.timestamp();
        ms1 = first.submit();
        busy_count = count.as<uint64_t>()[0];
        trimmed.emplace(context, 64, 8);
        rec = &*trimmed;
        rec->timestamp();
        rec->fill(mask, 0, VK_WHOLE_SIZE, 0);
        rec->fill(vlocal, 0, VK_WHOLE_SIZE, 0);
        rec->fill(codes, 0, VK_WHOLE_SIZE, 0);
        rec->fill(clocal, 0, VK_WHOLE_SIZE, 0);
    }
    const size_t lanes = row_shape(sub.size[0]);
    const uint64_t axis1 = trim ? 0 : sub.dim >= 2 ? sub.size[1] : 0;  // busy rows are listed, not spanned
    if (d <= 4) {
        std::vector<gpu::BufferRef> b = {&sign, &flag, &mask, &vlocal, &*buffers[table_offsets], &codes, &clocal};
        if (trim) b.push_back(&*buffers[busy_rows]);
        rec->dispatch_rows(trim ? count_edges_and_simplices_busy[lanes] : count_edges_and_simplices[lanes], grid, b, sub.size[0], busy_count, axis1);
    } else {
        Buffer& codes64 = buffer(cell_codes64, snc * 8);
        if (trim) rec->fill(codes64, 0, VK_WHOLE_SIZE, 0);
        std::vector<gpu::BufferRef> b = {&sign, &flag, &mask, &vlocal, &codes64};
        if (trim) b.push_back(&*buffers[busy_rows]);
        rec->dispatch_rows(trim ? count_edges_and_simplices_lazy_busy[lanes] : count_edges_and_simplices_lazy[lanes], grid, b, sub.size[0], busy_count, axis1);
        rec->copy(codes64, 0, buffer(cell_codes64_host, snc * 8), 0, snc * 8);
        rec->timestamp();
        const std::vector<double> ms = rec->submit();
        ms1.insert(ms1.end(), ms.begin(), ms.end());
        const uint64_t distinct = upload_compact_table(d, options.pure_hull, snc);
        lookup.emplace(context, 64, 8);
        rec = &*lookup;
        rec->timestamp();
        const gpu::BufferRef l[] = {&codes64, &*buffers[cases], &*buffers[table_offsets], &codes, &clocal};
        rec->dispatch(lookup_cells, grid, l, snc, 256, distinct);
    }
    gpu::Recorder& scans = *rec;
    scans.timestamp();
    Buffer& vsums = record_scan(scans, grid, vlocal, snv, 0);
    Buffer& csums = record_scan(scans, grid, clocal, snc, 1, true);
    // The totals, and where the slab's own vertices end (where layer z1 begins: counted for
    // its ids, owned by the next slab; the layers outside [z0, z1] count nothing).
    const uint64_t owned_end = static_cast<uint64_t>(z1 - zs) * static_cast<uint64_t>(layer_vertices);
    Buffer& totals = buffer(readback, 32);
    scans.copy(vsums, (snv + 1023) / 1024 * 8, totals, 0, 8);
    scans.copy(csums, (snc + 1023) / 1024 * 8, totals, 8, 8);
    if (owned_end < snv) {
        scans.copy(vlocal, owned_end * 4, totals, 16, 4);
        scans.copy(vsums, owned_end / 1024 * 8, totals, 24, 8);
    }
    scans.timestamp();
    {
        const std::vector<double> ms = scans.submit();
        ms1.insert(ms1.end(), ms.begin(), ms.end());
    }
    // Intervals: classification in one to three submissions, then the scans.
    if (ms1.size() > 2) {
        const double scan = ms1.back();
        double classify = 0;
        for (size_t k = 0; k + 1 < ms1.size(); ++k) classify += ms1[k];
        ms1 = {classify, scan};
    }

    const uint64_t* t = totals.as<uint64_t>();
    const uint64_t owned_vertices = owned_end < snv ? (t[2] & 0xffffffffu) + t[3] : t[0];
    const uint64_t cell_totals = t[1];  // packed: see pack_cell
    const uint64_t slab_simplices = cell_totals & 0xffffffffu, slab_active = cell_totals >> 32;
    if (vertex_base + owned_vertices > std::numeric_limits<uint32_t>::max())
        throw std::runtime_error("mesh too large for 32-bit indices on the Vulkan backend");

    slab = SlabState{sub, snv, snc, owned_vertices, slab_simplices, slab_active};
    sum.classify += ms1.size() > 0 ? ms1[0] : 0;
    sum.scan += ms1.size() > 1 ? ms1[1] : 0;
    ++sum.slabs;
}

// Phase 2 for the slab classify_slab left: compaction and generation recorded into rec, the
// positions, edges of vertices and simplices written to the given bindings.
void VulkanExtractor::Impl::record_generation(gpu::Recorder& rec, ScalarType type, gpu::BufferRef pos, gpu::BufferRef eov, gpu::BufferRef simp) {
    const SlabState& s = slab;
    Buffer& cells = buffer(active_cells, s.active * 4);
    const Buffer& grid = *buffers[uniforms];
    rec.timestamp();
    {
        const gpu::BufferRef b[] = {&*buffers[cell_codes], &*buffers[table_offsets], &*buffers[cell_local], &*levels[1][0], &cells};
        rec.dispatch(compact_cells, grid, b, s.cells);
    }
    rec.timestamp();
    if (s.vertices > 0) {
        const gpu::BufferRef b[] = {field_for_passes, &*buffers[masks], &*buffers[vertex_local], &*levels[0][0], pos, eov};
        rec.dispatch(place_vertices[static_cast<int>(type)], grid, b, s.vertices);
    }
    if (s.active > 0) {
        const gpu::BufferRef b[] = {&cells, &*buffers[cell_codes], &*buffers[cell_local], &*levels[1][0], &*buffers[table_offsets],
                                    &*buffers[table_edges], &*buffers[edges], &*buffers[masks], &*buffers[vertex_local], &*levels[0][0], simp};
        rec.dispatch(write_simplices, grid, b, s.active);
    }
    rec.timestamp();
}

void VulkanExtractor::Impl::check_grid(const ScalarField& f) const {
    const GridShape& shape = f.shape;
    check_grid_shape(shape);
    if (static_cast<uint64_t>(shape.num_vertices()) > std::numeric_limits<uint32_t>::max())
        throw std::runtime_error("grid too large for 32-bit vertex indices on the Vulkan backend");
}

void VulkanExtractor::Impl::throw_validation_messages() {
    if (auto messages = context.take_validation_messages(); !messages.empty())
        throw std::runtime_error("Vulkan validation: " + messages.front() +
                                 (messages.size() > 1 ? " (and " + std::to_string(messages.size() - 1) + " more)" : ""));
}

void VulkanExtractor::Impl::extract(const ScalarField& f, const ExtractOptions& options, Mesh& mesh, ExtractStats* stats, VulkanPassTimes* times) {
    check_grid(f);
    const int d = f.shape.dim;
    const SlabPlan plan = plan_slabs(f);
    mesh.dim = d;
    mesh.positions.clear();
    mesh.edge_of_vertex.clear();
    mesh.simplices.clear();
    uint64_t vertex_base = 0, total_active = 0;
    VulkanPassTimes sum;
    for (int64_t z0 = 0; z0 < plan.layers; z0 += plan.owned_per_slab) {
        classify_slab(f, options, plan, z0, vertex_base, sum);
        const SlabState& s = slab;
        const uint64_t pos_bytes = s.vertices * d * sizeof(float), eov_bytes = s.vertices * 8, simp_bytes = s.simplices * d * 4;
        Buffer& pos = buffer(positions, pos_bytes);
        Buffer& eov = buffer(edge_of_vertex, eov_bytes);
        Buffer& simp = buffer(simplices, simp_bytes);
        gpu::Recorder second(context, 8, 4);
        if (staged) {
            Buffer& dpos = buffer(positions_device, pos_bytes);
            Buffer& deov = buffer(edge_of_vertex_device, eov_bytes);
            Buffer& dsimp = buffer(simplices_device, simp_bytes);
            record_generation(second, f.type, dpos, deov, dsimp);
            if (pos_bytes) second.copy(dpos, 0, pos, 0, pos_bytes);
            if (eov_bytes) second.copy(deov, 0, eov, 0, eov_bytes);
            if (simp_bytes) second.copy(dsimp, 0, simp, 0, simp_bytes);
        } else {
            record_generation(second, f.type, pos, eov, simp);
        }
        const std::vector<double> ms2 = second.submit();
        throw_validation_messages();

        const size_t at_v = mesh.edge_of_vertex.size(), at_s = mesh.simplices.size();
        mesh.positions.resize((at_v + s.vertices) * d);
        std::memcpy(mesh.positions.data() + at_v * d, pos.data(), s.vertices * d * sizeof(float));
        mesh.edge_of_vertex.resize(at_v + s.vertices);
        std::memcpy(mesh.edge_of_vertex.data() + at_v, eov.data(), s.vertices * 8);
        mesh.simplices.resize(at_s + s.simplices * d);
        const uint32_t* si = simp.as<uint32_t>();
        for (uint64_t i = 0; i < s.simplices * d; ++i) mesh.simplices.data()[at_s + i] = si[i];
        vertex_base += s.vertices;
        total_active += s.active;
        sum.compact += ms2.size() > 0 ? ms2[0] : 0;
        sum.generate += ms2.size() > 1 ? ms2[1] : 0;
    }
    if (stats) {
        stats->cells = f.shape.num_cells();
        stats->active_cells = static_cast<int64_t>(total_active);
    }
    if (times) *times = sum;
}

bool vulkan_hardware_device_present() {
    try {
        for (const auto& d : gpu::list_devices())
            if (d.type != vk::PhysicalDeviceType::eCpu) return true;
    } catch (const std::exception&) {
    }
    return false;
}

VulkanExtractor::VulkanExtractor(const VulkanOptions& options) : impl_(std::make_unique<Impl>(options)) {}
VulkanExtractor::~VulkanExtractor() = default;
const std::string& VulkanExtractor::device_name() const { return impl_->context.device_name(); }
bool VulkanExtractor::software_device() const { return impl_->context.software(); }

void VulkanExtractor::extract(const ScalarField& field, const ExtractOptions& options, Mesh& out, ExtractStats* stats, VulkanPassTimes* times) {
    impl_->extract(field, options, out, stats, times);
}

struct VulkanEmbeddedExtractor::Impl {
    VulkanExtractor::Impl x;
    ScalarType type = ScalarType::f32;
    int dim = 0;
    bool prepared = false;
    std::optional<gpu::Recorder> recording;  // its descriptor sets live until the next call
    explicit Impl(const VulkanDeviceHandles& h) : x(h) {}
};

VulkanEmbeddedExtractor::VulkanEmbeddedExtractor(const VulkanDeviceHandles& handles) : impl_(std::make_unique<Impl>(handles)) {}
VulkanEmbeddedExtractor::~VulkanEmbeddedExtractor() = default;

VulkanMeshSizes VulkanEmbeddedExtractor::prepare(const ScalarField& field, const ExtractOptions& options) {
    auto& x = impl_->x;
    impl_->recording.reset();
    impl_->prepared = false;
    x.check_grid(field);
    const auto plan = x.plan_slabs(field);
    if (plan.slabs != 1) throw std::runtime_error("grid too large to embed: it needs " + std::to_string(plan.slabs) + " slabs on " + x.context.device_name());
    VulkanPassTimes times;
    x.classify_slab(field, options, plan, 0, 0, times);
    impl_->type = field.type;
    impl_->dim = field.shape.dim;
    impl_->prepared = true;
    return {field.shape.dim, x.slab.vertices, x.slab.simplices};
}

void VulkanEmbeddedExtractor::record(VkCommandBuffer cmd, VkBuffer vertex_buffer, VkDeviceSize vertex_offset, VkBuffer index_buffer,
                                     VkDeviceSize index_offset) {
    auto& x = impl_->x;
    if (!impl_->prepared) throw std::logic_error("VulkanEmbeddedExtractor::record before prepare");
    const uint64_t align = x.context.properties().limits.minStorageBufferOffsetAlignment;
    if (vertex_offset % align || index_offset % align)
        throw std::invalid_argument("buffer offsets must be multiples of minStorageBufferOffsetAlignment (" + std::to_string(align) + ")");
    const uint64_t d = static_cast<uint64_t>(impl_->dim);
    const uint64_t vbytes = x.slab.vertices * d * 4, ibytes = x.slab.simplices * d * 4;
    Buffer& eov = x.buffer(VulkanExtractor::Impl::edge_of_vertex, x.slab.vertices * 8);  // not asked for: scratch
    impl_->recording.reset();
    impl_->recording.emplace(x.context, vk::CommandBuffer(cmd), 8);
    x.record_generation(*impl_->recording, impl_->type, gpu::BufferRef(vertex_buffer, vertex_offset, std::max<uint64_t>(vbytes, 4)), eov,
                        gpu::BufferRef(index_buffer, index_offset, std::max<uint64_t>(ibytes, 4)));
    impl_->recording->finish_for_drawing();
    impl_->prepared = false;
}

}  // namespace isohull
