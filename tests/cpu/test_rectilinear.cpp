// Rectilinear grids (axes with coordinates of their own, uneven or decreasing) and mirrored
// grids: the same topology as the uniform grid, vertices on the coordinates, normals towards
// lower values in world space.
#include <gtest/gtest.h>

#include <cmath>

#include <isohull/core/axis_coordinates.hpp>
#include <isohull/cpu/extract.hpp>
#include <isohull/cpu/normals.hpp>

#include "support/fields.hpp"
#include "support/mesh_compare.hpp"

namespace isohull {
namespace {

// Uneven steps: 0, 1, 3, 6, 10, ... (the n-th triangular numbers), scaled.
std::vector<double> uneven(int64_t n, double scale) {
    std::vector<double> c(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) c[static_cast<size_t>(i)] = scale * static_cast<double>(i * (i + 1) / 2);
    return c;
}

TEST(Rectilinear, CoordinatesAreChecked) {
    GridShape s = test::shape_of({4, 3});
    s.coordinates[0] = {0, 1, 2};
    EXPECT_THROW(check_grid_shape(s), std::invalid_argument);  // 3 for 4 vertices
    s.coordinates[0] = {0, 1, 1, 2};
    EXPECT_THROW(check_grid_shape(s), std::invalid_argument);  // not strictly monotonic
    s.coordinates[0] = {0, 1, NAN, 2};
    EXPECT_THROW(check_grid_shape(s), std::invalid_argument);
    s.coordinates[0] = {3, 2, 1, -5};
    EXPECT_NO_THROW(check_grid_shape(s));
}

// A zero or non-finite spacing on an axis of two or more vertices puts them at one point, or
// nowhere; an axis of one vertex has no spacing to speak of.
TEST(Rectilinear, UniformSpacingsAreChecked) {
    GridShape s = test::shape_of({4, 3, 1});
    for (double bad : {0.0, -0.0, double(INFINITY), double(NAN)}) {
        s.spacing[1] = bad;
        EXPECT_THROW(check_grid_shape(s), std::invalid_argument) << bad;
    }
    s.spacing[1] = -0.5;  // mirrored: allowed
    EXPECT_NO_THROW(check_grid_shape(s));
    s.spacing[2] = 0;
    EXPECT_NO_THROW(check_grid_shape(s));
    s.origin[0] = NAN;
    EXPECT_THROW(check_grid_shape(s), std::invalid_argument);
}

// The topology is the uniform grid's (it depends on the values only); the coordinates move
// the vertices: off its edge's axis a vertex sits on a coordinate, on it between the two.
TEST(Rectilinear, SameTopologyVerticesOnTheCoordinates) {
    const GridShape uniform = test::shape_of({9, 8, 7, 5}, test::Placement::skewed);
    const auto v = test::random_values<float>(uniform, 5);
    GridShape s = uniform;
    s.coordinates[1] = uneven(8, 0.5);
    s.coordinates[3] = {10, 9, 7, 4, 0};  // decreasing: mirrors the grid
    const double iso = 0.1;
    const Mesh u = extract_cpu(ScalarField::dense(uniform, ScalarType::f32, v.data()), {.isovalue = iso});
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = iso});
    ASSERT_GT(m.num_simplices(), 0u);
    EXPECT_TRUE(test::valid_mesh(m, s));
    ASSERT_EQ(m.edge_of_vertex, u.edge_of_vertex);
    ASSERT_EQ(m.simplices.size(), u.simplices.size());
    for (size_t t = 0; t < m.num_simplices(); ++t) {  // the mirror swaps the first two vertices
        EXPECT_EQ(m.simplices[t * 4], u.simplices[t * 4 + 1]);
        EXPECT_EQ(m.simplices[t * 4 + 1], u.simplices[t * 4]);
        EXPECT_EQ(m.simplices[t * 4 + 2], u.simplices[t * 4 + 2]);
    }
    for (size_t i = 0; i < m.num_vertices(); ++i) {
        const uint64_t e = m.edge_of_vertex[i];
        const int axis = static_cast<int>(e % 4);
        int64_t rest = static_cast<int64_t>(e / 4), index[4];
        for (int a = 0; a < 4; ++a) index[a] = rest % s.size[a], rest /= s.size[a];
        for (int a : {0, 2}) EXPECT_EQ(m.positions[i * 4 + a], u.positions[i * 4 + a]);
        for (int a : {1, 3}) {
            const float p = m.positions[i * 4 + a], lo = static_cast<float>(s.coordinates[a][index[a]]);
            if (a != axis) {
                EXPECT_EQ(p, lo);
                continue;
            }
            const float hi = static_cast<float>(s.coordinates[a][index[a] + 1]);
            EXPECT_GE(p, std::min(lo, hi));
            EXPECT_LE(p, std::max(lo, hi));
        }
    }
}

// A sphere sampled at the world coordinates of an uneven grid: its vertices lie on the sphere
// (to the linear interpolation's error), and its normals point inwards, towards lower values.
TEST(Rectilinear, ASphereOnAnUnevenGridIsInWorldUnits) {
    GridShape s;
    s.dim = 3;
    for (int a = 0; a < 3; ++a) {
        s.size[a] = 33;
        std::vector<double> c(33);
        for (int i = 0; i < 33; ++i) c[i] = std::sinh(2.0 * (i - 16) / 16.0) / std::sinh(2.0);  // finer near the centre
        if (a == 2) std::reverse(c.begin(), c.end());                                          // and decreasing on one axis
        s.coordinates[a] = c;
    }
    std::vector<float> v(33 * 33 * 33);
    for (int z = 0; z < 33; ++z)
        for (int y = 0; y < 33; ++y)
            for (int x = 0; x < 33; ++x) {
                const double p[3] = {s.coordinate(0, x), s.coordinate(1, y), s.coordinate(2, z)};
                v[(z * 33 + y) * 33 + x] = static_cast<float>(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            }
    const auto field = ScalarField::dense(s, ScalarType::f32, v.data());
    const double iso = 0.37;
    const Mesh m = extract_cpu(field, {.isovalue = iso, .pure_hull = false}, {.threads = 3});
    ASSERT_TRUE(test::valid_mesh(m, s));
    EXPECT_TRUE(test::same_mesh(m, extract_cpu(field, {.isovalue = iso})));  // any thread count
    const std::vector<float> n = vertex_normals(field, m, iso, 2);
    double worst = 0;
    for (size_t i = 0; i < m.num_vertices(); ++i) {
        const float* p = &m.positions[i * 3];
        worst = std::max(worst, std::abs(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - std::sqrt(iso)));
        EXPECT_LT(n[i * 3] * p[0] + n[i * 3 + 1] * p[1] + n[i * 3 + 2] * p[2], 0) << i;
    }
    EXPECT_LT(worst, 0.01);
    for (size_t t = 0; t < m.num_simplices(); ++t) {  // triangle normals point inwards too
        const float* q[3];
        for (int j = 0; j < 3; ++j) q[j] = &m.positions[m.simplices[t * 3 + j] * 3];
        const double e1[3] = {q[1][0] - q[0][0], q[1][1] - q[0][1], q[1][2] - q[0][2]};
        const double e2[3] = {q[2][0] - q[0][0], q[2][1] - q[0][1], q[2][2] - q[0][2]};
        const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        EXPECT_LT(c[0] * q[0][0] + c[1] * q[0][1] + c[2] * q[0][2], 0) << t;
    }
}

TEST(Rectilinear, ANegativeSpacingMirrorsTheOrientation) {
    GridShape s = test::centered_cube(3, 12);
    const auto v = test::squared_distance<float>(s);
    const Mesh up = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.4});
    EXPECT_FALSE(mirrors_orientation(s));
    s.origin[0] = 1;
    s.spacing[0] = -s.spacing[0];
    EXPECT_TRUE(mirrors_orientation(s));
    const Mesh down = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.4});
    ASSERT_EQ(down.simplices.size(), up.simplices.size());
    for (size_t t = 0; t < down.num_simplices(); ++t) EXPECT_EQ(down.simplices[t * 3], up.simplices[t * 3 + 1]);
}

}  // namespace
}  // namespace isohull
