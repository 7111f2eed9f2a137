// Mesh equality and mesh validity for the test suites, as gtest assertion results that say
// what differs or what is wrong: EXPECT_TRUE(same_mesh(a, b)) << what.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>

#include <isohull/core/grid.hpp>
#include <isohull/validate/mesh_checks.hpp>

namespace isohull::test {

namespace detail {

template <class V>
::testing::AssertionResult same_array(const char* name, const V& got, const V& want) {
    if (got.size() != want.size())
        return ::testing::AssertionFailure() << name << ": " << got.size() << " elements, expected " << want.size();
    for (size_t i = 0; i < got.size(); ++i)
        if (got[i] != want[i]) return ::testing::AssertionFailure() << name << "[" << i << "] is " << got[i] << ", expected " << want[i];
    return ::testing::AssertionSuccess();
}

}  // namespace detail

// Byte for byte: the backends promise identical output, so positions are compared as bits
// (a float that rounds differently is a difference).
inline ::testing::AssertionResult same_mesh(const Mesh& got, const Mesh& want) {
    if (got.dim != want.dim) return ::testing::AssertionFailure() << "dimension " << got.dim << ", expected " << want.dim;
    if (auto r = detail::same_array("simplices", got.simplices, want.simplices); !r) return r;
    if (auto r = detail::same_array("edge_of_vertex", got.edge_of_vertex, want.edge_of_vertex); !r) return r;
    if (got.positions.size() != want.positions.size())
        return ::testing::AssertionFailure() << "positions: " << got.positions.size() << " floats, expected " << want.positions.size();
    for (size_t i = 0; i < got.positions.size(); ++i)
        if (std::memcmp(&got.positions[i], &want.positions[i], sizeof(float)) != 0)
            return ::testing::AssertionFailure() << "positions[" << i << "] is " << got.positions[i] << ", expected " << want.positions[i];
    return ::testing::AssertionSuccess();
}

// A simplicial complex that is an oriented manifold with boundary (validate_mesh), given the
// grid's missing vertices (missing_vertices of the field; empty without NaN); and, beyond what
// the validator sees, every vertex used by a simplex and lying on its grid edge, the vertices
// in the order of their edges.
inline ::testing::AssertionResult valid_mesh(const Mesh& m, const GridShape& grid, std::span<const uint8_t> missing = {}) {
    const MeshReport r = validate_mesh(m, grid, missing);
    const bool ok = r.ok();
    if (!ok)
        return ::testing::AssertionFailure() << "validate_mesh: " << r.problem << " (simplicial complex " << r.simplicial_complex << ", pseudo-manifold "
                                             << r.pseudo_manifold << ", vertex links " << r.vertex_links << ", boundary on the grid's "
                                             << r.boundary_on_grid_boundary << ", oriented " << r.oriented << ")";
    const int d = m.dim;
    const size_t nv = m.num_vertices();
    if (m.edge_of_vertex.size() != nv) return ::testing::AssertionFailure() << m.edge_of_vertex.size() << " edges for " << nv << " vertices";
    std::vector<bool> used(nv, false);
    for (uint64_t v : m.simplices) used[v] = true;
    for (size_t v = 0; v < nv; ++v)
        if (!used[v]) return ::testing::AssertionFailure() << "vertex " << v << " is in no simplex";
    for (size_t v = 0; v < nv; ++v) {
        const uint64_t e = m.edge_of_vertex[v];
        if (v > 0 && e <= m.edge_of_vertex[v - 1]) return ::testing::AssertionFailure() << "vertex " << v << " is out of edge order";
        const int axis = static_cast<int>(e % static_cast<uint64_t>(d));
        int64_t rest = static_cast<int64_t>(e / static_cast<uint64_t>(d));
        for (int a = 0; a < d; ++a) {
            const double index = static_cast<double>(rest % grid.size[a]);
            rest /= grid.size[a];
            if (a == axis && index + 1 >= static_cast<double>(grid.size[a]))
                return ::testing::AssertionFailure() << "vertex " << v << " names an edge that leaves the grid";
            const auto i = static_cast<int64_t>(index);
            const double lo = grid.coordinate(a, i);
            const double hi = a == axis ? grid.coordinate(a, i + 1) : lo;
            const double slack = 1e-5 * (std::abs(lo) + std::abs(hi - lo) + std::abs(grid.spacing[a]) + 1);
            const double x = m.positions[v * d + a];
            if (!(x >= std::min(lo, hi) - slack && x <= std::max(lo, hi) + slack))
                return ::testing::AssertionFailure() << "vertex " << v << " coordinate " << a << " is " << x << ", off its edge [" << lo << ", " << hi << "]";
        }
    }
    return ::testing::AssertionSuccess();
}

}  // namespace isohull::test
