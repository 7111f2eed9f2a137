// Slices of full-dimensional meshes (slice_solid_mesh): the 4D interval volume of a 3D field
// over time cut at a stored step is that step's own 3D interval volume, vertices bit for bit,
// simplices as oriented sets with their bands, grid faces alike; between steps the slice is a
// valid interval volume of the sliced lifted grid; random fields and the ocean file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <vector>

#include <isohull/interval/interval_volume.hpp>
#include <isohull/interval/solid_slice.hpp>
#include <isohull/io/volume.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "slice/slice_support.hpp"
#include "support/climate_files.hpp"
#include "support/fields.hpp"

namespace isohull::test {
namespace {

SolidMesh interval_cpu(const ScalarField& f, const std::vector<double>& levels, int threads = 2) {
    Extractor cpu({.backend = Backend::cpu, .cpu = {.threads = threads}});
    return interval_volume(cpu, f, levels, {.threads = threads});
}

// A full-dimensional mesh up to vertex and simplex order: each vertex by its position's bits and
// its grid edge (crossings a hair from a grid vertex round onto it, so several vertices can
// share a position, never an edge); simplices by their sorted corners, the parity of the sort
// and the band.
using Corner = std::pair<PointBits, uint64_t>;
struct SolidSet {
    std::multiset<Corner> vertices;
    std::multiset<std::tuple<std::vector<Corner>, int, int32_t>> simplices;
    bool operator==(const SolidSet&) const = default;
};

SolidSet solid_set(const SolidMesh& m) {
    SolidSet set;
    const size_t c = static_cast<size_t>(m.dim + 1);
    auto bits = [&](uint64_t v) {
        PointBits p(static_cast<size_t>(m.dim));
        std::memcpy(p.data(), &m.positions[v * m.dim], p.size() * sizeof(float));
        return p;
    };
    for (uint64_t v = 0; v < m.num_vertices(); ++v) set.vertices.emplace(bits(v), m.edge_of_vertex[v]);
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        std::vector<Corner> corners;
        for (size_t j = 0; j < c; ++j) corners.emplace_back(bits(m.simplices[s * c + j]), m.edge_of_vertex[m.simplices[s * c + j]]);
        int parity = 0;
        for (size_t a = 1; a < corners.size(); ++a)
            for (size_t b = a; b > 0 && corners[b - 1] > corners[b]; --b) std::swap(corners[b - 1], corners[b]), parity ^= 1;
        set.simplices.emplace(corners, parity, m.band[s]);
    }
    return set;
}

::testing::AssertionResult same_solid(const SolidMesh& got, const SolidMesh& want) {
    if (got.dim != want.dim) return ::testing::AssertionFailure() << "dimension " << got.dim << ", expected " << want.dim;
    if (got.num_vertices() != want.num_vertices() || got.num_simplices() != want.num_simplices())
        return ::testing::AssertionFailure() << got.num_vertices() << " vertices and " << got.num_simplices() << " simplices, expected " << want.num_vertices() << " and " << want.num_simplices();
    const SolidSet g = solid_set(got), w = solid_set(want);
    if (g.vertices != w.vertices) return ::testing::AssertionFailure() << "other vertex positions or grid edges";
    if (g.simplices != w.simplices) return ::testing::AssertionFailure() << "other simplices, orientations or bands";
    return ::testing::AssertionSuccess();
}

// Every stored step t = k of a random 3D field over time: the slice of its 4D interval volume is
// the 3D interval volume of step k, exactly (the first by the half-open layer [k, k + 1), the
// last by the top-extent rule), and validates; slices between steps validate too.
TEST(SolidSlice, AtEveryStoredStepTheStepsOwnIntervalVolume) {
    for (const auto& [g, levels] : std::vector<std::pair<GridShape, std::vector<double>>>{{shape_of({6, 5, 6, 5}), {-0.3, 0.3}},
                                                                                           {shape_of({7, 6, 5, 4}, Placement::skewed), {-0.5, -0.1, 0.4}}}) {
        for (uint64_t seed : {11u, 12u, 13u}) {
            const std::vector<float> f = random_values<float>(g, seed);
            const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
            const auto n = static_cast<int64_t>(levels.size());
            const SolidMesh m = interval_cpu(field, levels);
            ASSERT_GT(m.num_simplices(), 0u);
            const GridShape lifted = interval_grid(g, n), sliced = sliced_grid(g, 3);
            for (int64_t k = 0; k < g.size[3]; ++k) {
                const SolidMesh at = slice_solid_mesh(m, Hyperplane::axis(4, 3, grid_coordinate(g, 3, k)), {.lifted_grid = lifted});
                const SolidMesh own = interval_cpu(facet_of(field, 3, k), levels);
                EXPECT_GT(own.num_simplices(), 0u);
                EXPECT_TRUE(same_solid(at, own)) << "seed " << seed << ", step " << k;
                const SolidMeshReport r = validate_solid_mesh(at, interval_grid(sliced, n));
                EXPECT_TRUE(r.lifted.ok()) << "step " << k << ": " << r.lifted.problem;
            }
            // Between steps: a valid interval volume of the sliced lifted grid, with bands.
            for (double t : {0.37, 1.5, 2.999}) {
                const double at_t = g.origin[3] + t * g.spacing[3];
                const SolidMesh at = slice_solid_mesh(m, Hyperplane::axis(4, 3, at_t), {.lifted_grid = lifted});
                EXPECT_GT(at.num_simplices(), 0u);
                const SolidMeshReport r = validate_solid_mesh(at, interval_grid(sliced, n));
                EXPECT_TRUE(r.lifted.ok()) << "t " << t << ": " << r.lifted.problem;
                EXPECT_GT(r.first_layer_ridges, 0) << "t " << t;
                EXPECT_GT(r.last_layer_ridges, 0) << "t " << t;
                EXPECT_LT(r.negative_volume, static_cast<int64_t>(at.num_simplices()) / 20) << "t " << t;  // folds, as in the mesh
                EXPECT_EQ(*std::max_element(at.band.begin(), at.band.end()), static_cast<int32_t>(n - 2));
            }
        }
    }
}

// A spatial axis at a grid layer too (Lemma 2 holds for every facet), and a slice through the
// middle of a 3D band is a valid 2D one.
TEST(SolidSlice, SpatialAxesAndOtherDimensions) {
    const GridShape g = shape_of({6, 5, 6, 5});
    const std::vector<float> f = random_values<float>(g, 21);
    const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
    const SolidMesh m = interval_cpu(field, {-0.3, 0.3});
    for (int a = 0; a < 3; ++a)
        for (int64_t k : {int64_t(0), int64_t(2), g.size[a] - 1}) {
            const SolidMesh at = slice_solid_mesh(m, Hyperplane::axis(4, a, grid_coordinate(g, a, k)), {.lifted_grid = interval_grid(g, 2)});
            EXPECT_TRUE(same_solid(at, interval_cpu(facet_of(field, a, k), {-0.3, 0.3}))) << "axis " << a << ", layer " << k;
        }
    const GridShape g3 = shape_of({9, 8, 7});
    const std::vector<float> f3 = random_values<float>(g3, 5);
    const SolidMesh m3 = interval_cpu(ScalarField::dense(g3, ScalarType::f32, f3.data()), {-0.2, 0.2});
    const SolidMesh at = slice_solid_mesh(m3, Hyperplane::axis(3, 2, 3.25), {.lifted_grid = interval_grid(g3, 2)});
    ASSERT_EQ(at.dim, 2);
    const SolidMeshReport r = validate_solid_mesh(at, interval_grid(sliced_grid(g3, 2), 2));
    EXPECT_TRUE(r.lifted.ok()) << r.lifted.problem;
    EXPECT_GT(at.num_simplices(), 0u);
    // A tilted plane (slice_frame's coordinates, no grid faces): pieces positive in the frame
    // but for the folds, and a plane along an axis given by a scaled normal slices alike.
    const double tilted_normal[3] = {0, 0.3, 1};
    const SolidMesh tilted = slice_solid_mesh(m3, Hyperplane::through(3, tilted_normal, 4.5));
    ASSERT_GT(tilted.num_simplices(), 0u);
    int64_t negative = 0;
    for (size_t s = 0; s < tilted.num_simplices(); ++s) negative += simplex_volume(tilted, s) < 0;
    EXPECT_LT(negative, static_cast<int64_t>(tilted.num_simplices()) / 20);
    const double scaled[3] = {0, 0, 2};
    const SolidMesh twice = slice_solid_mesh(m3, Hyperplane::through(3, scaled, 6.5));
    EXPECT_TRUE(std::equal(twice.positions.begin(), twice.positions.end(), at.positions.begin(), at.positions.end()));
    EXPECT_TRUE(std::equal(twice.simplices.begin(), twice.simplices.end(), at.simplices.begin(), at.simplices.end()));
    // The plane with its normal reversed: the same coordinates, the sides swapped, and still
    // every piece positive in them (the frame's sign follows the normal's).
    const double reversed[3] = {0, 0, -1};
    const SolidMesh back = slice_solid_mesh(m3, Hyperplane::through(3, reversed, -3.25));
    ASSERT_EQ(back.num_simplices(), at.num_simplices());
    double area_back = 0, area_at = 0;
    for (size_t s = 0; s < at.num_simplices(); ++s) area_back += simplex_volume(back, s), area_at += simplex_volume(at, s);
    EXPECT_GT(area_at, 0);
    EXPECT_NEAR(area_back, area_at, 1e-9 * area_at);
    EXPECT_THROW(slice_solid_mesh(m3, Hyperplane::axis(4, 0, 1)), std::invalid_argument);
}

// The same bytes whatever thread count the interval volume was built with (the slice itself
// runs on one thread).
TEST(SolidSlice, SameBytes) {
    const GridShape g = shape_of({6, 5, 6, 5});
    const std::vector<float> f = random_values<float>(g, 31);
    const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
    const SolidMesh a = slice_solid_mesh(interval_cpu(field, {-0.3, 0.3}, 1), Hyperplane::axis(4, 3, 1.7), {.lifted_grid = interval_grid(g, 2)});
    const SolidMesh b = slice_solid_mesh(interval_cpu(field, {-0.3, 0.3}, 3), Hyperplane::axis(4, 3, 1.7), {.lifted_grid = interval_grid(g, 2)});
    EXPECT_TRUE(std::equal(a.positions.begin(), a.positions.end(), b.positions.begin(), b.positions.end()));
    EXPECT_TRUE(std::equal(a.simplices.begin(), a.simplices.end(), b.simplices.begin(), b.simplices.end()));
    EXPECT_EQ(a.band, b.band);
}

// The first float at or above level that no sample of v equals.
double level_off_samples(const Volume& v, double level) {
    const auto* x = static_cast<const float*>(v.field().data);
    std::vector<float> values;
    for (int64_t i = 0; i < v.shape.num_vertices(); ++i)
        if (!std::isnan(x[i])) values.push_back(x[i]);
    std::sort(values.begin(), values.end());
    float f = static_cast<float>(level);
    while (std::binary_search(values.begin(), values.end(), f)) f = std::nextafter(f, HUGE_VALF);
    return f;
}

// The ocean temperature (12 months x 19 depths x 90 x 180, land missing) between 10 and 12 °C
// (floats that are no sample of the file), in index time (spacing 1, as extract --at-t
// slices; month hours are too coarse in float to tell a crossing a hair from a month from the
// month): at every month the slice of the 4D interval volume is that month's 3D interval
// volume, and it validates against the month's missing data.
TEST(SolidSlice, OceanTemperatureAtEveryMonth) {
    const std::string p = climate_file("ocean_atlas_subset.nc");
    if (p.empty()) GTEST_SKIP() << "no ocean_atlas_subset.nc (tests/data/fetch.sh fetches it)";
    const Volume v = read_volume(p, {}, "", {.threads = 2, .variable = "TEMP"});
    ASSERT_EQ(v.shape.dim, 4);
    const std::vector<double> levels{level_off_samples(v, 10.0037), level_off_samples(v, 12.0037)};
    ScalarField field = v.field();
    field.shape = slicing_grid(v.shape, {});
    const SolidMesh m = interval_cpu(field, levels);
    ASSERT_GT(m.num_simplices(), 1000000u);
    const GridShape lifted = interval_grid(field.shape, 2), sliced = sliced_grid(field.shape, 3);
    const std::vector<uint8_t> missing = missing_vertices(field);
    const size_t frame = static_cast<size_t>(sliced.num_vertices());
    for (int64_t month = 0; month < field.shape.size[3]; ++month) {
        const SolidMesh at = slice_solid_mesh(m, Hyperplane::axis(4, 3, grid_coordinate(field.shape, 3, month)), {.lifted_grid = lifted});
        const SolidMesh own = interval_cpu(facet_of(field, 3, month), levels);
        EXPECT_GT(own.num_simplices(), 10000u);
        EXPECT_TRUE(same_solid(at, own)) << "month " << month;
        if (month == 0 || month == 6) {  // validation is the slow part: two months
            const std::vector<uint8_t> month_missing(missing.begin() + static_cast<int64_t>(month * frame), missing.begin() + static_cast<int64_t>((month + 1) * frame));
            const SolidMeshReport r = validate_solid_mesh(at, interval_grid(sliced, 2), month_missing);
            EXPECT_TRUE(r.lifted.ok()) << "month " << month << ": " << r.lifted.problem;
        }
    }
}

}  // namespace
}  // namespace isohull::test
