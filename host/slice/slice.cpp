// slice_mesh over the whole mesh; time layers and slice_time over the layers at one time.
#include <isohull/slice/slice.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "runs.hpp"
#include "slicer.hpp"

namespace isohull {

using slice_detail::Slicer;

namespace {

// Simplices [begin, end) by `slicer`, then finished. With nothing above the plane it is at the
// mesh's top, where offset + epsilon meets nothing, and the vertices on it are sliced from below
// instead (slice_again_from_below; later_above: simplices past the run have vertices above).
void cut_run(Slicer& slicer, uint64_t begin, uint64_t end, bool later_above) {
    slicer.run(begin, end, false);
    if (slice_detail::slice_again_from_below(slicer.saw_above(), slicer.saw_on(), later_above)) {
        slicer.reset();
        slicer.run(begin, end, true);
    }
    slicer.finish();
}

}  // namespace

SliceWorkspace::SliceWorkspace() : scratch_(std::make_unique<slice_detail::Scratch>()) {}
SliceWorkspace::~SliceWorkspace() = default;
SliceWorkspace::SliceWorkspace(SliceWorkspace&&) noexcept = default;
SliceWorkspace& SliceWorkspace::operator=(SliceWorkspace&&) noexcept = default;

Mesh slice_mesh(const Mesh& mesh, const Hyperplane& h, const SliceOptions& options) {
    Mesh out;
    SliceWorkspace workspace;
    slice_mesh(mesh, h, options, out, workspace);
    return out;
}

void slice_mesh(const Mesh& mesh, const Hyperplane& h, const SliceOptions& options, Mesh& out, SliceWorkspace& workspace) {
    check_hyperplane(h);
    Slicer slicer(mesh, h, options.grid, workspace.scratch(), out);
    cut_run(slicer, 0, mesh.num_simplices(), false);
}

std::vector<uint64_t> layer_offsets(const Mesh& mesh, const GridShape& grid) {
    check_grid_shape(grid);
    const int d = grid.dim;
    if (mesh.dim != d) throw std::invalid_argument("the grid is " + std::to_string(d) + "D; the mesh is " + std::to_string(mesh.dim) + "D");
    const uint64_t frame = static_cast<uint64_t>(grid.num_vertices() / grid.size[d - 1]);  // vertices per time step
    const uint64_t limit = static_cast<uint64_t>(grid.num_vertices()) * static_cast<uint64_t>(d);
    const auto layers = static_cast<uint64_t>(grid.size[d - 1]);
    std::vector<uint64_t> offsets(layers + 1, 0);
    uint64_t current = 0;
    const uint64_t n = mesh.num_simplices(), nv = mesh.num_vertices();
    for (uint64_t s = 0; s < n; ++s) {
        uint64_t layer = UINT64_MAX;
        for (int j = 0; j < d; ++j) {
            const uint64_t v = mesh.simplices[s * d + j];
            if (v >= nv || v >= mesh.edge_of_vertex.size()) throw std::invalid_argument("simplex " + std::to_string(s) + " names a missing vertex");
            const uint64_t e = mesh.edge_of_vertex[v];
            if (e >= limit) throw std::invalid_argument("vertex " + std::to_string(v) + " names an edge outside the grid");
            layer = std::min(layer, e / static_cast<uint64_t>(d) / frame);
        }
        if (layer < current)
            throw std::invalid_argument("simplex " + std::to_string(s) + " is in time layer " + std::to_string(layer) + ", after layer " + std::to_string(current) +
                                        ": the mesh is not in time order");
        for (; current < layer; ++current) offsets[current + 1] = s;
    }
    for (; current < layers; ++current) offsets[current + 1] = n;
    return offsets;
}

namespace {

struct LayerRange {
    uint64_t first = 0, last = 0;  // layers [first, last]
    bool empty = true;
};

// The layers whose time range, widened by float rounding, holds t: the others have every
// vertex strictly on one side of it.
LayerRange layers_at(const GridShape& grid, double t) {
    const int a = grid.dim - 1;
    const int64_t n = grid.size[a];
    const double first = grid.coordinate(a, 0), last = grid.coordinate(a, n - 1);
    const double tol = grid_tolerance(grid, a);
    const double lo = std::min(first, last), hi = std::max(first, last);
    if (!(t >= lo - tol && t <= hi + tol)) {
        char what[160];
        std::snprintf(what, sizeof what, "time %.9g is outside the data (%.9g to %.9g)", t, lo, hi);
        throw std::invalid_argument(what);
    }
    LayerRange r;
    if (n < 2) return r;
    const int64_t k = grid_interval(grid, a, t);
    for (int64_t j = std::max<int64_t>(0, k - 1); j <= std::min<int64_t>(n - 2, k + 1); ++j) {
        const double g0 = grid.coordinate(a, j), g1 = grid.coordinate(a, j + 1);
        if (t < std::min(g0, g1) - tol || t > std::max(g0, g1) + tol) continue;
        if (r.empty) r.first = static_cast<uint64_t>(j);
        r.last = static_cast<uint64_t>(j);
        r.empty = false;
    }
    return r;
}

}  // namespace

Mesh slice_time(const Mesh& mesh, const GridShape& grid, std::span<const uint64_t> offsets, double t) {
    Mesh out;
    SliceWorkspace workspace;
    slice_time(mesh, grid, offsets, t, out, workspace);
    return out;
}

void slice_time(const Mesh& mesh, const GridShape& grid, std::span<const uint64_t> offsets, double t, Mesh& out, SliceWorkspace& workspace) {
    const slice_detail::TimeRun run = slice_detail::time_run(mesh, grid, offsets, t);
    Slicer slicer(mesh, run.plane, grid, workspace.scratch(), out);
    if (run.empty) return;
    cut_run(slicer, run.begin, run.end, run.later_above);
}

struct TimeSlicer::Impl {
    const Mesh& mesh;
    GridShape grid;
    std::vector<uint64_t> offsets;
    SliceWorkspace workspace;
    std::array<slice_detail::LayerIndex, 2> indexes;  // the runs indexed last, [0] the latest
    std::array<uint64_t, 2> once{UINT64_MAX, UINT64_MAX};  // the run sliced last without an index

    // The index of run [begin, end), built on its second slice in a row or after one indexed:
    // a single slice does not pay for it. Null for none.
    slice_detail::LayerIndex* index(uint64_t begin, uint64_t end) {
        for (int k = 0; k < 2; ++k)
            if (indexes[k].begin == begin && indexes[k].end == end && indexes[k].dim != 0) {
                if (k == 1) std::swap(indexes[0], indexes[1]);
                return &indexes[0];
            }
        if (once != std::array<uint64_t, 2>{begin, end}) {
            once = {begin, end};
            return nullptr;
        }
        std::swap(indexes[0], indexes[1]);
        if (!slice_detail::build_layer_index(mesh, begin, end, grid.dim - 1, workspace.scratch().crossings, indexes[0])) return nullptr;
        return &indexes[0];
    }
};

TimeSlicer::TimeSlicer(const Mesh& mesh, const GridShape& grid, std::span<const uint64_t> offsets)
    : impl_(std::make_unique<Impl>(Impl{.mesh = mesh, .grid = grid, .offsets = {offsets.begin(), offsets.end()}})) {
    check_grid_shape(grid);
}

TimeSlicer::~TimeSlicer() = default;
TimeSlicer::TimeSlicer(TimeSlicer&&) noexcept = default;
TimeSlicer& TimeSlicer::operator=(TimeSlicer&&) noexcept = default;

bool TimeSlicer::has_offsets(std::span<const uint64_t> offsets) const { return std::ranges::equal(offsets, impl_->offsets); }

Mesh TimeSlicer::slice(double t) {
    Mesh out;
    slice(t, out);
    return out;
}

void TimeSlicer::slice(double t, Mesh& out) {
    Impl& x = *impl_;
    const slice_detail::TimeRun run = slice_detail::time_run(x.mesh, x.grid, x.offsets, t);
    slice_detail::LayerIndex* index = run.empty ? nullptr : x.index(run.begin, run.end);
    Slicer slicer(x.mesh, run.plane, x.grid, x.workspace.scratch(), out, index);
    if (run.empty) return;
    cut_run(slicer, run.begin, run.end, run.later_above);
}

double index_time(const GridShape& grid, double t) {
    const int a = grid.dim - 1;
    if (grid.size[a] < 2) return 0;
    const double s = snap_to_grid(grid, a, t);
    const int64_t k = grid_interval(grid, a, s);
    const double t0 = grid_coordinate(grid, a, k), t1 = grid_coordinate(grid, a, k + 1);
    if (s == t0) return double(k);
    if (s == t1) return double(k + 1);
    return double(k) + std::clamp((s - t0) / (t1 - t0), 0.0, 1.0);
}

GridShape slicing_grid(const GridShape& grid, std::span<const double> times) {
    GridShape g = grid;
    const int a = grid.dim - 1;
    g.origin[a] = times.size() == 1 ? -std::round(index_time(grid, times[0])) : 0;
    g.spacing[a] = 1;
    g.coordinates[a].clear();
    return g;
}

namespace slice_detail {

TimeRun time_run(const Mesh& mesh, const GridShape& grid, std::span<const uint64_t> offsets, double t) {
    check_grid_shape(grid);
    const int d = grid.dim;
    if (d < 2 || mesh.dim != d) throw std::invalid_argument("slice_time needs a mesh and a grid of one dimension, 2 or more");
    const bool uniform_time = grid.coordinates[d - 1].empty();
    if (uniform_time && (grid.spacing[d - 1] == 0 || !std::isfinite(grid.spacing[d - 1]))) throw std::invalid_argument("the grid's time spacing is zero");
    const auto layers = static_cast<uint64_t>(grid.size[d - 1]);
    if (offsets.size() != layers + 1 || offsets.front() != 0 || offsets.back() != mesh.num_simplices())
        throw std::invalid_argument("the layer offsets do not match the mesh and grid (" + std::to_string(offsets.size()) + " offsets for " +
                                    std::to_string(layers) + " time steps)");
    TimeRun run{.plane = Hyperplane::axis(d, d - 1, t)};
    const LayerRange r = layers_at(grid, t);
    if (r.empty) return run;
    run.begin = offsets[r.first];
    run.end = offsets[r.last + 1];
    run.empty = false;
    if (run.begin > run.end || run.end > mesh.num_simplices()) throw std::invalid_argument("the layer offsets decrease");
    const bool forward = uniform_time ? grid.spacing[d - 1] > 0 : grid.coordinate(d - 1, grid.size[d - 1] - 1) > grid.coordinate(d - 1, 0);
    run.later_above = forward ? run.end < mesh.num_simplices() : run.begin > 0;
    return run;
}

void check_slice(const Mesh& mesh, const Hyperplane& h, const std::optional<GridShape>& grid) {
    if (mesh.dim < 2) throw std::invalid_argument("slicing needs a mesh of dimension 2 or more; this one is " + std::to_string(mesh.dim) + "D");
    if (h.dim != mesh.dim) throw std::invalid_argument("a " + std::to_string(h.dim) + "D hyperplane cannot slice a " + std::to_string(mesh.dim) + "D mesh");
    if (grid && grid->dim != mesh.dim) throw std::invalid_argument("the grid is " + std::to_string(grid->dim) + "D; the mesh is " + std::to_string(mesh.dim) + "D");
}

}  // namespace slice_detail

}  // namespace isohull
