// Regular d-dimensional grids of scalars (d = 1 to 6) and the meshes extracted from them:
// plain data, 64-bit sizes and indices throughout.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <isohull/core/large_buffer.hpp>

namespace isohull {

inline constexpr int kMaxGridDim = 6;

enum class ScalarType : uint8_t { u8, i8, u16, i16, u32, i32, f32, f64 };

std::string_view scalar_type_name(ScalarType t);
size_t scalar_type_size(ScalarType t);

// Calls f.template operator()<C>() with the C++ type C of t (uint8_t ... double): the one
// place that maps the enumeration to types, e.g. visit_scalar_type(t, [&]<class C>() { ... }).
template <class F>
decltype(auto) visit_scalar_type(ScalarType t, F&& f) {
    switch (t) {
        case ScalarType::u8: return f.template operator()<uint8_t>();
        case ScalarType::i8: return f.template operator()<int8_t>();
        case ScalarType::u16: return f.template operator()<uint16_t>();
        case ScalarType::i16: return f.template operator()<int16_t>();
        case ScalarType::u32: return f.template operator()<uint32_t>();
        case ScalarType::i32: return f.template operator()<int32_t>();
        case ScalarType::f32: return f.template operator()<float>();
        case ScalarType::f64: break;
    }
    return f.template operator()<double>();
}

// Vertex counts per axis (axis 0 fastest in linear order) and where the vertices are in world
// units: on axis a, vertex i is at origin[a] + spacing[a] * i, unless the grid is rectilinear on
// that axis: then coordinates[a] holds its size[a] vertex coordinates, strictly increasing or
// strictly decreasing, and may be uneven (ocean depth levels, say).
struct GridShape {
    int dim = 0;
    std::array<int64_t, kMaxGridDim> size{};
    std::array<double, kMaxGridDim> spacing{1, 1, 1, 1, 1, 1};
    std::array<double, kMaxGridDim> origin{};
    std::array<std::vector<double>, kMaxGridDim> coordinates{};

    int64_t num_vertices() const;
    int64_t num_cells() const;  // product of (size - 1); 0 if any axis has fewer than 2 vertices
    bool rectilinear() const;   // some axis has coordinates of its own
    double coordinate(int axis, int64_t i) const;  // vertex i's world coordinate on the axis
};

// The checks every extractor makes of a grid: a dimension from 1 to kMaxGridDim, at least one
// vertex on every axis, a finite origin and a finite, nonzero spacing (on an axis of 2 or more
// vertices: zero would put every vertex at one point), and coordinate arrays (where given) of
// the axis's size, finite and strictly monotonic. Throws std::invalid_argument naming the
// problem.
void check_grid_shape(const GridShape& shape);

// A read-only view of the scalars: value of grid vertex (i_0, ..., i_{d-1}) at
// data + sum_j i_j * stride[j] * scalar_type_size(type) bytes. Any strides, so that C and
// Fortran order and sub-volumes are read without a copy.
struct ScalarField {
    GridShape shape;
    ScalarType type = ScalarType::f32;
    const void* data = nullptr;
    std::array<int64_t, kMaxGridDim> stride{};  // in elements

    // A dense field with axis 0 fastest.
    static ScalarField dense(const GridShape& shape, ScalarType type, const void* data);
    double value(const std::array<int64_t, kMaxGridDim>& index) const;
};

// The isosurface: a (d-1)-dimensional simplicial complex in R^d. Vertex i has coordinates
// positions[i * dim .. i * dim + dim); simplex s has vertex indices simplices[s * dim ..].
// Order (deterministic, the same for every thread count and backend): vertices by their grid
// edge (lower vertex's linear index, then axis); simplices by cell linear index, then table
// order. `edge_of_vertex` names each vertex's grid edge as lower_vertex * dim + axis.
struct Mesh {
    int dim = 0;
    OutputVector<float> positions;
    OutputVector<uint64_t> simplices;
    OutputVector<uint64_t> edge_of_vertex;

    size_t num_vertices() const { return dim ? positions.size() / dim : 0; }
    size_t num_simplices() const { return dim ? simplices.size() / dim : 0; }
};

// A full-dimensional simplicial mesh: d-simplices in R^d (an interval volume: triangles in the
// plane, tetrahedra in space). Vertex i has coordinates positions[i * dim .. i * dim + dim);
// simplex s has the dim + 1 vertex indices simplices[s * (dim + 1) ..], positively oriented:
// det[v1 - v0, ..., v_dim - v0] >= 0 (zero only where the producer says why). `band` holds one
// label per simplex (an interval volume's band index), written as cell data "band"; empty for
// none. `edge_of_vertex` is the producer's (for interval_volume, the edge of the lifted grid
// each vertex lies on). Mesh keeps dim vertices a simplex for surfaces; this is the one type
// with dim + 1, so that no function takes one for the other.
struct SolidMesh {
    int dim = 0;
    OutputVector<float> positions;
    OutputVector<uint64_t> simplices;
    OutputVector<uint64_t> edge_of_vertex;
    OutputVector<int32_t> band;

    size_t num_vertices() const { return dim ? positions.size() / dim : 0; }
    size_t num_simplices() const { return dim ? simplices.size() / (dim + 1) : 0; }
};

}  // namespace isohull
