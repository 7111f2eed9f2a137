// The mesh checks (validate/mesh_checks.hpp) on meshes built by hand: for every check of
// MeshReport, a mesh that must fail it and one that must pass, so that a check that stopped
// looking would be noticed. Positions do not matter to the checks (only that they are finite);
// the grid edges of the vertices do (the boundary check reads them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "support/fields.hpp"

namespace isohull {
namespace {

using test::shape_of;
using Complex = std::vector<std::vector<uint64_t>>;

const GridShape kGrid3 = shape_of({4, 4, 4});

// The grid edge from vertex `lower` along `axis`, as Mesh::edge_of_vertex names it.
uint64_t edge(const GridShape& g, std::initializer_list<int64_t> lower, int axis) {
    int64_t linear = 0, stride = 1, a = 0;
    for (int64_t c : lower) {
        linear += c * stride;
        stride *= g.size[a++];
    }
    return static_cast<uint64_t>(linear * g.dim + axis);
}

Mesh hand_mesh(int dim, const std::vector<uint64_t>& simplices, const std::vector<uint64_t>& edges) {
    Mesh m;
    m.dim = dim;
    m.simplices.assign(simplices.begin(), simplices.end());
    m.edge_of_vertex.assign(edges.begin(), edges.end());
    m.positions.assign(edges.size() * dim, 0.0f);
    return m;
}

// n vertices on edges inside the grid, none on a boundary facet.
std::vector<uint64_t> inner_edges(int n) {
    std::vector<uint64_t> e;
    for (int i = 0; i < n; ++i) e.push_back(edge(kGrid3, {1 + i % 2, 1 + (i / 2) % 2, 1 + (i / 4) % 2}, i % 3));
    return e;
}

// n vertices on edges of the facet z = 0 (lower vertex at z = 0, along x or y).
std::vector<uint64_t> floor_edges(int n) {
    std::vector<uint64_t> e;
    for (int i = 0; i < n; ++i) e.push_back(edge(kGrid3, {i % 3, i / 3, 0}, i % 2));
    return e;
}

// The boundary of the tetrahedron 0123, each face oriented as the tetrahedron induces.
const std::vector<uint64_t> kTetrahedron = {1, 2, 3, 0, 3, 2, 0, 1, 3, 0, 2, 1};
// A disk: two triangles sharing the edge 02, oriented alike.
const std::vector<uint64_t> kDisk = {0, 1, 2, 0, 2, 3};

TEST(MeshChecks, AClosedSurfacePassesEveryCheck) {
    const MeshReport r = validate_mesh(hand_mesh(3, kTetrahedron, inner_edges(4)), kGrid3);
    EXPECT_TRUE(r.ok()) << r.problem;
    EXPECT_TRUE(r.simplicial_complex && r.pseudo_manifold && r.vertex_links && r.boundary_on_grid_boundary && r.oriented);
    EXPECT_EQ(r.boundary_ridges, 0);
    EXPECT_EQ(r.euler_characteristic, 2);
}

TEST(MeshChecks, MeshAndGridDimensionsMustAgree) {
    EXPECT_FALSE(validate_mesh(hand_mesh(3, kTetrahedron, inner_edges(4)), shape_of({4, 4})).ok());
}

TEST(MeshChecks, ARepeatedVertexIsNoSimplex) {
    const MeshReport r = validate_mesh(hand_mesh(3, {1, 2, 3, 0, 3, 2, 0, 1, 3, 0, 2, 2}, inner_edges(4)), kGrid3);
    EXPECT_FALSE(r.simplicial_complex);
    EXPECT_NE(r.problem.find("repeats a vertex"), std::string::npos) << r.problem;
    const MeshReport missing = validate_mesh(hand_mesh(3, {1, 2, 3, 0, 3, 2, 0, 1, 3, 0, 2, 4}, inner_edges(4)), kGrid3);
    EXPECT_FALSE(missing.simplicial_complex);
    EXPECT_NE(missing.problem.find("missing vertex"), std::string::npos) << missing.problem;
}

// Infinite neighbours interpolate to NaN: no geometric complex, whatever the combinatorics.
TEST(MeshChecks, ANonFiniteCoordinateIsNoComplex) {
    for (float bad : {std::nanf(""), std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()}) {
        Mesh m = hand_mesh(3, kTetrahedron, inner_edges(4));
        m.positions[7] = bad;
        const MeshReport r = validate_mesh(m, kGrid3);
        EXPECT_FALSE(r.simplicial_complex);
        EXPECT_NE(r.problem.find("vertex 2 has a non-finite coordinate"), std::string::npos) << r.problem;
    }
}

TEST(MeshChecks, ADuplicateSimplexIsNoComplex) {
    // The same face again, in the same order and permuted (either orientation).
    for (const std::vector<uint64_t>& again : {std::vector<uint64_t>{1, 2, 3}, {3, 1, 2}, {2, 1, 3}}) {
        std::vector<uint64_t> s = kTetrahedron;
        s.insert(s.end(), again.begin(), again.end());
        const MeshReport r = validate_mesh(hand_mesh(3, s, inner_edges(4)), kGrid3);
        EXPECT_FALSE(r.simplicial_complex) << again[0] << again[1] << again[2];
        EXPECT_FALSE(r.ok());
    }
}

TEST(MeshChecks, ARidgeInThreeSimplicesIsNoPseudoManifold) {
    // Three triangles on the edge 01 (a book of three pages), all on the floor facet.
    const MeshReport r = validate_mesh(hand_mesh(3, {0, 1, 2, 1, 0, 3, 0, 1, 4}, floor_edges(5)), kGrid3);
    EXPECT_TRUE(r.simplicial_complex);
    EXPECT_FALSE(r.pseudo_manifold);
    EXPECT_NE(r.problem.find("shared by 3"), std::string::npos) << r.problem;
    // Two pages: a disk.
    EXPECT_TRUE(validate_mesh(hand_mesh(3, kDisk, floor_edges(4)), kGrid3).ok());
    // A curve in 2D through one vertex three times.
    const GridShape g2 = shape_of({4, 4});
    const std::vector<uint64_t> e2 = {edge(g2, {0, 0}, 0), edge(g2, {1, 0}, 0), edge(g2, {2, 0}, 0), edge(g2, {0, 3}, 0)};
    EXPECT_FALSE(validate_mesh(hand_mesh(2, {0, 1, 2, 0, 0, 3}, e2), g2).pseudo_manifold);
    EXPECT_TRUE(validate_mesh(hand_mesh(2, {0, 1, 2, 0}, e2), g2).ok());
}

TEST(MeshChecks, ABowtieHasAVertexLinkThatIsNeitherSphereNorBall) {
    // Two triangles touching only at vertex 0: every ridge is in one simplex and on the floor
    // facet, so only the link of vertex 0 (two separate edges) is wrong.
    const MeshReport r = validate_mesh(hand_mesh(3, {0, 1, 2, 0, 3, 4}, floor_edges(5)), kGrid3);
    EXPECT_TRUE(r.simplicial_complex && r.pseudo_manifold && r.boundary_on_grid_boundary && r.oriented) << r.problem;
    EXPECT_FALSE(r.vertex_links);
    EXPECT_NE(r.problem.find("link of vertex 0"), std::string::npos) << r.problem;
    // In 4D: two tetrahedra sharing a vertex, on the facet w = 0.
    const GridShape g4 = shape_of({4, 4, 4, 4});
    std::vector<uint64_t> e4;
    for (int i = 0; i < 7; ++i) e4.push_back(edge(g4, {i % 3, i / 3, 1, 0}, i % 3));
    const MeshReport r4 = validate_mesh(hand_mesh(4, {0, 1, 2, 3, 0, 4, 5, 6}, e4), g4);
    EXPECT_TRUE(r4.pseudo_manifold && r4.boundary_on_grid_boundary) << r4.problem;
    EXPECT_FALSE(r4.vertex_links);
    // Sharing a triangle instead: a 3-ball.
    EXPECT_TRUE(validate_mesh(hand_mesh(4, {0, 1, 2, 3, 1, 0, 2, 4}, e4), g4).ok()) << validate_mesh(hand_mesh(4, {0, 1, 2, 3, 1, 0, 2, 4}, e4), g4).problem;
}

// In 5D (4-simplices: a 5D isosurface, or a 4D interval volume's lifted mesh): two 4-simplices
// sharing only a vertex, on the facet v = 0, fail the links alone; sharing a tetrahedron
// they are a 4-ball and pass.
TEST(MeshChecks, FiveDimensionalVertexLinks) {
    const GridShape g5 = shape_of({4, 4, 4, 4, 4});
    std::vector<uint64_t> e5;
    for (int i = 0; i < 9; ++i) e5.push_back(edge(g5, {i % 3, i / 3, 1, 1, 0}, i % 4));
    const MeshReport r = validate_mesh(hand_mesh(5, {0, 1, 2, 3, 4, 0, 5, 6, 7, 8}, e5), g5);
    EXPECT_TRUE(r.simplicial_complex && r.pseudo_manifold && r.boundary_on_grid_boundary && r.oriented) << r.problem;
    EXPECT_FALSE(r.vertex_links);
    EXPECT_NE(r.problem.find("link of vertex 0"), std::string::npos) << r.problem;
    const MeshReport ball = validate_mesh(hand_mesh(5, {0, 1, 2, 3, 4, 1, 0, 2, 3, 5}, e5), g5);
    EXPECT_TRUE(ball.ok()) << ball.problem;
}

TEST(MeshChecks, TwoClosedSurfacesPinchedAtAVertexFailTheLinks) {
    // Two tetrahedron boundaries sharing vertex 0 pass the ridge checks but not the link check.
    const std::vector<uint64_t> tris = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2, 0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5};
    const MeshReport r = validate_mesh(hand_mesh(3, tris, inner_edges(7)), kGrid3);
    EXPECT_TRUE(r.pseudo_manifold && r.oriented);
    EXPECT_FALSE(r.vertex_links) << r.problem;
}

// The vertex links are checked on several threads, each piece of vertices up to its first
// failure; the report must still name the lowest failing vertex, as one thread would. A closed
// sphere pinched at several vertices (each merged with a far one: every ridge still in two
// triangles) fails there alone, and every thread count gives the same report.
TEST(MeshChecks, TheLowestFailingLinkIsReportedForAnyThreadCount) {
    const GridShape g = shape_of({64, 64, 64});
    const std::vector<float> f = test::squared_distance<float>(g, {31.5, 31.5, 31.5});
    const Mesh sphere = extract_cpu(ScalarField::dense(g, ScalarType::f32, f.data()), {.isovalue = 28.0 * 28.0});
    const auto nv = static_cast<uint64_t>(sphere.num_vertices());
    ASSERT_GT(nv, 3u * 4096);  // pieces on several threads
    ASSERT_TRUE(validate_mesh(sphere, g, {}, 3).ok());
    // Vertex k * nv / 8 with its opposite number, far across the sphere in grid order.
    Mesh pinched = sphere;
    std::vector<uint64_t> kept;
    for (uint64_t k = 7; k >= 3; --k) {
        const uint64_t keep = k * nv / 8, gone = nv - 1 - keep / 8;
        for (auto& v : pinched.simplices) v = v == gone ? keep : v;
        kept.push_back(keep);
    }
    const MeshReport one = validate_mesh(pinched, g, {}, 1);
    EXPECT_TRUE(one.simplicial_complex && one.pseudo_manifold && one.oriented) << one.problem;
    EXPECT_FALSE(one.vertex_links);
    EXPECT_NE(one.problem.find("link of vertex " + std::to_string(*std::min_element(kept.begin(), kept.end())) + " "), std::string::npos) << one.problem;
    for (int threads : {2, 3, 8}) {
        const MeshReport r = validate_mesh(pinched, g, {}, threads);
        EXPECT_EQ(r.problem, one.problem) << threads << " threads";
        EXPECT_EQ(r.vertex_links, one.vertex_links) << threads << " threads";
        EXPECT_EQ(r.euler_characteristic, one.euler_characteristic) << threads << " threads";
    }
}

TEST(MeshChecks, BoundaryRidgesMustLieInAFacetOfTheGrid) {
    const MeshReport inside = validate_mesh(hand_mesh(3, kDisk, inner_edges(4)), kGrid3);
    EXPECT_FALSE(inside.boundary_on_grid_boundary);
    EXPECT_NE(inside.problem.find("crack"), std::string::npos) << inside.problem;
    EXPECT_EQ(inside.boundary_ridges, 4);
    EXPECT_TRUE(inside.simplicial_complex && inside.pseudo_manifold && inside.vertex_links && inside.oriented);
    const MeshReport floor = validate_mesh(hand_mesh(3, kDisk, floor_edges(4)), kGrid3);
    EXPECT_TRUE(floor.ok()) << floor.problem;
    EXPECT_EQ(floor.boundary_ridges, 4);
    // The far facet x = 3 (edges along y or z).
    const std::vector<uint64_t> far = {edge(kGrid3, {3, 0, 0}, 1), edge(kGrid3, {3, 1, 0}, 2), edge(kGrid3, {3, 2, 2}, 1)};
    EXPECT_TRUE(validate_mesh(hand_mesh(3, {0, 1, 2}, far), kGrid3).ok());
    // Each vertex on a facet, but ridge 12 on two different ones (z = 0 and x = 0): a crack.
    const std::vector<uint64_t> two = {edge(kGrid3, {1, 1, 0}, 0), edge(kGrid3, {2, 1, 0}, 1), edge(kGrid3, {0, 1, 2}, 2)};
    EXPECT_FALSE(validate_mesh(hand_mesh(3, {0, 1, 2}, two), kGrid3).boundary_on_grid_boundary);
    // On the facet's plane but along the axis that leaves it: not in the facet.
    const std::vector<uint64_t> across = {edge(kGrid3, {1, 1, 0}, 0), edge(kGrid3, {2, 1, 0}, 1), edge(kGrid3, {2, 2, 0}, 2)};
    EXPECT_FALSE(validate_mesh(hand_mesh(3, {0, 1, 2}, across), kGrid3).boundary_on_grid_boundary);
}

TEST(MeshChecks, NeighboursMustInduceOppositeOrientations) {
    std::vector<uint64_t> flipped = kTetrahedron;
    std::swap(flipped[0], flipped[1]);
    const MeshReport r = validate_mesh(hand_mesh(3, flipped, inner_edges(4)), kGrid3);
    EXPECT_TRUE(r.simplicial_complex && r.pseudo_manifold && r.vertex_links);
    EXPECT_FALSE(r.oriented);
    EXPECT_NE(r.problem.find("orientation flips"), std::string::npos) << r.problem;
    EXPECT_FALSE(validate_mesh(hand_mesh(3, {0, 1, 2, 0, 3, 2}, floor_edges(4)), kGrid3).oriented);
    // A closed curve in 2D: each vertex the head of one segment and the tail of the next.
    const GridShape g2 = shape_of({4, 4});
    const std::vector<uint64_t> e2 = {edge(g2, {1, 1}, 0), edge(g2, {2, 1}, 1), edge(g2, {1, 2}, 0)};
    EXPECT_TRUE(validate_mesh(hand_mesh(2, {0, 1, 1, 2, 2, 0}, e2), g2).ok());
    EXPECT_FALSE(validate_mesh(hand_mesh(2, {0, 1, 2, 1, 2, 0}, e2), g2).oriented);
}

// The 7-vertex torus: triangles {i, i+1, i+3} and {i, i+2, i+3} mod 7.
Complex torus7() {
    Complex torus;
    for (uint64_t i = 0; i < 7; ++i) {
        std::vector<uint64_t> a = {i, (i + 1) % 7, (i + 3) % 7}, b = {i, (i + 2) % 7, (i + 3) % 7};
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        torus.push_back(a);
        torus.push_back(b);
    }
    return torus;
}

// The boundary of the 4-simplex 01234 as oriented tetrahedra (a 3-sphere).
std::vector<uint64_t> four_simplex_boundary() {
    std::vector<uint64_t> s;
    for (uint64_t omit = 0; omit < 5; ++omit) {
        std::vector<uint64_t> face;
        for (uint64_t v = 0; v < 5; ++v)
            if (v != omit) face.push_back(v);
        if (omit % 2) std::swap(face[0], face[1]);
        s.insert(s.end(), face.begin(), face.end());
    }
    return s;
}

TEST(MeshChecks, EulerCharacteristicOfKnownShapes) {
    EXPECT_EQ(validate_mesh(hand_mesh(3, kTetrahedron, inner_edges(4)), kGrid3).euler_characteristic, 2);  // a 2-sphere
    EXPECT_EQ(validate_mesh(hand_mesh(3, kDisk, floor_edges(4)), kGrid3).euler_characteristic, 1);
    std::vector<uint64_t> two = kTetrahedron;
    for (uint64_t v : kTetrahedron) two.push_back(v + 4);
    EXPECT_EQ(validate_mesh(hand_mesh(3, two, inner_edges(8)), kGrid3).euler_characteristic, 4);  // two spheres
    std::vector<uint64_t> torus;
    for (const auto& t : torus7()) torus.insert(torus.end(), t.begin(), t.end());
    EXPECT_EQ(validate_mesh(hand_mesh(3, torus, inner_edges(7)), kGrid3).euler_characteristic, 0);
    const GridShape g2 = shape_of({4, 4});
    const std::vector<uint64_t> e2 = {edge(g2, {1, 1}, 0), edge(g2, {2, 1}, 1), edge(g2, {1, 2}, 0)};
    EXPECT_EQ(validate_mesh(hand_mesh(2, {0, 1, 1, 2, 2, 0}, e2), g2).euler_characteristic, 0);  // a circle
    EXPECT_EQ(validate_mesh(hand_mesh(2, {0, 1, 1, 2}, e2), g2).euler_characteristic, 1);        // a path
    const GridShape g4 = shape_of({4, 4, 4, 4});
    std::vector<uint64_t> e4;
    for (int i = 0; i < 5; ++i) e4.push_back(edge(g4, {1, 1 + i % 2, 1 + i / 2, 1}, i % 4));
    const MeshReport s3 = validate_mesh(hand_mesh(4, four_simplex_boundary(), e4), g4);
    EXPECT_TRUE(s3.ok()) << s3.problem;
    EXPECT_EQ(s3.euler_characteristic, 0);  // a 3-sphere
    EXPECT_EQ(s3.boundary_ridges, 0);
}

TEST(MeshChecks, SphereOrBall) {
    using C = Complex;
    EXPECT_EQ(sphere_or_ball(C{}), LinkShape::neither);
    EXPECT_EQ(sphere_or_ball(C{{0}, {1}}), LinkShape::sphere);  // a 0-sphere: two points
    EXPECT_EQ(sphere_or_ball(C{{0}}), LinkShape::ball);
    EXPECT_EQ(sphere_or_ball(C{{0}, {1}, {2}}), LinkShape::neither);
    EXPECT_EQ(sphere_or_ball(C{{0, 1}, {1, 2}, {0, 2}}), LinkShape::sphere);           // a triangle's boundary
    EXPECT_EQ(sphere_or_ball(C{{0, 1}, {1, 2}}), LinkShape::ball);                     // a path
    EXPECT_EQ(sphere_or_ball(C{{0, 1}, {1, 2}, {0, 2}, {3, 4}}), LinkShape::neither);  // disconnected
    EXPECT_EQ(sphere_or_ball(C{{0, 1}, {0, 2}, {0, 3}}), LinkShape::neither);          // a star: not a manifold
    // The boundary of a tetrahedron (a 2-sphere), a disk, and two triangles sharing only a vertex.
    EXPECT_EQ(sphere_or_ball(C{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}), LinkShape::sphere);
    EXPECT_EQ(sphere_or_ball(C{{0, 1, 2}, {0, 2, 3}}), LinkShape::ball);
    EXPECT_EQ(sphere_or_ball(C{{0, 1, 2}, {0, 3, 4}}), LinkShape::neither);
    // Good links everywhere, but the wrong Euler characteristic: a torus (0, not 2) and an
    // annulus (0, not 1).
    EXPECT_EQ(sphere_or_ball(torus7()), LinkShape::neither);
    EXPECT_EQ(sphere_or_ball(C{{0, 1, 3}, {1, 3, 4}, {1, 2, 4}, {2, 4, 5}, {0, 2, 5}, {0, 3, 5}}), LinkShape::neither);
    // A 3-ball and a 3-sphere.
    EXPECT_EQ(sphere_or_ball(C{{0, 1, 2, 3}}), LinkShape::ball);
    EXPECT_EQ(sphere_or_ball(C{{1, 2, 3, 4}, {0, 2, 3, 4}, {0, 1, 3, 4}, {0, 1, 2, 4}, {0, 1, 2, 3}}), LinkShape::sphere);
    EXPECT_THROW(sphere_or_ball(C{{0, 1, 2, 3, 4, 5, 6}}), std::invalid_argument);
}

TEST(MeshChecks, SimplexAdjacencyNamesTheNeighbourAcrossEachFace) {
    // The disk: triangle 0's face opposite its vertex 1 (edge 02) is triangle 1's face opposite
    // its vertex 3 (slot 2); every other face is on the boundary.
    EXPECT_EQ(simplex_adjacency(hand_mesh(3, kDisk, floor_edges(4))), (std::vector<int64_t>{-1, 1, -1, -1, -1, 0}));
    // The tetrahedron's boundary: across the face opposite slot j is the one other triangle
    // holding that face's two vertices.
    const Mesh t = hand_mesh(3, kTetrahedron, inner_edges(4));
    const auto adj = simplex_adjacency(t);
    ASSERT_EQ(adj.size(), 12u);
    for (int s = 0; s < 4; ++s)
        for (int j = 0; j < 3; ++j) {
            const int64_t n = adj[s * 3 + j];
            ASSERT_GE(n, 0);
            ASSERT_NE(n, s);
            for (int k = 0; k < 3; ++k) {
                if (k == j) continue;
                const auto* other = &t.simplices[n * 3];
                EXPECT_NE(std::find(other, other + 3, t.simplices[s * 3 + k]), other + 3) << s << " " << j;
            }
        }
    // 1D: a mesh of points has no faces to share.
    EXPECT_EQ(simplex_adjacency(hand_mesh(1, {0, 1}, {0, 1})), (std::vector<int64_t>{-1, -1}));
}

// Extracted meshes, broken in the ways an extractor bug would break them.
TEST(MeshChecks, ValidatorRejectsBrokenExtractions) {
    const GridShape s = shape_of({7, 6, 5});
    const auto v = test::random_values<double>(s, 5);
    const Mesh good = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.0});
    ASSERT_TRUE(validate_mesh(good, s).ok());
    Mesh flipped = good;
    std::swap(flipped.simplices[0], flipped.simplices[1]);
    EXPECT_FALSE(validate_mesh(flipped, s).oriented);
    Mesh holed = good;
    holed.simplices.erase(holed.simplices.begin() + 3 * (good.num_simplices() / 2), holed.simplices.begin() + 3 * (good.num_simplices() / 2 + 1));
    EXPECT_FALSE(validate_mesh(holed, s).boundary_on_grid_boundary);
    Mesh doubled = good;
    doubled.simplices.insert(doubled.simplices.end(), good.simplices.begin(), good.simplices.begin() + 3);
    EXPECT_FALSE(validate_mesh(doubled, s).simplicial_complex);
    // A vertex moved to another grid edge: its ridges no longer lie where the grid says.
    Mesh moved = good;
    moved.edge_of_vertex[0] = edge(s, {3, 3, 2}, 0);
    EXPECT_FALSE(validate_mesh(moved, s).ok());
}

// Missing data (NaN): the surface ends on the faces of the cells with a missing corner, and
// pinches where complete cells meet only across missing ones; the checks follow that region
// and nothing else.

// Random values with each vertex missing at the given rate.
std::vector<double> holed_values(const GridShape& s, uint64_t seed, double rate) {
    std::vector<double> v = test::random_values<double>(s, seed);
    std::mt19937_64 rng(seed + 1000);
    for (double& x : v)
        if (std::uniform_real_distribution<double>(0, 1)(rng) < rate) x = std::nan("");
    return v;
}

TEST(MeshChecks, RandomFieldsWithHolesValidate) {
    int pinched = 0;
    for (const GridShape& s : {shape_of({40, 30}), shape_of({12, 11, 10}), shape_of({7, 6, 6, 5})})
        for (double rate : {0.02, 0.08, 0.2})
            for (uint64_t seed = 1; seed <= 3; ++seed) {
                const auto v = holed_values(s, seed * 7 + s.dim, rate);
                const ScalarField field = ScalarField::dense(s, ScalarType::f64, v.data());
                const Mesh m = extract_cpu(field, {.isovalue = 0.0});
                const auto missing = missing_vertices(field);
                const std::string what = std::to_string(s.dim) + "D, rate " + std::to_string(rate) + ", seed " + std::to_string(seed);
                ASSERT_FALSE(missing.empty()) << what;
                const MeshReport r = validate_mesh(m, s, missing);
                EXPECT_TRUE(r.ok()) << what << ": " << r.problem;
                EXPECT_GT(r.boundary_ridges, 0) << what;
                // Without the missing data the rims are cracks; links that are no ball there
                // are the pinches the missing data allows.
                const MeshReport blind = validate_mesh(m, s);
                EXPECT_FALSE(blind.boundary_on_grid_boundary) << what;
                pinched += !blind.vertex_links;
            }
    EXPECT_GT(pinched, 3);  // the pinch rule is exercised, not only the rim rule
}

TEST(MeshChecks, AFacetDeletedNextToAHoleStillFails) {
    for (const GridShape& s : {shape_of({12, 11, 10}), shape_of({7, 6, 6, 5})}) {
        const auto v = holed_values(s, 3, 0.05);
        const ScalarField field = ScalarField::dense(s, ScalarType::f64, v.data());
        const Mesh m = extract_cpu(field, {.isovalue = 0.0});
        const auto missing = missing_vertices(field);
        ASSERT_TRUE(validate_mesh(m, s, missing).ok()) << s.dim << "D";
        // A simplex on a hole's rim (a face with no neighbour, in a cell away from the grid's
        // boundary) that also has a neighbour: deleting it leaves a crack inside the data.
        const int d = s.dim;
        const auto adj = simplex_adjacency(m);
        int64_t pick = -1;
        for (size_t t = 0; t < m.num_simplices() && pick < 0; ++t) {
            const auto* f = &adj[t * d];
            const bool rim = std::count(f, f + d, -1) > 0, joined = std::count(f, f + d, -1) < d;
            bool inside = true;
            for (int j = 0; j < d; ++j) {
                int64_t lin = static_cast<int64_t>(m.edge_of_vertex[m.simplices[t * d + j]] / d);
                for (int a = 0; a < d; ++a, lin /= s.size[a - 1]) inside &= lin % s.size[a] > 0 && lin % s.size[a] < s.size[a] - 2;
            }
            if (rim && joined && inside) pick = static_cast<int64_t>(t);
        }
        ASSERT_GE(pick, 0) << s.dim << "D";
        Mesh cut = m;
        cut.simplices.erase(cut.simplices.begin() + pick * d, cut.simplices.begin() + (pick + 1) * d);
        const MeshReport r = validate_mesh(cut, s, missing);
        EXPECT_FALSE(r.boundary_on_grid_boundary) << s.dim << "D";
        EXPECT_NE(r.problem.find("crack"), std::string::npos) << r.problem;
    }
}

// A 3x3x2 grid whose cells (0,0) and (1,1) are complete and (1,0), (0,1) are not: the two
// square patches meet at the vertex on the middle vertical edge only.
struct PinchedField {
    const GridShape s = shape_of({3, 3, 2});
    std::vector<double> v;
    PinchedField() : v(18) {
        for (int i = 0; i < 18; ++i) v[i] = i < 9 ? 1 : -1;
        for (int z = 0; z < 2; ++z) v[2 + 9 * z] = v[6 + 9 * z] = std::nan("");
    }
    ScalarField field() const { return ScalarField::dense(s, ScalarType::f64, v.data()); }
};

TEST(MeshChecks, TheSurfaceMayPinchWhereTheDataDoes) {
    const PinchedField p;
    const Mesh m = extract_cpu(p.field(), {.isovalue = 0.0});
    ASSERT_EQ(m.num_simplices(), 4u);
    const auto missing = missing_vertices(p.field());
    const MeshReport r = validate_mesh(m, p.s, missing);
    EXPECT_TRUE(r.ok()) << r.problem;
    EXPECT_FALSE(validate_mesh(m, p.s).vertex_links);
    // Flags that are not this data's: a corner of a cell holding simplices marked missing.
    auto wrong = missing;
    wrong[0] = 1;
    const MeshReport other = validate_mesh(m, p.s, wrong);
    EXPECT_FALSE(other.in_complete_cells);
    EXPECT_NE(other.problem.find("free of missing values"), std::string::npos) << other.problem;
    // A simplex at the pinch reaching into the other cell: no longer a ball in each cell.
    const uint64_t middle = std::find(m.edge_of_vertex.begin(), m.edge_of_vertex.end(), edge(p.s, {1, 1, 0}, 2)) - m.edge_of_vertex.begin();
    const uint64_t corner = std::find(m.edge_of_vertex.begin(), m.edge_of_vertex.end(), edge(p.s, {0, 0, 0}, 2)) - m.edge_of_vertex.begin();
    Mesh reaching = m;
    for (size_t t = 0; t < 4; ++t) {
        uint64_t* f = &reaching.simplices[t * 3];
        const bool at_middle = std::count(f, f + 3, middle) == 1;
        uint64_t* far = std::find_if(f, f + 3, [&](uint64_t w) {
            const uint64_t e = m.edge_of_vertex[w];
            return e == edge(p.s, {2, 1, 0}, 2) || e == edge(p.s, {1, 2, 0}, 2) || e == edge(p.s, {2, 2, 0}, 2);
        });
        if (at_middle && far != f + 3) {
            *far = corner;
            break;
        }
    }
    ASSERT_FALSE(std::equal(reaching.simplices.begin(), reaching.simplices.end(), m.simplices.begin()));
    const MeshReport bad = validate_mesh(reaching, p.s, missing);
    EXPECT_FALSE(bad.vertex_links) << bad.problem;
}

TEST(MeshChecks, MissingVerticesAreTheFieldsNaN) {
    const PinchedField p;
    const auto missing = missing_vertices(p.field());
    ASSERT_EQ(missing.size(), 18u);
    EXPECT_EQ(std::count(missing.begin(), missing.end(), 1), 4);
    EXPECT_EQ(missing[2] + missing[6] + missing[11] + missing[15], 4);
    const std::vector<double> whole(18, 1.0);
    EXPECT_TRUE(missing_vertices(ScalarField::dense(p.s, ScalarType::f64, whole.data())).empty());
    const std::vector<int32_t> ints(18, 1);
    EXPECT_TRUE(missing_vertices(ScalarField::dense(p.s, ScalarType::i32, ints.data())).empty());
    EXPECT_THROW(validate_mesh(Mesh{}, p.s, std::vector<uint8_t>(17)), std::invalid_argument);
}

}  // namespace
}  // namespace isohull
