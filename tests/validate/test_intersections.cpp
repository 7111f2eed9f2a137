// The exact self-intersection check (validate/intersections.hpp): hand-made pairs in 2D, 3D and
// 4D that meet beyond their shared face (must be found) and that touch only there (must not),
// each also with the two simplices swapped and the axes and vertices permuted; the candidate
// pairs against every pair of a mesh; and extracted 3D meshes, which the paper says never
// intersect themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/validate/intersections.hpp>

#include "support/fields.hpp"

namespace isohull {
namespace {

using Points = std::vector<std::vector<float>>;

Mesh point_mesh(const Points& points, const std::vector<uint64_t>& simplices) {
    Mesh m;
    m.dim = static_cast<int>(points[0].size());
    for (const auto& p : points) m.positions.insert(m.positions.end(), p.begin(), p.end());
    m.simplices.assign(simplices.begin(), simplices.end());
    return m;
}

// The answer for simplices 0 and 1, the same in every orientation of the data: axes reversed,
// each simplex's vertices rotated, and the simplices swapped.
bool meet(const Points& points, const std::vector<uint64_t>& simplices) {
    const Mesh m = point_mesh(points, simplices);
    const bool result = simplices_intersect(m, 0, 1);
    EXPECT_EQ(simplices_intersect(m, 1, 0), result);
    Points flipped = points;
    for (auto& p : flipped) std::reverse(p.begin(), p.end());
    std::vector<uint64_t> rotated = simplices;
    const size_t d = points[0].size();
    std::rotate(rotated.begin(), rotated.begin() + 1, rotated.begin() + d);
    std::rotate(rotated.begin() + d, rotated.begin() + d + 1, rotated.end());
    EXPECT_EQ(simplices_intersect(point_mesh(flipped, rotated), 0, 1), result);
    const IntersectionReport r = find_self_intersections(m);
    EXPECT_EQ(r.intersecting_pairs, result ? 1 : 0);
    EXPECT_EQ(r.degenerate_simplices, 0);
    return result;
}

TEST(SelfIntersections, Segments2D) {
    EXPECT_TRUE(meet({{0, 0}, {2, 2}, {0, 2}, {2, 0}}, {0, 1, 2, 3}));   // a cross
    EXPECT_TRUE(meet({{0, 0}, {2, 0}, {1, 0}, {1, 1}}, {0, 1, 2, 3}));   // a T: an end on the other's interior
    EXPECT_TRUE(meet({{0, 0}, {1, 1}, {1, 1}, {2, 0}}, {0, 1, 2, 3}));   // ends at one position, two vertices
    EXPECT_TRUE(meet({{0, 0}, {2, 0}, {1, 0}}, {0, 1, 0, 2}));           // collinear, folded back onto each other
    EXPECT_FALSE(meet({{0, 0}, {2, 0}, {-1, 0}}, {0, 1, 0, 2}));         // collinear, on either side of the shared end
    EXPECT_FALSE(meet({{0, 0}, {2, 0}, {1, 1}}, {0, 1, 0, 2}));          // an angle at the shared end
    EXPECT_FALSE(meet({{0, 0}, {2, 0}, {0, 1}, {2, 1}}, {0, 1, 2, 3}));  // parallel
    EXPECT_FALSE(meet({{0, 0}, {1, 0}, {1.5f, 0}, {3, 0}}, {0, 1, 2, 3}));  // collinear, apart
    EXPECT_FALSE(meet({{0, 0}, {2, 0}, {0, 2}}, {0, 1, 1, 2}));          // a shared vertex only
}

TEST(SelfIntersections, Triangles3D) {
    const Points base = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
    auto with = [&](Points extra) {
        Points p = base;
        p.insert(p.end(), extra.begin(), extra.end());
        return p;
    };
    // Sharing an edge: folded (legal), flat on either side (legal), flat onto each other.
    EXPECT_FALSE(meet(with({{1, 1, 1}}), {0, 1, 2, 0, 1, 3}));
    EXPECT_FALSE(meet(with({{1, -1, 0}}), {0, 1, 2, 0, 1, 3}));
    EXPECT_TRUE(meet(with({{1, 0.5f, 0}}), {0, 1, 2, 0, 1, 3}));
    // Sharing a vertex; the other's edge crosses the plane inside (found) or outside
    // (legal, though each straddles the other's plane: decided by the linear program).
    EXPECT_TRUE(meet(with({{0.5f, 0.5f, -1}, {0.5f, 0.5f, 1}}), {0, 1, 2, 0, 3, 4}));
    EXPECT_FALSE(meet(with({{-0.5f, -0.5f, -1}, {-0.5f, -0.5f, 1}}), {0, 1, 2, 0, 3, 4}));
    // No shared vertex: piercing, a vertex on the face, apart.
    EXPECT_TRUE(meet(with({{0.5f, 0.5f, -1}, {0.5f, 0.5f, 1}, {3, 3, 3}}), {0, 1, 2, 3, 4, 5}));
    EXPECT_TRUE(meet(with({{0.5f, 0.5f, 0}, {0.5f, 0.5f, 1}, {1, 3, 3}}), {0, 1, 2, 3, 4, 5}));
    EXPECT_FALSE(meet(with({{0.5f, 0.5f, 0.125f}, {0.5f, 0.5f, 1}, {1, 3, 3}}), {0, 1, 2, 3, 4, 5}));
    // Neighbouring cells [0,1]^3 and [1,2]x[0,1]^2: edges in the common facet x = 1 that
    // cross (found) or do not (legal); the axis plane reduces the pair to those edges.
    const Points facet = {{1, 0, 0}, {1, 1, 1}, {0, 0.5f, 0.5f}, {1, 1, 0}, {1, 0, 1}, {2, 0.5f, 0.5f}};
    EXPECT_TRUE(meet(facet, {0, 1, 2, 3, 4, 5}));
    const Points apart = {{1, 0, 0}, {1, 0.25f, 0.75f}, {0, 0.5f, 0.5f}, {1, 1, 0.5f}, {1, 0.5f, 1}, {2, 0.5f, 0.5f}};
    EXPECT_FALSE(meet(apart, {0, 1, 2, 3, 4, 5}));
}

TEST(SelfIntersections, Tetrahedra4D) {
    const Points base = {{0, 0, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, 2, 0}};
    auto with = [&](Points extra) {
        Points p = base;
        p.insert(p.end(), extra.begin(), extra.end());
        return p;
    };
    // Sharing a triangle: in other hyperplanes (legal), in one, on either side (legal) or over it.
    EXPECT_FALSE(meet(with({{1, 1, 1, 1}}), {0, 1, 2, 3, 0, 1, 2, 4}));
    EXPECT_FALSE(meet(with({{1, 1, -1, 0}}), {0, 1, 2, 3, 0, 1, 2, 4}));
    EXPECT_TRUE(meet(with({{0.5f, 0.5f, 0.5f, 0}}), {0, 1, 2, 3, 0, 1, 2, 4}));
    // Sharing a vertex; an edge of the other through the first's interior, or past it.
    EXPECT_TRUE(meet(with({{0.5f, 0.5f, 0.5f, -1}, {0.5f, 0.5f, 0.5f, 1}, {0, 0, -1, 0.25f}}), {0, 1, 2, 3, 0, 4, 5, 6}));
    EXPECT_FALSE(meet(with({{-0.5f, -0.5f, -0.5f, -1}, {-0.5f, -0.5f, -0.5f, 1}, {0, 0, -1, 0.25f}}), {0, 1, 2, 3, 0, 4, 5, 6}));
    // Sharing an edge, the other's opposite edge crossing the first's interior (found) or the
    // first's edge's line beyond it (legal).
    EXPECT_TRUE(meet(with({{0.25f, 0.5f, 0.5f, -1}, {0.25f, 0.5f, 0.5f, 1}}), {0, 1, 2, 3, 0, 1, 4, 5}));
    EXPECT_FALSE(meet(with({{0.25f, -0.5f, -0.5f, -1}, {0.25f, -0.5f, -0.5f, 1}}), {0, 1, 2, 3, 0, 1, 4, 5}));
    // No shared vertex, the other below z = 0 but for one vertex: on the first's triangle
    // (touching: found), or below it too (apart).
    EXPECT_TRUE(meet(with({{0.5f, 0.5f, 0, 0}, {3, 3, -3, 1}, {3, 0, -3, 1}, {0, 3, -3, -1}}), {0, 1, 2, 3, 4, 5, 6, 7}));
    EXPECT_FALSE(meet(with({{0.5f, 0.5f, -0.125f, 0}, {3, 3, -3, 1}, {3, 0, -3, 1}, {0, 3, -3, -1}}), {0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(SelfIntersections, DegenerateSimplicesAreCounted) {
    const Mesh flat = point_mesh({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 5, 0}}, {0, 1, 2, 1, 2, 3});
    const IntersectionReport r = find_self_intersections(flat);
    EXPECT_EQ(r.degenerate_simplices, 1);
    ASSERT_EQ(r.degenerate.size(), 1u);
    EXPECT_EQ(r.degenerate[0], 0u);
    EXPECT_EQ(r.intersecting_pairs, 0);
    EXPECT_FALSE(r.ok());
    // Nearly flat ones are not: a tetrahedron in R^4 whose four 3x3 minors (about 2^23) are
    // all within the double filter's bound (the products reach 2^70), so that GMP decides.
    const Mesh thin = point_mesh({{0, 0, 0, 0}, {10384798, 9482673, 11492016, 12365257}, {10384798, 9482672, 11492017, 12365258},
                                  {10384798, 9482673, 11492017, 12365258}},
                                 {0, 1, 2, 3});
    EXPECT_EQ(find_self_intersections(thin).degenerate_simplices, 0);
    Mesh empty;  // no simplices: nothing to bucket (the buckets' spans would be NaN)
    empty.dim = 4;
    EXPECT_TRUE(find_self_intersections(empty).ok());
    EXPECT_THROW(find_self_intersections(point_mesh({{0, NAN}, {1, 1}}, {0, 1})), std::invalid_argument);
    EXPECT_THROW(find_self_intersections(point_mesh({{0, 0}, {1, 1}}, {0, 2})), std::invalid_argument);
}

// A mesh of the extractor with vertices thrown about: the buckets must find exactly the pairs
// that a test of every pair finds.
TEST(SelfIntersections, CandidatesMissNoPair) {
    for (int dim : {2, 3, 4}) {
        const GridShape shape = dim == 2 ? test::shape_of({7, 6}) : dim == 3 ? test::shape_of({4, 5, 4}) : test::shape_of({3, 3, 4, 3});
        const auto values = test::random_values<float>(shape, 40 + dim);
        Mesh m = extract_cpu(ScalarField::dense(shape, ScalarType::f32, values.data()), {.isovalue = 0});
        std::mt19937 rng(dim);
        std::uniform_real_distribution<float> shift(-1.5f, 1.5f);
        for (size_t v = 0; v < m.num_vertices(); v += 7)
            for (int a = 0; a < dim; ++a) m.positions[v * dim + a] += shift(rng);
        int64_t all = 0;
        for (uint64_t s = 0; s < m.num_simplices(); ++s)
            for (uint64_t t = s + 1; t < m.num_simplices(); ++t) all += simplices_intersect(m, s, t);
        const IntersectionReport r = find_self_intersections(m, 1000);
        EXPECT_EQ(r.degenerate_simplices, 0) << dim;
        EXPECT_GT(all, 0) << dim;
        EXPECT_EQ(r.intersecting_pairs, all) << dim;
    }
}

// Section 2.2 of the paper: moving the vertices does not make a 3D surface intersect itself.
TEST(SelfIntersections, NoneInExtracted3DMeshes) {
    int64_t pairs = 0, programs = 0;
    for (bool pure : {false, true})
        for (uint64_t seed = 1; seed <= 4; ++seed)
            for (double iso : {-0.4, 0.0, 0.3}) {
                const GridShape shape = test::shape_of({9, 8, 7}, seed % 2 ? test::Placement::skewed : test::Placement::unit);
                const auto values = test::random_values<float>(shape, seed);
                const Mesh m = extract_cpu(ScalarField::dense(shape, ScalarType::f32, values.data()), {.isovalue = iso, .pure_hull = pure});
                const IntersectionReport r = find_self_intersections(m);
                EXPECT_TRUE(r.ok()) << "seed " << seed << " iso " << iso << ": " << r.intersecting_pairs << " pairs, " << r.degenerate_simplices << " flat";
                pairs += r.candidate_pairs;
                programs += r.linear_programs;
            }
    EXPECT_GT(pairs, 10000);
    EXPECT_GT(programs, 0);  // the hardest step ran too
}


// The counterexample of tests/README.md ("Self-intersections"): one 5-cube, values 0 but 1 at
// corners 13, 19, 21, 26 and 29, so that every crossing is at the isovalue's fraction of its
// edge from the negative end (exact in float: 13/16 and 5/8 are dyadic). Built on the edge
// midpoints, as the table is, the patch is embedded (the paper's theorem); moved to 13/16 it
// meets itself in 26 pairs of simplices (10 sharing a ridge, 13 a triangle, 3 an edge), from
// the golden ratio's 0.618... on: at 5/8, just past it, the same pairs, at 0.6 none. Both
// tables give the same patch.
TEST(SelfIntersections, FiveCubeCounterexample) {
    std::vector<float> values(32, 0.0f);
    for (int corner : {13, 19, 21, 26, 29}) values[corner] = 1;
    const GridShape cube = test::shape_of({2, 2, 2, 2, 2});
    for (bool pure : {false, true}) {
        auto pairs = [&](double iso) {  // counted by the number of vertices the two share
            const Mesh m = extract_cpu(ScalarField::dense(cube, ScalarType::f32, values.data()), {.isovalue = iso, .pure_hull = pure});
            const IntersectionReport r = find_self_intersections(m, 100);
            EXPECT_EQ(r.degenerate_simplices, 0) << iso;
            std::map<int, int> by_shared;
            for (const auto& [s, t] : r.pairs)
                by_shared[std::count_if(m.simplices.begin() + s * 5, m.simplices.begin() + s * 5 + 5,
                                        [&](uint64_t v) { return std::count(m.simplices.begin() + t * 5, m.simplices.begin() + t * 5 + 5, v); })]++;
            if (r.intersecting_pairs) {
                EXPECT_EQ(by_shared, (std::map<int, int>{{2, 3}, {3, 13}, {4, 10}})) << iso;
            }
            return r.intersecting_pairs;
        };
        EXPECT_EQ(pairs(0.8125), 26) << pure;
        EXPECT_EQ(pairs(0.625), 26) << pure;
        EXPECT_EQ(pairs(0.6), 0) << pure;
        EXPECT_EQ(pairs(0.5), 0) << pure;  // the table's own midpoints
    }
}

}  // namespace
}  // namespace isohull
