// Slices of a full-dimensional mesh: the intersection of a d-simplicial SolidMesh in R^d (an
// interval volume) with a hyperplane, a (d-1)-simplicial SolidMesh in R^(d-1). The 4D interval
// volume of a 3D field over time, cut at t = c, is the 3D interval volume at time c, between
// stored steps too. (slice_mesh, isohull/slice/slice.hpp, cuts (d-1)-simplicial meshes.)
//
// - Pieces. A simplex with p vertices below the plane and q above (p, q >= 1, p + q = d + 1)
//   meets it in Delta^(p-1) x Delta^(q-1), a (d-1)-polytope (a simplex when p or q is 1, a
//   prism-like piece otherwise), triangulated by the staircase rule with the below and the
//   above vertices each sorted by global vertex id: the pieces of two simplices sharing a face
//   agree on it, so the slice has no cracks. Pieces come in the order of their step masks (bit
//   k set: step k moves along the below vertices).
// - Vertices: one per crossed mesh edge (identified by its two vertex ids), interpolated in
//   double from the endpoint of lower id and rounded to float once, in slice_frame(h)'s
//   coordinates (for an axis plane x_a = c: the other coordinates, exactly).
// - Vertices on the plane (normal . x == offset in double from the float position): the plane
//   is taken at offset + epsilon (they count as below), unless no vertex of the mesh lies above
//   it (the mesh's top extent): then at offset - epsilon, and they count as above. An edge from
//   such a vertex crosses at the vertex itself: one slice vertex per mesh vertex on the plane,
//   and pieces that then repeat a vertex are dropped.
// - A plane through a grid layer (with the lifted grid, an axis plane x_a = c, a < d, at a grid
//   coordinate of axis a within snap_to_grid's rounding): the sides come from the grid, not
//   from rounded positions: a vertex on a lifted edge in the layer is on the plane, one on an
//   edge above or along axis a from the layer upwards is above, the rest below (a crossing a
//   hair from the layer can round onto it in float, and is still off it). No simplex of a
//   lifted cube then has vertices on both sides, and the slice is the mesh's (d-1)-faces in the
//   layer, each once (from the first simplex in mesh order that has it, either side: the mesh
//   is a closed set, so a face whose cell above lacks data, or at the top layer, comes from
//   below), oriented as the face of the simplex above would be. That is the layer's own
//   interval volume by Lemma 2, as long as every complete cell of the layer has a complete cell
//   beside it along axis a (missing data can leave a layer's cells with no neighbour): checked
//   in tests/interval/test_solid_slice.cpp at every stored step, bit for bit.
// - Orientation is combinatorial, like slice_mesh's: the piece followed by an above vertex,
//   in barycentric coordinates of its simplex with the crossings at their edges' midpoints,
//   has the sign of an integer determinant; times det[frame; unit normal] that is the sign of
//   the piece in the slice's coordinates, made positive by swapping its first two vertices. A
//   mesh simplex is taken as positively oriented in its stored order (validate_solid_mesh
//   counts the folds where it is not), so the slice is oriented as the mesh is.
// - band: each piece's simplex's. Order: vertices by first crossing, simplices by mesh simplex
//   then step mask; one pass, the same bytes for the same input.
#pragma once

#include <optional>

#include <isohull/core/grid.hpp>
#include <isohull/slice/slice.hpp>

namespace isohull {

struct SolidSliceOptions {
    // The lifted grid the mesh's edge_of_vertex names (interval_grid of f's grid). With it, a
    // slice by an axis plane x_a = c (a < d, a spatial axis) names in edge_of_vertex faces of
    // sliced_grid(lifted, a), the lifted grid of the sliced field: for a vertex on the plane its
    // own edge without axis a; for a crossing the smallest lifted grid face holding both
    // edges of the crossed mesh edge, without axis a, by its lowest vertex and lowest free axis
    // (a face that is a vertex: its first axis into the grid). Otherwise kNoGridEdge.
    std::optional<GridShape> lifted_grid;
};

// Throws std::invalid_argument for a mesh below 2 dimensions, a plane of another dimension or
// a bad plane (check_hyperplane), or a lifted grid of a dimension other than mesh.dim + 1.
SolidMesh slice_solid_mesh(const SolidMesh& mesh, const Hyperplane& h, const SolidSliceOptions& options = {});

}  // namespace isohull
