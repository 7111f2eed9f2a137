// Slices of an isosurface: the intersection of a (d-1)-simplicial mesh in R^d with a hyperplane,
// a (d-2)-simplicial mesh in R^(d-1). A 3D field over time is one 4D field; its 4D isosurface
// sliced at t = c is the surface at time c, between stored time steps too (the paper's §5.1).
//
// Each mesh simplex with p vertices below the plane and q above (p, q >= 1) meets it in a
// product of simplices, Delta^(p-1) x Delta^(q-1), triangulated by the staircase rule with the
// below and the above vertices each sorted by their global vertex id: simplices sharing a face
// cut it alike, so the slice has no cracks. The slice's orientation is derived from the vertex
// order and the sides, without floating determinants: like the extraction's, each slice simplex's
// normal (within the plane, in the output coordinates) points towards lower field values.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

namespace slice_detail {
struct Scratch;
}

// The points x of R^dim with normal . x = offset. "Below" is normal . x < offset.
struct Hyperplane {
    int dim = 0;
    std::array<double, kMaxGridDim> normal{};
    double offset = 0;

    // x_a = value. Throws std::invalid_argument for an axis outside [0, dim).
    static Hyperplane axis(int dim, int a, double value);
    // Throws std::invalid_argument for a dimension outside [1, kMaxGridDim], a normal of another
    // length, a zero or non-finite normal or a non-finite offset.
    static Hyperplane through(int dim, std::span<const double> normal, double offset);

    // The axis a when the normal has one non-zero component, a; otherwise -1.
    int aligned_axis() const;
};

// Throws std::invalid_argument naming what is wrong with h (as Hyperplane::through does).
void check_hyperplane(const Hyperplane& h);

// The output coordinates: slice vertex x (a point of the plane) has coordinates f_i . x for
// i = 0 .. dim-2, where f_0 .. f_(dim-2) are the rows returned here, an orthonormal basis of the
// plane's directions: Gram-Schmidt, after the unit normal, of the standard basis vectors
// without e_k, in axis order, where k is the axis of the normal's largest component (the first
// such). For an axis plane x_a = c the rows are e_0 .. e_(a-1), e_(a+1) .. e_(dim-1) exactly: the
// coordinates are x's own without x_a. A point of R^dim back from coordinates y:
// x = sum_i y_i f_i + offset * normal / |normal|^2.
std::array<std::array<double, kMaxGridDim>, kMaxGridDim - 1> slice_frame(const Hyperplane& h);

// edge_of_vertex of a slice vertex that names no grid face (see slice_mesh).
inline constexpr uint64_t kNoGridEdge = UINT64_MAX;

struct SliceOptions {
    // The grid the mesh was extracted from (its edge_of_vertex names that grid's edges). With it,
    // a slice by an axis plane x_a = c names in edge_of_vertex a face of sliced_grid(grid, a) that
    // holds the vertex, as lower_vertex * (dim - 1) + axis: the smallest grid face holding both
    // grid edges of the crossed mesh edge, by its lowest vertex and lowest free axis (for a vertex
    // on a grid edge, exactly that edge; a vertex on a grid vertex takes an axis along which that
    // vertex is inside the grid where there is one). validate_mesh(slice, sliced_grid(grid, a))
    // then checks the slice's boundary against the grid's. Without a grid, or for any other
    // plane, every vertex has kNoGridEdge.
    std::optional<GridShape> grid;
};

// The slice of `mesh` (dim >= 2) by h (h.dim == mesh.dim): a mesh of dimension mesh.dim - 1, in
// the coordinates of slice_frame(h).
//
// - Vertices: one per crossed mesh edge (identified by the edge's two vertex ids), at the point
//   where the plane cuts it, interpolated in double from the float endpoints (from the endpoint
//   of lower id) and rounded to float once.
// - Vertices on the plane (normal . x == offset, computed in double from the float position):
//   the plane is taken at offset + epsilon, so they count as below, unless no vertex of the
//   mesh's simplices lies above it (the plane is at the mesh's largest extent along the
//   normal); then at offset - epsilon, and they count as above. An edge from such a vertex
//   crosses at the vertex itself: its coordinates, no interpolation. The crossings at one such
//   vertex are welded into one slice vertex, sheet by sheet (those joined through the simplices
//   at the vertex), and pieces that then repeat a vertex are dropped; pieces lying in a mesh
//   face in the plane that come twice (from both sides of a fold along the plane) are dropped
//   both. Slicing a 4D isosurface at a stored time step (at the coordinate snap_to_grid gives)
//   therefore gives that frame's own 3D isosurface, by Lemma 2 (the pure-hull one: the 3D
//   default table's opposite-corner exception belongs to the 3-cube alone).
//   Where welding would pinch the slice (the surface has a saddle at the plane, along a mesh
//   face in it: a ridge in three or more pieces, or a vertex whose link falls apart), that
//   vertex's crossings stay apart: one slice vertex per crossed edge, all at its position, and
//   pieces of zero size there, the perturbed plane's topology (as the extractors keep it at
//   grid values equal to the isovalue), which is a manifold. (A pinch those two tests miss, say
//   a vertex link in one part that is no sphere or disk, stays.)
// - Order: vertices by their first crossing (by mesh simplex, then below vertex, then above
//   vertex, each side by id); simplices by mesh simplex, then staircase path (in the order of
//   their step masks, a bit a below step). The same input gives the same bytes.
// Throws std::invalid_argument for a mesh of dimension below 2, a plane of another dimension
// or a bad plane.
Mesh slice_mesh(const Mesh& mesh, const Hyperplane& h, const SliceOptions& options = {});

// Scratch arrays kept between slices: with a workspace and a reused output mesh, repeated
// slices (an animation through time) touch no fresh memory. Contents are not kept.
class SliceWorkspace {
public:
    SliceWorkspace();
    ~SliceWorkspace();
    SliceWorkspace(SliceWorkspace&&) noexcept;
    SliceWorkspace& operator=(SliceWorkspace&&) noexcept;
    slice_detail::Scratch& scratch() { return *scratch_; }  // the library's

private:
    std::unique_ptr<slice_detail::Scratch> scratch_;
};

// The same into `out`, reusing its capacity and the workspace's.
void slice_mesh(const Mesh& mesh, const Hyperplane& h, const SliceOptions& options, Mesh& out, SliceWorkspace& workspace);

// The grid without axis a (a lower-dimensional grid of the same spacing, origin and
// coordinates per axis).
GridShape sliced_grid(const GridShape& grid, int a);

// The coordinate of grid layer k along axis a as the extractors compute a grid vertex's
// coordinate, in float: float(origin[a]) + float(spacing[a]) * float(k), or float(c[k]) on a
// rectilinear axis.
double grid_coordinate(const GridShape& grid, int a, int64_t k);

// How far a value may be from a grid layer along axis a and still be that layer: float
// rounding of the axis's coordinates (2^-18 of their magnitude and extent).
double grid_tolerance(const GridShape& grid, int a);

// The grid interval [k, k + 1] along axis a that holds value (clamped to the grid), uniform or
// rectilinear, increasing or decreasing.
int64_t grid_interval(const GridShape& grid, int a, double value);

// value, or the grid_coordinate of the grid layer along axis a within float rounding of it
// (2^-18 of the axis's extent): slicing at a stored layer hits the mesh vertices there exactly.
double snap_to_grid(const GridShape& grid, int a, double value);

// Time t of grid's time axis (the last) as a fractional index: k at stored step k (within
// snap_to_grid's rounding), k + (t - t_k) / (t_(k+1) - t_k) between, the affine map of each
// layer, so a slice of a mesh extracted in index time is the slice at t of grid's mesh.
double index_time(const GridShape& grid, double t);

// The grid the direct paths (isohull extract --at-t and --frames, morph, Python's slice_time) extract on and slice: grid with its time
// axis in index units (spacing 1, no coordinates), the one time's nearest layer at 0 when
// `times` has one, else layer 0. The mesh never leaves the process and the slices leave t out,
// so only precision changes: float positions near a large time (hours, thousands of them)
// cannot tell a crossing a hair from a step from the step, and near 0 they can.
GridShape slicing_grid(const GridShape& grid, std::span<const double> times);

// Time layers, t the slowest axis (d-1): simplices of layer k come from the cells between
// t-index k and k+1. A simplex's layer is the smallest t-index of the lower grid vertices of its
// vertices' edges. Returns grid.size[d-1] + 1 offsets: the simplices of layer k are
// [offsets[k], offsets[k+1]). An extracted mesh is in layer order already (cells in linear
// order); throws std::invalid_argument for a mesh out of layer order, of another dimension than
// the grid's, or naming edges outside the grid. One pass over the simplices.
std::vector<uint64_t> layer_offsets(const Mesh& mesh, const GridShape& grid);

// slice_mesh(mesh, Hyperplane::axis(d, d - 1, t), {.grid = grid}), byte for byte, from the
// simplices of the one or two layers whose time range holds t alone: its time depends on those
// layers' sizes, not on the number of time steps (no pass over the whole mesh). The mesh must
// be extracted from `grid` (every vertex used, on its grid edge) and `offsets` its
// layer_offsets. Throws std::invalid_argument for offsets of another size or total, or for t
// outside the grid's time range (beyond float rounding).
Mesh slice_time(const Mesh& mesh, const GridShape& grid, std::span<const uint64_t> offsets, double t);
void slice_time(const Mesh& mesh, const GridShape& grid, std::span<const uint64_t> offsets, double t, Mesh& out, SliceWorkspace& workspace);

// slice_time at many times of one mesh (an animation, a time slider), byte for byte, and about
// twice as fast where several slices fall in one run of layers: what does not depend on t is
// kept for the last two runs sliced more than once (each simplex's vertices sorted, its edges
// numbered, the grid edges of its vertices decoded; about 40 bytes a tetrahedron and 4 an
// edge), so a slice there sorts nothing and finds its crossings' vertices by edge number
// instead of through a map. The second slice in a run builds that index (about 1.5 plain
// slices); a lone slice is a plain one. The mesh must outlive the slicer and not change; the
// grid and offsets are copied. Throws as slice_time does.
class TimeSlicer {
public:
    TimeSlicer(const Mesh& mesh, const GridShape& grid, std::span<const uint64_t> offsets);
    ~TimeSlicer();
    TimeSlicer(TimeSlicer&&) noexcept;
    TimeSlicer& operator=(TimeSlicer&&) noexcept;

    void slice(double t, Mesh& out);
    Mesh slice(double t);
    // Whether `offsets` are the ones given at construction.
    bool has_offsets(std::span<const uint64_t> offsets) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace isohull
