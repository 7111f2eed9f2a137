// The direct construction (CpuOptions::direct): after the table passes have placed the
// vertices and written the table's simplices, every cell with a crossing gets the patch of
// the paper's basic algorithm instead (tables/direct_patch.hpp), on the same mesh vertices.
//
// Cells are taken in fixed blocks of linear indices, each block's simplices into a buffer of
// its own, and the buffers are joined in block order: the bytes do not depend on the threads.
#include <isohull/cpu/extract.hpp>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <isohull/core/cell_table.hpp>
#include <isohull/support/piece_pool.hpp>
#include <isohull/tables/direct_patch.hpp>

namespace isohull {

namespace {

constexpr int64_t kBlockCells = 1024;

struct Block {
    std::vector<uint64_t> simplices;
    DirectStats stats;
};

// What every cell's patch needs: the patcher and the table beside it, the cube's corners and
// edges as grid offsets and axes, the mesh's vertices by grid edge.
struct DirectCells {
    const ScalarField& field;
    const ExtractOptions& options;
    const tables::DirectCubePatcher patcher;
    const CellTable table;
    const tables::Polytope& cube;
    std::array<int64_t, kMaxGridDim> vstride{};  // grid vertices' linear strides
    std::vector<int64_t> corner_offset;          // cube vertex v's offset from the cell's base vertex
    std::vector<int> edge_axis;
    std::span<const uint64_t> edge_of_vertex;

    DirectCells(const ScalarField& f, const ExtractOptions& o, const Mesh& mesh)
        : field(f), options(o), patcher(f.shape.dim, {.pure_hull = o.pure_hull}), table(f.shape.dim, o.pure_hull), cube(patcher.cube()),
          corner_offset(cube.num_vertices(), 0), edge_axis(cube.edges.size()), edge_of_vertex(mesh.edge_of_vertex.data(), mesh.num_vertices()) {
        const int d = f.shape.dim;
        for (int64_t a = 0, st = 1; a < d; st *= f.shape.size[a], ++a) vstride[a] = st;
        for (uint32_t v = 0; v < cube.num_vertices(); ++v)
            for (int a = 0; a < d; ++a) corner_offset[v] += ((v >> a) & 1) * vstride[a];
        for (size_t e = 0; e < cube.edges.size(); ++e) edge_axis[e] = std::countr_zero(cube.edges[e].first ^ cube.edges[e].second);
    }

    // Cell c's patch (the direct one, or the table's where the patcher declines) into the
    // block, counted there. Scratch: value, crossing, direct, looked_up.
    void patch_cell(int64_t c, Block& block, std::vector<float>& value, std::vector<float>& crossing, std::vector<uint32_t>& direct,
                    std::vector<uint32_t>& looked_up) const {
        const GridShape& shape = field.shape;
        const int d = shape.dim;
        const uint32_t corners = cube.num_vertices();
        std::array<int64_t, kMaxGridDim> cell{}, at{};
        int64_t rest = c, base = 0;
        for (int a = 0; a < d; ++a) {
            cell[a] = rest % (shape.size[a] - 1);
            rest /= shape.size[a] - 1;
            base += cell[a] * vstride[a];
        }
        // The labeling as the extractor makes it: double(value) >= isovalue; a missing corner
        // (NaN or infinite) leaves the cell empty. Positions as place_vertices computes them.
        uint64_t labeling = 0;
        for (uint32_t v = 0; v < corners; ++v) {
            for (int a = 0; a < d; ++a) at[a] = cell[a] + ((v >> a) & 1);
            const double x = field.value(at);
            if (!std::isfinite(x)) return;
            if (x >= options.isovalue) labeling |= uint64_t(1) << v;
            value[v] = static_cast<float>(x);
        }
        const uint64_t all = corners == 64 ? ~uint64_t(0) : (uint64_t(1) << corners) - 1;
        if (labeling == 0 || labeling == all) return;
        const float iso = static_cast<float>(options.isovalue);
        for (size_t k = 0; k < cube.edges.size(); ++k) {
            auto [u, v] = cube.edges[k];
            crossing[k] = (iso - value[u]) / (value[v] - value[u]);
        }
        DirectStats& s = block.stats;
        const int positive = std::popcount(labeling);
        ++s.cells;
        ++s.cells_by_positive[positive];
        looked_up.clear();
        table.for_each_edge(labeling, [&](uint32_t k) { looked_up.push_back(k); });
        const std::vector<uint32_t>* patch = &direct;
        if (!patcher.patch(labeling, crossing, direct)) {
            ++s.table_cells;
            patch = &looked_up;
        } else if (direct != looked_up) {
            ++s.differing_cells;
            ++s.differing_by_positive[positive];
            if (direct.size() != looked_up.size()) ++s.count_differs;
        }
        for (uint32_t k : *patch) {
            const uint32_t u = cube.edges[k].first;
            const uint64_t key = static_cast<uint64_t>(base + corner_offset[u]) * static_cast<uint64_t>(d) + static_cast<uint64_t>(edge_axis[k]);
            const auto it = std::lower_bound(edge_of_vertex.begin(), edge_of_vertex.end(), key);
            if (it == edge_of_vertex.end() || *it != key) throw std::logic_error("direct patches: a crossed edge without a mesh vertex");
            block.simplices.push_back(static_cast<uint64_t>(it - edge_of_vertex.begin()));
        }
    }
};

// The blocks' simplices, in block order, as the mesh's; their counts summed.
DirectStats join(const std::vector<Block>& blocks, Mesh& mesh) {
    size_t total = 0;
    for (const Block& block : blocks) total += block.simplices.size();
    mesh.simplices.resize(total);
    size_t pos = 0;
    DirectStats sum;
    for (const Block& block : blocks) {
        std::copy(block.simplices.begin(), block.simplices.end(), mesh.simplices.data() + pos);
        pos += block.simplices.size();
        sum.cells += block.stats.cells;
        sum.differing_cells += block.stats.differing_cells;
        sum.count_differs += block.stats.count_differs;
        sum.table_cells += block.stats.table_cells;
        for (size_t i = 0; i < sum.cells_by_positive.size(); ++i) {
            sum.cells_by_positive[i] += block.stats.cells_by_positive[i];
            sum.differing_by_positive[i] += block.stats.differing_by_positive[i];
        }
    }
    return sum;
}

}  // namespace

void apply_direct_patches(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu, Mesh& mesh, DirectStats* stats) {
    if (stats) *stats = {};
    const int64_t cells = field.shape.num_cells();
    if (cells == 0 || mesh.num_vertices() == 0) return;
    const DirectCells direct(field, options, mesh);
    const int64_t blocks = (cells + kBlockCells - 1) / kBlockCells;
    std::vector<Block> out(static_cast<size_t>(blocks));
    PiecePool pool(std::max(1, cpu.threads));
    std::atomic<int64_t> done{0};
    pool.run(blocks, [&](int64_t b, int64_t e, bool calling_thread) {
        std::vector<float> value(direct.cube.num_vertices()), crossing(direct.cube.edges.size());
        std::vector<uint32_t> patch, looked_up;
        for (int64_t blk = b; blk < e; ++blk) {
            const int64_t first = blk * kBlockCells, last = std::min(cells, first + kBlockCells);
            for (int64_t c = first; c < last; ++c) direct.patch_cell(c, out[static_cast<size_t>(blk)], value, crossing, patch, looked_up);
            const int64_t now = done.fetch_add(last - first) + (last - first);
            if (calling_thread && cpu.progress) cpu.progress(now, cells);
        }
    });
    const DirectStats sum = join(out, mesh);
    if (stats) *stats = sum;
}

}  // namespace isohull
