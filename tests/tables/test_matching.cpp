// Lemma 2 and Corollary 1: patches of neighbouring cubes agree on their shared facet, and
// both equal the facet's own (pure) patch, in the default and the pure tables.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include <isohull/tables/builtin.hpp>
#include <isohull/tables/table.hpp>
#include "patch_checks.hpp"

namespace isohull::tables {
namespace {

using testing::cube_facet_labeling;
using testing::restrict_to_cube_facet;

using Simplices = std::vector<std::vector<uint32_t>>;

Simplices sorted_simplices(const Patch& p) {
    Simplices out;
    for (size_t s = 0; s < p.size(); ++s) {
        std::vector<uint32_t> t(p.simplex(s).begin(), p.simplex(s).end());
        std::sort(t.begin(), t.end());
        out.push_back(t);
    }
    std::sort(out.begin(), out.end());
    return out;
}

// Labeling of the cube above `lower` along axis: its facet x_axis = 0 takes the lower cube's
// x_axis = 2 labels; the other half comes from `fresh`.
uint64_t upper_neighbour(int d, uint64_t lower, int axis, uint64_t fresh) {
    uint64_t up = 0;
    for (uint32_t v = 0; v < (1u << d); ++v) {
        const bool bit = (v >> axis) & 1u ? (fresh >> v) & 1u : (lower >> (v | (1u << axis))) & 1u;
        up |= static_cast<uint64_t>(bit) << v;
    }
    return up;
}

TEST(Matching, Cube3AllPairs) {
    const Polytope cube = make_cube(3);
    for (bool pure : {false, true}) {
        const Table& t = builtin_cube_table(3, pure);
        const Table& facet = builtin_cube_table(2, true);
        int pairs = 0;
        for (int axis = 0; axis < 3; ++axis)
            for (uint64_t a = 0; a < 256; ++a)
                for (uint64_t fresh = 0; fresh < 256; ++fresh) {
                    if (fresh & upper_neighbour(3, 0xff, axis, 0)) continue;  // only the free half varies
                    const uint64_t b = upper_neighbour(3, a, axis, fresh);
                    const Simplices ra = restrict_to_cube_facet(cube, t.entry(a), axis, 1);
                    const Simplices rb = restrict_to_cube_facet(cube, t.entry(b), axis, 0);
                    ASSERT_EQ(ra, rb) << "axis " << axis << " labelings " << a << " " << b << " pure " << pure;
                    ASSERT_EQ(ra, sorted_simplices(facet.entry(cube_facet_labeling(3, a, axis, 1))));
                    ++pairs;
                }
        EXPECT_EQ(pairs, 3 * 256 * 16);
    }
}

// Modified Marching Cubes resolves an ambiguous face by joining its positive vertices.
TEST(Matching, AmbiguousFacesJoinThePositiveVertices) {
    const Polytope square = make_cube(2);
    const Patch p = builtin_cube_table(2, true).entry(0b1001);  // + at vertices 0 and 3
    auto edge = [&](uint32_t u, uint32_t v) {
        return static_cast<uint32_t>(std::find(square.edges.begin(), square.edges.end(), std::make_pair(u, v)) - square.edges.begin());
    };
    Simplices cut_off_negatives = {{edge(0, 1), edge(1, 3)}, {edge(0, 2), edge(2, 3)}};
    for (auto& s : cut_off_negatives) std::sort(s.begin(), s.end());
    std::sort(cut_off_negatives.begin(), cut_off_negatives.end());
    EXPECT_EQ(sorted_simplices(p), cut_off_negatives);
    // And every 3D entry restricts to that on each such face.
    const Polytope cube = make_cube(3);
    int ambiguous = 0;
    for (uint64_t l = 0; l < 256; ++l)
        for (int axis = 0; axis < 3; ++axis)
            for (int side = 0; side < 2; ++side)
                if (cube_facet_labeling(3, l, axis, side) == 0b1001) {
                    ++ambiguous;
                    EXPECT_EQ(restrict_to_cube_facet(cube, builtin_cube_table(3).entry(l), axis, side), cut_off_negatives);
                }
    EXPECT_GT(ambiguous, 0);
}

TEST(Matching, Cube4RandomPairs) {
    const Polytope cube = make_cube(4);
    std::mt19937_64 rng(4);
    for (bool pure : {false, true}) {
        const Table& t = builtin_cube_table(4, pure);
        const Table& facet = builtin_cube_table(3, true);
        for (int i = 0; i < 100000; ++i) {
            const int axis = static_cast<int>(rng() % 4);
            const uint64_t a = rng() & 0xffff, b = upper_neighbour(4, a, axis, rng());
            const Simplices ra = restrict_to_cube_facet(cube, t.entry(a), axis, 1);
            ASSERT_EQ(ra, restrict_to_cube_facet(cube, t.entry(b), axis, 0)) << a << " " << b;
            ASSERT_EQ(ra, sorted_simplices(facet.entry(cube_facet_labeling(4, a, axis, 1))));
        }
    }
}

// 5D: random labelings of small 5D grids, every pair of cubes sharing a facet (3,840 per
// 5^5 grid, 27 grids: 103,680 pairs), each cube against all ten of its facets.
TEST(Matching, Cube5RandomGridPairs) {
    const int d = 5, k = 4, side = k + 1;
    const Polytope cube = make_cube(d);
    const Table& facet_table = builtin_cube_table(4, true);
    constexpr int kGrids = 27;
    std::vector<std::string> failures(2);
    std::vector<long> pairs(2, 0);
    auto work = [&](int part) {
        LazyTable lazy(PatchGenerator(make_cube(d)));
        for (int g = part; g < kGrids; g += 2) {
            std::mt19937_64 rng(500 + g);
            std::bernoulli_distribution coin(0.2 + 0.6 * g / kGrids);
            std::vector<uint8_t> label(static_cast<size_t>(std::pow(side, d)));
            for (auto& x : label) x = coin(rng);
            auto vertex_index = [&](const int* c) {
                int i = 0;
                for (int a = d - 1; a >= 0; --a) i = i * side + c[a];
                return i;
            };
            auto cell_labeling = [&](const int* c) {
                uint64_t l = 0;
                for (uint32_t v = 0; v < 32; ++v) {
                    int p[5];
                    for (int a = 0; a < d; ++a) p[a] = c[a] + ((v >> a) & 1);
                    l |= static_cast<uint64_t>(label[vertex_index(p)]) << v;
                }
                return l;
            };
            for (int cell = 0; cell < k * k * k * k * k; ++cell) {
                int c[5];
                for (int a = 0, r = cell; a < d; ++a, r /= k) c[a] = r % k;
                const uint64_t la = cell_labeling(c);
                const Patch& pa = lazy.entry(la);
                for (int axis = 0; axis < d; ++axis) {
                    for (int s = 0; s < 2; ++s) {
                        if (restrict_to_cube_facet(cube, pa, axis, s) != sorted_simplices(facet_table.entry(cube_facet_labeling(d, la, axis, s)))) {
                            failures[part] = "cell labeling " + std::to_string(la) + " disagrees with its facet's own patch";
                            return;
                        }
                    }
                    if (c[axis] + 1 == k) continue;
                    int up[5];
                    std::copy(c, c + d, up);
                    ++up[axis];
                    const uint64_t lb = cell_labeling(up);
                    if (restrict_to_cube_facet(cube, pa, axis, 1) != restrict_to_cube_facet(cube, lazy.entry(lb), axis, 0)) {
                        failures[part] = "labelings " + std::to_string(la) + " and " + std::to_string(lb) + " disagree on axis " + std::to_string(axis);
                        return;
                    }
                    ++pairs[part];
                }
            }
        }
    };
    std::thread other(work, 1);
    work(0);
    other.join();
    EXPECT_EQ(failures[0], "");
    EXPECT_EQ(failures[1], "");
    EXPECT_GE(pairs[0] + pairs[1], 100000);
}

}  // namespace
}  // namespace isohull::tables
