#include <isohull/cpu/slabs.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

#include <isohull/core/axis_coordinates.hpp>

namespace isohull {

std::vector<int64_t> split_layers(const GridShape& grid, int parts) {
    if (parts < 1) throw std::invalid_argument("slabs: " + std::to_string(parts) + " parts; give 1 or more");
    if (grid.num_cells() == 0) throw std::invalid_argument("slabs: the grid has no cells");
    const int64_t layers = grid.size[grid.dim - 1] - 1;
    std::vector<int64_t> b(static_cast<size_t>(parts) + 1);
    for (int k = 0; k <= parts; ++k) b[static_cast<size_t>(k)] = layers * k / parts;
    return b;
}

SlabReach slab_reach(const GridShape& grid, int64_t first_cell, int64_t end_cell) {
    const int64_t top = grid.size[grid.dim - 1] - 1;
    if (!(0 <= first_cell && first_cell <= end_cell && end_cell <= top))
        throw std::invalid_argument("slabs: cell layers [" + std::to_string(first_cell) + ", " + std::to_string(end_cell) + ") of " + std::to_string(top));
    return {std::max<int64_t>(first_cell - 1, 0), std::min(end_cell + 1, top)};
}

ScalarField layer_field(const GridShape& whole, const HeldLayers& held, int64_t first, int64_t last) {
    const int d = whole.dim;
    if (held.samples.shape.dim != d || first < held.first || last >= held.first + held.count() || first > last)
        throw std::invalid_argument("slabs: layers " + std::to_string(first) + " to " + std::to_string(last) + " are not among the " +
                                    std::to_string(held.count()) + " held from " + std::to_string(held.first));
    ScalarField f = held.samples;
    f.shape = whole;
    f.shape.size[d - 1] = last - first + 1;
    f.data = static_cast<const char*>(held.samples.data) + (first - held.first) * held.samples.stride[d - 1] * static_cast<int64_t>(scalar_type_size(f.type));
    return f;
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
    if (stats) *stats = {};
    if (first_cell == end_cell) return;
    extract_cpu(layer_field(g, held, reach.first, reach.last), options, slab_cpu, part, ws, stats);
    if (stats) {
        // The ghost cell layers' active cells are not the slab's (a cell's activity depends on
        // its corners alone: one layer extracted on its own tells).
        stats->cells = (end_cell - first_cell) * (g.num_cells() / (g.size[d - 1] - 1));
        CpuOptions one = slab_cpu;
        one.progress = nullptr;
        for (const int64_t ghost : {reach.first < first_cell ? reach.first : -1, reach.last > end_cell ? end_cell : -1}) {
            if (ghost < 0) continue;
            ExtractStats layer;
            one.first_layer = ghost;
            Mesh scratch;
            extract_cpu(layer_field(g, held, ghost, ghost + 1), options, one, scratch, ws, &layer);
            stats->active_cells -= layer.active_cells;
        }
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
    for (size_t s = 0; s < ns; ++s) {
        const uint64_t* v = part.simplices.data() + s * static_cast<size_t>(d);
        int64_t cell_layer = INT64_MAX;
        for (int k = 0; k < d; ++k) cell_layer = std::min(cell_layer, layer(edges[v[k]]));
        if (cell_layer < first_cell || cell_layer >= end_cell) continue;
        for (int k = 0; k < d; ++k) {
            if (v[k] < lo || v[k] >= shared_end) throw std::logic_error("slabs: a simplex of the slab names a vertex outside it");
            out.mesh.simplices.push_back(v[k] - lo);
        }
    }
}

void append_slab(Mesh& whole, const SlabMesh& slab) {
    if (whole.dim == 0) whole.dim = slab.mesh.dim;
    const uint64_t base = whole.num_vertices();
    whole.positions.insert(whole.positions.end(), slab.mesh.positions.begin(), slab.mesh.positions.end());
    whole.edge_of_vertex.insert(whole.edge_of_vertex.end(), slab.mesh.edge_of_vertex.begin(), slab.mesh.edge_of_vertex.end());
    for (const uint64_t v : slab.mesh.simplices) whole.simplices.push_back(base + v);
}

}  // namespace isohull
