// The direct construction (the paper's §2.1, CpuOptions::direct, extract --direct) against
// table lookup (§2.2): the same vertices bit for bit, a valid manifold with the same topology
// (Euler characteristic, components, boundary), no self-intersection, and the cells whose
// triangulations differ counted. Findings: tests/README.md, "The direct construction".
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <span>
#include <vector>

#include <isohull/core/cell_table.hpp>
#include <isohull/cpu/extract.hpp>
#include <isohull/extractor.hpp>
#include <isohull/tables/direct_patch.hpp>
#include <isohull/validate/intersections.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "support/fields.hpp"
#include "support/mesh_compare.hpp"
#include "support/ridges.hpp"

namespace isohull {
namespace {

using test::Placement;

// With every crossing at its edge's midpoint the direct hull is the table's own construction
// (the same points, the same order, the same arithmetic): every entry must come out equal.
void expect_midpoints_give_the_table(int dim, bool pure) {
    const tables::DirectCubePatcher patcher(dim, {.pure_hull = pure});
    const CellTable table(dim, pure);
    const std::vector<float> half(patcher.cube().edges.size(), 0.5f);
    const uint64_t n = patcher.cube().num_vertices(), all = (uint64_t(1) << n) - 1;
    std::vector<uint32_t> direct, looked_up;
    int64_t checked = 0;
    for (uint64_t lab = 1; lab < all; ++lab) {
        ASSERT_TRUE(patcher.patch(lab, half, direct));
        looked_up.clear();
        table.for_each_edge(lab, [&](uint32_t e) { looked_up.push_back(e); });
        ASSERT_EQ(direct, looked_up) << "cube " << dim << (pure ? " pure" : "") << ", labeling " << lab;
        ++checked;
    }
    EXPECT_EQ(checked, static_cast<int64_t>(all - 1));
}

TEST(DirectPatch, MidpointsGiveTheTable2D3D) {
    for (bool pure : {false, true}) {
        expect_midpoints_give_the_table(2, pure);
        expect_midpoints_give_the_table(3, pure);
    }
}

TEST(DirectPatch, MidpointsGiveTheTable4D) { expect_midpoints_give_the_table(4, false); }

// The 3-cube with vertex 0 positive: one triangle, on edges 0, 1, 2 wherever the crossings are.
// With vertices 0 and 1 positive (edges 1, 2, 3, 4 crossed, 5 vertices of W+: a quadrilateral)
// the diagonal follows the crossings: where both crossings on one end move towards it, the
// quadrilateral's other diagonal becomes the canonical one.
TEST(DirectPatch, FollowsTheCrossings) {
    const tables::DirectCubePatcher patcher(3);
    std::vector<float> t(12, 0.5f);
    std::vector<uint32_t> edges;
    ASSERT_TRUE(patcher.patch(1, t, edges));
    EXPECT_EQ(edges, (std::vector<uint32_t>{0, 1, 2}));
    // Every labeling, crossings at random: a patch of valid edges, crossed ones only.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<float> u(0.01f, 0.99f);
    std::set<std::vector<uint32_t>> seen_for_3;
    for (int trial = 0; trial < 50; ++trial) {
        for (float& x : t) x = u(rng);
        for (uint64_t lab = 1; lab < 255; ++lab) {
            ASSERT_TRUE(patcher.patch(lab, t, edges));
            ASSERT_FALSE(edges.empty());
            ASSERT_EQ(edges.size() % 3, 0u);
            for (uint32_t e : edges) {
                const auto [a, b] = patcher.cube().edges[e];
                ASSERT_NE((lab >> a) & 1, (lab >> b) & 1) << "labeling " << lab << ": edge " << e << " is not crossed";
            }
            if (lab == 3) seen_for_3.insert(edges);
        }
    }
    EXPECT_EQ(seen_for_3.size(), 2u) << "the quadrilateral of labeling 3 takes both diagonals over random crossings";
    // Crossings on a cube vertex, or too fine for 61 bits: refused.
    t.assign(12, 0.5f);
    t[0] = 0.0f;
    EXPECT_FALSE(patcher.patch(1, t, edges));
    t[0] = 1.0f;
    EXPECT_FALSE(patcher.patch(1, t, edges));
    t[0] = std::ldexp(1.0f, -62);
    EXPECT_FALSE(patcher.patch(1, t, edges));
    t[0] = std::ldexp(1.0f + std::ldexp(1.0f, -23), -40);  // 63 bits
    EXPECT_FALSE(patcher.patch(1, t, edges));
    t[0] = std::ldexp(1.0f, -61);
    EXPECT_TRUE(patcher.patch(1, t, edges));
    EXPECT_EQ(edges, (std::vector<uint32_t>{0, 1, 2}));
    t[0] = std::ldexp(1.0f + std::ldexp(1.0f, -23), -38);  // 61 bits
    EXPECT_TRUE(patcher.patch(1, t, edges));
    t[0] = 0.0f;
    EXPECT_TRUE(patcher.patch(8, t, edges)) << "an edge that is not crossed (edge 0 of vertex 3's patch) is not read";
}

// Components of a simplicial complex: simplices joined through shared vertices.
int64_t components(std::span<const uint64_t> simplices, int per, size_t vertices) {
    std::vector<uint64_t> parent(vertices);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](uint64_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::vector<bool> used(vertices, false);
    for (size_t s = 0; s + per <= simplices.size(); s += per)
        for (int j = 0; j < per; ++j) {
            used[simplices[s + j]] = true;
            parent[find(simplices[s + j])] = find(simplices[s]);
        }
    int64_t count = 0;
    for (size_t v = 0; v < vertices; ++v)
        if (used[v] && find(v) == v) ++count;
    return count;
}

// Euler characteristic of the complex generated by `simplices` (all their faces).
int64_t euler(const std::vector<std::vector<uint64_t>>& simplices) {
    std::set<std::vector<uint64_t>> faces;
    for (const auto& s : simplices) {
        const int k = static_cast<int>(s.size());
        for (uint32_t mask = 1; mask < (1u << k); ++mask) {
            std::vector<uint64_t> f;
            for (int j = 0; j < k; ++j)
                if ((mask >> j) & 1) f.push_back(s[j]);
            faces.insert(f);
        }
    }
    int64_t chi = 0;
    for (const auto& f : faces) chi += (f.size() % 2) ? 1 : -1;
    return chi;
}

// Each cell's vector area: the sum over its simplices of the normal det[v1 - v0, ..., v_{d-1}
// - v0, .] (cofactors). It depends only on the patch's boundary in the cell (the same polygons
// on the cell's facets, triangulated alike up to 3D, perhaps not in 4D), so a cell
// retriangulated with the same orientation keeps it and a flipped one negates it. A simplex's
// cell has, on each axis, the least lower-vertex coordinate of its vertices' edges.
std::array<int64_t, kMaxGridDim> simplex_cell(const Mesh& m, const GridShape& g, size_t s) {
    const int d = m.dim;
    std::array<int64_t, kMaxGridDim> cell{};
    for (int a = 0; a < d; ++a) cell[a] = INT64_MAX;
    for (int i = 0; i < d; ++i) {
        int64_t rest = static_cast<int64_t>(m.edge_of_vertex[m.simplices[s * d + i]] / d);
        for (int a = 0; a < d; ++a) {
            cell[a] = std::min(cell[a], rest % g.size[a]);
            rest /= g.size[a];
        }
    }
    return cell;
}

// The normal N of simplex s with det[v1 - v0, ..., v_{d-1} - v0, x] = N . x (d = 2 to 4).
std::array<double, 4> simplex_normal(const Mesh& m, size_t s) {
    const int d = m.dim;
    std::array<std::array<double, 4>, 3> r{};
    const float* p0 = &m.positions[m.simplices[s * d] * d];
    for (int i = 1; i < d; ++i)
        for (int j = 0; j < d; ++j) r[i - 1][j] = static_cast<double>(m.positions[m.simplices[s * d + i] * d + j]) - p0[j];
    std::array<double, 4> n{};
    if (d == 2) n = {-r[0][1], r[0][0]};
    if (d == 3) n = {r[0][1] * r[1][2] - r[0][2] * r[1][1], r[0][2] * r[1][0] - r[0][0] * r[1][2], r[0][0] * r[1][1] - r[0][1] * r[1][0]};
    if (d == 4)
        for (int j = 0; j < 4; ++j) {
            double minor[3][3];
            for (int a = 0; a < 3; ++a)
                for (int b = 0, bb = 0; b < 4; ++b)
                    if (b != j) minor[a][bb++] = r[a][b];
            const double det = minor[0][0] * (minor[1][1] * minor[2][2] - minor[1][2] * minor[2][1]) -
                               minor[0][1] * (minor[1][0] * minor[2][2] - minor[1][2] * minor[2][0]) +
                               minor[0][2] * (minor[1][0] * minor[2][1] - minor[1][1] * minor[2][0]);
            n[j] = ((3 + j) % 2 ? -1 : 1) * det;
        }
    return n;
}

std::map<int64_t, std::array<double, 4>> cell_vector_areas(const Mesh& m, const GridShape& g) {
    const int d = m.dim;
    std::map<int64_t, std::array<double, 4>> out;
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        const auto cell = simplex_cell(m, g, s);
        int64_t lin = 0;
        for (int a = d - 1; a >= 0; --a) lin = lin * g.size[a] + cell[a];
        const auto n = simplex_normal(m, s);
        auto& sum = out[lin];
        for (int j = 0; j < d; ++j) sum[j] += n[j];
    }
    return out;
}

// Every direct simplex is a facet of the hull of its cell's W+, its normal pointing out of it
// (towards the negative corners): no positive corner of the cell lies beyond its hyperplane.
// (A cell of two opposite positive corners takes the hull of W-, the normal pointing into it:
// no negative corner lies on the positive side.) Up to float rounding of the positions.
::testing::AssertionResult supporting_and_outward(const Mesh& m, const GridShape& g, const std::vector<float>& values, double iso, bool pure) {
    const int d = m.dim;
    const uint32_t corners = 1u << d;
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        const auto cell = simplex_cell(m, g, s);
        const auto n = simplex_normal(m, s);
        double norm = 0;
        for (int j = 0; j < d; ++j) norm += n[j] * n[j];
        norm = std::sqrt(norm);
        uint64_t labeling = 0;
        std::array<std::array<double, 4>, 16> at{};
        for (uint32_t v = 0; v < corners; ++v) {
            int64_t lin = 0;
            for (int a = d - 1; a >= 0; --a) lin = lin * g.size[a] + cell[a] + ((v >> a) & 1);
            if (values[lin] >= iso) labeling |= 1u << v;
            for (int a = 0; a < d; ++a) at[v][a] = g.origin[a] + g.spacing[a] * static_cast<double>(cell[a] + ((v >> a) & 1));
        }
        const bool complement = !pure && std::popcount(labeling) == 2 && ((labeling >> (std::countr_zero(labeling) ^ (corners - 1))) & 1);
        const float* p0 = &m.positions[m.simplices[s * d] * d];
        for (uint32_t v = 0; v < corners; ++v) {
            if (((labeling >> v) & 1) == complement) continue;
            double side = 0;
            for (int j = 0; j < d; ++j) side += (at[v][j] - p0[j]) * n[j];
            if (complement) side = -side;
            if (side > 1e-5 * norm)
                return ::testing::AssertionFailure() << "simplex " << s << ": corner " << v << " lies beyond it (" << side / norm << ")";
        }
    }
    return ::testing::AssertionSuccess();
}

struct Totals {
    int64_t fields = 0, cells = 0, differing = 0, count_differs = 0, table_cells = 0;
    int64_t table_not_hull = 0;  // fields whose table mesh fails supporting_and_outward: the check can fail
};

// One random field at one isovalue: the table mesh and the direct mesh compared.
void compare(const GridShape& shape, uint64_t seed, double iso, bool pure, Totals& totals, bool check_intersections) {
    SCOPED_TRACE(::testing::Message() << shape.dim << "D seed " << seed << " iso " << iso << (pure ? " pure" : ""));
    const std::vector<float> values = test::random_values<float>(shape, seed, 0, 1);
    const ScalarField field = ScalarField::dense(shape, ScalarType::f32, values.data());
    const ExtractOptions options{.isovalue = iso, .pure_hull = pure};
    const Mesh table = extract_cpu(field, options, {.threads = 2});
    DirectStats stats;
    const Mesh direct = extract_cpu(field, options, {.threads = 2, .direct = true, .direct_stats = &stats});
    // The same vertices, bit for bit.
    ASSERT_EQ(direct.positions.size(), table.positions.size());
    ASSERT_EQ(std::memcmp(direct.positions.data(), table.positions.data(), table.positions.size() * sizeof(float)), 0);
    ASSERT_TRUE(std::equal(direct.edge_of_vertex.begin(), direct.edge_of_vertex.end(), table.edge_of_vertex.begin(), table.edge_of_vertex.end()));
    // A valid manifold with boundary, of the same topology.
    ASSERT_TRUE(test::valid_mesh(direct, shape));
    const MeshReport rt = validate_mesh(table, shape), rd = validate_mesh(direct, shape);
    ASSERT_TRUE(rt.ok()) << rt.problem;
    EXPECT_EQ(rd.euler_characteristic, rt.euler_characteristic);
    EXPECT_EQ(rd.boundary_ridges, rt.boundary_ridges);
    const int d = shape.dim;
    EXPECT_EQ(components(direct.simplices, d, direct.num_vertices()), components(table.simplices, d, table.num_vertices()));
    const auto bt = test::boundary_ridges(table), bd = test::boundary_ridges(direct);
    EXPECT_EQ(euler(bd), euler(bt));
    std::vector<uint64_t> flat_t, flat_d;
    for (const auto& r : bt) flat_t.insert(flat_t.end(), r.begin(), r.end());
    for (const auto& r : bd) flat_d.insert(flat_d.end(), r.begin(), r.end());
    if (d >= 2) {
        EXPECT_EQ(components(flat_d, d - 1, direct.num_vertices()), components(flat_t, d - 1, table.num_vertices()));
    }
    std::set<uint64_t> vt(flat_t.begin(), flat_t.end()), vd(flat_d.begin(), flat_d.end());
    EXPECT_EQ(vd, vt) << "the boundary's vertices";
    // Up to 3D a grid facet's part of the boundary has no interior to triangulate: it is the same.
    if (d <= 3) {
        EXPECT_EQ(bd, bt);
    }
    // The same orientation, cell by cell: the vector area depends only on the boundary; up to
    // 3D the boundary in a cell is the same (in 4D it is the cell's 3-faces' own patches, not
    // flat once the crossings move, perhaps triangulated otherwise). And in any dimension each
    // simplex supports its cell's W+ from outside.
    const auto at = cell_vector_areas(table, shape), ad = cell_vector_areas(direct, shape);
    ASSERT_EQ(ad.size(), at.size());
    ASSERT_EQ(static_cast<int64_t>(ad.size()), stats.cells);
    for (const auto& [cell, area] : at) {
        ASSERT_TRUE(ad.count(cell)) << "cell " << cell;
        if (d <= 3) {
            for (int j = 0; j < d; ++j) ASSERT_NEAR(ad.at(cell)[j], area[j], 1e-4) << "cell " << cell << ", vector area axis " << j;
        }
    }
    EXPECT_TRUE(supporting_and_outward(direct, shape, values, iso, pure));
    if (!supporting_and_outward(table, shape, values, iso, pure)) ++totals.table_not_hull;
    EXPECT_EQ(stats.table_cells, 0);
    if (direct.num_simplices() != table.num_simplices()) {
        EXPECT_GT(stats.count_differs, 0);
    }
    if (stats.differing_cells == 0) EXPECT_TRUE(std::equal(direct.simplices.begin(), direct.simplices.end(), table.simplices.begin(), table.simplices.end()));
    else EXPECT_FALSE(std::equal(direct.simplices.begin(), direct.simplices.end(), table.simplices.begin(), table.simplices.end()));
    // The same bytes for any thread count.
    const Mesh one = extract_cpu(field, options, {.threads = 1, .direct = true});
    EXPECT_TRUE(test::same_mesh(one, direct));
    if (check_intersections) {
        const IntersectionReport x = find_self_intersections(direct, 1);
        EXPECT_EQ(x.intersecting_pairs, 0);
        EXPECT_EQ(x.degenerate_simplices, 0);
    }
    ++totals.fields;
    totals.cells += stats.cells;
    totals.differing += stats.differing_cells;
    totals.count_differs += stats.count_differs;
    totals.table_cells += stats.table_cells;
}

TEST(DirectExtract, SameAsTablesIn2D) {
    Totals t;
    for (uint64_t seed = 1; seed <= 6; ++seed)
        for (double iso : {0.25, 0.5, 0.75})
            for (bool pure : {false, true}) compare(test::shape_of({23, 19}, seed % 2 ? Placement::unit : Placement::skewed), seed, iso, pure, t, true);
    EXPECT_GT(t.cells, 1000);
    EXPECT_EQ(t.differing, 0) << "in 2D a patch is its crossings joined in pairs, wherever they are";
}

TEST(DirectExtract, SameTopologyAsTablesIn3D) {
    Totals t;
    for (uint64_t seed = 1; seed <= 4; ++seed)
        for (double iso : {0.25, 0.5, 0.75})
            for (bool pure : {false, true}) compare(test::shape_of({9, 8, 7}, seed % 2 ? Placement::unit : Placement::skewed), seed, iso, pure, t, true);
    EXPECT_GT(t.cells, 5000);
    EXPECT_GT(t.differing, 0) << "interpolated crossings change some triangulations";
    EXPECT_LT(t.differing, t.cells);
    EXPECT_EQ(t.count_differs, 0) << "in 3D a cell's patch has as many triangles either way";
    EXPECT_GT(t.table_not_hull, 0) << "moved table patches are not all hull facets";
}

TEST(DirectExtract, SameTopologyAsTablesIn4D) {
    Totals t;
    for (uint64_t seed = 1; seed <= 2; ++seed)
        for (double iso : {0.3, 0.6}) compare(test::shape_of({5, 5, 4, 4}, seed % 2 ? Placement::unit : Placement::skewed), seed, iso, false, t, true);
    compare(test::shape_of({5, 4, 4, 4}), 9, 0.5, true, t, true);
    EXPECT_GT(t.cells, 500);
    EXPECT_GT(t.differing, 0);
    EXPECT_GT(t.count_differs, 0) << "in 4D a polytope's tetrahedra vary in number with the placing order";
    EXPECT_GT(t.table_not_hull, 0);
}

// A crossing on a grid vertex (a value equal to the isovalue) keeps that cell at the table's
// patch, counted; the mesh stays valid here.
TEST(DirectExtract, CrossingOnAVertexKeepsTheTable) {
    const GridShape shape = test::shape_of({6, 6, 6});
    std::vector<float> values = test::random_values<float>(shape, 3, 0, 1);
    values[43] = 0.5f;
    const ScalarField field = ScalarField::dense(shape, ScalarType::f32, values.data());
    DirectStats stats;
    const Mesh direct = extract_cpu(field, {.isovalue = 0.5}, {.threads = 2, .direct = true, .direct_stats = &stats});
    EXPECT_GT(stats.table_cells, 0);
    EXPECT_LE(stats.table_cells, 8);
    EXPECT_TRUE(test::valid_mesh(direct, shape));
}

// The library's entry point: automatic runs the direct construction on the CPU, Vulkan refuses it.
TEST(DirectExtract, ExtractorRunsItOnTheCpu) {
    const GridShape shape = test::shape_of({7, 6, 5});
    const std::vector<float> values = test::random_values<float>(shape, 5, 0, 1);
    const ScalarField field = ScalarField::dense(shape, ScalarType::f32, values.data());
    const CpuOptions cpu{.threads = 2, .direct = true};
    Extractor automatic({.backend = Backend::automatic, .cpu = cpu});
    EXPECT_EQ(automatic.backend(), Backend::cpu);
    EXPECT_TRUE(test::same_mesh(automatic.extract(field, {.isovalue = 0.5}), extract_cpu(field, {.isovalue = 0.5}, cpu)));
    EXPECT_THROW(Extractor({.backend = Backend::vulkan, .cpu = cpu}), std::invalid_argument);
}

}  // namespace
}  // namespace isohull
