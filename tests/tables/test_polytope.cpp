// Built-in polytopes agree with the generic facet and edge computation; exact arithmetic.
#include <gtest/gtest.h>

#include <gmpxx.h>

#include <limits>
#include <numeric>
#include <random>

#include "../../tables/src/exact.hpp"
#include <isohull/tables/polytope.hpp>

namespace isohull::tables {
namespace {

TEST(Polytopes, BuiltinsMatchGenericHull) {
    for (int d = 1; d <= 5; ++d)
        for (auto kind : {PolytopeKind::cube, PolytopeKind::simplex, PolytopeKind::pyramid, PolytopeKind::prism}) {
            const Polytope p = make_polytope(kind, d);
            EXPECT_EQ(compute_facets(d, p.coords), p.facets) << p.description();
            EXPECT_EQ(compute_edges(d, p.coords, p.facets), p.edges) << p.description();
        }
}

TEST(Polytopes, CountsAndNumbering) {
    const Polytope c4 = make_cube(4);
    EXPECT_EQ(c4.num_vertices(), 16u);
    EXPECT_EQ(c4.edges.size(), 32u);
    EXPECT_EQ(c4.facets.size(), 8u);
    EXPECT_EQ(c4.edges[0], std::make_pair(0u, 1u));  // lower endpoint, then axis
    EXPECT_EQ(c4.edges[1], std::make_pair(0u, 2u));
    EXPECT_EQ(c4.vertex(5)[0], 2);
    EXPECT_EQ(c4.vertex(5)[2], 2);
    EXPECT_EQ(make_simplex(10).edges.size(), 55u);
    EXPECT_EQ(make_pyramid(4).num_vertices(), 9u);
    EXPECT_EQ(make_pyramid(4).edges.size(), 12u + 8u);
    EXPECT_EQ(make_prism(4).num_vertices(), 8u);
    EXPECT_EQ(make_prism(4).edges.size(), 6u + 6u + 4u);
    EXPECT_EQ(make_simplex(12).num_vertices(), 13u);
}

TEST(Polytopes, CustomPolytopeErrors) {
    auto error = [](int d, std::vector<int64_t> c) {
        try {
            make_custom_polytope(d, std::move(c));
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(error(2, {0, 0, 1, 1, 2, 2}).find("do not span"), std::string::npos);
    EXPECT_NE(error(2, {0, 0, 4, 0, 0, 4, 1, 1}).find("not a vertex"), std::string::npos);
    EXPECT_NE(error(2, {0, 0, 4, 0, 2, 0, 0, 4}).find("not a vertex"), std::string::npos);  // on an edge
    EXPECT_NE(error(2, {0, 0, 4, 0, 0, 4, 4, 0}).find("repeats"), std::string::npos);
    EXPECT_NE(error(2, {0, 0, 4}).find("multiple"), std::string::npos);
    EXPECT_NE(error(0, {}).find("out of range"), std::string::npos);
    EXPECT_THROW(make_cube(17), std::invalid_argument);
    EXPECT_THROW(parse_kind("sphere"), std::invalid_argument);
    // INT64_MIN, whose negation does not exist (a table file's coordinates, found by fuzz_table).
    const int64_t least = std::numeric_limits<int64_t>::min();
    EXPECT_NE(error(2, {least, 0, 4, 0, 0, 4}).find("vertex coordinates too large"), std::string::npos);
    EXPECT_NE(error(2, {0, 0, 4, 0, 0, least}).find("vertex coordinates too large"), std::string::npos);
    // Large coordinates take the multiprecision path and still give exact facets.
    const int64_t big = int64_t(1) << 39;
    const Polytope p = make_custom_polytope(3, {0, 0, 0, big, 0, 0, 0, big, 0, 0, 0, big, big, big, big});
    EXPECT_EQ(p.facets.size(), 6u);
    EXPECT_EQ(p.edges.size(), 9u);
}

TEST(Exact, DeterminantsMatchLeibniz) {
    std::mt19937_64 rng(7);
    for (int d = 1; d <= 6; ++d)
        for (int trial = 0; trial < 200; ++trial) {
            std::vector<int64_t> m(d * d);
            for (auto& x : m) x = static_cast<int64_t>(rng() % 9) - 4;
            if (trial % 3 == 0)  // singular: repeat a row
                for (int j = 0; j < d && d > 1; ++j) m[(d - 1) * d + j] = m[j];
            std::vector<int> perm(d);
            std::iota(perm.begin(), perm.end(), 0);
            int64_t leibniz = 0;
            do {
                int64_t term = 1;
                int inversions = 0;
                for (int i = 0; i < d; ++i) {
                    term *= m[i * d + perm[i]];
                    for (int j = i + 1; j < d; ++j) inversions += perm[j] < perm[i];
                }
                leibniz += inversions % 2 ? -term : term;
            } while (std::next_permutation(perm.begin(), perm.end()));
            auto a = m;
            EXPECT_EQ(exact::determinant(a.data(), d), leibniz);
            EXPECT_EQ(exact::orientation_sign(m.data(), d), (leibniz > 0) - (leibniz < 0));
            std::vector<mpz_class> z(m.begin(), m.end());
            EXPECT_EQ(exact::determinant(z.data(), d), leibniz);
            // Cofactors of the first d-1 rows reproduce the determinant along the last row.
            if (d >= 2) {
                int64_t c[8];
                exact::last_row_cofactors(m.data(), d, c);
                int64_t s = 0;
                for (int j = 0; j < d; ++j) s += c[j] * m[(d - 1) * d + j];
                EXPECT_EQ(s, leibniz);
            }
        }
}

TEST(Exact, BoundChoosesMultiprecisionForLargeInputs) {
    EXPECT_TRUE(exact::int64_is_exact(4, 4));
    EXPECT_TRUE(exact::int64_is_exact(6, 4));
    EXPECT_FALSE(exact::int64_is_exact(4, int64_t(1) << 20));
    EXPECT_FALSE(exact::int64_is_exact(16, 4));
}

}  // namespace
}  // namespace isohull::tables
