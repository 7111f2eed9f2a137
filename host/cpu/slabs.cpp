#include <isohull/cpu/slabs.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <utility>
#include <stdexcept>
#include <string>

#include <isohull/core/axis_coordinates.hpp>
#include <isohull/core/threshold.hpp>
#include <isohull/support/piece_pool.hpp>

#include "sign_words.hpp"

namespace isohull {

namespace {

// A vertex layer as sign words (sign_words.hpp): for each row along axis 0, which vertices
// are positive, negative and missing, `words` a row.
struct LayerWords {
    std::vector<uint64_t> positive, negative, missing;
    std::vector<uint8_t> scratch;  // classify_row's bytes
};

// `negative` is below `hi` where it is given (a band's top level), else below t.
template <class T>
void classify_layer(const ScalarField& f, int64_t layer, const Threshold<T>& t, int64_t rows, int64_t words, LayerWords& out,
                    const Threshold<T>* hi = nullptr) {
    const int d = f.shape.dim;
    const int64_t n0 = f.shape.size[0];
    const auto size = static_cast<size_t>(rows * words);
    out.positive.assign(size, 0), out.negative.assign(size, 0), out.missing.assign(size, 0);
    out.scratch.assign(static_cast<size_t>(words) * 64, 0);
    std::array<int64_t, kMaxGridDim> at{};  // the row's index along axes 1 to d - 2
    const T* base = static_cast<const T*>(f.data) + layer * f.stride[d - 1];
    for (int64_t row = 0; row < rows; ++row) {
        int64_t offset = 0;
        for (int a = 1; a + 1 < d; ++a) offset += at[a] * f.stride[a];
        uint64_t* positive = out.positive.data() + row * words;
        uint64_t* missing = out.missing.data() + row * words;
        classify_row(base + offset, n0, f.stride[0], t, out.scratch.data(), positive, missing);
        uint64_t* negative = out.negative.data() + row * words;
        if (hi) {
            classify_row(base + offset, n0, f.stride[0], *hi, out.scratch.data(), negative, missing);  // the same missing values
            for (int64_t w = 0; w < words; ++w) negative[w] = ~negative[w] & ~missing[w] & bits_below(n0, w);
        } else {
            for (int64_t w = 0; w < words; ++w) negative[w] = ~positive[w] & ~missing[w] & bits_below(n0, w);
        }
        for (int a = 1; a + 1 < d && ++at[a] == f.shape.size[a]; ++a) at[a] = 0;
    }
}

// The active cells between two vertex layers: for each of a cell's corner sets (positive,
// negative, missing) the OR over its corners, made by ORing the two layers, then each row with
// its upper neighbour along every axis past the first (in increasing order a row reads its
// neighbour before the neighbour changes), then each vertex with the next along axis 0; a
// cell is active with a positive and a negative corner and no missing one. `lower` is spent.
int64_t count_active(const GridShape& g, int64_t rows, int64_t words, LayerWords& lower, const LayerWords& upper) {
    const int d = g.dim;
    std::vector<uint64_t>* sets[3] = {&lower.positive, &lower.negative, &lower.missing};
    const std::vector<uint64_t>* tops[3] = {&upper.positive, &upper.negative, &upper.missing};
    for (int k = 0; k < 3; ++k) {
        uint64_t* bits = sets[k]->data();
        const uint64_t* up = tops[k]->data();
        const int64_t total = rows * words;
        for (int64_t i = 0; i < total; ++i) bits[i] |= up[i];
        int64_t stride = words;  // a row's words
        for (int a = 1; a + 1 < d; ++a) {
            const int64_t n = g.size[a], block = stride * n, run = stride * (n - 1);
            for (int64_t b = 0; b < total; b += block)
                for (int64_t i = b; i < b + run; ++i) bits[i] |= bits[i + stride];
            stride = block;
        }
    }
    const int64_t n0 = g.size[0];
    int64_t active = 0;
    std::array<int64_t, kMaxGridDim> at{};
    for (int64_t row = 0; row < rows; ++row) {
        bool top = false;  // a row on the top of an axis past the first holds no cells
        for (int a = 1; a + 1 < d; ++a) top |= at[a] + 1 == g.size[a];
        if (!top) {
            const uint64_t* p = lower.positive.data() + row * words;
            const uint64_t* q = lower.negative.data() + row * words;
            const uint64_t* m = lower.missing.data() + row * words;
            for (int64_t w = 0; w < words; ++w) {
                const uint64_t cells = (p[w] | next_vertex_bits(p, w, words)) & (q[w] | next_vertex_bits(q, w, words)) &
                                       ~(m[w] | next_vertex_bits(m, w, words)) & bits_below(n0 - 1, w);
                active += std::popcount(cells);
            }
        }
        for (int a = 1; a + 1 < d && ++at[a] == g.size[a]; ++a) at[a] = 0;
    }
    return active;
}

}  // namespace

std::vector<int64_t> active_cells_per_layer(const GridShape& whole, const HeldLayers& held, double isovalue, int64_t first_cell, int64_t end_cell,
                                            int threads) {
    return active_band_cells_per_layer(whole, held, isovalue, isovalue, first_cell, end_cell, threads);
}

std::vector<int64_t> active_band_cells_per_layer(const GridShape& whole, const HeldLayers& held, double lo, double hi, int64_t first_cell,
                                                 int64_t end_cell, int threads) {
    const int d = whole.dim;
    if (!(lo <= hi)) throw std::invalid_argument("active cells of a band: levels " + std::to_string(lo) + " and " + std::to_string(hi) + " not increasing");
    if (!(0 <= first_cell && first_cell <= end_cell && end_cell < whole.size[d - 1]))
        throw std::invalid_argument("slabs: cell layers [" + std::to_string(first_cell) + ", " + std::to_string(end_cell) + ") of " + std::to_string(whole.size[d - 1] - 1));
    std::vector<int64_t> active(static_cast<size_t>(end_cell - first_cell), 0);
    if (first_cell == end_cell) return active;
    const ScalarField f = layer_field(whole, held, first_cell, end_cell);
    visit_scalar_type(f.type, [&]<class T>() {
        const Threshold<T> t(lo), top(hi);
        const Threshold<T>* band = lo == hi ? nullptr : &top;
        // The layers are independent: each run of them makes its own first layer's bits, which
        // few runs (four a thread) keep a small part of the work.
        const int64_t layers = end_cell - first_cell, runs = threads <= 1 ? 1 : std::min<int64_t>(layers, 4 * threads);
        PiecePool pool(PiecePool::threads_for(threads, runs));
        int64_t rows = 1;
        for (int a = 1; a + 1 < d; ++a) rows *= whole.size[a];
        const int64_t words = (whole.size[0] + 63) / 64;
        pool.run(runs, [&](int64_t rb, int64_t re, bool) {
            LayerWords lower, upper;
            for (int64_t run = rb; run < re; ++run) {
                const int64_t b = layers * run / runs, e = layers * (run + 1) / runs;
                classify_layer(f, b, t, rows, words, upper, band);
                for (int64_t layer = b; layer < e; ++layer) {
                    std::swap(lower, upper);
                    classify_layer(f, layer + 1, t, rows, words, upper, band);
                    active[static_cast<size_t>(layer)] = count_active(f.shape, rows, words, lower, upper);
                }
            }
        });
    });
    return active;
}

namespace {

// The vertex layer an edge starts in (edge_of_vertex: lower vertex * dim + axis).
struct LayerOf {
    int d;
    int64_t layer_vertices;
    int64_t operator()(uint64_t edge) const { return static_cast<int64_t>(edge / static_cast<uint64_t>(d)) / layer_vertices; }
};

}  // namespace

void extract_slab(const GridShape& g, const HeldLayers& held, const ExtractOptions& options, const CpuOptions& cpu, int64_t first_cell,
                  int64_t end_cell, SlabMesh& out, ExtractWorkspace& ws, ExtractStats* stats) {
    const int d = g.dim;
    // (CpuOptions::first_layer's own check passes the first slab, whose first layer is 0.)
    if (needs_world_finish(g, options) || cpu.direct)
        throw std::invalid_argument("slabs are extracted by table lookup, with one isovalue, on uniform increasing axes");
    const SlabReach reach = slab_reach(g, first_cell, end_cell);
    const bool last_slab = end_cell == g.size[d - 1] - 1;
    CpuOptions slab_cpu = cpu;
    slab_cpu.first_layer = reach.first;
    Mesh part;
    out.mesh.dim = d;
    out.mesh.positions.clear(), out.mesh.simplices.clear(), out.mesh.edge_of_vertex.clear();
    out.owned_vertices = 0;
    out.shared_positions.clear();
    if (stats) *stats = {};
    if (first_cell == end_cell) return;
    extract_cpu(layer_field(g, held, reach.first, reach.last), options, slab_cpu, part, ws, stats);
    if (stats) {
        // The ghost cell layers' active cells are not the slab's.
        stats->cells = (end_cell - first_cell) * (g.num_cells() / (g.size[d - 1] - 1));
        if (reach.first < first_cell) stats->active_cells -= active_cells_per_layer(g, held, options.isovalue, reach.first, first_cell)[0];
        if (reach.last > end_cell) stats->active_cells -= active_cells_per_layer(g, held, options.isovalue, end_cell, reach.last)[0];
    }

    int64_t layer_vertices = 1;
    for (int a = 0; a + 1 < d; ++a) layer_vertices *= g.size[a];
    const LayerOf layer{d, layer_vertices};
    // Vertices by edge, so by layer: the bottom ghost layer, the owned ones, the next slab's.
    const auto& edges = part.edge_of_vertex;
    const size_t n = edges.size();
    size_t lo = 0;
    while (lo < n && layer(edges[lo]) < first_cell) ++lo;
    size_t owned_end = lo;
    while (owned_end < n && (last_slab || layer(edges[owned_end]) < end_cell)) ++owned_end;
    size_t shared_end = owned_end;
    while (shared_end < n && layer(edges[shared_end]) == end_cell) ++shared_end;

    out.owned_vertices = owned_end - lo;
    out.mesh.positions.assign(part.positions.begin() + static_cast<int64_t>(lo) * d, part.positions.begin() + static_cast<int64_t>(owned_end) * d);
    out.mesh.edge_of_vertex.assign(edges.begin() + static_cast<int64_t>(lo), edges.begin() + static_cast<int64_t>(owned_end));
    // A simplex's cell layer is the lowest layer its vertices' edges start in (slice/slice.hpp's
    // layer_offsets): the ghost cells' simplices, before and after the slab's, go.
    const size_t ns = part.num_simplices();
    uint64_t named_end = owned_end;  // past the last shared vertex named
    for (size_t s = 0; s < ns; ++s) {
        const uint64_t* v = part.simplices.data() + s * static_cast<size_t>(d);
        int64_t cell_layer = INT64_MAX;
        for (int k = 0; k < d; ++k) cell_layer = std::min(cell_layer, layer(edges[v[k]]));
        if (cell_layer < first_cell || cell_layer >= end_cell) continue;
        for (int k = 0; k < d; ++k) {
            if (v[k] < lo || v[k] >= shared_end) throw std::logic_error("slabs: a simplex of the slab names a vertex outside it");
            out.mesh.simplices.push_back(v[k] - lo);
            named_end = std::max<uint64_t>(named_end, v[k] + 1);
        }
    }
    out.shared_positions.assign(part.positions.begin() + static_cast<int64_t>(owned_end) * d, part.positions.begin() + static_cast<int64_t>(named_end) * d);
}

}  // namespace isohull
