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

}  // namespace

void apply_direct_patches(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu, Mesh& mesh, DirectStats* stats) {
    const GridShape& shape = field.shape;
    const int d = shape.dim;
    if (stats) *stats = {};
    const int64_t cells = shape.num_cells();
    if (cells == 0 || mesh.num_vertices() == 0) return;
    const tables::DirectCubePatcher patcher(d, {.pure_hull = options.pure_hull});
    const CellTable table(d, options.pure_hull);
    const tables::Polytope& cube = patcher.cube();
    const uint32_t corners = cube.num_vertices();
    const size_t num_edges = cube.edges.size();
    std::array<int64_t, kMaxGridDim> vstride{};  // grid vertices' linear strides
    for (int64_t a = 0, st = 1; a < d; st *= shape.size[a], ++a) vstride[a] = st;
    std::vector<int64_t> corner_offset(corners, 0);  // cube vertex v's offset from the cell's base vertex
    for (uint32_t v = 0; v < corners; ++v)
        for (int a = 0; a < d; ++a) corner_offset[v] += ((v >> a) & 1) * vstride[a];
    std::vector<int> edge_axis(num_edges);
    for (size_t e = 0; e < num_edges; ++e) edge_axis[e] = std::countr_zero(cube.edges[e].first ^ cube.edges[e].second);
    const float iso = static_cast<float>(options.isovalue);
    const uint64_t* const ev_begin = mesh.edge_of_vertex.data();
    const uint64_t* const ev_end = ev_begin + mesh.num_vertices();

    const int64_t blocks = (cells + kBlockCells - 1) / kBlockCells;
    std::vector<Block> out(static_cast<size_t>(blocks));
    PiecePool pool(std::max(1, cpu.threads));
    std::atomic<int64_t> done{0};
    pool.run(blocks, [&](int64_t b, int64_t e, bool calling_thread) {
        std::vector<float> value(corners), crossing(num_edges);
        std::vector<uint32_t> direct, looked_up;
        std::array<int64_t, kMaxGridDim> cell{}, at{};
        for (int64_t blk = b; blk < e; ++blk) {
            Block& block = out[static_cast<size_t>(blk)];
            const int64_t first = blk * kBlockCells, last = std::min(cells, first + kBlockCells);
            for (int64_t c = first; c < last; ++c) {
                int64_t rest = c, base = 0;
                for (int a = 0; a < d; ++a) {
                    cell[a] = rest % (shape.size[a] - 1);
                    rest /= shape.size[a] - 1;
                    base += cell[a] * vstride[a];
                }
                // The labeling as the extractor makes it: double(value) >= isovalue; a NaN
                // corner leaves the cell empty. Positions as place_vertices computes them.
                uint64_t labeling = 0;
                bool missing = false;
                for (uint32_t v = 0; v < corners && !missing; ++v) {
                    for (int a = 0; a < d; ++a) at[a] = cell[a] + ((v >> a) & 1);
                    const double x = field.value(at);
                    if (std::isnan(x)) missing = true;
                    if (x >= options.isovalue) labeling |= uint64_t(1) << v;
                    value[v] = static_cast<float>(x);
                }
                const uint64_t all = corners == 64 ? ~uint64_t(0) : (uint64_t(1) << corners) - 1;
                if (missing || labeling == 0 || labeling == all) continue;
                for (size_t k = 0; k < num_edges; ++k) {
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
                    const uint64_t* it = std::lower_bound(ev_begin, ev_end, key);
                    if (it == ev_end || *it != key) throw std::logic_error("direct patches: a crossed edge without a mesh vertex");
                    block.simplices.push_back(static_cast<uint64_t>(it - ev_begin));
                }
            }
            const int64_t now = done.fetch_add(last - first) + (last - first);
            if (calling_thread && cpu.progress) cpu.progress(now, cells);
        }
    });
    size_t total = 0;
    for (const Block& block : out) total += block.simplices.size();
    mesh.simplices.resize(total);
    size_t pos = 0;
    DirectStats sum;
    for (const Block& block : out) {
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
    if (stats) *stats = sum;
}

}  // namespace isohull
