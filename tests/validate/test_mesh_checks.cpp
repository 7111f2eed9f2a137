// The mesh checks (validate/mesh_checks.hpp) on meshes built by hand: for every check of
// MeshReport, a mesh that must fail it and one that must pass, so that a check that stopped
// looking would be noticed. Positions do not matter to the checks; the grid edges of the
// vertices do (the boundary check reads them).
#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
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

TEST(MeshChecks, TwoClosedSurfacesPinchedAtAVertexFailTheLinks) {
    // Two tetrahedron boundaries sharing vertex 0 pass the ridge checks but not the link check.
    const std::vector<uint64_t> tris = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2, 0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5};
    const MeshReport r = validate_mesh(hand_mesh(3, tris, inner_edges(7)), kGrid3);
    EXPECT_TRUE(r.pseudo_manifold && r.oriented);
    EXPECT_FALSE(r.vertex_links) << r.problem;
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

}  // namespace
}  // namespace isohull
