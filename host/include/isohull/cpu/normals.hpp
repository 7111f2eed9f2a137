// Per-vertex normals of a 3D extraction, for rendering: the negated field gradient (central
// differences at grid vertices, one-sided on the boundary, interpolated along the vertex's grid
// edge), normalized. They point, like the triangles' orientation, towards lower values.
#pragma once

#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

// 3 floats per mesh vertex; throws std::invalid_argument unless the field is 3D.
std::vector<float> vertex_normals(const ScalarField& field, const Mesh& mesh, double isovalue);

}  // namespace isohull
