// The CPU extractor on d-dimensional grids: every mesh validated as a simplicial complex and
// an oriented manifold with boundary on the grid boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include <isohull/core/cell_table.hpp>
#include <isohull/cpu/extract.hpp>
#include <isohull/cpu/normals.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "support/fields.hpp"
#include "support/mesh_compare.hpp"

namespace isohull {
namespace {

using test::same_mesh;
using test::shape_of;
using test::valid_mesh;

// The strides of a dense grid, axis 0 fastest.
std::array<int64_t, kMaxGridDim> strides_of(const GridShape& s) {
    std::array<int64_t, kMaxGridDim> stride{};
    int64_t st = 1;
    for (int a = 0; a < s.dim; ++a) stride[a] = st, st *= s.size[a];
    return stride;
}

// Bipolar grid edges counted directly from the values.
uint64_t bipolar_edges(const std::vector<double>& v, const GridShape& s, double iso) {
    uint64_t n = 0;
    const auto stride = strides_of(s);
    for (int64_t i = 0; i < s.num_vertices(); ++i)
        for (int a = 0; a < s.dim; ++a) {
            if ((i / stride[a]) % s.size[a] + 1 >= s.size[a]) continue;
            n += (v[i] >= iso) != (v[i + stride[a]] >= iso);
        }
    return n;
}

TEST(CpuExtract, RandomFieldsInEveryDimension) {
    const std::vector<GridShape> shapes = {shape_of({13}),          shape_of({7, 5}),       shape_of({11, 7, 5}),
                                           shape_of({5, 7, 3, 4}), shape_of({3, 4, 3, 5, 3}), shape_of({3, 3, 3, 2, 3, 3})};
    for (const auto& s : shapes)
        for (uint64_t seed = 1; seed <= 6; ++seed) {
            const auto v = test::random_values<double>(s, seed * 31 + s.dim);
            const double iso = 0.1 * static_cast<double>(seed % 3);
            ExtractStats stats;
            const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = iso}, {}, &stats);
            const std::string what = std::to_string(s.dim) + "D seed " + std::to_string(seed);
            EXPECT_TRUE(valid_mesh(m, s)) << what;
            EXPECT_EQ(m.num_vertices(), bipolar_edges(v, s, iso)) << what;
            EXPECT_EQ(stats.cells, s.num_cells());
            EXPECT_GT(m.num_simplices(), 0u) << what;
        }
}

// Rows longer than a sign word: cells at x = 63 and 127 take their far corners from the next
// word. Each cell's code made from the values, its simplices counted from the table, must
// match what the extractor made of the sign words, and the mesh must be valid.
TEST(CpuExtract, CellsAcrossSignWordsMatchTheirCodes) {
    const std::vector<GridShape> shapes = {shape_of({130, 5}), shape_of({130, 4, 3}), shape_of({129, 3, 3, 2}), shape_of({130, 2, 2, 2, 2}),
                                           shape_of({66, 2, 2, 2, 2, 2})};
    for (const auto& s : shapes)
        for (uint64_t seed = 1; seed <= 3; ++seed) {
            const auto v = test::random_values<double>(s, seed * 17 + s.dim);
            const double iso = 0.1 * static_cast<double>(seed % 3);
            const CellTable table(s.dim, false);
            const auto stride = strides_of(s);
            std::array<int64_t, kMaxGridDim> cell{};
            uint64_t simplices = 0;
            int64_t active = 0;
            for (int64_t c = 0; c < s.num_cells(); ++c) {
                int64_t rest = c, base = 0;
                for (int a = 0; a < s.dim; ++a) cell[a] = rest % (s.size[a] - 1), rest /= s.size[a] - 1, base += cell[a] * stride[a];
                uint64_t code = 0;
                for (uint32_t u = 0; u < (1u << s.dim); ++u) {
                    int64_t corner = base;
                    for (int a = 0; a < s.dim; ++a) corner += ((u >> a) & 1) * stride[a];
                    code |= static_cast<uint64_t>(v[static_cast<size_t>(corner)] >= iso) << u;
                }
                simplices += table.count(code);
                active += table.count(code) != 0;
            }
            ExtractStats stats;
            const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = iso}, {}, &stats);
            const std::string what = std::to_string(s.dim) + "D seed " + std::to_string(seed);
            EXPECT_TRUE(valid_mesh(m, s)) << what;
            EXPECT_EQ(m.num_simplices(), simplices) << what;
            EXPECT_EQ(stats.active_cells, active) << what;
            EXPECT_EQ(m.num_vertices(), bipolar_edges(v, s, iso)) << what;
        }
}

TEST(CpuExtract, ThreadCountDoesNotChangeTheOutput) {
    for (const auto& s : {shape_of({31, 17, 9}), shape_of({9, 7, 6, 5}), shape_of({4, 3, 5, 3, 4})}) {
        const auto v = test::random_values<float>(s, s.dim);
        const auto field = ScalarField::dense(s, ScalarType::f32, v.data());
        const Mesh one = extract_cpu(field, {.isovalue = 0.0}), three = extract_cpu(field, {.isovalue = 0.0}, {.threads = 3});
        EXPECT_TRUE(same_mesh(three, one)) << s.dim << "D";
        EXPECT_TRUE(valid_mesh(one, s)) << s.dim << "D";
    }
}

// Closed surfaces: a sphere's Euler characteristic is 2 in 3D, 0 for the circle and the 3-sphere.
TEST(CpuExtract, SpheresAreClosedWithTheRightEulerCharacteristic) {
    for (int d : {2, 3, 4}) {
        const GridShape s = test::centered_cube(d, d == 4 ? 11 : 23);
        const auto v = test::squared_distance(s);
        const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.5}, {.threads = 2});
        EXPECT_TRUE(valid_mesh(m, s)) << d;
        const MeshReport r = validate_mesh(m, s);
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
    const auto u8 = test::random_values<uint8_t>(s, 3);
    std::vector<int16_t> i16(u8.begin(), u8.end());
    std::vector<double> f64(u8.begin(), u8.end());
    std::vector<uint32_t> u32(u8.begin(), u8.end());
    const ExtractOptions opt{.isovalue = 100.5};
    const Mesh a = extract_cpu(ScalarField::dense(s, ScalarType::u8, u8.data()), opt);
    const Mesh b = extract_cpu(ScalarField::dense(s, ScalarType::i16, i16.data()), opt);
    const Mesh c = extract_cpu(ScalarField::dense(s, ScalarType::f64, f64.data()), opt);
    const Mesh e = extract_cpu(ScalarField::dense(s, ScalarType::u32, u32.data()), opt);
    EXPECT_TRUE(same_mesh(b, a)) << "i16";
    EXPECT_TRUE(same_mesh(c, a)) << "f64";
    EXPECT_TRUE(same_mesh(e, a)) << "u32";
    EXPECT_TRUE(valid_mesh(a, s)) << "u8";
    // Fortran order through strides reads the same field.
    std::vector<double> fortran(s.num_vertices());
    for (int64_t z = 0; z < 7; ++z)
        for (int64_t y = 0; y < 8; ++y)
            for (int64_t x = 0; x < 9; ++x) fortran[z + 7 * (y + 8 * x)] = f64[x + 9 * (y + 8 * z)];
    ScalarField f = ScalarField::dense(s, ScalarType::f64, fortran.data());
    f.stride = {56, 7, 1};
    EXPECT_TRUE(same_mesh(extract_cpu(f, opt), a)) << "Fortran order";
}

TEST(CpuExtract, NanCellsProduceNothing) {
    const GridShape s = shape_of({9, 9, 9});
    auto v = test::random_values<double>(s, 9);
    const Mesh full = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.0});
    EXPECT_TRUE(valid_mesh(full, s));
    v[4 + 9 * (4 + 9 * 4)] = std::nan("");
    ExtractStats stats;
    const Mesh holed = extract_cpu(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.0}, {.threads = 2}, &stats);
    EXPECT_LT(holed.num_simplices(), full.num_simplices());
    EXPECT_TRUE(valid_mesh(holed, s, missing_vertices(ScalarField::dense(s, ScalarType::f64, v.data()))));
    // The missing cells leave a hole, whose rim is boundary inside the grid.
    EXPECT_GT(validate_mesh(holed, s).boundary_ridges, validate_mesh(full, s).boundary_ridges);
    EXPECT_FALSE(validate_mesh(holed, s).boundary_on_grid_boundary);
}

// +inf and -inf are missing data as NaN is (core/threshold.hpp): the same mesh, byte for byte,
// as NaN in their places, with every position finite, in 3D and 4D, float and double.
TEST(CpuExtract, InfinitiesAreMissingAsNanIs) {
    for (const GridShape& s : {shape_of({11, 9, 8}), shape_of({6, 5, 7, 4})}) {
        const auto v = test::random_values<double>(s, 3);
        std::vector<double> inf = v, nan = v;
        for (size_t i = 2; i < v.size(); i += 13) {
            inf[i] = (i / 13) % 2 ? HUGE_VAL : -HUGE_VAL;
            nan[i] = std::nan("");
        }
        const std::vector<float> inf_f(inf.begin(), inf.end()), nan_f(nan.begin(), nan.end());
        for (int threads : {1, 2}) {
            const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f64, inf.data()), {.isovalue = 0.1}, {.threads = threads});
            EXPECT_TRUE(same_mesh(m, extract_cpu(ScalarField::dense(s, ScalarType::f64, nan.data()), {.isovalue = 0.1}))) << s.dim << "D";
            EXPECT_TRUE(same_mesh(extract_cpu(ScalarField::dense(s, ScalarType::f32, inf_f.data()), {.isovalue = 0.1}, {.threads = threads}),
                                  extract_cpu(ScalarField::dense(s, ScalarType::f32, nan_f.data()), {.isovalue = 0.1})))
                << s.dim << "D float";
            EXPECT_TRUE(valid_mesh(m, s, missing_vertices(ScalarField::dense(s, ScalarType::f64, inf.data())))) << s.dim << "D";
            for (float p : m.positions) ASSERT_TRUE(std::isfinite(p));
        }
    }
    // The case: -inf beside +inf, where an interpolation would be NaN.
    const GridShape s = shape_of({4, 4, 4});
    std::vector<float> v(64);
    for (size_t i = 0; i < v.size(); ++i) v[i] = i % 4 < 2 ? -HUGE_VALF : HUGE_VALF;
    EXPECT_EQ(extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0}).num_vertices(), 0u);
}

TEST(CpuExtract, SphereNormalsPointInwardsAndAgreeWithTriangles) {
    const GridShape s = test::centered_cube(3, 21);
    const auto v = test::squared_distance<float>(s);
    // An isovalue no grid value equals: where one does, its crossings sit on the grid vertex
    // and the triangles there have zero area (the topology stays right).
    const double iso = 0.503;
    const auto field = ScalarField::dense(s, ScalarType::f32, v.data());
    const Mesh m = extract_cpu(field, {.isovalue = iso});
    ASSERT_TRUE(valid_mesh(m, s));
    const std::vector<float> n = vertex_normals(field, m, iso);
    ASSERT_EQ(n.size(), m.num_vertices() * 3);
    EXPECT_EQ(vertex_normals(field, m, iso, 3), n);  // the same bytes on more threads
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

// The progress report, whatever the number of passes: on the calling thread, never backwards,
// with one total that depends on the grid alone, ending at it.
struct ProgressLog {
    std::vector<std::pair<int64_t, int64_t>> calls;
    bool on_calling_thread = true;
};

ProgressLog progress_of(const GridShape& s, double iso, int threads) {
    const auto v = test::random_values<float>(s, 2);
    ProgressLog log;
    const auto caller = std::this_thread::get_id();
    const CpuOptions cpu{.threads = threads, .progress = [&](int64_t done, int64_t total) {
                             log.calls.emplace_back(done, total);
                             log.on_calling_thread &= std::this_thread::get_id() == caller;
                         }};
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = iso}, cpu);
    EXPECT_TRUE(valid_mesh(m, s));
    return log;
}

int64_t checked_total(const ProgressLog& log, const std::string& what) {
    if (log.calls.empty()) {
        ADD_FAILURE() << what << ": no progress reported";
        return -1;
    }
    const int64_t total = log.calls.back().second;
    EXPECT_GT(total, 0) << what;
    EXPECT_TRUE(log.on_calling_thread) << what;
    for (size_t i = 0; i < log.calls.size(); ++i) {
        const auto [done, t] = log.calls[i];
        EXPECT_EQ(t, total) << what << ", call " << i;
        EXPECT_GE(done, 0) << what << ", call " << i;
        EXPECT_LE(done, total) << what << ", call " << i;
        if (i > 0) {
            EXPECT_LE(log.calls[i - 1].first, done) << what << ", call " << i;
        }
    }
    EXPECT_EQ(log.calls.back().first, total) << what;
    return total;
}

TEST(CpuExtract, ProgressIsMonotoneAndEndsAtTheTotal) {
    const GridShape s = shape_of({17, 13, 11});
    const int64_t total = checked_total(progress_of(s, 0.0, 1), "1 thread");
    // Four threads: the workers take pieces too, and must not report.
    EXPECT_EQ(checked_total(progress_of(s, 0.0, 4), "4 threads"), total);
    EXPECT_EQ(checked_total(progress_of(s, 0.4, 2), "another isovalue"), total);
    // Progress counts rows: more rows along any slower axis, a larger total.
    EXPECT_GT(checked_total(progress_of(shape_of({17, 14, 11}), 0.0, 2), "a longer axis 1"), total);
    EXPECT_GT(checked_total(progress_of(shape_of({17, 13, 12}), 0.0, 2), "a longer axis 2"), total);
}

// One workspace and one output mesh through grids that shrink, grow and change dimension,
// type, isovalue, table, missing data and thread count. The workspace's scratch is not
// initialized, so a pass that reads what it did not write this time reads the last grid's
// data: each result must equal a fresh extraction's, byte for byte. The fields are spheres
// with a little noise (whole rows of one sign far from the surface, so the quiet-row paths
// run), cylinders along the rows (every row of one sign, rows of both signs side by side, so
// a stale row state would hide bipolar edges between rows), or noise (surface everywhere, up
// to the last rows, so stale data anywhere shows).
enum class Shape { sphere, cylinder, noise };

struct ReuseStep {
    GridShape shape;
    ScalarType type;
    double radius;  // as a fraction of the distance from the middle to a corner
    Shape kind;
    bool nan;
    bool pure_hull;
    int threads;
};

template <class T>
void reuse_step(const ReuseStep& st, uint64_t seed, Mesh& out, ExtractWorkspace& ws, const std::string& what) {
    const GridShape& s = st.shape;
    const int first_axis = st.kind == Shape::cylinder ? 1 : 0;
    std::vector<double> middle(s.dim);
    double corner = 0;
    for (int a = 0; a < s.dim; ++a) {
        middle[a] = s.origin[a] + s.spacing[a] * static_cast<double>(s.size[a] - 1) / 2;
        if (a >= first_axis) corner += std::pow(s.spacing[a] * static_cast<double>(s.size[a] - 1) / 2, 2);
    }
    auto r2 = test::squared_distance(s, middle, first_axis);
    if (st.kind == Shape::noise) r2.assign(r2.size(), 0);
    const auto noise = test::random_values<double>(s, seed, 0, st.kind == Shape::sphere ? 0.05 * corner : st.kind == Shape::noise ? corner : 0);
    // Integer types get the field rounded on a scale of about 200 steps, shifted into i8's range.
    // Every other step turns it upside down (positive inside): then rows uniform with one sign
    // follow rows uniform with the other, and stale row states are wrong states.
    const double scale = std::is_integral_v<T> ? 200 / corner : 1, shift = std::is_integral_v<T> && std::is_signed_v<T> ? -100 : 0;
    const double top = 1.1 * corner * scale;
    const bool invert = seed % 2 == 0;
    std::vector<T> v(r2.size());
    for (size_t i = 0; i < v.size(); ++i) {
        const double x = (r2[i] + noise[i]) * scale;
        const double y = (invert ? top - x : x) + shift;
        v[i] = static_cast<T>(std::is_integral_v<T> ? std::round(y) : y);
    }
    if constexpr (std::is_floating_point_v<T>)
        if (st.nan) test::punch_nan(v, seed % 7, 23);
    const ScalarField field = ScalarField::dense(s, test::scalar_type_of<T>(), v.data());
    const double iso = st.radius * st.radius * corner * scale;
    const ExtractOptions options{.isovalue = (invert ? top - iso : iso) + shift + 0.25, .pure_hull = st.pure_hull};
    ExtractStats reused_stats, fresh_stats;
    extract_cpu(field, options, {.threads = st.threads}, out, ws, &reused_stats);
    const Mesh fresh = extract_cpu(field, options, {.threads = st.threads}, &fresh_stats);
    EXPECT_TRUE(same_mesh(out, fresh)) << what;
    EXPECT_EQ(reused_stats.active_cells, fresh_stats.active_cells) << what;
    EXPECT_TRUE(valid_mesh(out, s, missing_vertices(field))) << what;
}

TEST(CpuExtract, AReusedWorkspaceGivesTheFreshResult) {
    using test::Placement;
    using enum ScalarType;
    using enum Shape;
    // radius, shape, NaN, pure hull, threads
    const std::vector<ReuseStep> steps = {
        {shape_of({70, 24, 14}), f32, 0.6, sphere, false, false, 2},  // two words a row
        {shape_of({9, 7}), f64, 0.7, noise, true, false, 1},
        {shape_of({130, 3}, Placement::skewed), u8, 0.7, sphere, false, false, 2},  // three words a row
        {shape_of({30, 37, 19}), f32, 0.5, cylinder, false, false, 2},
        {shape_of({30, 37, 19}), f32, 0.5, cylinder, false, false, 1},  // the same grid the other way up
        {shape_of({12, 11, 10, 9}), f32, 0.5, sphere, true, false, 2},
        {shape_of({200}), f64, 0.6, noise, false, false, 1},
        {shape_of({5, 4, 5, 3, 4}), f32, 0.6, sphere, false, true, 2},
        {shape_of({3, 4, 3, 3, 4, 3}), i16, 0.7, sphere, false, false, 1},
        {shape_of({66, 20, 15}, Placement::skewed), f64, 0.4, sphere, true, false, 2},  // larger again, with NaN
        {shape_of({64, 20, 20}), u16, 0.8, cylinder, false, false, 2},  // exactly one word a row
        {shape_of({20, 20, 20}), f32, 0.5, sphere, false, false, 1},  // no NaN after NaN
        {shape_of({7, 1, 6}), f32, 0.5, sphere, false, false, 2},     // an axis of one vertex: no cells
        {shape_of({4, 5, 4, 5}), i8, 0.6, cylinder, false, true, 2},
        {shape_of({45, 22, 17}), f32, 0.7, noise, true, false, 2},
        {shape_of({40, 40}), f64, 0.9, cylinder, false, false, 2},
        {shape_of({33, 41, 17}), i16, 0.45, cylinder, false, false, 1},
        {shape_of({33, 41, 17}), f64, 0.6, noise, true, false, 2},
    };
    Mesh out;
    ExtractWorkspace ws;
    for (size_t i = 0; i < steps.size(); ++i) {
        const ReuseStep& st = steps[i];
        const std::string what = "step " + std::to_string(i) + " (" + std::to_string(st.shape.dim) + "D " + std::string(scalar_type_name(st.type)) + ")";
        switch (st.type) {
            case u8: reuse_step<uint8_t>(st, i + 1, out, ws, what); break;
            case i8: reuse_step<int8_t>(st, i + 1, out, ws, what); break;
            case u16: reuse_step<uint16_t>(st, i + 1, out, ws, what); break;
            case i16: reuse_step<int16_t>(st, i + 1, out, ws, what); break;
            case f32: reuse_step<float>(st, i + 1, out, ws, what); break;
            default: reuse_step<double>(st, i + 1, out, ws, what); break;
        }
    }
}

}  // namespace
}  // namespace isohull
