// Interval volumes (the paper's §5.2 and §5.4): the region {l_0 <= f <= l_(n-1)} of a
// d-dimensional field f (d = 1 to 5), cut into the bands [l_k, l_(k+1)], as one conforming
// d-simplicial mesh (SolidMesh: triangles in 2D, tetrahedra in 3D, 4-simplices in 4D).
//
// Construction. F(x, k) = f(x) - l_k on the lifted grid: f's grid and a last axis k = 0 ..
// n-1 (interval_grid), linear in between as the extractor's interpolation is. Its isosurface
// F = 0 (the extractor's, any backend: the same bytes) is a d-manifold in R^(d+1) that meets
// every line along the last axis once, so dropping the last coordinate maps it one to one onto
// the interval volume; layer k of the lifted mesh (cells between k and k + 1) is band k.
//
// - Labels: a lifted vertex (x, k) is positive when double(f(x)) >= l_k, the extractor's rule
//   for f at l_k. F is not stored: the extractor reads f through a last axis of stride 0 with
//   a level per layer (ExtractOptions::layer_levels; NaN in f empties the cells around it in
//   every layer, as in extraction). The Vulkan shaders, which label against one isovalue, get
//   the signs stored (+1 and -1, int8 or float with NaN) from Extractor; the table depends on
//   signs alone, so the mesh is the same. As l_k increases with k, a positive (x, k + 1) has a positive
//   (x, k) below it; the cube's opposite-corner exception (two diametrically opposite corners
//   alone positive) never arises in a lifted cube, so the default table and pure_hull give the
//   same mesh. (A facet of the lifted cube is a cube of f's grid, which may have the
//   exception: the boundary on the first and last layers is f's pure-hull isosurface.)
// - Positions are then those of f's own extraction, bit for bit: a vertex on a spatial edge of
//   layer k is placed as the extractor places f's vertex at isovalue l_k (float
//   interpolation, rectilinear axes included; one formula for every backend, layered_edge_t in
//   core/axis_coordinates.hpp); a vertex on a last-axis edge (x, k)-(x, k + 1) (where
//   l_k <= f(x) < l_(k+1)) projects to the grid vertex x itself. So the boundary on
//   layer 0 and on layer n-1 is exactly f's pure-hull isosurface at l_0 and at l_(n-1) (the
//   paper's Lemma 2: the lifted surface restricted to a facet of the lifted grid is that
//   facet's own).
// - Orientation. The extractor orients each simplex with det[v1 - v0, ..., vd - v0, N] > 0,
//   N the normal towards lower F. Expanding that determinant along its last column, the
//   coefficient of N's last component is det[p1 - p0, ..., pd - p0] of the projected
//   vertices, and N = w / |w| for the generalised cross product w of the frame, so
//   det[P] = |w| N_last. F decreases along the last axis (l_k increases), so N_last > 0 and
//   the projected simplex, in the extractor's vertex order, is positively oriented. A simplex
//   has zero volume where f equals a level at a grid vertex (two vertices then project to the
//   same point).
// - Folds. That holds exactly for the table's patches on edge midpoints, where many lifted
//   simplices are vertical (zero projected volume). Moving the vertices to their interpolated
//   positions tilts those either way: in 3D and 4D, on rough fields, some slivers come out
//   with negative volume (the lifted surface is then not a graph over R^d there, and the
//   projection folds): 311 of 18,864 tetrahedra for a random 13^3 field between -0.2 and 0.1,
//   2 of 31,644 for the distance from the centre of a 40 x 36 x 32 grid between 10 and 12,
//   none for the squared distance in the tests. The signed volumes still add up to the volume
//   between the two boundary surfaces; validate_solid_mesh reports the inverted simplices.
// - Memory: on the CPU nothing beyond the extraction's own scratch (a few bits a lifted
//   vertex) and the lifted mesh (d + 1 coordinates a vertex), projected in place; on Vulkan
//   also the stored signs, n bytes per grid vertex (n floats where f has NaN).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/core/slabs.hpp>
#include <isohull/extractor.hpp>

namespace isohull {

// f's grid with a last axis of `levels` vertices at 0, 1, ..., levels - 1 (spacing 1, no
// coordinates): the grid of F, whose edges the interval volume's edge_of_vertex names
// (lower_vertex * (d + 1) + axis; axis d: a last-axis edge, the vertex on grid vertex x).
GridShape interval_grid(const GridShape& grid, int64_t levels);

// Throws std::invalid_argument unless there are at least two levels, all finite and strictly
// increasing; the message names the first pair at fault.
void check_levels(std::span<const double> levels);

struct IntervalOptions {
    bool pure_hull = false;  // passed on to the extraction (the same mesh: see above)
    // The lifted hull around the vertices below each level (f(x) < l_k positive), as the
    // paper's implementation labels them: its counts (4,204 tetrahedra and 1,496 vertices for
    // the §5.2 example) come from this side; the default side gives 4,184 and the same
    // vertices. The lifted normals then point towards lower t, so each simplex's first two
    // vertices are swapped to keep the projection positive. The boundary on the first and
    // last layers is then the isosurface of -f at -l (the same positions; the triangulation
    // of the other side's hull).
    bool hull_below = false;
    int threads = 1;         // for the projection, the bands and the hull below (the extractor has its own)
};

// The interval volume of `field` (1 to 5 dimensions) between the levels, band k between
// levels[k] and levels[k + 1] (SolidMesh::band). Order: vertices and simplices as the lifted
// extraction gives them (by lifted grid edge; by lifted cell, so band by band). Throws
// std::invalid_argument for bad levels, a field of 6 dimensions or a lifted field over 64 GiB,
// and what the extractor throws.
SolidMesh interval_volume(Extractor& extractor, const ScalarField& field, std::span<const double> levels, const IntervalOptions& options = {},
                          ExtractStats* stats = nullptr);

// A slab of an interval volume (core/slabs.hpp's slabs of f's last axis; an MPI rank's part):
// what cell layers [first_cell, end_cell) of f's grid give of interval_volume's mesh. The whole
// mesh numbers vertices level by level (the lifted grid's last axis is the slowest), so a
// slab's own vertices are a run of each level's vertices and its simplices a run of each
// band's.
struct IntervalSlab {
    // The own vertices, level by level (positions bit for bit the whole mesh's, edge_of_vertex
    // the whole lifted grid's), the simplices band by band. A simplex's vertex id v: below
    // owned(), the own vertex v; from owned() on, one of the next slab's first vertices, the
    // j-th on level k for v = owned() + next_first(k) + j (the next slab's j-th own vertex there).
    SolidMesh mesh;
    std::vector<uint64_t> level_vertices;       // own vertices a level
    std::vector<uint64_t> band_simplices;       // simplices a band
    std::vector<uint64_t> next_level_vertices;  // the next slab's first layer's vertices a level
    std::vector<float> next_positions;          // theirs, level by level: ids from owned() on index them
    uint64_t owned() const;
    uint64_t next_first(size_t level) const;
};

// The slab of `whole`'s interval volume from the held layers of f (slab_reach's at least), on
// the extractor's backend. Uniform increasing axes (std::invalid_argument else); levels and
// options as interval_volume's. `stats`: the slab's lifted cells and active cells (summed over
// the slabs: interval_volume's).
void interval_slab(Extractor& extractor, const GridShape& whole, const HeldLayers& held, std::span<const double> levels, const IntervalOptions& options,
                   int64_t first_cell, int64_t end_cell, IntervalSlab& out, ExtractStats* stats = nullptr);

// The slab's simplices renumbered by the whole mesh's vertex ids, given where its own vertices
// of each level begin in the whole mesh (level_first) and where the next slab's do
// (next_level_first; unused by the last slab).
void number_interval_slab(IntervalSlab& slab, std::span<const uint64_t> level_first, std::span<const uint64_t> next_level_first);

// Where the slabs' runs lie in the whole mesh, from every slab's own vertices a level (or
// simplices a band), in slab order: first[p][k] for slab p's run k, level (band) by level.
std::vector<std::vector<uint64_t>> interval_run_starts(const std::vector<std::vector<uint64_t>>& counts);

}  // namespace isohull
