// Slices of isosurfaces by hyperplanes: exact at stored grid layers (Lemma 2: the d-dimensional
// patch restricted to a facet is the facet's own patch), valid oriented manifolds between them
// and for oblique planes, the time layers' slice byte for byte the whole mesh's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include <isohull/cpu/extract.hpp>
#include <isohull/slice/slice.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "slice/slice_support.hpp"
#include "support/fields.hpp"
#include "support/mesh_compare.hpp"
#include "support/ridges.hpp"

namespace isohull {
namespace {

using test::same_mesh;
using test::same_oriented_set;
using test::shape_of;

// An isovalue equal to no value of v, so that no crossing sits on a grid vertex.
template <class T>
double isovalue_off(const std::vector<T>& v, double iso) {
    for (bool hit = true; hit;) {
        hit = std::find(v.begin(), v.end(), static_cast<T>(iso)) != v.end();
        if (hit) iso = std::nextafter(iso, 2.0);
    }
    return iso;
}

// Slicing at grid layer k along axis a gives the facet's own extraction: the same vertices bit
// for bit, naming the facet's grid edges, and the same oriented simplices. The facet's
// extraction takes the pure-hull table: the 3D default table's opposite-corner exception is
// the 3-cube's own, and a 4-cube's hull restricted to its facet is the pure one (Lemma 2).
void expect_facets_exact(const ScalarField& f, double iso, bool pure, const std::string& what) {
    const Mesh m = extract_cpu(f, {.isovalue = iso, .pure_hull = pure});
    ASSERT_GT(m.num_simplices(), 0u) << what;
    const int d = f.shape.dim;
    const auto layers = layer_offsets(m, f.shape);
    for (int a = 0; a < d; ++a)
        for (int64_t k = 0; k < f.shape.size[a]; ++k) {
            const double at = snap_to_grid(f.shape, a, f.shape.coordinate(a, k));
            const Mesh slice = slice_mesh(m, Hyperplane::axis(d, a, at), {.grid = f.shape});
            const Mesh facet = extract_cpu(test::facet_of(f, a, k), {.isovalue = iso, .pure_hull = true});
            EXPECT_TRUE(same_oriented_set(slice, facet)) << what << " axis " << a << " layer " << k;
            if (a == d - 1) {
                EXPECT_TRUE(same_mesh(slice_time(m, f.shape, layers, at), slice)) << what << " layer " << k;
            }
        }
}

TEST(Slice, StoredLayersOfRandom4DFieldsAreTheirFacetsExtractions) {
    for (uint64_t seed = 1; seed <= 6; ++seed) {
        const GridShape s = shape_of({6, 5, 7, 4}, seed % 2 ? test::Placement::skewed : test::Placement::unit);
        const auto v = test::random_values<float>(s, seed);
        const double iso = isovalue_off(v, 0.05 * static_cast<double>(seed) - 0.2);
        const auto f = ScalarField::dense(s, ScalarType::f32, v.data());
        expect_facets_exact(f, iso, false, "seed " + std::to_string(seed));
        expect_facets_exact(f, iso, true, "pure, seed " + std::to_string(seed));
    }
}

// The same in 2D to 5D slices (contours of 3D fields, 4D isosurfaces of 5D ones).
TEST(Slice, StoredLayersAreFacetExtractionsInEveryDimension) {
    for (const GridShape& s : {shape_of({5, 6}), shape_of({7, 6, 5}, test::Placement::skewed), shape_of({4, 3, 4, 3, 4}, test::Placement::skewed)})
        for (uint64_t seed = 1; seed <= 3; ++seed) {
            const auto v = test::random_values<float>(s, seed * 7 + s.dim);
            const double iso = isovalue_off(v, 0.1 * static_cast<double>(seed) - 0.2);
            expect_facets_exact(ScalarField::dense(s, ScalarType::f32, v.data()), iso, false, std::to_string(s.dim) + "D seed " + std::to_string(seed));
        }
}

TEST(Slice, StoredTimesOfA4DSphereAreItsFrames) {
    GridShape s = test::centered_cube(4, 12);
    s.spacing[3] = 0.15;
    s.origin[3] = -0.8;
    const auto v = test::squared_distance<float>(s);
    expect_facets_exact(ScalarField::dense(s, ScalarType::f32, v.data()), isovalue_off(v, 0.503), false, "sphere");
}


// Boundary ridges lie in a boundary facet of the grid by their positions too: every vertex
// there has the facet's float coordinate exactly (interpolated between equal coordinates).
::testing::AssertionResult boundary_on_grid_by_position(const Mesh& m, const GridShape& g) {
    const int n = m.dim;
    for (const auto& r : test::boundary_ridges(m)) {
        bool on = false;
        for (int b = 0; b < n && !on; ++b)
            for (int64_t k : {int64_t(0), g.size[b] - 1}) {
                const auto at = static_cast<float>(grid_coordinate(g, b, k));
                on |= std::all_of(r.begin(), r.end(), [&](uint64_t v) { return m.positions[v * n + b] == at; });
            }
        if (!on) return ::testing::AssertionFailure() << "a boundary ridge at vertex " << r[0] << " lies inside the grid";
    }
    return ::testing::AssertionSuccess();
}

// validate_mesh's checks, every one, and the boundary by position too. A slice vertex on a
// grid vertex (a vertex on the plane, on an edge across it) names one grid edge from there, so
// validate_mesh sees it off the facet across that edge: at a corner of the grid it can report a
// crack where the positions show none (grid_vertices: check the boundary by position alone).
enum class Codes { exact, grid_vertices };
::testing::AssertionResult valid_slice(const Mesh& m, const GridShape& grid, Codes codes = Codes::exact) {
    const MeshReport r = validate_mesh(m, grid);
    if (!(r.simplicial_complex && r.pseudo_manifold && r.vertex_links && r.oriented && (r.boundary_on_grid_boundary || codes == Codes::grid_vertices)))
        return ::testing::AssertionFailure() << "validate_mesh: " << r.problem;
    std::vector<bool> used(m.num_vertices(), false);
    for (uint64_t v : m.simplices) used[v] = true;
    if (std::find(used.begin(), used.end(), false) != used.end()) return ::testing::AssertionFailure() << "a vertex is in no simplex";
    return boundary_on_grid_by_position(m, grid);
}

TEST(Slice, BetweenTimeStepsRandom4DFieldsGiveValidSurfaces) {
    for (uint64_t seed = 1; seed <= 6; ++seed) {
        const GridShape s = shape_of({6, 5, 7, 4}, seed % 2 ? test::Placement::skewed : test::Placement::unit);
        const auto v = test::random_values<float>(s, seed + 100);
        const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = isovalue_off(v, 0.03 * static_cast<double>(seed))});
        const auto layers = layer_offsets(m, s);
        for (double step : {0.25, 0.5, 0.731, 1.001, 2.999}) {
            const double t = s.origin[3] + s.spacing[3] * step;
            const Mesh slice = slice_time(m, s, layers, t);
            const std::string what = "seed " + std::to_string(seed) + " t " + std::to_string(step);
            EXPECT_GT(slice.num_simplices(), 0u) << what;
            EXPECT_TRUE(valid_slice(slice, sliced_grid(s, 3))) << what;
            EXPECT_TRUE(same_mesh(slice, slice_mesh(m, Hyperplane::axis(4, 3, t), {.grid = s}))) << what;
        }
    }
}

// A sphere of radius 1/2 moving along x through [-1, 1]^4: at any time its slice is a closed
// surface (Euler characteristic 2) with the sphere's area, its normals pointing inwards.
TEST(Slice, AMovingSphereBetweenTimeStepsHasTheRightTopologyAndArea) {
    GridShape s = test::centered_cube(4, 26);
    s.size[3] = 11;
    s.spacing[3] = 0.2;
    std::vector<float> v(static_cast<size_t>(s.num_vertices()));
    for (int64_t i = 0; i < s.num_vertices(); ++i) {
        double x[4];
        for (int64_t a = 0, rest = i; a < 4; rest /= s.size[a], ++a) x[a] = s.origin[a] + s.spacing[a] * static_cast<double>(rest % s.size[a]);
        v[i] = static_cast<float>((x[0] - 0.4 * x[3]) * (x[0] - 0.4 * x[3]) + x[1] * x[1] + x[2] * x[2]);
    }
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.25});
    const auto layers = layer_offsets(m, s);
    for (double t : {-0.77, -0.1234, 0.05, 0.61, 0.93}) {
        const Mesh slice = slice_time(m, s, layers, t);
        const GridShape g = sliced_grid(s, 3);
        ASSERT_TRUE(valid_slice(slice, g)) << t;
        EXPECT_EQ(validate_mesh(slice, g).euler_characteristic, 2) << t;
        EXPECT_EQ(validate_mesh(slice, g).boundary_ridges, 0) << t;
        double area = 0;
        for (uint64_t k = 0; k < slice.num_simplices(); ++k) area += test::simplex_volume(slice, k);
        // The 4D hull patches have a few tetrahedra whose normal leans away from the gradient
        // (here 2 of 3,765 at t = -0.77); their pieces do too.
        const test::Inwardness in = test::inwardness(slice, {0.4 * t, 0, 0});
        EXPECT_GT(in.inward_share, 0.99) << t;
        EXPECT_NEAR(in.enclosed, 4 * std::numbers::pi / 3 * 0.125, 0.04 * 4 * std::numbers::pi / 3 * 0.125) << t;  // inscribed: 2.5% less
        EXPECT_NEAR(area, std::numbers::pi, 0.02 * std::numbers::pi) << t;
    }
}

// The sphere x^2 + .. = 0.503 in d dimensions, its mesh, and the checks of its slice by (n, c):
// closed, every check of validate_mesh, each piece's normal towards the sphere's centre (the
// origin, whose frame coordinates are 0), and the Euler characteristic of a (d-2)-sphere.
void expect_sphere_slice(const Mesh& m, const std::vector<double>& n, double c) {
    const int d = m.dim;
    const Hyperplane h = Hyperplane::through(d, n, c);
    const Mesh slice = slice_mesh(m, h);
    std::string what = std::to_string(d) + "D, offset " + std::to_string(c) + ", normal";
    for (double x : n) what += " " + std::to_string(x);
    ASSERT_GT(slice.num_simplices(), 0u) << what;
    GridShape any_grid;  // a closed slice has no boundary to check against a grid
    any_grid.dim = d - 1;
    const MeshReport r = validate_mesh(slice, any_grid);
    EXPECT_TRUE(r.ok()) << what << ": " << r.problem;
    EXPECT_EQ(r.boundary_ridges, 0) << what;
    EXPECT_EQ(r.euler_characteristic, d - 1 == 3 ? 2 : 0) << what;
    // Every piece of some size points to the centre (pieces a float apart from the plane's
    // neighbours can round to nothing), and together they enclose the section's ball.
    for (uint64_t k = 0; k < slice.num_simplices(); ++k) {
        if (test::simplex_volume(slice, k) > 1e-12) {
            ASSERT_GT(test::towards(slice, k, std::vector<double>(d - 1, 0.0)), 0) << what << " piece " << k;
        }
    }
    const double radius2 = 0.503 - c * c / std::inner_product(n.begin(), n.end(), n.begin(), 0.0);
    const double ball = d - 1 == 2 ? std::numbers::pi * radius2 : d - 1 == 3 ? 4 * std::numbers::pi / 3 * radius2 * std::sqrt(radius2) : std::numbers::pi * std::numbers::pi / 2 * radius2 * radius2;
    // The 5D grid has 8 vertices an axis, 2.5 cells a radius: its sections' volume is 25% short.
    EXPECT_NEAR(test::inwardness(slice, std::vector<double>(d - 1, 0.0)).enclosed, ball, (d == 5 ? 0.3 : 0.1) * ball) << what;
    if (d - 1 == 2) {  // closed curves: each vertex in two segments
        std::vector<int> uses(slice.num_vertices(), 0);
        for (uint64_t v : slice.simplices) ++uses[v];
        EXPECT_TRUE(std::all_of(uses.begin(), uses.end(), [](int u) { return u == 2; })) << what;
    }
    // The vertices lie on the sphere's section.
    for (uint64_t v = 0; v < slice.num_vertices(); ++v) {
        double r2 = 0;
        for (int j = 0; j < d - 1; ++j) r2 += slice.positions[v * (d - 1) + j] * slice.positions[v * (d - 1) + j];
        EXPECT_NEAR(std::sqrt(r2), std::sqrt(radius2), 0.08) << what;
    }
}

Mesh sphere_mesh(int d, int64_t n) {
    const GridShape s = test::centered_cube(d, n);
    const auto v = test::squared_distance<float>(s);
    return extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.503});
}

TEST(Slice, ObliquePlanesCutA3DSphereInClosedCurves) {
    const Mesh m = sphere_mesh(3, 21);
    for (const std::vector<double>& n : {std::vector<double>{1, 2, 3}, {0.3, -1, 0.2}, {-1, -1, 1}, {0, 1, 1e-3}, {0, 0, -1}})
        for (double c : {0.0, 0.3, -0.5}) {
            const double len = std::sqrt(std::inner_product(n.begin(), n.end(), n.begin(), 0.0));
            expect_sphere_slice(m, n, c * len);
        }
}

TEST(Slice, ObliquePlanesCutA4DSphereInClosedSurfaces) {
    const Mesh m = sphere_mesh(4, 13);
    for (const std::vector<double>& n : {std::vector<double>{1, 2, 3, 4}, {0.3, -1, 0.2, 0.1}, {-1, -1, 1, 1}, {0, 0, 0, 1}, {0, -2, 0, 0}})
        for (double c : {0.0, 0.25, -0.4}) {
            const double len = std::sqrt(std::inner_product(n.begin(), n.end(), n.begin(), 0.0));
            expect_sphere_slice(m, n, c * len);
        }
}

TEST(Slice, ObliquePlanesCutA5DSphereInClosed3Manifolds) {
    const Mesh m = sphere_mesh(5, 8);
    for (const std::vector<double>& n : {std::vector<double>{1, 2, 3, 4, 5}, {0.3, -1, 0.2, 0.1, -0.7}, {0, 0, 0, 0, 1}})
        for (double c : {0.0, 0.2}) {
            const double len = std::sqrt(std::inner_product(n.begin(), n.end(), n.begin(), 0.0));
            expect_sphere_slice(m, n, c * len);
        }
}


// Every time from before the first step to after the last, stored steps snapped and not,
// halfway and within float rounding of them: the layers' slice is the whole mesh's, bytes.
void expect_layers_match_whole(const Mesh& m, const GridShape& s, const std::string& what) {
    const auto layers = layer_offsets(m, s);
    const int d = s.dim;
    const int64_t n = s.size[d - 1];
    std::vector<double> times;
    for (int64_t k = 0; k < n; ++k) {
        const double g = s.coordinate(d - 1, k), half = k + 1 < n ? 0.5 * (s.coordinate(d - 1, k + 1) - g) : 0.0;
        times.insert(times.end(), {g, snap_to_grid(s, d - 1, g), std::nextafter(g, -1e9), std::nextafter(g, 1e9), g + half});
    }
    const double lo = std::min(s.coordinate(d - 1, 0), s.coordinate(d - 1, n - 1));
    const double hi = std::max(s.coordinate(d - 1, 0), s.coordinate(d - 1, n - 1));
    std::erase_if(times, [&](double t) { return t < lo - 1e-6 || t > hi + 1e-6; });  // past the ends: refused (ErrorsAreOneLine)
    std::vector<Mesh> wholes;
    for (double t : times) {
        wholes.push_back(slice_mesh(m, Hyperplane::axis(d, d - 1, t), {.grid = s}));
        EXPECT_TRUE(same_mesh(slice_time(m, s, layers, t), wholes.back())) << what << " at t = " << t;
    }
    // A TimeSlicer through the same times forwards (each run's index built, then read) and
    // backwards into one output mesh (runs coming back to the index kept, or to the one before).
    TimeSlicer slicer(m, s, layers);
    for (size_t i = 0; i < times.size(); ++i) EXPECT_TRUE(same_mesh(slicer.slice(times[i]), wholes[i])) << what << " at t = " << times[i] << ", indexed";
    Mesh out;
    for (size_t i = times.size(); i-- > 0;) {
        slicer.slice(times[i], out);
        EXPECT_TRUE(same_mesh(out, wholes[i])) << what << " at t = " << times[i] << ", indexed, backwards";
    }
}

TEST(Slice, TheLayersSliceIsTheWholeMeshsSlice) {
    for (uint64_t seed = 1; seed <= 4; ++seed) {
        const GridShape s = shape_of({6, 5, 7, 5}, seed % 2 ? test::Placement::skewed : test::Placement::unit);
        const auto v = test::random_values<float>(s, seed + 200);
        expect_layers_match_whole(extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = isovalue_off(v, 0.02)}), s,
                                  "seed " + std::to_string(seed));
    }
    // A sphere that exists only in the first half of the time steps, and one with time running
    // backwards (negative spacing).
    GridShape s = test::centered_cube(4, 11);
    const auto early = test::squared_distance<float>(s, {0, 0, 0, -0.6});
    expect_layers_match_whole(extract_cpu(ScalarField::dense(s, ScalarType::f32, early.data()), {.isovalue = 0.203}), s, "early sphere");
    s.origin[3] = 1;
    s.spacing[3] = -0.2;
    const auto back = test::squared_distance<float>(s, {0, 0, 0, 0.6});
    expect_layers_match_whole(extract_cpu(ScalarField::dense(s, ScalarType::f32, back.data()), {.isovalue = 0.203}), s, "backwards");
}

// The layers' slice (and TimeSlicer's) is the whole mesh's in 2D, 3D, 5D and 6D too.
TEST(Slice, TheLayersSliceIsTheWholeMeshsSliceInEveryDimension) {
    for (const GridShape& s : {shape_of({5, 6}), shape_of({7, 6, 5}, test::Placement::skewed), shape_of({4, 3, 4, 3, 4}, test::Placement::skewed),
                               shape_of({3, 3, 3, 3, 3, 4})}) {
        const auto v = test::random_values<float>(s, 40 + s.dim);
        expect_layers_match_whole(extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = isovalue_off(v, 0.0)}), s,
                                  std::to_string(s.dim) + "D");
    }
}

// The mesh with vertex v at id v * spread (the ids between unused), so that no run of simplices
// has a dense range of vertex ids: the slicer's other path (no per-vertex tables, the crossings
// in open addressing, grid edges decoded per crossing). Multiplying keeps each simplex's sorted
// order, and with it the slice's.
Mesh with_sparse_ids(const Mesh& m, uint64_t spread) {
    const int d = m.dim;
    const uint64_t n = m.num_vertices();
    Mesh out;
    out.dim = d;
    out.positions.assign(n * spread * d, 0.0f);
    out.edge_of_vertex.assign(n * spread, 0);
    for (uint64_t v = 0; v < n; ++v) {
        std::copy_n(m.positions.begin() + v * d, d, out.positions.begin() + v * spread * d);
        out.edge_of_vertex[v * spread] = m.edge_of_vertex[v];
    }
    out.simplices.resize(m.simplices.size());
    std::transform(m.simplices.begin(), m.simplices.end(), out.simplices.begin(), [&](uint64_t v) { return v * spread; });
    return out;
}

// The fewest ids between the least and the greatest vertex of a time layer's simplices.
uint64_t narrowest_layer(const Mesh& m, const std::vector<uint64_t>& layers) {
    uint64_t narrowest = UINT64_MAX;
    for (size_t k = 0; k + 1 < layers.size(); ++k) {
        if (layers[k] == layers[k + 1]) continue;
        const auto [lo, hi] = std::minmax_element(m.simplices.begin() + layers[k] * m.dim, m.simplices.begin() + layers[k + 1] * m.dim);
        narrowest = std::min(narrowest, *hi - *lo);
    }
    return narrowest;
}

// Between steps and at them, by the layers and along every axis: the same slice, bytes, whether
// the mesh's vertex ids are dense (a layer of an extracted mesh) or not.
TEST(Slice, SparseVertexIdsGiveTheDenseIdsSlice) {
    const GridShape s = shape_of({6, 5, 7, 5}, test::Placement::skewed);
    const auto v = test::random_values<float>(s, 7);
    const Mesh dense = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = isovalue_off(v, 0.02)});
    const auto layers = layer_offsets(dense, s);
    // Wider than the dense range allows (EdgeMap::prepare: 8 ids a simplex and 2^16) in every run.
    const Mesh sparse = with_sparse_ids(dense, (8 * dense.num_simplices() + (uint64_t(1) << 16)) / narrowest_layer(dense, layers) + 1);
    ASSERT_EQ(layer_offsets(sparse, s), layers);
    for (int a = 0; a < 4; ++a)
        for (int64_t k = 0; k + 1 < s.size[a]; ++k) {
            const double g = s.coordinate(a, k), next = s.coordinate(a, k + 1);
            for (double at : {snap_to_grid(s, a, g), 0.5 * (g + next)}) {
                const std::string what = "axis " + std::to_string(a) + " at " + std::to_string(at);
                const Hyperplane h = Hyperplane::axis(4, a, at);
                EXPECT_TRUE(same_mesh(slice_mesh(sparse, h, {.grid = s}), slice_mesh(dense, h, {.grid = s}))) << what;
                if (a == 3) {
                    EXPECT_TRUE(same_mesh(slice_time(sparse, s, layers, at), slice_time(dense, s, layers, at))) << what;
                    EXPECT_TRUE(same_mesh(TimeSlicer(sparse, s, layers).slice(at), slice_time(dense, s, layers, at))) << what << ", indexed";
                }
            }
        }
}

// A mesh vertex in no simplex, on the plane t = t_k but on a time edge: the facet rule reads
// the simplices' vertices only, so the slice is the one without that vertex (both backends
// decide by the simplices; the CPU's dense range holds the stray vertex too).
TEST(Slice, AVertexOfNoSimplexOnThePlaneChangesNothing) {
    const GridShape s = shape_of({6, 5, 7, 5});
    const auto v = test::random_values<float>(s, 12);
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = isovalue_off(v, 0.04)});
    const auto layers = layer_offsets(m, s);
    const int64_t k = 2;
    const double t = snap_to_grid(s, 3, s.coordinate(3, k));
    // Inserted in the middle of layer k's vertex ids, every id above it moved up by one.
    uint64_t lo = UINT64_MAX, hi = 0;
    for (uint64_t i = layers[k] * 4; i < layers[k + 1] * 4; ++i) lo = std::min(lo, m.simplices[i]), hi = std::max(hi, m.simplices[i]);
    const uint64_t at = (lo + hi) / 2;
    Mesh stray = m;
    for (uint64_t& id : stray.simplices) id += id >= at;
    const float x[4] = {0.1f, 0.2f, 0.3f, static_cast<float>(t)};
    stray.positions.insert(stray.positions.begin() + static_cast<int64_t>(at * 4), x, x + 4);
    const uint64_t time_edge = static_cast<uint64_t>(k * (s.num_vertices() / s.size[3])) * 4 + 3;
    stray.edge_of_vertex.insert(stray.edge_of_vertex.begin() + static_cast<int64_t>(at), time_edge);
    const Mesh want = slice_time(m, s, layers, t);
    ASSERT_GT(want.num_simplices(), 0u);
    EXPECT_TRUE(same_mesh(slice_time(stray, s, layers, t), want));
    EXPECT_TRUE(same_mesh(slice_mesh(stray, Hyperplane::axis(4, 3, t), {.grid = s}), want));
}

// Rectilinear axes (uneven time steps, a decreasing spatial axis that mirrors the grid): the
// layers are found by the coordinates, and the facets are still the frames' extractions.
TEST(Slice, StoredLayersOfRectilinearGridsAreTheirFacetsExtractions) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
        GridShape s = shape_of({6, 5, 7, 5}, test::Placement::skewed);
        s.coordinates[3] = {0, 0.5, 2, 2.25, 7};
        if (seed != 2) s.coordinates[1] = {4, 3, 1.5, 1, -2};
        const auto v = test::random_values<float>(s, seed + 40);
        const double iso = isovalue_off(v, 0.05 * static_cast<double>(seed));
        const auto f = ScalarField::dense(s, ScalarType::f32, v.data());
        expect_facets_exact(f, iso, false, "rectilinear seed " + std::to_string(seed));
        const Mesh m = extract_cpu(f, {.isovalue = iso});
        expect_layers_match_whole(m, s, "rectilinear seed " + std::to_string(seed));
        for (double t : {0.3, 1.1, 2.1, 5.0})
            EXPECT_TRUE(valid_slice(slice_time(m, s, layer_offsets(m, s), t), sliced_grid(s, 3))) << "t = " << t;
    }
}

// The top of a surface: no vertex above the plane through its highest vertex, which counts as
// above. The sphere's pole is a single vertex, so its slice is empty there, and just below it
// a small closed surface.
TEST(Slice, AtTheTopExtentVerticesOnThePlaneCountAsAbove) {
    const test::TopExtent e = test::top_extent_sphere();
    const GridShape& s = e.shape;
    const Mesh& m = e.mesh;
    const float top = e.top;
    const auto layers = layer_offsets(m, s);
    const Mesh at_top = slice_time(m, s, layers, top);
    EXPECT_TRUE(same_mesh(at_top, slice_mesh(m, Hyperplane::axis(4, 3, top), {.grid = s})));
    TimeSlicer slicer(m, s, layers);
    EXPECT_TRUE(same_mesh(slicer.slice(top - 0.05), slice_time(m, s, layers, top - 0.05)));
    EXPECT_TRUE(same_mesh(slicer.slice(top), at_top));
    EXPECT_EQ(at_top.num_simplices(), 0u);
    const Mesh below = slice_time(m, s, layers, top - 0.05);
    EXPECT_GT(below.num_simplices(), 0u);
    EXPECT_EQ(validate_mesh(below, sliced_grid(s, 3)).euler_characteristic, 2);
}

// Binary data at isovalue 1/2 puts every crossing at an edge's middle: slices at half steps go
// through all the vertices on time edges, and through the mesh's faces between them, which
// can fold along the plane. The slice stays a valid surface, the layers' the whole mesh's.
TEST(Slice, BinaryDataSlicedThroughItsVerticesStaysValid) {
    for (uint64_t seed = 1; seed <= 6; ++seed) {
        const GridShape s = shape_of({7, 6, 5, 5});
        std::vector<float> v = test::random_values<float>(s, seed + 300, 0, 1);
        for (float& x : v) x = x < 0.5f ? 0.0f : 1.0f;
        const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.5});
        const auto layers = layer_offsets(m, s);
        for (double t : {0.5, 1.5, 2.5, 3.5, 1.0, 4.0}) {
            const Mesh slice = slice_time(m, s, layers, t);
            const std::string what = "seed " + std::to_string(seed) + " t " + std::to_string(t);
            EXPECT_TRUE(valid_slice(slice, sliced_grid(s, 3), Codes::grid_vertices)) << what;
            EXPECT_TRUE(same_mesh(slice, slice_mesh(m, Hyperplane::axis(4, 3, t), {.grid = s}))) << what;
        }
        expect_layers_match_whole(m, s, "binary seed " + std::to_string(seed));
    }
}

// The plane (n, c) is the plane (-n, -c): with no vertex on it, the same pieces with the same
// orientation and positions, bit for bit (crossings are interpolated from the endpoint of lower
// id, whichever side is below); only their order differs.
TEST(Slice, TheNegatedPlaneGivesTheSamePieces) {
    const GridShape s = shape_of({6, 5, 7, 5}, test::Placement::skewed);
    const auto v = test::random_values<float>(s, 9);
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = isovalue_off(v, 0.1)});
    for (const std::vector<double>& n : {std::vector<double>{0, 0, 0, 1}, {0, 2, 0, 0}, {1, -2, 0.5, 3}, {0.1, 0.2, -0.3, 0}}) {
        std::vector<double> minus(n);
        for (double& x : minus) x = -x;
        const Mesh a = slice_mesh(m, Hyperplane::through(4, n, 0.4321), {.grid = s});
        const Mesh b = slice_mesh(m, Hyperplane::through(4, minus, -0.4321), {.grid = s});
        EXPECT_GT(a.num_simplices(), 0u);
        EXPECT_TRUE(same_oriented_set(b, a)) << n[0] << " " << n[1] << " " << n[2] << " " << n[3];
        EXPECT_TRUE(validate_mesh(a, shape_of({2, 2, 2})).oriented);
    }
}

// A circle cut by lines: two points. A line through its highest vertex touches it there: the
// plane is taken just below, whose two crossings meet at the vertex, two points at its position
// (two sheets through it, which are not welded).
TEST(Slice, ContoursSlicedByLinesArePoints) {
    const GridShape s = test::centered_cube(2, 21);
    const auto v = test::squared_distance<float>(s);
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.503});
    for (const Hyperplane& h : {Hyperplane::axis(2, 0, 0.1), Hyperplane::axis(2, 1, snap_to_grid(s, 1, 0.3)), Hyperplane::through(2, std::vector<double>{1, 1}, 0.2)}) {
        const Mesh slice = slice_mesh(m, h, {.grid = s});
        ASSERT_EQ(slice.dim, 1);
        EXPECT_EQ(slice.num_simplices(), 2u);
        EXPECT_EQ(slice.num_vertices(), 2u);
    }
    float top = -2;
    for (uint64_t i = 0; i < m.num_vertices(); ++i) top = std::max(top, m.positions[i * 2 + 1]);
    const Mesh touch = slice_mesh(m, Hyperplane::axis(2, 1, top));
    ASSERT_EQ(touch.num_simplices(), 2u);
    ASSERT_EQ(touch.num_vertices(), 2u);
    EXPECT_EQ(touch.positions[0], touch.positions[1]);
    EXPECT_EQ(slice_mesh(m, Hyperplane::axis(2, 1, top - 1e-3)).num_simplices(), 2u);
}

TEST(Slice, TheFrameIsOrthonormalAndKeepsAxisCoordinates) {
    const auto axis = slice_frame(Hyperplane::axis(5, 2, 0.5));
    const std::array<int, 4> kept = {0, 1, 3, 4};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 5; ++j) EXPECT_EQ(axis[i][j], j == kept[i] ? 1.0 : 0.0);
    const std::vector<double> n = {0.3, -2, 0.5, 1};
    const auto f = slice_frame(Hyperplane::through(4, n, 1));
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(std::inner_product(n.begin(), n.end(), f[i].begin(), 0.0), 0, 1e-15);
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(std::inner_product(f[i].begin(), f[i].begin() + 4, f[j].begin(), 0.0), i == j ? 1 : 0, 1e-15);
    }
    // Gram-Schmidt of e_0, e_2, e_3 (e_1 is the axis most aligned with the normal): f_0 leans on e_0.
    EXPECT_GT(f[0][0], 0.9);
    EXPECT_EQ(Hyperplane::through(3, std::vector<double>{0, 0, -2}, 1).aligned_axis(), 2);
    EXPECT_EQ(Hyperplane::through(3, std::vector<double>{0, 1, -2}, 1).aligned_axis(), -1);
}

TEST(Slice, LayerOffsetsFollowTheCellLayers) {
    const GridShape s = shape_of({5, 6, 4, 6}, test::Placement::skewed);
    const auto v = test::random_values<float>(s, 4);
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.0});
    const auto off = layer_offsets(m, s);
    ASSERT_EQ(off.size(), 7u);
    EXPECT_EQ(off.front(), 0u);
    EXPECT_EQ(off.back(), m.num_simplices());
    EXPECT_EQ(off[5], off[6]);  // no cells start at the last time step
    const uint64_t frame = 5 * 6 * 4;
    for (uint64_t k = 0; k + 1 < off.size(); ++k)
        for (uint64_t t = off[k]; t < off[k + 1]; ++t) {
            uint64_t layer = UINT64_MAX;
            for (int j = 0; j < 4; ++j) layer = std::min(layer, m.edge_of_vertex[m.simplices[t * 4 + j]] / 4 / frame);
            ASSERT_EQ(layer, k) << t;
        }
    Mesh reversed = m;
    const uint64_t n = m.num_simplices();
    for (uint64_t t = 0; t < n; ++t)
        for (int j = 0; j < 4; ++j) reversed.simplices[t * 4 + j] = m.simplices[(n - 1 - t) * 4 + j];
    EXPECT_THROW(layer_offsets(reversed, s), std::invalid_argument);
    EXPECT_THROW(layer_offsets(m, shape_of({5, 6, 4})), std::invalid_argument);
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(Slice, BadPlanesAndTimesAreRefused) {
    const GridShape s = shape_of({4, 4, 4, 3});
    const auto v = test::random_values<float>(s, 1);
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.0});
    const auto layers = layer_offsets(m, s);
    EXPECT_NE(error_of([&] { Hyperplane::through(4, std::vector<double>{0, 0, 0, 0}, 1); }).find("normal is zero"), std::string::npos);
    EXPECT_NE(error_of([&] { Hyperplane::through(4, std::vector<double>{1, 0, 0}, 1); }).find("3 components"), std::string::npos);
    EXPECT_NE(error_of([&] { Hyperplane::axis(4, 4, 1); }).find("axis 4 out of range"), std::string::npos);
    EXPECT_NE(error_of([&] { Hyperplane::through(2, std::vector<double>{NAN, 1}, 1); }).find("not finite"), std::string::npos);
    EXPECT_NE(error_of([&] { slice_mesh(m, Hyperplane{}); }).find("dimension 0"), std::string::npos);
    EXPECT_NE(error_of([&] { slice_mesh(m, Hyperplane::axis(3, 0, 1)); }).find("3D hyperplane"), std::string::npos);
    EXPECT_NE(error_of([&] { slice_time(m, s, layers, 2.001); }).find("outside the data"), std::string::npos);
    EXPECT_NE(error_of([&] { slice_time(m, s, layers, -0.1); }).find("outside the data"), std::string::npos);
    EXPECT_NE(error_of([&] { slice_time(m, s, std::vector<uint64_t>(3, 0), 1); }).find("layer offsets"), std::string::npos);
    Mesh points;
    points.dim = 1;
    EXPECT_NE(error_of([&] { slice_mesh(points, Hyperplane::axis(1, 0, 0)); }).find("dimension 2 or more"), std::string::npos);
    EXPECT_NO_THROW(slice_time(m, s, layers, 2.0));
    EXPECT_NO_THROW(slice_time(m, s, layers, 0.0));
}

}  // namespace
}  // namespace isohull
