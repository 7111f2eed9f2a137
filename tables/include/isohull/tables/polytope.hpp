// Convex polytopes given by integer vertex coordinates: the cells whose isosurface
// patches the table generator computes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace isohull::tables {

// Dimensions the generator accepts. The fixed bound keeps per-facet arrays on the stack.
inline constexpr int kMaxDim = 16;

enum class PolytopeKind : uint32_t { custom = 0, cube = 1, simplex = 2, pyramid = 3, prism = 4 };

std::string_view kind_name(PolytopeKind kind);
// Throws std::invalid_argument naming the accepted kinds.
PolytopeKind parse_kind(std::string_view name);

// A facet hyperplane: normal . x <= offset holds on the polytope, with equality on the facet.
// Normals are primitive integer vectors (gcd 1).
struct Hyperplane {
    std::vector<int64_t> normal;
    int64_t offset = 0;
    friend bool operator==(const Hyperplane&, const Hyperplane&) = default;
};

struct Polytope {
    PolytopeKind kind = PolytopeKind::custom;
    int dim = 0;
    std::vector<int64_t> coords;  // vertex v, axis i at coords[v * dim + i]
    // Edges as vertex pairs (u < v), sorted lexicographically. A table simplex names its
    // vertices by index into this list; for the cube this is "lower endpoint, then axis",
    // the order of a grid's edges by (vertex linear index, axis).
    std::vector<std::pair<uint32_t, uint32_t>> edges;
    std::vector<Hyperplane> facets;

    uint32_t num_vertices() const { return static_cast<uint32_t>(coords.size() / (dim ? dim : 1)); }
    std::span<const int64_t> vertex(uint32_t v) const {
        return {coords.data() + static_cast<size_t>(v) * dim, static_cast<size_t>(dim)};
    }
    std::string description() const;  // "cube 4", "custom 3 (5 vertices)"
};

// [0,2]^d; vertex v has coordinate 2 * bit i of v on axis i (x fastest, as a grid's linear index).
Polytope make_cube(int dim);
// conv(0, 2 e_0, ..., 2 e_{d-1}); vertex 0 is the origin, vertex i+1 is 2 e_i.
Polytope make_simplex(int dim);
// Pyramid over the (d-1)-cube [0,2]^(d-1) x {0} with apex (1, ..., 1, 2); the apex is last.
Polytope make_pyramid(int dim);
// (d-1)-simplex x [0,2]: the simplex's vertices (as make_simplex) at x_{d-1} = 0, then at 2.
Polytope make_prism(int dim);
Polytope make_polytope(PolytopeKind kind, int dim);

// The largest cube whose table entries the programs on top (the command line, the Python
// module) offer.
inline constexpr int kMaxOfferedCubeDim = 12;
// What those programs accept, checked before anything else is parsed: a dimension from 1 to
// kMaxDim, for a cube up to kMaxOfferedCubeDim. Throws std::invalid_argument.
void check_offered_dim(PolytopeKind kind, int dim);

// Any full-dimensional convex polytope from its vertices (each must be a vertex of the hull:
// no repeated, interior or non-extreme points). Facets and edges are computed exactly.
// Throws std::invalid_argument with a one-line reason.
Polytope make_custom_polytope(int dim, std::vector<int64_t> coords);

// Facets and edges from the vertices alone, by exact hull computation. The built-in builders
// construct theirs directly; tests check that both agree.
std::vector<Hyperplane> compute_facets(int dim, std::span<const int64_t> coords);
std::vector<std::pair<uint32_t, uint32_t>> compute_edges(int dim, std::span<const int64_t> coords,
                                                         std::span<const Hyperplane> facets);

}  // namespace isohull::tables
