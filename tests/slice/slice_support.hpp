// What the slice suites share: meshes as sets of oriented simplices over vertex positions (bits),
// views of a grid's facets, and geometric orientation.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <vector>

#include <isohull/core/grid.hpp>
#include <isohull/cpu/extract.hpp>

#include "support/fields.hpp"

namespace isohull::test {

using PointBits = std::vector<uint32_t>;

inline PointBits point_bits(const Mesh& m, uint64_t v) {
    PointBits p(static_cast<size_t>(m.dim));
    std::memcpy(p.data(), &m.positions[v * m.dim], p.size() * sizeof(float));
    return p;
}

// A mesh up to the order of its vertices and simplices: each vertex by its position's bits, each
// simplex by its vertices sorted and the parity of the sort (even permutations are alike).
struct OrientedSet {
    std::set<PointBits> vertices;
    std::multiset<std::pair<std::vector<PointBits>, int>> simplices;
    std::map<PointBits, uint64_t> edges;  // each position's edge_of_vertex
};

inline OrientedSet oriented_set(const Mesh& m) {
    OrientedSet s;
    for (uint64_t v = 0; v < m.num_vertices(); ++v) {
        s.vertices.insert(point_bits(m, v));
        s.edges[point_bits(m, v)] = m.edge_of_vertex[v];
    }
    for (uint64_t t = 0; t < m.num_simplices(); ++t) {
        std::vector<PointBits> corners;
        for (int j = 0; j < m.dim; ++j) corners.push_back(point_bits(m, m.simplices[t * m.dim + j]));
        int parity = 0;
        for (size_t a = 1; a < corners.size(); ++a)
            for (size_t b = a; b > 0 && corners[b - 1] > corners[b]; --b) std::swap(corners[b - 1], corners[b]), parity ^= 1;
        s.simplices.emplace(corners, parity);
    }
    return s;
}

inline ::testing::AssertionResult same_oriented_set(const Mesh& got, const Mesh& want) {
    if (got.dim != want.dim) return ::testing::AssertionFailure() << "dimension " << got.dim << ", expected " << want.dim;
    const OrientedSet g = oriented_set(got), w = oriented_set(want);
    if (g.vertices.size() != got.num_vertices()) return ::testing::AssertionFailure() << "two vertices share a position";
    if (g.vertices != w.vertices) return ::testing::AssertionFailure() << got.num_vertices() << " vertices, expected " << want.num_vertices() << " (or other positions)";
    if (g.edges != w.edges) return ::testing::AssertionFailure() << "the vertices name other grid edges";
    if (g.simplices != w.simplices) {
        size_t flipped = 0;
        for (const auto& [corners, parity] : g.simplices) flipped += w.simplices.count({corners, parity ^ 1});
        return ::testing::AssertionFailure() << got.num_simplices() << " simplices, expected " << want.num_simplices() << "; " << flipped << " of them flipped";
    }
    return ::testing::AssertionSuccess();
}

// The facet of a field at index k along axis a, as a (d-1)-dimensional field over the same
// values (no copy).
inline ScalarField facet_of(const ScalarField& f, int a, int64_t k) {
    ScalarField g;
    g.type = f.type;
    g.shape.dim = f.shape.dim - 1;
    g.data = static_cast<const char*>(f.data) + k * f.stride[a] * static_cast<int64_t>(scalar_type_size(f.type));
    for (int j = 0, n = 0; j < f.shape.dim; ++j) {
        if (j == a) continue;
        g.shape.size[n] = f.shape.size[j];
        g.shape.spacing[n] = f.shape.spacing[j];
        g.shape.origin[n] = f.shape.origin[j];
        g.shape.coordinates[n] = f.shape.coordinates[j];
        g.stride[n] = f.stride[j];
        ++n;
    }
    return g;
}

// det[v_1 - v_0, .., v_(n-1) - v_0, dir] for simplex s of an n-dimensional mesh, in double.
inline double orientation(const Mesh& m, uint64_t s, const std::vector<double>& dir) {
    const int n = m.dim;
    std::vector<std::vector<double>> a(n, std::vector<double>(n));
    const float* p0 = &m.positions[m.simplices[s * n] * n];
    for (int r = 0; r + 1 < n; ++r) {
        const float* p = &m.positions[m.simplices[s * n + r + 1] * n];
        for (int c = 0; c < n; ++c) a[r][c] = static_cast<double>(p[c]) - p0[c];
    }
    a[n - 1] = dir;
    double det = 1;
    for (int c = 0; c < n; ++c) {
        int piv = c;
        for (int r = c + 1; r < n; ++r)
            if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
        if (a[piv][c] == 0) return 0;
        if (piv != c) std::swap(a[piv], a[c]), det = -det;
        det *= a[c][c];
        for (int r = c + 1; r < n; ++r) {
            const double f = a[r][c] / a[c][c];
            for (int k = c; k < n; ++k) a[r][k] -= f * a[c][k];
        }
    }
    return det;
}

// Simplex s's normal points to `center`: its orientation against the direction from its
// centroid to center (lower values inside a sphere).
inline double towards(const Mesh& m, uint64_t s, const std::vector<double>& center) {
    const int n = m.dim;
    std::vector<double> dir(center);
    for (int j = 0; j < n; ++j)
        for (int c = 0; c < n; ++c) dir[c] -= m.positions[m.simplices[s * n + j] * n + c] / static_cast<double>(n);
    return orientation(m, s, dir);
}

// The share of a closed slice's (n-1)-volume whose pieces point to `center`, and the volume
// the pieces enclose, signed by their orientation: the cones from the centre over the pieces,
// det[v_0 - c, .., v_(n-1) - c] / n!, sum to (-1)^n times the enclosed volume when the normals
// point inwards (det[v_1 - v_0, .., N] > 0 with N towards c).
struct Inwardness {
    double inward_share = 0, enclosed = 0;
};

double simplex_volume(const Mesh& m, uint64_t s);

inline Inwardness inwardness(const Mesh& m, const std::vector<double>& center) {
    const int n = m.dim;
    double inward = 0, total = 0, cones = 0, fact = 1;
    for (int i = 2; i <= n; ++i) fact *= i;
    Mesh apex = m;  // each piece's cone: its vertices relative to the centre, as a piece of R^n
    for (uint64_t v = 0; v < m.num_vertices(); ++v)
        for (int c = 0; c < n; ++c) apex.positions[v * n + c] = static_cast<float>(m.positions[v * n + c] - center[c]);
    for (uint64_t s = 0; s < m.num_simplices(); ++s) {
        const double vol = simplex_volume(m, s);
        total += vol;
        if (towards(m, s, center) > 0) inward += vol;
        std::vector<double> first(n);
        for (int c = 0; c < n; ++c) first[c] = apex.positions[apex.simplices[s * n] * n + c];
        // det[v_0, v_1, .., v_(n-1)] = (-1)^(n-1) det[v_1 - v_0, .., v_(n-1) - v_0, v_0]
        cones += ((n - 1) % 2 ? -1 : 1) * orientation(apex, s, first) / fact;
    }
    return {total > 0 ? inward / total : 0, (n % 2 ? -1 : 1) * cones};
}

// A 4D sphere whose surface's highest vertex along t is a single pole: the plane t = top meets
// nothing above it (slice.hpp's rule for vertices on the plane then counts them as above).
struct TopExtent {
    GridShape shape;
    Mesh mesh;
    float top = 0;
};

inline TopExtent top_extent_sphere() {
    TopExtent e{.shape = centered_cube(4, 11)};
    const auto v = squared_distance<float>(e.shape, {0, 0, 0, -0.3});
    e.mesh = extract_cpu(ScalarField::dense(e.shape, ScalarType::f32, v.data()), {.isovalue = 0.203});
    e.top = -2;
    for (uint64_t i = 0; i < e.mesh.num_vertices(); ++i) e.top = std::max(e.top, e.mesh.positions[i * 4 + 3]);
    return e;
}

// The (n-1)-volume of simplex s of an n-dimensional mesh (Gram determinant).
inline double simplex_volume(const Mesh& m, uint64_t s) {
    const int n = m.dim, k = n - 1;
    std::vector<std::vector<double>> e(k, std::vector<double>(n));
    const float* p0 = &m.positions[m.simplices[s * n] * n];
    for (int r = 0; r < k; ++r)
        for (int c = 0; c < n; ++c) e[r][c] = static_cast<double>(m.positions[m.simplices[s * n + r + 1] * n + c]) - p0[c];
    std::vector<std::vector<double>> g(k, std::vector<double>(k));
    for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b)
            for (int c = 0; c < n; ++c) g[a][b] += e[a][c] * e[b][c];
    double det = 1;
    for (int c = 0; c < k; ++c) {
        int piv = c;
        for (int r = c + 1; r < k; ++r)
            if (std::abs(g[r][c]) > std::abs(g[piv][c])) piv = r;
        if (g[piv][c] == 0) return 0;
        if (piv != c) std::swap(g[piv], g[c]), det = -det;
        det *= g[c][c];
        for (int r = c + 1; r < k; ++r) {
            const double f = g[r][c] / g[c][c];
            for (int q = c; q < k; ++q) g[r][q] -= f * g[c][q];
        }
    }
    double fact = 1;
    for (int i = 2; i <= k; ++i) fact *= i;
    return std::sqrt(std::max(det, 0.0)) / fact;
}

}  // namespace isohull::test
