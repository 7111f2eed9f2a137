// A slab of an interval volume: the lifted extraction of the slab's reach of f (all levels),
// cut to the slab's own vertices and cells as core/slabs.hpp cuts a surface's, and renumbered
// level by level. The lifted grid's vertex (x, k) is x + k * (f's vertices): a layer of f's
// last axis is a run within each level, and the extraction's vertices, by edge, come level by
// level and within a level layer by layer.
#include <isohull/interval/interval_volume.hpp>

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>
#include <string>

#include <isohull/core/axis_coordinates.hpp>

namespace isohull {

uint64_t IntervalSlab::owned() const { return std::accumulate(level_vertices.begin(), level_vertices.end(), uint64_t(0)); }

uint64_t IntervalSlab::next_first(size_t level) const {
    return std::accumulate(next_level_vertices.begin(), next_level_vertices.begin() + static_cast<std::ptrdiff_t>(level), uint64_t(0));
}

namespace {

// Where a lifted vertex of the reach's extraction lies: its level, its layer of f's last axis
// (in the whole grid) and its lifted grid edge in the whole lifted grid.
struct LiftedEdge {
    uint64_t level;
    int64_t layer;
    uint64_t whole_edge;
};

// The reach's lifted grid in the whole lifted grid: its lifted dimension, vertices a level, a
// layer's vertices, the whole grid's vertices a level, and the reach's first layer.
struct ReachGrid {
    uint64_t lifted_dim, frame, layer_vertices, whole_frame;
    int64_t first_layer;  // the reach's first layer in the whole grid

    LiftedEdge operator()(uint64_t edge) const {
        const uint64_t lower = edge / lifted_dim, axis = edge % lifted_dim;
        const uint64_t level = lower / frame, in_frame = lower % frame;
        const int64_t layer = static_cast<int64_t>(in_frame / layer_vertices) + first_layer;
        const uint64_t whole_lower = in_frame % layer_vertices + static_cast<uint64_t>(layer) * layer_vertices + level * whole_frame;
        return {level, layer, whole_lower * lifted_dim + axis};
    }
};

// The reach's lifted mesh cut to the slab [first_cell, end_cell): which of its vertices are
// the slab's own or the next slab's (on layer end_cell), their ids, and the slab's simplices.
struct SlabCut {
    const ScalarField& view;  // the reach's lifted field
    std::span<const double> levels;
    const IntervalOptions& options;
    int64_t first_cell, end_cell, first_layer;
    bool top_slab;
    std::vector<LiftedEdge> where;
    std::vector<uint64_t> id;  // each vertex's id in the slab (own, then the next slab's), or kGhost
    static constexpr uint64_t kGhost = UINT64_MAX;

    bool owns(int64_t layer) const { return layer >= first_cell && (layer < end_cell || top_slab); }

    // The own and the next slab's vertices, counted, numbered level by level, placed with the
    // whole grid's index and projected by dropping the last coordinate (interval_volume's).
    void vertices(const Mesh& m, const ReachGrid& at, IntervalSlab& out) {
        const int d = view.shape.dim - 1;
        const size_t nv = m.num_vertices(), n = levels.size();
        where.resize(nv);
        for (size_t v = 0; v < nv; ++v) {
            where[v] = at(m.edge_of_vertex[v]);
            if (owns(where[v].layer)) ++out.level_vertices[where[v].level];
            else if (where[v].layer == end_cell) ++out.next_level_vertices[where[v].level];
        }
        const uint64_t owned = out.owned(), next_total = out.next_first(n);
        std::vector<uint64_t> own_at(n), next_at(n);
        for (size_t k = 0; k < n; ++k) own_at[k] = k ? own_at[k - 1] + out.level_vertices[k - 1] : 0, next_at[k] = owned + out.next_first(k);
        Mesh kept;  // the own vertices, then the next slab's first ones
        kept.dim = d + 1;
        kept.edge_of_vertex.resize(owned + next_total);
        id.assign(nv, kGhost);
        out.mesh.edge_of_vertex.resize(owned);
        for (size_t v = 0; v < nv; ++v) {
            const LiftedEdge& e = where[v];
            if (owns(e.layer)) id[v] = own_at[e.level]++, out.mesh.edge_of_vertex[id[v]] = e.whole_edge;
            else if (e.layer == end_cell) id[v] = next_at[e.level]++;
            if (id[v] != kGhost) kept.edge_of_vertex[id[v]] = m.edge_of_vertex[v];
        }
        std::array<int64_t, kMaxGridDim> offset{};
        offset[d - 1] = first_layer;
        place_layered_vertices(view, levels, offset, kept, options.threads);
        out.mesh.positions.resize(owned * static_cast<size_t>(d));
        out.next_positions.resize(next_total * static_cast<size_t>(d));
        for (size_t v = 0; v < owned + next_total; ++v)
            for (int a = 0; a < d; ++a) (v < owned ? out.mesh.positions[v * d + a] : out.next_positions[(v - owned) * d + a]) = kept.positions[v * (d + 1) + a];
    }

    // The slab's simplices: those of its cells (a simplex's cell layer is the lowest layer of
    // its vertices' edges, its band the lowest level), in the extraction's order, so band by
    // band. A cell is active exactly when it has a simplex; its corner is the lowest lifted
    // index of its simplices' edges on each axis (no simplex lies in a facet of its cube).
    // Returns the active cells.
    int64_t simplices(const Mesh& m, IntervalSlab& out) const {
        const int d = view.shape.dim - 1;
        const size_t corners = static_cast<size_t>(d + 1), ns = m.num_simplices();
        std::array<int64_t, kMaxGridDim> cell{}, last_cell{};
        last_cell.fill(-1);
        int64_t active = 0;
        for (size_t s = 0; s < ns; ++s) {
            const uint64_t* v = m.simplices.data() + s * corners;
            int64_t layer = INT64_MAX;
            uint64_t band = UINT64_MAX;
            for (size_t j = 0; j < corners; ++j) layer = std::min(layer, where[v[j]].layer), band = std::min(band, where[v[j]].level);
            if (layer < first_cell || layer >= end_cell) continue;
            cell.fill(INT64_MAX);
            for (size_t j = 0; j < corners; ++j) {
                uint64_t rest = m.edge_of_vertex[v[j]] / corners;
                for (int a = 0; a <= d; ++a) {
                    cell[a] = std::min(cell[a], static_cast<int64_t>(rest % static_cast<uint64_t>(view.shape.size[a])));
                    rest /= static_cast<uint64_t>(view.shape.size[a]);
                }
            }
            active += cell != last_cell;
            last_cell = cell;
            const size_t at = out.mesh.simplices.size();
            for (size_t j = 0; j < corners; ++j) {
                if (id[v[j]] == kGhost) throw std::logic_error("interval slab: a simplex of the slab names a vertex outside it");
                out.mesh.simplices.push_back(id[v[j]]);
            }
            // The hull below: interval_volume's swap, to keep the projection positive.
            if (options.hull_below) std::swap(out.mesh.simplices[at], out.mesh.simplices[at + 1]);
            out.mesh.band.push_back(static_cast<int32_t>(band));
            ++out.band_simplices[band];
        }
        return active;
    }
};

}  // namespace

void interval_slab(Extractor& extractor, const GridShape& whole, const HeldLayers& held, std::span<const double> levels, const IntervalOptions& options,
                   int64_t first_cell, int64_t end_cell, IntervalSlab& out, ExtractStats* stats) {
    check_levels(levels);
    const GridShape lifted_whole = interval_grid(whole, static_cast<int64_t>(levels.size()));
    if (needs_world_finish(whole)) throw std::invalid_argument("interval volume slabs are extracted on uniform increasing axes");
    const int d = whole.dim;
    const size_t n = levels.size();
    const SlabReach reach = slab_reach(whole, first_cell, end_cell);
    out.mesh = SolidMesh{};
    out.mesh.dim = d;
    out.level_vertices.assign(n, 0);
    out.band_simplices.assign(n - 1, 0);
    out.next_level_vertices.assign(n, 0);
    out.next_positions.clear();
    if (stats) *stats = {};
    if (first_cell == end_cell) return;

    // F(x, k) = f(x) - l_k over the reach (interval_volume's lifted view).
    const ScalarField f = layer_field(whole, held, reach.first, reach.last);
    ScalarField view = f;
    view.shape = interval_grid(f.shape, static_cast<int64_t>(n));
    view.stride[d] = 0;
    Mesh m;
    extractor.extract(view, {.pure_hull = options.pure_hull, .layer_levels = levels, .layers_below = options.hull_below}, m);

    const uint64_t layer_vertices = static_cast<uint64_t>(f.shape.num_vertices() / f.shape.size[d - 1]);
    const ReachGrid at{static_cast<uint64_t>(d + 1), static_cast<uint64_t>(f.shape.num_vertices()), layer_vertices, static_cast<uint64_t>(whole.num_vertices()),
                       reach.first};
    SlabCut cut{view, levels, options, first_cell, end_cell, reach.first, end_cell == whole.size[d - 1] - 1, {}, {}};
    cut.vertices(m, at, out);
    const int64_t active = cut.simplices(m, out);
    if (stats) {
        const int64_t layer_cells = lifted_whole.num_cells() / (whole.size[d - 1] - 1) / static_cast<int64_t>(n - 1);
        *stats = {.cells = (end_cell - first_cell) * layer_cells * static_cast<int64_t>(n - 1), .active_cells = active};
    }
}

void number_interval_slab(IntervalSlab& slab, std::span<const uint64_t> level_first, std::span<const uint64_t> next_level_first) {
    const size_t n = slab.level_vertices.size();
    if (level_first.size() != n || (next_level_first.size() != n && !next_level_first.empty()))
        throw std::invalid_argument("number_interval_slab: a first vertex a level");
    // Each id's level by the runs' ends (few levels: a linear search).
    std::vector<uint64_t> own_end(n), next_end(n);
    const uint64_t owned = slab.owned();
    for (size_t k = 0; k < n; ++k)
        own_end[k] = (k ? own_end[k - 1] : 0) + slab.level_vertices[k], next_end[k] = (k ? next_end[k - 1] : owned) + slab.next_level_vertices[k];
    for (uint64_t& v : slab.mesh.simplices) {
        const bool next = v >= owned;
        const std::vector<uint64_t>& ends = next ? next_end : own_end;
        size_t k = 0;
        while (k < n && v >= ends[k]) ++k;
        if (k == n || (next && next_level_first.empty())) throw std::logic_error("number_interval_slab: a vertex id past the slab's and the next slab's");
        const uint64_t run_start = ends[k] - (next ? slab.next_level_vertices[k] : slab.level_vertices[k]);
        v = (next ? next_level_first[k] : level_first[k]) + (v - run_start);
    }
}

std::vector<std::vector<uint64_t>> interval_run_starts(const std::vector<std::vector<uint64_t>>& counts) {
    std::vector<std::vector<uint64_t>> first(counts.size());
    const size_t runs = counts.empty() ? 0 : counts[0].size();
    uint64_t at = 0;
    for (size_t k = 0; k < runs; ++k)
        for (size_t p = 0; p < counts.size(); ++p) {
            first[p].push_back(at);
            at += counts[p].at(k);
        }
    return first;
}

}  // namespace isohull
