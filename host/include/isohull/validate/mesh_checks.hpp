// Checks of an extracted mesh against the paper's theorems: a simplicial complex (Theorem 1)
// that is a (d-1)-manifold with boundary (Theorem 2) whose boundary lies on the grid's
// boundary, consistently oriented.
//
// Missing values (NaN, +inf and -inf: core/threshold.hpp) leave every cell with a missing
// corner empty, so the theorems hold for the union of the complete cells instead of the grid. Given the missing grid vertices, the
// checks follow that region exactly:
//  - a boundary ridge may lie on a face of a cell with a missing corner as well as on the
//    grid's boundary (each point of such a ridge's face is in a complete and an incomplete
//    cell, so it is on the complete region's boundary);
//  - where the complete cells around a vertex's grid edge form a sphere or ball of directions,
//    the vertex's link must be a sphere or ball as without missing data; where they do not
//    (the complete region is pinched there: cells meeting at the edge across missing ones),
//    the surface may pinch too, and the link must instead split, by the cells its simplices
//    lie in, into balls: one per facet-connected wedge of those cells that is itself a ball,
//    else one per cell (each cell's patch is a ball), every simplex in one complete cell
//    around the edge;
//  - every simplex lies in one complete cell, so that flags that are not the mesh's data's
//    do not pass it.
// Without missing vertices nothing changes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

struct MeshReport {
    bool simplicial_complex = true;  // no repeated vertex in a simplex, no duplicate simplex
    bool pseudo_manifold = true;     // every ridge in at most two simplices
    bool vertex_links = true;        // every vertex's link is a (d-2)-sphere or ball (checked for d <= 5: sphere_or_ball)
    bool boundary_on_grid_boundary = true;  // ridges in one simplex lie in a boundary facet of the grid, or of the missing data
    bool oriented = true;            // the two simplices at an interior ridge induce opposite orientations
    bool in_complete_cells = true;   // with missing data: every simplex in one cell with no missing corner
    int64_t boundary_ridges = 0;
    int64_t euler_characteristic = 0;  // over all faces of all dimensions
    std::string problem;             // the first failure, in words; empty when all hold

    bool ok() const { return problem.empty(); }
};

// missing: one byte per grid vertex in linear order (axis 0 fastest), nonzero where the value
// is missing; empty when none is (std::invalid_argument for any other size). `threads` check
// the vertex links, the one step that grows with the mesh's size times its links'; the report
// is the same for any count.
MeshReport validate_mesh(const Mesh& mesh, const GridShape& grid, std::span<const uint8_t> missing = {}, int threads = 1);

// The field's missing (NaN or infinite) vertices as validate_mesh takes them; empty when there are none.
std::vector<uint8_t> missing_vertices(const ScalarField& field);

// Checks of a full-dimensional mesh in R^d that is the projection of an isosurface of `lifted`
// (d + 1 dimensions) dropping its last axis: an interval volume (isohull/interval), whose
// edge_of_vertex names lifted edges. The combinatorial checks are validate_mesh's of the same
// simplices as the lifted isosurface (a simplicial complex, every ridge in at most two
// simplices, vertex links for d <= 4 (the lifted mesh's, for d + 1 <= 5), opposite orientations at every interior ridge, each
// boundary ridge in a boundary facet of the lifted grid or of the missing data: the first or
// last layer, which are the isosurfaces at the first and last level, or the grid's boundary);
// the geometric one, that every simplex has positive volume after projection (zero counted
// apart: a grid value equal to a level; "zero" is within what rounding the positions to float
// can change, a bound from the simplex's edges and each axis's coordinates). missing: one byte per vertex of the d-dimensional
// grid (lifted without its last axis), as missing_vertices gives it for f; the same at every
// layer.
struct SolidMeshReport {
    MeshReport lifted;              // validate_mesh of the lifted isosurface
    int64_t negative_volume = 0;    // simplices of negative volume beyond float rounding: a failure
    int64_t zero_volume = 0;        // of zero volume within the rounding of float positions: reported, not a failure
    int64_t first_layer_ridges = 0; // boundary ridges on the first level's isosurface
    int64_t last_layer_ridges = 0;  // on the last level's
    int64_t other_boundary_ridges = 0;  // on the grid's boundary or the missing data's
    double volume = 0;              // the sum of the simplices' volumes
    std::string problem;            // the first failure, in words; empty when all hold

    bool ok() const { return problem.empty(); }
};

SolidMeshReport validate_solid_mesh(const SolidMesh& mesh, const GridShape& lifted, std::span<const uint8_t> missing = {}, int threads = 1);

// The signed d-dimensional volume of simplex s: det[v1 - v0, ..., vd - v0] / d!, in double
// from the float positions (exactly 0 where two vertices coincide).
double simplex_volume(const SolidMesh& mesh, size_t s);
// The same of the simplex whose d + 1 corners (d floats each) are `corners`; d is 1 to 6
// (std::invalid_argument otherwise).
double simplex_volume(int dim, const float* const* corners);

// Combinatorial test of a pure k-dimensional complex (simplices of k+1 sorted vertices):
// connected through its (k-1)-faces, each of those in at most two simplices, every vertex link
// a (k-1)-sphere or ball (recursively), and Euler characteristic 1 + (-1)^k without boundary
// (a sphere) or 1 with boundary (a ball). Necessary conditions, exact for k <= 2 (for k = 3,
// the links of a 5D mesh, a closed 3-manifold other than the sphere would pass). Simplices
// of up to 6 vertices (std::invalid_argument beyond).
enum class LinkShape { sphere, ball, neither };
LinkShape sphere_or_ball(const std::vector<std::vector<uint64_t>>& simplices);

// Neighbours across (d-2)-faces: for simplex s and its face opposite vertex j, the adjacent
// simplex at adjacency[s * dim + j], or -1 on the boundary.
std::vector<int64_t> simplex_adjacency(const Mesh& mesh);

}  // namespace isohull
