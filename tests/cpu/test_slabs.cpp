// Slabs of the last axis extracted apart and joined (cpu/slabs.hpp, what the ranks of an MPI
// job do): the whole grid's extract_cpu mesh, byte for byte, for every number of slabs (more
// slabs than layers too), with missing values at the seams, in 2D to 5D; the joined mesh
// validated.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <utility>
#include <stdexcept>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/cpu/slabs.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "support/fields.hpp"
#include "support/mesh_compare.hpp"

namespace isohull {
namespace {

using test::random_values;
using test::same_mesh;
using test::shape_of;
using test::valid_mesh;

// The slabs' meshes joined, and their stats summed (which must be the whole grid's).
// b: the slabs' boundaries (split_layers' by default).
Mesh joined(const ScalarField& f, const ExtractOptions& o, int parts, int threads = 1, ExtractStats* total = nullptr, std::vector<int64_t> b = {}) {
    if (b.empty()) b = split_layers(f.shape, parts);
    Mesh whole;
    SlabMesh slab;
    ExtractWorkspace ws;
    ExtractStats sum;
    for (int k = 0; k < parts; ++k) {
        ExtractStats stats;
        extract_slab(f.shape, {f, 0}, o, {.threads = threads}, b[static_cast<size_t>(k)], b[static_cast<size_t>(k) + 1], slab, ws, &stats);
        append_slab(whole, slab);
        sum.cells += stats.cells, sum.active_cells += stats.active_cells;
    }
    if (total) *total = sum;
    return whole;
}

void expect_slabs_join(const GridShape& s, const std::vector<float>& v, double iso, const std::vector<int>& parts) {
    const ScalarField f = ScalarField::dense(s, ScalarType::f32, v.data());
    ExtractStats want_stats;
    const Mesh want = extract_cpu(f, {.isovalue = iso}, {}, &want_stats);
    ASSERT_GT(want.num_simplices(), 0u);
    for (const int p : parts) {
        SCOPED_TRACE("slabs: " + std::to_string(p));
        ExtractStats stats;
        const Mesh got = joined(f, {.isovalue = iso}, p, 1 + p % 2, &stats);
        EXPECT_TRUE(same_mesh(got, want));
        EXPECT_EQ(stats.cells, want_stats.cells);
        EXPECT_EQ(stats.active_cells, want_stats.active_cells);
    }
    EXPECT_TRUE(valid_mesh(joined(f, {.isovalue = iso}, 3), s, missing_vertices(f)));

    // The active cells counted layer by layer are the extraction's, and slabs balanced by them
    // join to the same mesh.
    const int64_t layers = s.size[s.dim - 1] - 1;
    const std::vector<int64_t> active = active_cells_per_layer(s, {f, 0}, iso, 0, layers);
    ASSERT_EQ(active.size(), static_cast<size_t>(layers));
    int64_t sum = 0;
    for (const int64_t a : active) sum += a;
    EXPECT_EQ(sum, want_stats.active_cells);
    const std::vector<int64_t> upper = active_cells_per_layer(s, {f, 0}, iso, layers / 2, layers);
    EXPECT_EQ(upper, std::vector<int64_t>(active.begin() + layers / 2, active.end()));
    for (const int p : parts) {
        const std::vector<int64_t> b = balanced_layers(active, s.num_cells() / layers, p);
        EXPECT_TRUE(same_mesh(joined(f, {.isovalue = iso}, p, 1, nullptr, b), want)) << p << " balanced slabs";
    }
}

TEST(Slabs, JoinToTheWholeMeshIn2DTo5D) {
    for (const auto& s : {shape_of({23, 17}, test::Placement::skewed), shape_of({9, 8, 13}, test::Placement::skewed), shape_of({6, 5, 7, 9}), shape_of({4, 4, 5, 6})}) {
        SCOPED_TRACE(std::to_string(s.dim) + "D");
        expect_slabs_join(s, random_values<float>(s, 7 + s.dim), 0.05, {1, 2, 3, 4, 7, int(s.size[s.dim - 1]) - 1, int(s.size[s.dim - 1]) + 3});
    }
}

// The cells of an interval volume's band, counted by brute force over each cell's corners: a
// corner at or above lo, one below hi, none missing (NaN or infinite).
std::vector<int64_t> band_cells_per_layer(const GridShape& s, const std::vector<float>& v, double lo, double hi) {
    const int d = s.dim;
    std::vector<int64_t> per_layer(static_cast<size_t>(s.size[d - 1] - 1), 0);
    std::array<int64_t, kMaxGridDim> c{};
    for (int64_t cell = 0; cell < s.num_cells(); ++cell) {
        int64_t rest = cell, base = 0, stride = 1;
        for (int a = 0; a < d; ++a) {
            c[a] = rest % (s.size[a] - 1), rest /= s.size[a] - 1;
            base += c[a] * stride, stride *= s.size[a];
        }
        bool above = false, below = false, missing = false;
        for (int u = 0; u < (1 << d); ++u) {
            int64_t at = base, st = 1;
            for (int a = 0; a < d; ++a) at += ((u >> a) & 1) * st, st *= s.size[a];
            const float x = v[static_cast<size_t>(at)];
            missing |= !std::isfinite(x);
            above |= double(x) >= lo;
            below |= double(x) < hi;
        }
        if (above && below && !missing) ++per_layer[static_cast<size_t>(c[d - 1])];
    }
    return per_layer;
}

TEST(Slabs, ActiveCellsOfABandAreTheCellsBetweenItsLevels) {
    for (const auto& s : {shape_of({70, 9}), shape_of({9, 8, 13}), shape_of({6, 5, 7, 9}), shape_of({4, 4, 5, 6, 5})}) {
        SCOPED_TRACE(std::to_string(s.dim) + "D");
        std::vector<float> v = random_values<float>(s, 3 + s.dim);
        test::punch_nan(v, 2, 37);
        v[v.size() / 3] = INFINITY;
        const ScalarField f = ScalarField::dense(s, ScalarType::f32, v.data());
        const int64_t layers = s.size[s.dim - 1] - 1;
        for (const auto& [lo, hi] : {std::pair(-0.2, 0.3), std::pair(0.05, 0.05), std::pair(-5.0, 5.0), std::pair(0.1, 0.1000001)}) {
            const std::vector<int64_t> want = band_cells_per_layer(s, v, lo, hi);
            EXPECT_EQ(active_band_cells_per_layer(s, {f, 0}, lo, hi, 0, layers, 3), want) << lo << ":" << hi;
            EXPECT_EQ(active_band_cells_per_layer(s, {f, 0}, lo, hi, 2, layers), std::vector<int64_t>(want.begin() + 2, want.end())) << lo << ":" << hi;
        }
        // One isovalue is a band of one level.
        EXPECT_EQ(active_cells_per_layer(s, {f, 0}, 0.05, 0, layers), active_band_cells_per_layer(s, {f, 0}, 0.05, 0.05, 0, layers));
        EXPECT_THROW(active_band_cells_per_layer(s, {f, 0}, 0.3, 0.2, 0, layers), std::invalid_argument);
    }
}

TEST(Slabs, EachReadsItsReachAlone) {
    // Every slab given a copy of its reach's layers alone: the same joined mesh.
    const GridShape s = shape_of({10, 9, 8, 15}, test::Placement::skewed);
    const std::vector<float> v = random_values<float>(s, 11);
    const ScalarField f = ScalarField::dense(s, ScalarType::f32, v.data());
    const Mesh want = extract_cpu(f, {.isovalue = 0.1});
    const int64_t layer = s.size[0] * s.size[1] * s.size[2];
    for (const int parts : {2, 3, 5}) {
        const std::vector<int64_t> b = split_layers(s, parts);
        Mesh whole;
        SlabMesh slab;
        ExtractWorkspace ws;
        for (int k = 0; k < parts; ++k) {
            const SlabReach r = slab_reach(s, b[size_t(k)], b[size_t(k) + 1]);
            std::vector<float> held(v.begin() + r.first * layer, v.begin() + (r.last + 1) * layer);
            GridShape held_shape = s;
            held_shape.size[3] = r.last - r.first + 1;
            extract_slab(s, {ScalarField::dense(held_shape, ScalarType::f32, held.data()), r.first}, {.isovalue = 0.1}, {}, b[size_t(k)], b[size_t(k) + 1], slab, ws);
            append_slab(whole, slab);
        }
        EXPECT_TRUE(same_mesh(whole, want)) << parts << " slabs";
    }
}

TEST(Slabs, MissingValuesAtTheSeams) {
    // NaN on every layer boundary of 4 slabs: an edge on a seam is a vertex only if a complete
    // cell on one side or the other holds it.
    const GridShape s = shape_of({11, 10, 17});
    std::vector<float> v = random_values<float>(s, 3);
    const int64_t layer = s.size[0] * s.size[1];
    for (const int64_t z : {4, 8, 12})
        for (int64_t i = 0; i < layer; i += 3) v[static_cast<size_t>(z * layer + i)] = NAN;
    v[5] = INFINITY;
    expect_slabs_join(s, v, 0.0, {2, 3, 4, 5, 16});
}

TEST(Slabs, BalancedByActiveCells) {
    // Layers of no active cells cost 1 each (a cell a layer), an active cell kActiveCellCost:
    // the active layers are spread over the slabs, the others gathered.
    std::vector<int64_t> active(20, 0);
    active[3] = active[4] = active[5] = active[6] = 10;
    const std::vector<int64_t> b = balanced_layers(active, 1, 4);
    EXPECT_EQ(b, (std::vector<int64_t>{0, 4, 5, 6, 20}));
    EXPECT_EQ(balanced_layers(std::vector<int64_t>(6, 0), 4, 3), (std::vector<int64_t>{0, 2, 4, 6}));  // even: split_layers'
    EXPECT_EQ(balanced_layers(std::vector<int64_t>(2, 5), 4, 4), (std::vector<int64_t>{0, 1, 1, 2, 2}));  // more slabs than layers
    EXPECT_THROW(balanced_layers({}, 1, 2), std::invalid_argument);
    EXPECT_THROW(balanced_layers(active, 1, 0), std::invalid_argument);
}

TEST(Slabs, LayersAndBoundariesAreChecked) {
    const GridShape s = shape_of({4, 4, 6});
    EXPECT_EQ(split_layers(s, 2), (std::vector<int64_t>{0, 2, 5}));
    EXPECT_EQ(split_layers(s, 7), (std::vector<int64_t>{0, 0, 1, 2, 2, 3, 4, 5}));
    EXPECT_THROW(split_layers(s, 0), std::invalid_argument);
    EXPECT_EQ(slab_reach(s, 0, 2).first, 0);
    EXPECT_EQ(slab_reach(s, 0, 2).last, 3);
    EXPECT_EQ(slab_reach(s, 2, 5).first, 1);
    EXPECT_EQ(slab_reach(s, 2, 5).last, 5);
    EXPECT_THROW(slab_reach(s, 3, 6), std::invalid_argument);
    const std::vector<float> v = random_values<float>(s, 1);
    GridShape mirrored = s;
    mirrored.spacing[2] = -1;
    SlabMesh out;
    ExtractWorkspace ws;
    EXPECT_THROW(extract_slab(mirrored, {ScalarField::dense(mirrored, ScalarType::f32, v.data()), 0}, {}, {}, 1, 3, out, ws), std::invalid_argument);
    // A slab reads its reach alone: layers 1 to 5 held are enough for cells [2, 5), not [1, 5).
    const ScalarField f = ScalarField::dense(s, ScalarType::f32, v.data());
    ScalarField upper = f;
    upper.shape.size[2] = 5;
    upper.data = v.data() + 16;
    EXPECT_NO_THROW(extract_slab(s, {upper, 1}, {}, {}, 2, 5, out, ws));
    EXPECT_THROW(extract_slab(s, {upper, 1}, {}, {}, 1, 5, out, ws), std::invalid_argument);
}

}  // namespace
}  // namespace isohull
