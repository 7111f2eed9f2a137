// Per-vertex attributes of a 3D extraction, for rendering and for scikit-image's
// marching_cubes: normals, the negated field gradient (central differences at grid vertices,
// one-sided on the boundary, interpolated along the vertex's grid edge), normalized, pointing
// like the triangles' orientation towards lower values; and the local value range.
#pragma once

#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

struct VertexAttributeOptions {
    float* normals = nullptr;  // 3 per vertex, or null
    // Per vertex, or null: the largest range of the values of a cell's corners and the isovalue
    // (max - min) over the cells that hold the vertex's grid edge (scikit-image's `values`).
    float* value_ranges = nullptr;
    bool index_space = false;  // gradients per grid step, the spacing ignored (scikit-image's normals)
    int threads = 1;
};

// One visit of each vertex's neighbourhood (3 x 3 x 2 values around its grid edge, read in their
// own type) for every attribute asked for. Throws std::invalid_argument unless the field is 3D.
void vertex_attributes(const ScalarField& field, const Mesh& mesh, double isovalue, const VertexAttributeOptions& options);

// 3 normals per mesh vertex, in world space (spacing applied); the same for any thread count.
std::vector<float> vertex_normals(const ScalarField& field, const Mesh& mesh, double isovalue, int threads = 1);

}  // namespace isohull
