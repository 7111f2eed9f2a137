#include <isohull/interval/interval_volume.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include <isohull/support/piece_pool.hpp>

namespace isohull {

namespace {

// The lifted field's signs, where a backend needs them stored, are at most n floats a grid vertex
// (with NaN): refused past this, as the readers refuse a volume past it.
constexpr uint64_t kMaxLiftedBytes = uint64_t(64) << 30;

// Band k is lifted layer k, and the simplices come in lifted cell order, so the bands are
// runs: each boundary found by bisection on a simplex's layer (the lowest layer of its
// vertices' edges), not by a pass over the mesh.
OutputVector<int32_t> bands(const Mesh& lifted, const GridShape& grid, size_t layers) {
    const int c = lifted.dim;
    const size_t ns = lifted.num_simplices();
    const auto frame = static_cast<uint64_t>(grid.num_vertices());
    auto layer = [&](size_t s) {
        uint64_t k = UINT64_MAX;
        for (int j = 0; j < c; ++j) k = std::min(k, lifted.edge_of_vertex[lifted.simplices[s * c + j]] / static_cast<uint64_t>(c) / frame);
        return k;
    };
    OutputVector<int32_t> band(ns, 0);
    size_t begin = 0;
    for (size_t k = 1; k + 1 < layers && begin < ns; ++k) {
        size_t lo = begin, hi = ns;  // the first simplex of layer k or above
        while (lo < hi) {
            const size_t mid = lo + (hi - lo) / 2;
            if (layer(mid) < k) lo = mid + 1;
            else hi = mid;
        }
        std::fill(band.begin() + static_cast<int64_t>(lo), band.end(), static_cast<int32_t>(k));
        begin = lo;
    }
    return band;
}

// Vertex v's first D of its D + 1 coordinates moved to v * D, in place: they go where its D + 1
// began, at or before any that a later vertex reads. With D known to the compiler a vertex is
// a fixed-size copy (a move or two), where a loop over a run-time d did D loads and stores and
// their index arithmetic (one-shot runs, medians: the 128^3 sphere band's 0.10 M vertices
// 0.24 -> 0.18 ms, the gyroid band's 0.29 M 0.77 -> 0.55 ms).
template <int D>
void drop_last_coordinate(float* p, size_t vertices) {
    static_assert(D + 1 <= kMaxGridDim);
    for (size_t v = 0; v < vertices; ++v) {
        float c[D];
        std::memcpy(c, p + v * (D + 1), sizeof c);
        std::memcpy(p + v * D, c, sizeof c);
    }
}

}  // namespace

GridShape interval_grid(const GridShape& grid, int64_t levels) {
    check_grid_shape(grid);
    if (grid.dim >= kMaxGridDim)
        throw std::invalid_argument("an interval volume adds an axis: give a field of 1 to " + std::to_string(kMaxGridDim - 1) + " dimensions, not " + std::to_string(grid.dim));
    if (levels < 2) throw std::invalid_argument("an interval volume needs two levels or more, not " + std::to_string(levels));
    GridShape lifted = grid;
    const int d = grid.dim;
    lifted.dim = d + 1;
    lifted.size[d] = levels;
    lifted.origin[d] = 0;
    lifted.spacing[d] = 1;
    lifted.coordinates[d].clear();
    return lifted;
}

void check_levels(std::span<const double> levels) {
    if (levels.size() < 2) throw std::invalid_argument("an interval volume needs two levels or more, not " + std::to_string(levels.size()));
    for (size_t k = 0; k < levels.size(); ++k) {
        if (!std::isfinite(levels[k])) throw std::invalid_argument("level " + std::to_string(k) + " is not finite");
        if (k && !(levels[k - 1] < levels[k]))
            throw std::invalid_argument("levels must increase strictly: level " + std::to_string(k - 1) + " (" + std::to_string(levels[k - 1]) + ") is not below level " +
                                        std::to_string(k) + " (" + std::to_string(levels[k]) + ")");
    }
}

SolidMesh interval_volume(Extractor& extractor, const ScalarField& field, std::span<const double> levels, const IntervalOptions& options, ExtractStats* stats) {
    check_levels(levels);
    const GridShape lifted = interval_grid(field.shape, static_cast<int64_t>(levels.size()));
    const auto vertices = static_cast<uint64_t>(field.shape.num_vertices());
    if (vertices > kMaxLiftedBytes / sizeof(float) / levels.size())
        throw std::invalid_argument(std::to_string(levels.size()) + " levels over " + std::to_string(vertices) + " grid vertices: the lifted field would exceed 64 GiB");
    // The paper's lifted field F(x, k) = f(x) - l_k, read straight from f: its last axis has
    // stride 0 and a level per layer (ExtractOptions::layer_levels).
    ScalarField view = field;
    view.shape = lifted;
    view.stride[field.shape.dim] = 0;
    Mesh mesh;
    extractor.extract(view, {.pure_hull = options.pure_hull, .layer_levels = levels, .layers_below = options.hull_below}, mesh, stats);
    const int d = field.shape.dim;
    SolidMesh out;
    out.dim = d;
    const size_t nv = mesh.num_vertices(), ns = mesh.num_simplices();
    // Projected by dropping the last coordinate.
    auto project = [&] {
        switch (d) {
            case 1: drop_last_coordinate<1>(mesh.positions.data(), nv); break;
            case 2: drop_last_coordinate<2>(mesh.positions.data(), nv); break;
            case 3: drop_last_coordinate<3>(mesh.positions.data(), nv); break;
            case 4: drop_last_coordinate<4>(mesh.positions.data(), nv); break;
            default: drop_last_coordinate<5>(mesh.positions.data(), nv); break;
        }
        mesh.positions.resize(nv * static_cast<size_t>(d));
    };
    // The projection and the bands touch different arrays, both long out of cache after the
    // simplex pass: with a second thread they run side by side. Starting it costs about what it
    // saves at half a million vertices and simplices (measured, one-shot runs of `interval`,
    // median: the 128^3 sphere band's 0.59 M, 0.50 ms alone and 0.67 ms side by side; the
    // gyroid's 1.57 M, 1.5 and 0.8 ms), so it starts from a million. The hull below's swap
    // takes a thread per 64 Ki simplices.
    const int side_by_side = std::min(2, PiecePool::threads_for(options.threads, static_cast<int64_t>(nv + ns), int64_t(1) << 19));
    PiecePool pool(std::max(side_by_side, options.hull_below ? PiecePool::threads_for(options.threads, static_cast<int64_t>(ns), 65536) : 1));
    pool.run(2, [&](int64_t task, int64_t, bool) {
        if (task == 0) project();
        else out.band = bands(mesh, field.shape, levels.size());
    });
    out.positions = std::move(mesh.positions);
    // The hull below: F increases along the last axis, the lifted normals point down.
    if (options.hull_below)
        pool.run(static_cast<int64_t>(ns), [&](int64_t begin, int64_t end, bool) {
            for (auto s = static_cast<size_t>(begin); s < static_cast<size_t>(end); ++s) std::swap(mesh.simplices[s * (d + 1)], mesh.simplices[s * (d + 1) + 1]);
        });
    out.simplices = std::move(mesh.simplices);
    out.edge_of_vertex = std::move(mesh.edge_of_vertex);
    return out;
}

}  // namespace isohull
