// Interval volumes (host/interval): the paper's example, Lemma 2 on the first and last levels,
// the volume of a spherical band, bands of several levels against two-level volumes, the
// validation of full-dimensional meshes, missing data, and the Vulkan backend's bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/interval/interval_volume.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "slice/slice_support.hpp"
#include "support/fields.hpp"

namespace isohull::test {
namespace {

// The unit cube [0, 1]^dim with n vertices per axis (spacing 1 / (n - 1)).
GridShape unit_cube(int dim, int64_t n) {
    GridShape s;
    s.dim = dim;
    for (int a = 0; a < dim; ++a) {
        s.size[a] = n;
        s.spacing[a] = 1.0 / static_cast<double>(n - 1);
    }
    return s;
}

// (x - .5)^2 + ... in float: the paper's §5.2 field.
std::vector<float> paper_field(const GridShape& s) { return squared_distance<float>(s, std::vector<double>(static_cast<size_t>(s.dim), 0.5)); }

SolidMesh interval_cpu(const ScalarField& f, const std::vector<double>& levels) {
    Extractor cpu({.backend = Backend::cpu, .cpu = {.threads = 2}});
    return interval_volume(cpu, f, levels, {.threads = 2});
}

// The simplices of band k alone, over the vertices they use (positions kept).
SolidMesh band_of(const SolidMesh& m, int32_t k) {
    SolidMesh b;
    b.dim = m.dim;
    const size_t c = static_cast<size_t>(m.dim + 1);
    std::vector<uint64_t> index(m.num_vertices(), UINT64_MAX);
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        if (m.band[s] != k) continue;
        for (size_t j = 0; j < c; ++j) {
            uint64_t& i = index[m.simplices[s * c + j]];
            if (i == UINT64_MAX) {
                i = b.num_vertices();
                const float* p = m.positions.data() + m.simplices[s * c + j] * m.dim;
                b.positions.insert(b.positions.end(), p, p + m.dim);
            }
            b.simplices.push_back(i);
        }
        b.band.push_back(0);
    }
    return b;
}

// A full-dimensional mesh up to vertex and simplex order: simplices by their corners' bits,
// sorted, with the parity of the sort.
std::multiset<std::pair<std::vector<PointBits>, int>> solid_set(const SolidMesh& m) {
    std::multiset<std::pair<std::vector<PointBits>, int>> set;
    const size_t c = static_cast<size_t>(m.dim + 1);
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        std::vector<PointBits> corners;
        for (size_t j = 0; j < c; ++j) {
            PointBits p(static_cast<size_t>(m.dim));
            std::memcpy(p.data(), &m.positions[m.simplices[s * c + j] * m.dim], p.size() * sizeof(float));
            corners.push_back(p);
        }
        int parity = 0;
        for (size_t a = 1; a < corners.size(); ++a)
            for (size_t b = a; b > 0 && corners[b - 1] > corners[b]; --b) std::swap(corners[b - 1], corners[b]), parity ^= 1;
        set.emplace(corners, parity);
    }
    return set;
}

// The boundary ridges of m whose vertices all lie on spatial edges of lifted layer `layer`, as
// a surface mesh of f's grid (edge_of_vertex of f's grid), each oriented as the boundary of its
// simplex: the facet opposite vertex j with sign (-1)^j.
Mesh boundary_on_layer(const SolidMesh& m, const GridShape& grid, int64_t layer) {
    const int d = m.dim;
    const size_t c = static_cast<size_t>(d + 1);
    const auto frame = static_cast<uint64_t>(grid.num_vertices());
    std::map<std::vector<uint64_t>, std::vector<std::vector<uint64_t>>> ridges;  // sorted ids -> oriented faces
    for (size_t s = 0; s < m.num_simplices(); ++s)
        for (size_t j = 0; j < c; ++j) {
            std::vector<uint64_t> face;
            for (size_t i = 0; i < c; ++i)
                if (i != j) face.push_back(m.simplices[s * c + i]);
            if (j % 2 == 1) std::swap(face[0], face[1]);
            auto key = face;
            std::sort(key.begin(), key.end());
            ridges[key].push_back(face);
        }
    Mesh out;
    out.dim = d;
    std::map<uint64_t, uint64_t> index;
    for (const auto& [key, faces] : ridges) {
        if (faces.size() != 1) continue;
        bool on_layer = true;
        for (uint64_t v : key) {
            const uint64_t e = m.edge_of_vertex[v];
            on_layer &= e % c != static_cast<uint64_t>(d) && e / c / frame == static_cast<uint64_t>(layer);
        }
        if (!on_layer) continue;
        for (uint64_t v : faces[0]) {
            auto [it, fresh] = index.emplace(v, out.num_vertices());
            if (fresh) {
                out.positions.insert(out.positions.end(), m.positions.begin() + static_cast<int64_t>(v * d), m.positions.begin() + static_cast<int64_t>(v * d + d));
                const uint64_t e = m.edge_of_vertex[v];
                out.edge_of_vertex.push_back(e / c % frame * static_cast<uint64_t>(d) + e % c);
            }
            out.simplices.push_back(it->second);
        }
    }
    return out;
}

void flip(Mesh& m) {
    for (size_t s = 0; s < m.num_simplices(); ++s) std::swap(m.simplices[s * m.dim], m.simplices[s * m.dim + 1]);
}

// The paper's §5.2 example: 14^3 points over [0, 1]^3, levels .35 and .37.
TEST(IntervalVolume, PaperExample) {
    const GridShape g = unit_cube(3, 14);
    const std::vector<float> f = paper_field(g);
    const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
    const std::vector<double> levels{0.35, 0.37};
    Extractor cpu({.backend = Backend::cpu});
    // The paper's counts: the lifted hull around the vertices below the levels.
    const SolidMesh paper = interval_volume(cpu, field, levels, {.hull_below = true});
    EXPECT_EQ(paper.num_simplices(), 4204u);
    EXPECT_EQ(paper.num_vertices(), 1496u);
    // The extractor's own side: the same vertices, another triangulation.
    const SolidMesh m = interval_volume(cpu, field, levels);
    EXPECT_EQ(m.num_simplices(), 4184u);
    EXPECT_EQ(m.num_vertices(), 1496u);
    for (const SolidMesh* mesh : {&paper, &m}) {
        const SolidMeshReport r = validate_solid_mesh(*mesh, interval_grid(g, 2));
        EXPECT_TRUE(r.ok()) << r.problem;
        EXPECT_EQ(r.zero_volume, 0);
        EXPECT_GT(r.other_boundary_ridges, 0);  // the shell is cut by the cube
    }
    // The same with the pure-hull table: no lifted cube has the exception.
    const SolidMesh pure = interval_volume(cpu, field, levels, {.pure_hull = true});
    EXPECT_EQ(pure.simplices, m.simplices);
}

// Lemma 2: the boundary on the first layer is f's isosurface at the first level, on the last
// layer the one at the last level: the same vertices bit for bit, the same grid edges, the
// same triangles as oriented sets (the first with the boundary's orientation in odd
// dimensions, the last reversed; in even dimensions the other way round).
// With the hull below, the facets' isosurfaces are those of -f at -l (the same positions).
void expect_lemma2(const GridShape& g, const std::vector<float>& f, const std::vector<double>& levels) {
    const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
    std::vector<float> negated(f.size());
    for (size_t i = 0; i < f.size(); ++i) negated[i] = -f[i];
    const ScalarField negative = ScalarField::dense(g, ScalarType::f32, negated.data());
    const int d = g.dim;
    Extractor cpu({.backend = Backend::cpu});
    for (const bool below : {false, true}) {
        const SolidMesh m = interval_volume(cpu, field, levels, {.hull_below = below});
        for (int end = 0; end < 2; ++end) {
            const double level = end ? levels.back() : levels.front();
            Mesh boundary = boundary_on_layer(m, g, end ? static_cast<int64_t>(levels.size()) - 1 : 0);
            // The boundary's outward normal is towards lower f on the first level's surface and
            // towards higher f on the last's; the boundary of a positive d-simplex has
            // det[frame, outward] of sign (-1)^(d-1); -f's normals point the other way.
            if (((d % 2 == 0) != (end == 1)) != below) flip(boundary);
            const Mesh want = below ? extract_cpu(negative, {.isovalue = -level, .pure_hull = true}) : extract_cpu(field, {.isovalue = level, .pure_hull = true});
            ASSERT_GT(want.num_simplices(), 0u);
            EXPECT_TRUE(same_oriented_set(boundary, want)) << d << "D, level " << level << (below ? ", hull below" : "");
        }
    }
}

TEST(IntervalVolume, BoundaryIsTheIsosurfacesAtTheEndLevels) {
    const GridShape g3 = unit_cube(3, 20);
    expect_lemma2(g3, paper_field(g3), {0.35, 0.37});
    expect_lemma2(g3, paper_field(g3), {0.05, 0.09, 0.2});
    const GridShape g2 = shape_of({23, 19}, Placement::skewed);
    const std::vector<float> r2 = random_values<float>(g2, 7);
    expect_lemma2(g2, r2, {-0.3, 0.1, 0.4});
    const GridShape g4 = unit_cube(4, 7);
    expect_lemma2(g4, paper_field(g4), {0.2, 0.45});
}

// The band .05 <= |x - c|^2 <= .07 lies inside the unit cube: its volume converges to
// 4 pi / 3 (r_b^3 - r_a^3).
// The volume a closed surface encloses, by the divergence theorem: the extractor's normals point
// towards lower values, into a ball of the squared distance, hence the sign.
double enclosed(const Mesh& surface) {
    double v = 0;
    for (size_t s = 0; s < surface.num_simplices(); ++s) {
        const float* p[3];
        for (int j = 0; j < 3; ++j) p[j] = &surface.positions[surface.simplices[s * 3 + j] * 3];
        v += double(p[0][0]) * (double(p[1][1]) * p[2][2] - double(p[1][2]) * p[2][1]) - double(p[0][1]) * (double(p[1][0]) * p[2][2] - double(p[1][2]) * p[2][0]) +
             double(p[0][2]) * (double(p[1][0]) * p[2][1] - double(p[1][1]) * p[2][0]);
    }
    return -v / 6;
}

// The band's volume error against the analytic one; the simplices' volumes add up to the
// volume between the two piecewise-linear spheres exactly (up to rounding).
double band_volume_error(int64_t n) {
    const GridShape g = unit_cube(3, n);
    const std::vector<float> f = paper_field(g);
    const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
    const SolidMesh m = interval_cpu(field, {0.05, 0.07});
    const SolidMeshReport r = validate_solid_mesh(m, interval_grid(g, 2));
    EXPECT_TRUE(r.ok()) << r.problem;
    EXPECT_EQ(r.other_boundary_ridges, 0);
    const double pl = enclosed(extract_cpu(field, {.isovalue = 0.07})) - enclosed(extract_cpu(field, {.isovalue = 0.05}));
    EXPECT_NEAR(r.volume, pl, 1e-9 * pl) << n << "^3";
    const double exact = 4 * std::numbers::pi / 3 * (std::pow(0.07, 1.5) - std::pow(0.05, 1.5));
    return std::abs(r.volume - exact) / exact;
}

TEST(IntervalVolume, VolumeOfASphericalBandConverges) {
    const double e32 = band_volume_error(32), e64 = band_volume_error(64);
    EXPECT_LT(e32, 0.03);
    EXPECT_LT(e64, e32 / 2);  // second order in the spacing, roughly
}

// Several levels: one conforming mesh (validated as a whole), each band the two-level interval
// volume of its levels, simplex for simplex.
TEST(IntervalVolume, BandsConformAndEqualTwoLevelVolumes) {
    const GridShape g = unit_cube(3, 24);
    const std::vector<float> f = paper_field(g);
    const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
    const std::vector<double> levels{0.03, 0.05, 0.07, 0.12, 0.3};
    const SolidMesh m = interval_cpu(field, levels);
    const SolidMeshReport r = validate_solid_mesh(m, interval_grid(g, static_cast<int64_t>(levels.size())));
    EXPECT_TRUE(r.ok()) << r.problem;
    double sum = 0;
    for (int32_t k = 0; k + 1 < static_cast<int32_t>(levels.size()); ++k) {
        const SolidMesh two = interval_cpu(field, {levels[k], levels[k + 1]});
        const SolidMesh band = band_of(m, k);
        ASSERT_GT(two.num_simplices(), 0u);
        EXPECT_TRUE(solid_set(band) == solid_set(two)) << "band " << k << ": " << band.num_simplices() << " simplices, " << two.num_simplices() << " alone";
        sum += validate_solid_mesh(two, interval_grid(g, 2)).volume;
    }
    EXPECT_NEAR(sum, r.volume, 1e-12 * r.volume);
}

// The projected volume of simplex s with every vertex at its edge's midpoint, where the
// tables' patches are made, relative to a cell's.
double midpoint_volume(const SolidMesh& m, const GridShape& g, size_t s) {
    SolidMesh mid;
    mid.dim = m.dim;
    const auto c = static_cast<size_t>(m.dim + 1);
    for (size_t j = 0; j < c; ++j) {
        const uint64_t e = m.edge_of_vertex[m.simplices[s * c + j]];
        uint64_t x = e / c % static_cast<uint64_t>(g.num_vertices());
        for (int a = 0; a < m.dim; ++a) {
            const double i = static_cast<double>(x % static_cast<uint64_t>(g.size[a])) + (e % c == static_cast<uint64_t>(a) ? 0.5 : 0.0);
            mid.positions.push_back(static_cast<float>(g.origin[a] + g.spacing[a] * i));
            x /= static_cast<uint64_t>(g.size[a]);
        }
        mid.simplices.push_back(j);
    }
    double cell = 1;
    for (int a = 0; a < m.dim; ++a) cell *= std::abs(g.spacing[a]);
    return simplex_volume(mid, 0) / cell;
}

// Random fields in 1D to 4D (skewed and mirrored grids among them): one conforming complex,
// every simplex of non-negative volume at the midpoints (the orientation rule), positive in
// 1D and 2D; in 3D and 4D interpolation folds a few slivers over (see interval_volume.hpp).
TEST(IntervalVolume, RandomFieldsInEveryDimension) {
    struct Case {
        GridShape g;
        std::vector<double> levels;
        bool folds;
    };
    GridShape mirrored = unit_cube(3, 13);
    mirrored.spacing[1] = -mirrored.spacing[1];
    const std::vector<Case> cases{{shape_of({40}), {-0.5, 0.2}, false},
                                  {shape_of({30, 27}, Placement::skewed), {-0.4, -0.1, 0.3}, false},
                                  {unit_cube(3, 13), {-0.2, 0.1}, true},
                                  {mirrored, {-0.2, 0.1}, true},
                                  {shape_of({6, 5, 6, 5}), {-0.3, 0.3}, true}};
    for (const Case& c : cases) {
        const std::vector<float> f = random_values<float>(c.g, 11);
        const SolidMesh m = interval_cpu(ScalarField::dense(c.g, ScalarType::f32, f.data()), c.levels);
        const SolidMeshReport r = validate_solid_mesh(m, interval_grid(c.g, static_cast<int64_t>(c.levels.size())));
        const int d = c.g.dim;
        EXPECT_GT(m.num_simplices(), 0u) << d << "D";
        EXPECT_TRUE(r.lifted.ok()) << d << "D: " << r.lifted.problem;
        EXPECT_GT(r.first_layer_ridges, 0);
        EXPECT_GT(r.last_layer_ridges, 0);
        int64_t negative_at_midpoints = 0;
        for (size_t s = 0; s < m.num_simplices(); ++s) negative_at_midpoints += midpoint_volume(m, c.g, s) < -1e-6;
        EXPECT_EQ(negative_at_midpoints, 0) << d << "D";
        if (c.folds) {
            EXPECT_GT(r.negative_volume, 0) << d << "D";  // the finding: should this change, update interval_volume.hpp
            EXPECT_LT(r.negative_volume, static_cast<int64_t>(m.num_simplices()) / 20) << d << "D";
        } else {
            EXPECT_TRUE(r.ok()) << d << "D: " << r.problem;
            EXPECT_EQ(r.zero_volume, 0) << d << "D";
        }
        std::printf("%dD: %zu simplices, %lld of negative volume\n", d, m.num_simplices(), static_cast<long long>(r.negative_volume));
    }
}

// The validation fails where it should: a simplex turned inside out, a simplex twice.
TEST(IntervalVolume, ValidationCatchesDefects) {
    const GridShape g = unit_cube(3, 14);
    const std::vector<float> f = paper_field(g);
    const SolidMesh m = interval_cpu(ScalarField::dense(g, ScalarType::f32, f.data()), {0.35, 0.37});
    SolidMesh flipped = m;
    std::swap(flipped.simplices[40], flipped.simplices[41]);
    const SolidMeshReport r = validate_solid_mesh(flipped, interval_grid(g, 2));
    EXPECT_FALSE(r.ok());
    EXPECT_FALSE(r.lifted.oriented);
    EXPECT_EQ(r.negative_volume, 1);
    SolidMesh twice = m;
    twice.simplices.insert(twice.simplices.end(), m.simplices.begin(), m.simplices.begin() + 4);
    twice.band.push_back(0);
    EXPECT_FALSE(validate_solid_mesh(twice, interval_grid(g, 2)).lifted.simplicial_complex);
}

// Vertex links up to d = 4 (the lifted 5D mesh): two far vertices of the first level's
// boundary merged into one pinch the 4D interval volume there; every other combinatorial check
// still passes, so the links alone must catch it (in 3D as well).
TEST(IntervalVolume, ValidationCatchesAPinchedVertex) {
    for (int d : {3, 4}) {
        const GridShape g = unit_cube(d, d == 3 ? 12 : 9);
        const std::vector<float> f = paper_field(g);
        SolidMesh m = interval_cpu(ScalarField::dense(g, ScalarType::f32, f.data()), {0.1, 0.2});
        const GridShape lifted = interval_grid(g, 2);
        ASSERT_TRUE(validate_solid_mesh(m, lifted).lifted.ok());
        // The first and the last vertex on a spatial edge of layer 0: far apart (grid order).
        const auto c = static_cast<uint64_t>(d + 1), frame = static_cast<uint64_t>(g.num_vertices());
        std::vector<uint64_t> on_first;
        for (uint64_t v = 0; v < m.num_vertices(); ++v)
            if (m.edge_of_vertex[v] % c != static_cast<uint64_t>(d) && m.edge_of_vertex[v] / c / frame == 0) on_first.push_back(v);
        ASSERT_GE(on_first.size(), 2u);
        const uint64_t keep = on_first.front(), gone = on_first.back();
        for (auto& v : m.simplices) v = v == gone ? keep : v;
        const SolidMeshReport r = validate_solid_mesh(m, lifted);
        EXPECT_TRUE(r.lifted.simplicial_complex && r.lifted.pseudo_manifold && r.lifted.oriented && r.lifted.boundary_on_grid_boundary) << d << "D: " << r.lifted.problem;
        EXPECT_FALSE(r.lifted.vertex_links) << d << "D";
        EXPECT_FALSE(r.ok()) << d << "D";
    }
}

// A grid value equal to a level: two vertices project to one point; the simplices there have
// zero volume, counted, and the mesh still validates.
TEST(IntervalVolume, LevelOnAGridValue) {
    const GridShape g = shape_of({9, 9, 9});
    std::vector<float> f = squared_distance<float>(g, {4, 4, 4});  // integers: 9 is a sample
    const SolidMesh m = interval_cpu(ScalarField::dense(g, ScalarType::f32, f.data()), {9, 12});
    const SolidMeshReport r = validate_solid_mesh(m, interval_grid(g, 2));
    EXPECT_TRUE(r.ok()) << r.problem;
    EXPECT_GT(r.zero_volume, 0);
    EXPECT_EQ(r.negative_volume, 0);
}

// NaN empties the cells around it, at every level.
TEST(IntervalVolume, MissingData) {
    const GridShape g = unit_cube(3, 20);
    std::vector<float> f = paper_field(g);
    punch_nan(f, 1234, 997);
    const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
    const SolidMesh m = interval_cpu(field, {0.05, 0.1, 0.2});
    const SolidMeshReport r = validate_solid_mesh(m, interval_grid(g, 3), missing_vertices(field));
    EXPECT_TRUE(r.ok()) << r.problem;
    EXPECT_GT(r.other_boundary_ridges, 0);  // around the holes
    EXPECT_FALSE(validate_solid_mesh(m, interval_grid(g, 3)).ok());  // not without them
}

TEST(IntervalVolume, BadLevels) {
    const GridShape g = unit_cube(3, 5);
    const std::vector<float> f = paper_field(g);
    const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
    EXPECT_THROW(interval_cpu(field, {0.3}), std::invalid_argument);
    EXPECT_THROW(interval_cpu(field, {0.3, 0.3}), std::invalid_argument);
    EXPECT_THROW(interval_cpu(field, {0.1, 0.3, 0.2}), std::invalid_argument);
    EXPECT_THROW(interval_cpu(field, {0.1, NAN}), std::invalid_argument);
    const GridShape g6 = shape_of({2, 2, 2, 2, 2, 2});
    const std::vector<float> f6(64, 0.0f);
    EXPECT_THROW(interval_cpu(ScalarField::dense(g6, ScalarType::f32, f6.data()), {0, 1}), std::invalid_argument);
}

// The Vulkan backend (lavapipe in CI) gives the same bytes.
TEST(IntervalVolume, VulkanBackendSameBytes) {
    if (!vulkan_backend_built()) GTEST_SKIP() << "built without Vulkan";
    std::optional<Extractor> gpu;
    try {
        gpu.emplace(ExtractorOptions{.backend = Backend::vulkan});
    } catch (const std::runtime_error& e) {
        GTEST_SKIP() << e.what();
    }
    const GridShape g = unit_cube(3, 30);
    const std::vector<float> f = paper_field(g);
    const ScalarField field = ScalarField::dense(g, ScalarType::f32, f.data());
    const std::vector<double> levels{0.03, 0.07, 0.2};
    const SolidMesh want = interval_cpu(field, levels);
    const SolidMesh got = interval_volume(*gpu, field, levels);
    EXPECT_EQ(got.simplices, want.simplices);
    EXPECT_EQ(got.band, want.band);
    EXPECT_EQ(got.edge_of_vertex, want.edge_of_vertex);
    ASSERT_EQ(got.positions.size(), want.positions.size());
    EXPECT_EQ(std::memcmp(got.positions.data(), want.positions.data(), want.positions.size() * sizeof(float)), 0);
}

// Slabs of f's last axis (an MPI rank's part), each from a copy of its reach alone, on the CPU
// and on Vulkan, numbered in the whole mesh and joined level by level and band by band:
// interval_volume's mesh, byte for byte, with its stats; in 2D to 4D, with missing data, three
// levels, both hull sides, more slabs than layers.
TEST(IntervalVolume, SlabsJoinToTheWholeVolume) {
    std::vector<Extractor> backends;
    backends.emplace_back(ExtractorOptions{.backend = Backend::cpu});
    try {
        if (vulkan_backend_built()) backends.emplace_back(ExtractorOptions{.backend = Backend::vulkan});
    } catch (const std::runtime_error&) {
    }
    const std::vector<double> levels{-0.3, 0.05, 0.4};
    for (const GridShape& s : {shape_of({17, 13}), shape_of({9, 8, 11}, Placement::skewed), shape_of({5, 6, 4, 7})}) {
        auto v = random_values<float>(s, 40 + s.dim);
        punch_nan(v, 2, 31);
        const ScalarField f = ScalarField::dense(s, ScalarType::f32, v.data());
        const int d = s.dim;
        int64_t layer = 1;
        for (int a = 0; a + 1 < d; ++a) layer *= s.size[a];
        for (const bool below : {false, true}) {
            ExtractStats want_stats;
            Extractor cpu({.backend = Backend::cpu});
            const SolidMesh want = interval_volume(cpu, f, levels, {.hull_below = below}, &want_stats);
            ASSERT_GT(want.num_simplices(), 0u);
            for (Extractor& x : backends)
                for (const int parts : {1, 2, 3, int(s.size[d - 1]) + 1}) {
                    SCOPED_TRACE(std::to_string(d) + "D, " + std::to_string(parts) + " slabs on " + std::string(backend_name(x.backend())) + (below ? ", below" : ""));
                    const std::vector<int64_t> b = split_layers(s, parts);
                    std::vector<IntervalSlab> slabs(static_cast<size_t>(parts));
                    std::vector<std::vector<uint64_t>> level_counts, band_counts;
                    ExtractStats sum;
                    for (int k = 0; k < parts; ++k) {
                        const SlabReach r = slab_reach(s, b[size_t(k)], b[size_t(k) + 1]);
                        std::vector<float> held(v.begin() + r.first * layer, v.begin() + (r.last + 1) * layer);
                        GridShape held_shape = s;
                        held_shape.size[d - 1] = r.last - r.first + 1;
                        ExtractStats stats;
                        interval_slab(x, s, {ScalarField::dense(held_shape, ScalarType::f32, held.data()), r.first}, levels, {.hull_below = below}, b[size_t(k)],
                                      b[size_t(k) + 1], slabs[size_t(k)], &stats);
                        level_counts.push_back(slabs[size_t(k)].level_vertices);
                        band_counts.push_back(slabs[size_t(k)].band_simplices);
                        sum.cells += stats.cells, sum.active_cells += stats.active_cells;
                    }
                    EXPECT_EQ(sum.cells, want_stats.cells);
                    EXPECT_EQ(sum.active_cells, want_stats.active_cells);
                    const auto vfirst = interval_run_starts(level_counts), sfirst = interval_run_starts(band_counts);
                    SolidMesh got;
                    got.dim = d;
                    got.positions.resize(want.positions.size());
                    got.edge_of_vertex.resize(want.edge_of_vertex.size());
                    got.simplices.resize(want.simplices.size());
                    got.band.resize(want.band.size());
                    for (int k = 0; k < parts; ++k) {
                        IntervalSlab& slab = slabs[size_t(k)];
                        number_interval_slab(slab, vfirst[size_t(k)], k + 1 < parts ? vfirst[size_t(k) + 1] : std::vector<uint64_t>{});
                        for (size_t l = 0, from = 0; l < levels.size(); from += slab.level_vertices[l], ++l) {
                            ASSERT_LE(vfirst[size_t(k)][l] + slab.level_vertices[l], want.num_vertices());
                            std::copy_n(slab.mesh.positions.begin() + int64_t(from) * d, slab.level_vertices[l] * d, got.positions.begin() + int64_t(vfirst[size_t(k)][l]) * d);
                            std::copy_n(slab.mesh.edge_of_vertex.begin() + int64_t(from), slab.level_vertices[l], got.edge_of_vertex.begin() + int64_t(vfirst[size_t(k)][l]));
                        }
                        for (size_t l = 0, from = 0; l + 1 < levels.size(); from += slab.band_simplices[l], ++l) {
                            ASSERT_LE(sfirst[size_t(k)][l] + slab.band_simplices[l], want.num_simplices());
                            std::copy_n(slab.mesh.simplices.begin() + int64_t(from) * (d + 1), slab.band_simplices[l] * (d + 1),
                                        got.simplices.begin() + int64_t(sfirst[size_t(k)][l]) * (d + 1));
                            std::copy_n(slab.mesh.band.begin() + int64_t(from), slab.band_simplices[l], got.band.begin() + int64_t(sfirst[size_t(k)][l]));
                        }
                    }
                    EXPECT_EQ(got.simplices, want.simplices);
                    EXPECT_EQ(got.band, want.band);
                    EXPECT_EQ(got.edge_of_vertex, want.edge_of_vertex);
                    EXPECT_EQ(std::memcmp(got.positions.data(), want.positions.data(), want.positions.size() * sizeof(float)), 0);
                }
        }
    }
}

}  // namespace
}  // namespace isohull::test
