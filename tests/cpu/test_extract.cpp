// The CPU extractor on d-dimensional grids: every mesh validated as a simplicial complex and
// an oriented pseudo-manifold with boundary on the grid boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include <isohull/cpu/extract.hpp>
#include <isohull/validate/mesh_checks.hpp>

namespace isohull {
namespace {

GridShape shape_of(std::initializer_list<int64_t> sizes) {
    GridShape s;
    s.dim = static_cast<int>(sizes.size());
    int a = 0;
    for (int64_t n : sizes) s.size[a++] = n;
    return s;
}

// Bipolar grid edges counted directly from the values.
uint64_t bipolar_edges(const std::vector<double>& v, const GridShape& s, double iso) {
    uint64_t n = 0;
    std::array<int64_t, kMaxGridDim> stride{};
    int64_t st = 1;
    for (int a = 0; a < s.dim; ++a) {
        stride[a] = st;
        st *= s.size[a];
    }
    for (int64_t i = 0; i < s.num_vertices(); ++i)
        for (int a = 0; a < s.dim; ++a) {
            if ((i / stride[a]) % s.size[a] + 1 >= s.size[a]) continue;
            n += (v[i] >= iso) != (v[i + stride[a]] >= iso);
        }
    return n;
}

void expect_valid(const Mesh& m, const GridShape& s, const std::string& what) {
    const MeshReport r = validate_mesh(m, s);
    EXPECT_TRUE(r.ok()) << what << ": " << r.problem;
    // Every vertex is used by some simplex.
    std::set<uint64_t> used(m.simplices.begin(), m.simplices.end());
    EXPECT_EQ(used.size(), m.num_vertices()) << what;
}

TEST(CpuExtract, RandomFieldsInEveryDimension) {
    const std::vector<GridShape> shapes = {shape_of({13}),          shape_of({7, 5}),       shape_of({11, 7, 5}),
                                           shape_of({5, 7, 3, 4}), shape_of({3, 4, 3, 5, 3}), shape_of({3, 3, 3, 2, 3, 3})};
    for (const auto& s : shapes)
        for (uint64_t seed = 1; seed <= 6; ++seed) {
            std::mt19937_64 rng(seed * 31 + s.dim);
            std::vector<double> v(s.num_vertices());
            for (auto& x : v) x = std::uniform_real_distribution<double>(-1, 1)(rng);
            const double iso = 0.1 * static_cast<double>(seed % 3);
            ExtractStats stats;
            const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = iso}, {}, &stats);
            const std::string what = std::to_string(s.dim) + "D seed " + std::to_string(seed);
            expect_valid(m, s, what);
            EXPECT_EQ(m.num_vertices(), bipolar_edges(v, s, iso)) << what;
            EXPECT_EQ(stats.cells, s.num_cells());
            EXPECT_GT(m.num_simplices(), 0u) << what;
        }
}

TEST(CpuExtract, ThreadCountDoesNotChangeTheOutput) {
    for (const auto& s : {shape_of({31, 17, 9}), shape_of({9, 7, 6, 5}), shape_of({4, 3, 5, 3, 4})}) {
        std::mt19937_64 rng(s.dim);
        std::vector<float> v(s.num_vertices());
        for (auto& x : v) x = std::uniform_real_distribution<float>(-1, 1)(rng);
        const auto field = ScalarField::dense(s, ScalarType::f32, v.data());
        const Mesh one = extract_cpu(field, {.isovalue = 0.0}), three = extract_cpu(field, {.isovalue = 0.0}, {.threads = 3});
        EXPECT_EQ(one.positions, three.positions);
        EXPECT_EQ(one.simplices, three.simplices);
        EXPECT_EQ(one.edge_of_vertex, three.edge_of_vertex);
    }
}

// Closed surfaces: a sphere's Euler characteristic is 2 in 3D, 0 for the circle and the 3-sphere.
TEST(CpuExtract, SpheresAreClosedWithTheRightEulerCharacteristic) {
    for (int d : {2, 3, 4}) {
        GridShape s;
        s.dim = d;
        const int64_t n = d == 4 ? 11 : 23;
        for (int a = 0; a < d; ++a) {
            s.size[a] = n;
            s.spacing[a] = 2.0 / (n - 1);
            s.origin[a] = -1;
        }
        std::vector<double> v(s.num_vertices());
        for (int64_t i = 0; i < s.num_vertices(); ++i) {
            double r2 = 0;
            int64_t rest = i;
            for (int a = 0; a < d; ++a) {
                const double x = -1 + 2.0 * (rest % n) / (n - 1);
                rest /= n;
                r2 += x * x;
            }
            v[i] = r2;
        }
        const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.5}, {.threads = 2});
        const MeshReport r = validate_mesh(m, s);
        EXPECT_TRUE(r.ok()) << r.problem;
        EXPECT_EQ(r.boundary_ridges, 0) << d;
        EXPECT_EQ(r.euler_characteristic, d == 3 ? 2 : 0) << d;
        // Vertices lie on the grid edges near radius sqrt(0.5).
        for (size_t i = 0; i < m.num_vertices(); ++i) {
            double r2 = 0;
            for (int a = 0; a < d; ++a) r2 += m.positions[i * d + a] * m.positions[i * d + a];
            EXPECT_NEAR(std::sqrt(r2), std::sqrt(0.5), 0.1);
        }
    }
}

TEST(CpuExtract, ScalarTypesGiveTheSameMesh) {
    const GridShape s = shape_of({9, 8, 7});
    std::mt19937_64 rng(3);
    std::vector<uint8_t> u8(s.num_vertices());
    for (auto& x : u8) x = static_cast<uint8_t>(rng() % 200);
    std::vector<int16_t> i16(u8.begin(), u8.end());
    std::vector<double> f64(u8.begin(), u8.end());
    std::vector<uint32_t> u32(u8.begin(), u8.end());
    const ExtractOptions opt{.isovalue = 100.5};
    const Mesh a = extract_cpu(ScalarField::dense(s, ScalarType::u8, u8.data()), opt);
    const Mesh b = extract_cpu(ScalarField::dense(s, ScalarType::i16, i16.data()), opt);
    const Mesh c = extract_cpu(ScalarField::dense(s, ScalarType::f64, f64.data()), opt);
    const Mesh e = extract_cpu(ScalarField::dense(s, ScalarType::u32, u32.data()), opt);
    EXPECT_EQ(a.simplices, b.simplices);
    EXPECT_EQ(a.simplices, c.simplices);
    EXPECT_EQ(a.positions, c.positions);
    EXPECT_EQ(a.positions, e.positions);
    expect_valid(a, s, "u8");
    // Fortran order through strides reads the same field.
    std::vector<double> fortran(s.num_vertices());
    for (int64_t z = 0; z < 7; ++z)
        for (int64_t y = 0; y < 8; ++y)
            for (int64_t x = 0; x < 9; ++x) fortran[z + 7 * (y + 8 * x)] = f64[x + 9 * (y + 8 * z)];
    ScalarField f = ScalarField::dense(s, ScalarType::f64, fortran.data());
    f.stride = {56, 7, 1};
    const Mesh g = extract_cpu(f, opt);
    EXPECT_EQ(a.simplices, g.simplices);
}

TEST(CpuExtract, NanCellsProduceNothing) {
    const GridShape s = shape_of({9, 9, 9});
    std::mt19937_64 rng(9);
    std::vector<double> v(s.num_vertices());
    for (auto& x : v) x = std::uniform_real_distribution<double>(-1, 1)(rng);
    const Mesh full = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.0});
    v[4 + 9 * (4 + 9 * 4)] = std::nan("");
    ExtractStats stats;
    const Mesh holed = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.0}, {.threads = 2}, &stats);
    EXPECT_LT(holed.num_simplices(), full.num_simplices());
    const MeshReport r = validate_mesh(holed, s);
    EXPECT_TRUE(r.simplicial_complex && r.pseudo_manifold && r.oriented) << r.problem;
    std::set<uint64_t> used(holed.simplices.begin(), holed.simplices.end());
    EXPECT_EQ(used.size(), holed.num_vertices());
}

TEST(CpuExtract, ValidatorRejectsBrokenMeshes) {
    const GridShape s = shape_of({7, 6, 5});
    std::mt19937_64 rng(5);
    std::vector<double> v(s.num_vertices());
    for (auto& x : v) x = std::uniform_real_distribution<double>(-1, 1)(rng);
    const Mesh good = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.0});
    ASSERT_TRUE(validate_mesh(good, s).ok());
    Mesh flipped = good;
    std::swap(flipped.simplices[0], flipped.simplices[1]);
    EXPECT_FALSE(validate_mesh(flipped, s).oriented);
    Mesh holed = good;
    holed.simplices.erase(holed.simplices.begin() + 3 * (good.num_simplices() / 2), holed.simplices.begin() + 3 * (good.num_simplices() / 2 + 1));
    EXPECT_FALSE(validate_mesh(holed, s).ok());
    Mesh doubled = good;
    doubled.simplices.insert(doubled.simplices.end(), good.simplices.begin(), good.simplices.begin() + 3);
    EXPECT_FALSE(validate_mesh(doubled, s).simplicial_complex);
}

}  // namespace
}  // namespace isohull

#include <isohull/cpu/normals.hpp>

namespace isohull {
namespace {

TEST(CpuExtract, SphereNormalsPointInwardsAndAgreeWithTriangles) {
    GridShape s;
    s.dim = 3;
    for (int a = 0; a < 3; ++a) {
        s.size[a] = 21;
        s.spacing[a] = 0.1;
        s.origin[a] = -1;
    }
    std::vector<float> v(s.num_vertices());
    for (int64_t i = 0; i < s.num_vertices(); ++i) {
        const double x = -1 + 0.1 * (i % 21), y = -1 + 0.1 * ((i / 21) % 21), z = -1 + 0.1 * (i / 441);
        v[i] = static_cast<float>(x * x + y * y + z * z);
    }
    // An isovalue no grid value equals: where one does, its crossings sit on the grid vertex
    // and the triangles there have zero area (the topology stays right).
    const double iso = 0.503;
    const auto field = ScalarField::dense(s, ScalarType::f32, v.data());
    const Mesh m = extract_cpu(field, {.isovalue = iso});
    const std::vector<float> n = vertex_normals(field, m, iso);
    ASSERT_EQ(n.size(), m.num_vertices() * 3);
    for (size_t i = 0; i < m.num_vertices(); ++i) {
        double dot = 0, len = 0;
        for (int a = 0; a < 3; ++a) {
            dot += n[i * 3 + a] * m.positions[i * 3 + a];
            len += n[i * 3 + a] * n[i * 3 + a];
        }
        EXPECT_LT(dot, 0) << i;  // towards the inside, where values are lower
        EXPECT_NEAR(len, 1.0, 1e-5);
    }
    // The triangles' orientation (normal towards lower values) agrees with the vertex normals.
    for (size_t t = 0; t < m.num_simplices(); ++t) {
        const float* p[3];
        for (int j = 0; j < 3; ++j) p[j] = &m.positions[m.simplices[t * 3 + j] * 3];
        const double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
        const double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
        const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        const float* nv = &n[m.simplices[t * 3] * 3];
        EXPECT_GT(c[0] * nv[0] + c[1] * nv[1] + c[2] * nv[2], 0) << t;
    }
    EXPECT_THROW(vertex_normals(ScalarField::dense(GridShape{2, {4, 4}}, ScalarType::f32, v.data()), m, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace isohull

namespace isohull {
namespace {

TEST(MeshChecks, SphereOrBall) {
    using C = std::vector<std::vector<uint64_t>>;
    EXPECT_EQ(sphere_or_ball(C{{0, 1}, {1, 2}, {0, 2}}), LinkShape::sphere);        // a triangle's boundary
    EXPECT_EQ(sphere_or_ball(C{{0, 1}, {1, 2}}), LinkShape::ball);                  // a path
    EXPECT_EQ(sphere_or_ball(C{{0, 1}, {1, 2}, {0, 2}, {3, 4}}), LinkShape::neither);  // disconnected
    EXPECT_EQ(sphere_or_ball(C{{0, 1}, {0, 2}, {0, 3}}), LinkShape::neither);       // a star: not a manifold
    // The boundary of a tetrahedron (a 2-sphere), a disk, and two triangles sharing only a vertex.
    EXPECT_EQ(sphere_or_ball(C{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}), LinkShape::sphere);
    EXPECT_EQ(sphere_or_ball(C{{0, 1, 2}, {0, 2, 3}}), LinkShape::ball);
    EXPECT_EQ(sphere_or_ball(C{{0, 1, 2}, {0, 3, 4}}), LinkShape::neither);
    // A torus-like closed surface fails on the Euler characteristic (7-vertex torus).
    C torus;
    for (uint64_t i = 0; i < 7; ++i) {
        std::vector<uint64_t> a = {i, (i + 1) % 7, (i + 3) % 7}, b = {i, (i + 2) % 7, (i + 3) % 7};
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        torus.push_back(a);
        torus.push_back(b);
    }
    EXPECT_EQ(sphere_or_ball(torus), LinkShape::neither);
}

TEST(MeshChecks, VertexLinksCatchAPinchedSurface) {
    // Two spheres touching at one grid vertex's edges would pinch; build it directly: two
    // tetrahedron boundaries sharing one vertex pass the ridge checks but not the link check.
    Mesh m;
    m.dim = 3;
    m.positions.assign(7 * 3, 0.0f);
    m.edge_of_vertex.assign(7, 0);
    const std::vector<uint64_t> tris = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2, 0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5};
    m.simplices.assign(tris.begin(), tris.end());
    GridShape s;
    s.dim = 3;
    s.size = {4, 4, 4};
    const MeshReport r = validate_mesh(m, s);
    EXPECT_TRUE(r.pseudo_manifold);
    EXPECT_FALSE(r.vertex_links) << r.problem;
}

}  // namespace
}  // namespace isohull

namespace isohull {
namespace {

TEST(CpuExtract, ProgressIsMonotoneAndEndsAtTheTotal) {
    GridShape s;
    s.dim = 3;
    s.size = {17, 13, 11};
    std::vector<float> v(s.num_vertices());
    std::mt19937_64 rng(2);
    for (auto& x : v) x = std::uniform_real_distribution<float>(-1, 1)(rng);
    std::vector<std::pair<int64_t, int64_t>> calls;
    const CpuOptions cpu{.threads = 2, .progress = [&](int64_t done, int64_t total) { calls.emplace_back(done, total); }};
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.0}, cpu);
    ASSERT_FALSE(calls.empty());
    for (size_t i = 1; i < calls.size(); ++i) EXPECT_LE(calls[i - 1].first, calls[i].first);
    EXPECT_EQ(calls.back().first, calls.back().second);
    EXPECT_EQ(calls.back().second, 3 * 13 * 11 + 2 * 12 * 10);  // three passes over vertex rows, two over cell rows
    EXPECT_GT(m.num_simplices(), 0u);
}

}  // namespace
}  // namespace isohull
