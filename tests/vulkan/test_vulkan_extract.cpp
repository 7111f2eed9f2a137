// The Vulkan backend against the CPU reference: the same vertex order, the same simplex index
// arrays and bit-identical positions, on lavapipe in CI with validation (and synchronization
// validation) on; any validation message fails the extraction.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include <isohull/cpu/extract.hpp>
#include <isohull/cpu/slabs.hpp>
#include <isohull/extractor.hpp>
#include <isohull/vulkan/extract_vulkan.hpp>

#include "host/vulkan/context.hpp"
#include "support/fields.hpp"
#include "support/mesh_compare.hpp"

namespace isohull {
namespace {

using test::same_mesh;
using test::valid_mesh;

// Skewed: positions depend on every axis's origin and spacing, so they are really compared.
GridShape shape_of(std::initializer_list<int64_t> sizes) { return test::shape_of(sizes, test::Placement::skewed); }

VulkanExtractor& extractor() {
    static VulkanExtractor x(VulkanOptions{"", true});
    return x;
}

void expect_same(const ScalarField& field, const ExtractOptions& options, const std::string& what) {
    const Mesh cpu = extract_cpu(field, options);
    Mesh gpu;
    ExtractStats stats;
    VulkanPassTimes times;
    ASSERT_NO_THROW(extractor().extract(field, options, gpu, &stats, &times)) << what;
    ASSERT_TRUE(same_mesh(gpu, cpu)) << what;
    EXPECT_TRUE(valid_mesh(gpu, field.shape, missing_vertices(field))) << what;
    EXPECT_EQ(stats.cells, field.shape.num_cells()) << what;
}

TEST(VulkanExtract, RandomFieldsEqualTheCpuReference) {
    std::cout << "device: " << extractor().device_name() << "\n";
    // Odd and prime sizes; sizes past one workgroup (256) and one scan block (1024 elements).
    const std::vector<GridShape> shapes = {shape_of({13}), shape_of({7, 5}), shape_of({41, 37}), shape_of({11, 7, 5}), shape_of({31, 29, 23}),
                                           shape_of({5, 7, 3, 4}), shape_of({11, 13, 7, 9})};
    for (const auto& s : shapes)
        for (uint64_t seed = 1; seed <= 3; ++seed) {
            const auto v = test::random_values<double>(s, seed * 17 + s.dim);
            const double iso = 0.1 * static_cast<double>(seed % 3);
            for (bool pure : {false, true})
                expect_same(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = iso, .pure_hull = pure},
                            std::to_string(s.dim) + "D seed " + std::to_string(seed) + (pure ? " pure" : ""));
        }
}

// Every scalar type, with isovalues between and on the values (the threshold must match the
// CPU's double comparison exactly).
TEST(VulkanExtract, EveryScalarTypeEqualsTheCpuReference) {
    const GridShape s = shape_of({17, 13, 11});
    const size_t n = static_cast<size_t>(s.num_vertices());
    std::mt19937_64 rng(5);
    std::vector<uint8_t> u8(n);
    std::vector<int8_t> i8(n);
    std::vector<uint16_t> u16(n);
    std::vector<int16_t> i16(n);
    std::vector<uint32_t> u32(n);
    std::vector<int32_t> i32(n);
    std::vector<float> f32(n);
    std::vector<double> f64(n);
    for (size_t i = 0; i < n; ++i) {
        const uint64_t r = rng();
        u8[i] = static_cast<uint8_t>(r);
        i8[i] = static_cast<int8_t>(r >> 8);
        u16[i] = static_cast<uint16_t>(r >> 16);
        i16[i] = static_cast<int16_t>(r >> 24);
        u32[i] = static_cast<uint32_t>(r >> 32);
        i32[i] = static_cast<int32_t>(r >> 20);
        f32[i] = std::ldexp(static_cast<float>(r % 100000) - 50000.0f, -7);
        f64[i] = std::ldexp(static_cast<double>(r % 1000003) - 500000.0, -9);
    }
    struct Case {
        ScalarType type;
        const void* data;
        std::vector<double> isos;
    };
    const std::vector<Case> cases = {
        {ScalarType::u8, u8.data(), {127.5, 128, 0.3}},
        {ScalarType::i8, i8.data(), {-0.5, 0, 17}},
        {ScalarType::u16, u16.data(), {32768, 1000.25}},
        {ScalarType::i16, i16.data(), {-1, 0.5}},
        {ScalarType::u32, u32.data(), {2147483648.0, 3.1e9}},
        {ScalarType::i32, i32.data(), {0, -123456.5}},
        {ScalarType::f32, f32.data(), {0.1, 0, static_cast<double>(f32[7])}},
        {ScalarType::f64, f64.data(), {0.1, f64[3]}},
    };
    for (const auto& c : cases)
        for (double iso : c.isos)
            expect_same(ScalarField::dense(s, c.type, c.data), {.isovalue = iso},
                        std::string(scalar_type_name(c.type)) + " iso " + std::to_string(iso));
}

TEST(VulkanExtract, NanCellsAndStridedFieldsEqualTheCpuReference) {
    GridShape s = shape_of({9, 8, 7});
    auto v = test::random_values<float>(s, 3);
    test::punch_nan(v, 0, 37);
    expect_same(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.0}, "NaN holes");
    // Infinities are missing as NaN is (core/threshold.hpp), in float and double.
    auto inf = v;
    for (size_t i = 5; i < inf.size(); i += 29) inf[i] = i % 2 ? HUGE_VALF : -HUGE_VALF;
    expect_same(ScalarField::dense(s, ScalarType::f32, inf.data()), {.isovalue = 0.0}, "infinite holes");
    const std::vector<double> inf_d(inf.begin(), inf.end());
    expect_same(ScalarField::dense(s, ScalarType::f64, inf_d.data()), {.isovalue = 0.0}, "infinite holes, double");
    // Axis 2 fastest in memory (Fortran-like view of a C array).
    std::vector<float> fortran(v.size());
    for (int64_t z = 0; z < 7; ++z)
        for (int64_t y = 0; y < 8; ++y)
            for (int64_t x = 0; x < 9; ++x) fortran[(x * 8 + y) * 7 + z] = v[(z * 8 + y) * 9 + x];
    ScalarField f = ScalarField::dense(s, ScalarType::f32, fortran.data());
    f.stride = {56, 7, 1};
    expect_same(f, {.isovalue = 0.0}, "strided");
}

// The shaders read signs from words of 32 vertices of a row (shaders/sign_words.glsl): rows
// just short of, at and past a word's end, over several words, and of one vertex; with NaN
// holes on both sides of a word's end and without, and a trimmed grid (uniform rows around).
TEST(VulkanExtract, RowsAcrossSignWordBoundariesEqualTheCpuReference) {
    for (const int64_t n0 : {1, 2, 31, 32, 33, 63, 64, 65, 97})
        for (const GridShape& s : {shape_of({n0, 5}), shape_of({n0, 4, 3}), shape_of({n0, 3, 2, 3})}) {
            const std::string what = std::to_string(s.dim) + "D rows of " + std::to_string(n0);
            auto v = test::random_values<float>(s, static_cast<uint64_t>(n0 * 7 + s.dim));
            expect_same(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.05}, what);
            for (size_t i = 0; i < v.size(); ++i)
                if (i % static_cast<size_t>(n0) == 31 || i % static_cast<size_t>(n0) == 32 || i % 23 == 0) v[i] = NAN;
            expect_same(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.05}, what + ", NaN");
            // A sphere in the grid's middle: the rows around it are uniform and trimmed.
            std::vector<float> ball(static_cast<size_t>(s.num_vertices()));
            for (size_t i = 0; i < ball.size(); ++i) {
                double r2 = 0;
                for (int a = 0, rest = static_cast<int>(i); a < s.dim; rest /= static_cast<int>(s.size[a]), ++a) {
                    const double c = (rest % s.size[a]) - 0.5 * static_cast<double>(s.size[a] - 1);
                    r2 += c * c / std::max(1.0, 0.25 * static_cast<double>(s.size[a] * s.size[a]));
                }
                ball[i] = static_cast<float>(r2);
            }
            expect_same(ScalarField::dense(s, ScalarType::f32, ball.data()), {.isovalue = 0.3}, what + ", ball");
        }
}

// classify_vertices by subgroup ballots (what GPUs with 32 lanes or more run), asked for on
// lavapipe's subgroups of 8: the same meshes, every scalar type's module included.
TEST(VulkanExtract, BallotClassificationEqualsTheCpuReference) {
    setenv("ISOHULL_VULKAN_BALLOTS", "1", 1);
    VulkanExtractor ballots(VulkanOptions{"", true});
    unsetenv("ISOHULL_VULKAN_BALLOTS");
    for (const GridShape& s : {shape_of({97}), shape_of({33, 31}), shape_of({1, 7, 5}), shape_of({64, 9, 7}), shape_of({7, 6, 5, 4}),
                               shape_of({5, 4, 4, 3, 4}), shape_of({33, 3, 3, 2, 3, 3})}) {
        auto v = test::random_values<double>(s, static_cast<uint64_t>(s.size[0] + s.dim));
        for (const bool nan : {false, true}) {
            if (nan) test::punch_nan(v, 0, 23);
            const ScalarField field = ScalarField::dense(s, ScalarType::f64, v.data());
            Mesh gpu;
            ASSERT_NO_THROW(ballots.extract(field, {.isovalue = 0.05}, gpu)) << s.dim << "D";
            ASSERT_TRUE(same_mesh(gpu, extract_cpu(field, {.isovalue = 0.05}))) << s.dim << "D, rows of " << s.size[0] << (nan ? ", NaN" : "");
        }
    }
    for (const ScalarType type : {ScalarType::u8, ScalarType::i8, ScalarType::u16, ScalarType::i16, ScalarType::u32, ScalarType::i32, ScalarType::f32}) {
        const GridShape s = shape_of({37, 6, 5});
        std::vector<uint32_t> raw(static_cast<size_t>(s.num_vertices()));
        for (size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<uint32_t>((i * 2654435761u) >> 8);
        const ScalarField field = ScalarField::dense(s, type, raw.data());  // bytes of any type: every type reads its own
        const double iso = type == ScalarType::f32 ? 0.0 : 20.5;
        Mesh gpu;
        ASSERT_NO_THROW(ballots.extract(field, {.isovalue = iso}, gpu));
        ASSERT_TRUE(same_mesh(gpu, extract_cpu(field, {.isovalue = iso}))) << static_cast<int>(type);
    }
}

// Axis coordinates and a mirrored axis are finished on the host, the same way for both backends.
TEST(VulkanExtract, RectilinearAndMirroredGridsEqualTheCpuReference) {
    GridShape s = shape_of({13, 9, 7});
    s.coordinates[1] = {0, 0.5, 2, 2.25, 3, 7, 7.5, 8, 12};
    s.coordinates[2] = {3, 2.5, 2, 1, 0, -1, -4};
    const auto v = test::random_values<float>(s, 11);
    expect_same(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.2}, "rectilinear");
    GridShape m = shape_of({13, 9, 7});
    m.spacing[0] = -m.spacing[0];
    expect_same(ScalarField::dense(m, ScalarType::f32, v.data()), {.isovalue = 0.2}, "mirrored");
}

TEST(VulkanExtract, ReusedBuffersAcrossSizes) {
    // Large, then small, then large again: results stay equal with buffers kept between calls.
    for (int64_t n : {40, 9, 33}) {
        const GridShape s = shape_of({n, n - 1, n - 2});
        std::vector<float> v(static_cast<size_t>(s.num_vertices()));
        int64_t i = 0;
        for (int64_t z = 0; z < s.size[2]; ++z)
            for (int64_t y = 0; y < s.size[1]; ++y)
                for (int64_t x = 0; x < s.size[0]; ++x, ++i)
                    v[i] = std::sin(0.4f * x) + std::cos(0.3f * y) + std::sin(0.5f * z);
        expect_same(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.25}, "size " + std::to_string(n));
    }
}

// Slabs: a binding limit of a few layers makes every grid cross several slab boundaries;
// the output must not change (vertex ids across slabs, cells at the seams, NaN tests that
// reach into the layer below, strided input).
TEST(VulkanExtract, SlabsGiveTheSameOutput) {
    static VulkanExtractor slabbed(VulkanOptions{"", true, 4096, true});  // and staged, as on a discrete GPU
    auto same = [&](const ScalarField& field, const ExtractOptions& options, const std::string& what, int min_slabs) {
        const Mesh cpu = extract_cpu(field, options);
        Mesh gpu;
        VulkanPassTimes times;
        ASSERT_NO_THROW(slabbed.extract(field, options, gpu, nullptr, &times)) << what;
        EXPECT_GE(times.slabs, min_slabs) << what;
        EXPECT_EQ(times.submissions, times.slabs * (field.shape.dim <= 4 ? 2 : 3)) << what;  // 5D: the host's lookup between
        ASSERT_TRUE(same_mesh(gpu, cpu)) << what;
        EXPECT_TRUE(valid_mesh(gpu, field.shape, missing_vertices(field))) << what;
    };
    for (const GridShape& s : {shape_of({131, 40}), shape_of({13, 11, 29}), shape_of({7, 6, 5, 23}), shape_of({4, 3, 4, 3, 9})}) {
        auto v = test::random_values<float>(s, 23 + s.dim);
        same(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.1}, std::to_string(s.dim) + "D", 3);
        test::punch_nan(v, 5, 41);
        same(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.1}, std::to_string(s.dim) + "D with NaN", 3);
    }
    // 1D, where a slab's shared top layer is its vertex's mask: a slab without a crossing (its
    // row not busy, its masks not rewritten) after extractions that marked every vertex.
    const GridShape line = shape_of({5000});
    std::vector<float> alternating(5000);
    for (size_t x = 0; x < alternating.size(); ++x) alternating[x] = x % 2 ? 1.0f : -1.0f;
    const ScalarField crossed = ScalarField::dense(line, ScalarType::f32, alternating.data());
    same(crossed, {.isovalue = 0}, "1D, every edge crossed", 3);
    same(crossed, {.isovalue = 5}, "1D, no edge crossed", 3);
    // A strided view: axis 0 slowest in memory.
    const GridShape s = shape_of({9, 8, 40});
    const auto c = test::random_values<int16_t>(s, 23);
    ScalarField f = ScalarField::dense(s, ScalarType::i16, c.data());
    f.stride = {8 * 40, 40, 1};
    same(f, {.isovalue = 12.5}, "strided i16", 3);
    // One layer beyond the limit: a clear error.
    const GridShape wide = shape_of({300, 300, 3});
    std::vector<float> w(static_cast<size_t>(wide.num_vertices()), 0.0f);
    Mesh m;
    try {
        slabbed.extract(ScalarField::dense(wide, ScalarType::f32, w.data()), {.isovalue = 0.5}, m);
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("does not fit in a binding"), std::string::npos) << e.what();
    }
}

// A batch of isovalues: each mesh the separate extraction's bytes, through the Vulkan
// extractor (one upload a slab: a whole binding, and 4 KiB staged bindings, where the
// isovalues take turns within each slab) and through Extractor on both backends; a rectilinear
// grid (whose vertices are placed again on the host) and NaN too.
TEST(VulkanExtract, BatchesOfIsovaluesEqualSeparateExtractions) {
    static VulkanExtractor slabbed(VulkanOptions{"", true, 4096, true});
    Extractor cpu(ExtractorOptions{.backend = Backend::cpu, .cpu = {.threads = 2}});
    Extractor gpu(ExtractorOptions{.backend = Backend::vulkan, .vulkan = {.validation = true}});
    const std::vector<double> isovalues = {0.1, -0.3, 0.1, 5.0, 0.0};  // a repeat, and one above every value: an empty mesh
    auto same = [&](const ScalarField& field, bool pure, const std::string& what) {
        const ExtractOptions options{.isovalue = 99, .pure_hull = pure};  // the batch's isovalues replace it
        for (VulkanExtractor* x : {&extractor(), &slabbed}) {
            std::vector<Mesh> meshes;
            std::vector<ExtractStats> stats;
            VulkanPassTimes times;
            ASSERT_NO_THROW(x->extract_batch(field, isovalues, options, meshes, &stats, &times)) << what;
            ASSERT_EQ(meshes.size(), isovalues.size());
            ASSERT_EQ(stats.size(), isovalues.size());
            EXPECT_EQ(times.uploads, times.slabs) << what;  // not one an isovalue
            // Each generation shares a submission with the next classification, up to 4D.
            const int n = static_cast<int>(isovalues.size());
            EXPECT_EQ(times.submissions, times.slabs * (field.shape.dim <= 4 ? n + 1 : 3 * n)) << what;
            if (x == &slabbed && field.shape.dim > 1) {
                EXPECT_GE(times.slabs, 3) << what;
            }
            for (size_t k = 0; k < isovalues.size(); ++k) {
                ExtractOptions one = options;
                one.isovalue = isovalues[k];
                ExtractStats cpu_stats;
                const Mesh want = extract_cpu(field, one, {}, &cpu_stats);
                ASSERT_TRUE(same_mesh(meshes[k], want)) << what << ", isovalue " << isovalues[k];
                EXPECT_EQ(stats[k].active_cells, cpu_stats.active_cells) << what;
                EXPECT_EQ(stats[k].cells, cpu_stats.cells) << what;
            }
            EXPECT_EQ(meshes[3].num_simplices(), 0u);
        }
        for (Extractor* x : {&cpu, &gpu}) {
            std::vector<Mesh> meshes(7);  // resized to the batch
            ASSERT_NO_THROW(x->extract_batch(field, isovalues, options, meshes)) << what;
            ASSERT_EQ(meshes.size(), isovalues.size());
            for (size_t k = 0; k < isovalues.size(); ++k) {
                ExtractOptions one = options;
                one.isovalue = isovalues[k];
                ASSERT_TRUE(same_mesh(meshes[k], extract_cpu(field, one))) << what << ", backend " << backend_name(x->backend()) << ", isovalue " << isovalues[k];
                EXPECT_TRUE(valid_mesh(meshes[k], field.shape, missing_vertices(field))) << what;
            }
        }
    };
    for (const GridShape& s : {shape_of({40}), shape_of({67, 40}), shape_of({13, 11, 17}), shape_of({7, 6, 5, 12}), shape_of({4, 3, 4, 3, 9})}) {
        auto v = test::random_values<float>(s, 31 + s.dim);
        same(ScalarField::dense(s, ScalarType::f32, v.data()), false, std::to_string(s.dim) + "D");
        test::punch_nan(v, 5, 41);
        same(ScalarField::dense(s, ScalarType::f32, v.data()), s.dim == 3, std::to_string(s.dim) + "D with NaN");
    }
    GridShape rect = shape_of({9, 8, 12});
    rect.coordinates[1] = {0, 0.5, 0.75, 2, 2.5, 4, 4.25, 7};
    rect.spacing[2] = -rect.spacing[2];  // mirrored: the winding flipped on the host
    const auto r = test::random_values<double>(rect, 3);
    same(ScalarField::dense(rect, ScalarType::f64, r.data()), false, "rectilinear");
    // An empty batch gives no meshes; layer levels are refused.
    std::vector<Mesh> none(2);
    gpu.extract_batch(ScalarField::dense(rect, ScalarType::f64, r.data()), {}, {}, none);
    EXPECT_TRUE(none.empty());
    const double levels[2] = {0, 1};
    EXPECT_THROW(cpu.extract_batch(ScalarField::dense(rect, ScalarType::f64, r.data()), isovalues, {.layer_levels = levels}, none), std::invalid_argument);
    EXPECT_THROW(gpu.extract_batch(ScalarField::dense(rect, ScalarType::f64, r.data()), isovalues, {.layer_levels = levels}, none), std::invalid_argument);
}

// A list of fields pipelined (prefetch): each next field uploaded on a thread of its own
// (staged: its copy to device memory signalling the upload timeline that the passes wait for)
// while the one before is extracted. Every mesh is the CPU's, whatever the order of prefetches
// and extractions, and the extraction of a prefetched field uploads nothing more.
TEST(VulkanExtract, PrefetchedFieldsEqualTheCpuReference) {
    // Sizes that grow and shrink, so that the two field buffers alternate and are remade.
    const std::vector<GridShape> shapes = {shape_of({31, 29, 23}), shape_of({13, 11, 17}), shape_of({45, 41, 39}), shape_of({7, 6, 5, 12}),
                                           shape_of({40, 33}), shape_of({33, 31, 35})};
    std::vector<std::vector<float>> values;
    std::vector<ScalarField> fields;
    for (size_t k = 0; k < shapes.size(); ++k) {
        values.push_back(test::random_values<float>(shapes[k], 50 + k));
        if (k % 2) test::punch_nan(values.back(), 7, 60 + k);
    }
    for (size_t k = 0; k < shapes.size(); ++k) fields.push_back(ScalarField::dense(shapes[k], ScalarType::f32, values[k].data()));
    const ExtractOptions options{.isovalue = 0.1};
    std::vector<Mesh> cpu;
    for (const ScalarField& f : fields) cpu.push_back(extract_cpu(f, options));
    VulkanExtractor unified(VulkanOptions{"", true});
    VulkanExtractor staged(VulkanOptions{"", true, 0, true});
    for (VulkanExtractor* x : {&unified, &staged}) {
        const std::string way = x == &staged ? "staged" : "unified";
        auto expect = [&](size_t k, int ahead, const std::string& what) {
            Mesh gpu;
            VulkanPassTimes times;
            ASSERT_NO_THROW(x->extract(fields[k], options, gpu, nullptr, &times)) << way << ", " << what;
            ASSERT_TRUE(same_mesh(gpu, cpu[k])) << way << ", " << what << ", field " << k;
            EXPECT_EQ(times.uploads, 1) << way << ", " << what;
            EXPECT_EQ(times.uploads_ahead, ahead) << way << ", " << what << ", field " << k;
        };
        // The pipeline: field k + 1 prefetched before field k is extracted.
        ASSERT_TRUE(x->prefetch(fields[0]));
        for (size_t k = 0; k < fields.size(); ++k) {
            if (k + 1 < fields.size()) EXPECT_TRUE(x->prefetch(fields[k + 1]));
            expect(k, 1, "in a pipeline");
        }
        // A field between a prefetch and its extraction uses the other buffer.
        ASSERT_TRUE(x->prefetch(fields[2]));
        expect(1, 0, "between");
        expect(4, 0, "between");
        expect(2, 1, "after two between");
        // Two can be pending; a third drops the older (uploaded then as any field), and so does
        // an extraction of a field not pending while two are.
        ASSERT_TRUE(x->prefetch(fields[3]));
        ASSERT_TRUE(x->prefetch(fields[5]));
        ASSERT_TRUE(x->prefetch(fields[1]));
        expect(3, 0, "dropped by a third");
        expect(5, 0, "dropped by an extraction");
        expect(1, 1, "the newest");
        // Other isovalues of a prefetched field.
        ASSERT_TRUE(x->prefetch(fields[0]));
        const std::vector<double> isovalues = {0.1, -0.2, 0.35};
        std::vector<Mesh> meshes;
        VulkanPassTimes times;
        ASSERT_NO_THROW(x->extract_batch(fields[0], isovalues, options, meshes, nullptr, &times)) << way;
        EXPECT_EQ(times.uploads, 1);
        EXPECT_EQ(times.uploads_ahead, 1);
        for (size_t k = 0; k < isovalues.size(); ++k)
            EXPECT_TRUE(same_mesh(meshes[k], extract_cpu(fields[0], {.isovalue = isovalues[k]}))) << way << ", batch isovalue " << isovalues[k];
        // Dropped prefetches: the field's data may change after them, and its extraction
        // uploads it again (a prefetch still taken would give the mesh of the old values).
        ASSERT_TRUE(x->prefetch(fields[2]));
        ASSERT_TRUE(x->prefetch(fields[3]));
        x->drop_prefetches();
        std::vector<float> before = values[2];
        for (float& v : values[2]) v = -v;
        {
            Mesh gpu;
            VulkanPassTimes t;
            ASSERT_NO_THROW(x->extract(fields[2], options, gpu, nullptr, &t)) << way;
            EXPECT_TRUE(same_mesh(gpu, extract_cpu(fields[2], options))) << way << ", after drop_prefetches";
            EXPECT_EQ(t.uploads_ahead, 0) << way;
        }
        values[2] = before;
        // One left pending: the extractor waits for it as it goes.
        ASSERT_TRUE(x->prefetch(fields[1]));
    }
    // A field of several slabs is uploaded slab by slab as its extraction reaches it.
    VulkanExtractor slabbed(VulkanOptions{"", true, 4096, true});
    EXPECT_FALSE(slabbed.prefetch(fields[1]));
    Mesh gpu;
    VulkanPassTimes times;
    ASSERT_NO_THROW(slabbed.extract(fields[1], options, gpu, nullptr, &times));
    EXPECT_GT(times.slabs, 1);
    EXPECT_EQ(times.uploads_ahead, 0);
    EXPECT_TRUE(same_mesh(gpu, cpu[1]));
    // Through Extractor; the CPU reads the field where it is.
    Extractor on_gpu(ExtractorOptions{.backend = Backend::vulkan, .vulkan = {.validation = true}});
    Extractor on_cpu(ExtractorOptions{.backend = Backend::cpu});
    EXPECT_TRUE(on_gpu.prefetch(fields[4]));
    EXPECT_FALSE(on_cpu.prefetch(fields[4]));
    EXPECT_TRUE(same_mesh(on_gpu.extract(fields[4], options), cpu[4]));
    EXPECT_EQ(on_gpu.last_pass_times()->uploads_ahead, 1);
}

// Slabs of a larger grid (an MPI rank's part, core/slabs.hpp): each slab given a copy of its
// reach's layers alone, extracted in the engine's own slabs (a few layers a binding, staged),
// gives the CPU's SlabMesh byte for byte: its owned vertices, its simplices by ids counting
// from its first vertex, and the positions of the next slab's vertices that they name.
TEST(VulkanExtract, SlabsOfALargerGridEqualTheCpuSlabs) {
    static VulkanExtractor slabbed(VulkanOptions{"", true, 4096, true});
    VulkanExtractor whole_binding(VulkanOptions{"", true});
    for (const GridShape& s : {shape_of({131, 13}), shape_of({13, 11, 19}), shape_of({7, 6, 5, 14}), shape_of({4, 3, 4, 3, 9})}) {
        auto v = test::random_values<float>(s, 31 + s.dim);
        test::punch_nan(v, 3, 37);
        const int d = s.dim;
        int64_t layer = 1;
        for (int a = 0; a + 1 < d; ++a) layer *= s.size[a];
        for (const int parts : {1, 2, 3, 5, int(s.size[d - 1]) + 2}) {
            const std::vector<int64_t> b = split_layers(s, parts);
            ExtractWorkspace ws;
            for (int k = 0; k < parts; ++k) {
                const std::string what = std::to_string(d) + "D, slab " + std::to_string(k) + " of " + std::to_string(parts);
                const int64_t first = b[size_t(k)], end = b[size_t(k) + 1];
                const SlabReach r = slab_reach(s, first, end);
                std::vector<float> held(v.begin() + r.first * layer, v.begin() + (r.last + 1) * layer);
                GridShape held_shape = s;
                held_shape.size[d - 1] = r.last - r.first + 1;
                const HeldLayers layers{ScalarField::dense(held_shape, ScalarType::f32, held.data()), r.first};
                SlabMesh want;
                ExtractStats want_stats;
                extract_slab(s, layers, {.isovalue = 0.1}, {}, first, end, want, ws, &want_stats);
                for (VulkanExtractor* x : {&slabbed, &whole_binding}) {
                    SlabMesh got;
                    ExtractStats stats;
                    ASSERT_NO_THROW(x->extract_slab(s, layers, {.isovalue = 0.1}, first, end, got, &stats)) << what;
                    ASSERT_TRUE(same_mesh(got.mesh, want.mesh)) << what;
                    EXPECT_EQ(got.owned_vertices, want.owned_vertices) << what;
                    ASSERT_EQ(got.shared_positions.size(), want.shared_positions.size()) << what;
                    if (!want.shared_positions.empty()) {  // (memcmp takes no null pointers, even for no bytes)
                        EXPECT_EQ(std::memcmp(got.shared_positions.data(), want.shared_positions.data(), want.shared_positions.size() * 4), 0) << what;
                    }
                    EXPECT_EQ(stats.cells, want_stats.cells) << what;
                    EXPECT_EQ(stats.active_cells, want_stats.active_cells) << what;
                }
            }
        }
    }
    // Layers not held, and slabs outside the grid, are refused.
    const GridShape s = shape_of({5, 4, 9});
    const std::vector<float> v(static_cast<size_t>(s.num_vertices()), 0.5f);
    SlabMesh out;
    EXPECT_THROW(slabbed.extract_slab(s, {ScalarField::dense(shape_of({5, 4, 3}), ScalarType::f32, v.data()), 0}, {.isovalue = 0.1}, 3, 5, out),
                 std::invalid_argument);
    EXPECT_THROW(slabbed.extract_slab(s, {ScalarField::dense(s, ScalarType::f32, v.data()), 0}, {.isovalue = 0.1}, 3, 9, out), std::invalid_argument);
}

// With no device named, the ranks of an MPI job on one node take the GPUs of the best type in
// turn (VulkanOptions::rank_on_node); rank 0, and a single process, the first as before.
TEST(VulkanExtract, RanksOnANodeTakeTheBestDevicesInTurn) {
    const std::vector<int> node = {3, 0, -1, 1, 0, 0};  // lavapipe, a GPU, an unusable one, an integrated GPU, two more GPUs
    EXPECT_EQ(gpu::pick_device(node, 0), 1);
    EXPECT_EQ(gpu::pick_device(node, 1), 4);
    EXPECT_EQ(gpu::pick_device(node, 2), 5);
    EXPECT_EQ(gpu::pick_device(node, 3), 1);
    EXPECT_EQ(gpu::pick_device({3}, 5), 0);  // one device for all
    EXPECT_EQ(gpu::pick_device({-1, -1}, 0), -1);
    EXPECT_EQ(gpu::pick_device({}, 0), -1);
}

// Degenerate grids: no surface, a single cell, an axis of one vertex, all missing.
TEST(VulkanExtract, DegenerateGridsEqualTheCpuReference) {
    std::vector<float> v(64, 1.0f);
    expect_same(ScalarField::dense(shape_of({4, 4, 4}), ScalarType::f32, v.data()), {.isovalue = 5.0}, "no surface");
    const std::vector<float> cube = {0, 1, 1, 0, 1, 0, 0, 1};
    expect_same(ScalarField::dense(shape_of({2, 2, 2}), ScalarType::f32, cube.data()), {.isovalue = 0.5}, "one cell");
    expect_same(ScalarField::dense(shape_of({5, 1, 4}), ScalarType::f32, v.data()), {.isovalue = 0.5}, "an axis of one vertex");
    // With bipolar edges along the other axes: no cell holds them, so no mesh vertex either.
    const auto noise = test::random_values<float>(shape_of({7, 1, 6}), 5);
    expect_same(ScalarField::dense(shape_of({7, 1, 6}), ScalarType::f32, noise.data()), {.isovalue = 0.0}, "bipolar edges, no cell");
    EXPECT_EQ(extract_cpu(ScalarField::dense(shape_of({7, 1, 6}), ScalarType::f32, noise.data()), {.isovalue = 0.0}).num_vertices(), 0u);
    std::vector<float> nan(27, std::nanf(""));
    expect_same(ScalarField::dense(shape_of({3, 3, 3}), ScalarType::f32, nan.data()), {.isovalue = 0.5}, "all missing");
    std::vector<float> line = {0, 1, 0, 1, 0};
    expect_same(ScalarField::dense(shape_of({5}), ScalarType::f32, line.data()), {.isovalue = 0.5}, "1D");
}

// `--backend auto` asks this before creating a device: it must agree with the default choice.
TEST(VulkanExtract, HardwareDevicePresenceMatchesTheDefaultChoice) {
    EXPECT_EQ(vulkan_hardware_device_present(), !extractor().software_device());
}

// 5D and 6D: cases read back, lazy entries filled on the host, a compact table uploaded.
TEST(VulkanExtract, FiveAndSixDimensionsEqualTheCpuReference) {
    const std::vector<GridShape> shapes = {shape_of({3, 4, 3, 5, 3}), shape_of({7, 5, 4, 3, 5}), shape_of({3, 3, 3, 2, 3, 3}),
                                           shape_of({4, 3, 3, 3, 3, 4})};
    for (const auto& s : shapes)
        for (uint64_t seed = 1; seed <= 2; ++seed) {
            const auto v = test::random_values<float>(s, seed * 7 + s.dim);
            for (bool pure : {false, true})
                expect_same(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.05 * static_cast<double>(seed), .pure_hull = pure},
                            std::to_string(s.dim) + "D seed " + std::to_string(seed) + (pure ? " pure" : ""));
        }
    // NaN holes in 5D and 6D, and 6D rows of two sign words (31 and 33 vertices: a 6D cell has
    // up to 64 corners and many simplices, which the passes walk without long loops; lavapipe
    // ends an invocation's loops after 65,535 iterations in all).
    for (const GridShape& s : {shape_of({5, 4, 4, 3, 4}), shape_of({31, 3, 3, 3, 3, 3}), shape_of({33, 3, 3, 2, 3, 3})}) {
        auto v = test::random_values<double>(s, 11);
        expect_same(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.0}, std::to_string(s.dim) + "D, rows of " + std::to_string(s.size[0]));
        test::punch_nan(v, 0, 29);
        expect_same(ScalarField::dense(s, ScalarType::f64, v.data()), {.isovalue = 0.0}, std::to_string(s.dim) + "D NaN holes");
    }
}

// Device faults, injected (ISOHULL_VULKAN_FAULT, read when a device is made): out of device
// memory is retried in smaller slabs and gives the CPU's bytes, or a clear error when no slab is
// small enough; a lost device and one that never finishes are errors naming the device, never
// a wait without end.
struct InjectedFault {
    InjectedFault(const char* fault, const char* timeout = nullptr) {
        setenv("ISOHULL_VULKAN_FAULT", fault, 1);
        if (timeout) setenv("ISOHULL_VULKAN_TIMEOUT", timeout, 1);
    }
    ~InjectedFault() {
        unsetenv("ISOHULL_VULKAN_FAULT");
        unsetenv("ISOHULL_VULKAN_TIMEOUT");
    }
};

std::string error_of(const ScalarField& f, Mesh& out) {
    try {
        VulkanExtractor x(VulkanOptions{"", true});
        x.extract(f, {.isovalue = 0.1}, out);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "no error";
}

TEST(VulkanExtract, OutOfDeviceMemoryIsRetriedInSmallerSlabs) {
    const GridShape s = test::centered_cube(3, 96);  // 3.5 MB of floats
    const auto v = test::squared_distance<float>(s);
    const ScalarField f = ScalarField::dense(s, ScalarType::f32, v.data());
    const Mesh cpu = extract_cpu(f, {.isovalue = 0.1});
    {
        const InjectedFault fault("oom-above=2097152");  // no buffer over 2 MiB
        VulkanExtractor x(VulkanOptions{"", true});
        Mesh gpu;
        VulkanPassTimes times;
        ASSERT_NO_THROW(x.extract(f, {.isovalue = 0.1}, gpu, nullptr, &times));
        EXPECT_TRUE(same_mesh(gpu, cpu));
        EXPECT_GT(times.slabs, 1);
    }
    const InjectedFault fault("oom-above=4096");  // smaller than any slab can be
    Mesh out;
    const std::string e = error_of(f, out);
    EXPECT_NE(e.find("out of memory for a buffer of"), std::string::npos) << e;
    EXPECT_NE(e.find("even in slabs of"), std::string::npos) << e;
}

TEST(VulkanExtract, LostAndHungDevicesAreErrors) {
    const GridShape s = shape_of({20, 18, 16});
    const auto v = test::random_values<float>(s, 22);
    const ScalarField f = ScalarField::dense(s, ScalarType::f32, v.data());
    Mesh out;
    {
        const InjectedFault fault("device-lost");
        const std::string e = error_of(f, out);
        EXPECT_NE(e.find("was lost (VK_ERROR_DEVICE_LOST)"), std::string::npos) << e;
    }
    // A field uploaded ahead, staged: the copy's submission fails on its own thread, and the
    // extraction that takes it says so.
    auto ahead_error = [&] {
        try {
            VulkanExtractor x(VulkanOptions{"", true, 0, true});
            EXPECT_TRUE(x.prefetch(f));
            x.extract(f, {.isovalue = 0.1}, out);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    {
        const InjectedFault fault("device-lost");
        const std::string e = ahead_error();
        EXPECT_NE(e.find("was lost (VK_ERROR_DEVICE_LOST)"), std::string::npos) << e;
    }
    const InjectedFault fault("hang", "0.25");
    const auto start = std::chrono::steady_clock::now();
    const std::string e = error_of(f, out);
    EXPECT_NE(e.find("did not finish its work in 0.25 s, taken as hung"), std::string::npos) << e;
    const std::string ahead = ahead_error();
    EXPECT_NE(ahead.find("did not finish its work in 0.25 s, taken as hung"), std::string::npos) << ahead;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));  // not a wait without end
}

// Layer levels (the interval volume's lifted field, read from f with a last axis of stride 0):
// the shaders get the layered signs from Extractor, and the host places the vertices. Plain
// VulkanExtractor takes one isovalue.
TEST(VulkanExtract, LayerLevelsThroughExtractorEqualTheCpuReference) {
    ExtractorOptions options;
    options.backend = Backend::vulkan;
    options.cpu.threads = 2;
    options.vulkan.validation = true;
    Extractor gpu(options);
    auto lifted = [](GridShape s, const void* data, ScalarType type, int64_t layers) { return test::layered_view(ScalarField::dense(s, type, data), layers); };
    GridShape rect = shape_of({13, 9, 7});
    rect.coordinates[1] = {0, 0.5, 2, 2.25, 3, 7, 7.5, 8, 12};
    rect.spacing[2] = -rect.spacing[2];
    auto holed = test::random_values<float>(rect, 3);
    test::punch_nan(holed, 5, 23);
    const double three[] = {-0.3, 0.1, 0.4}, two[] = {-0.2, 0.3};
    for (bool below : {false, true}) {
        const std::string what = below ? " below" : "";
        const ScalarField f = lifted(rect, holed.data(), ScalarType::f32, 3);
        const ExtractOptions o{.layer_levels = three, .layers_below = below};
        Mesh got;
        ASSERT_NO_THROW(gpu.extract(f, o, got)) << what;
        ASSERT_TRUE(same_mesh(got, extract_cpu(f, o))) << "3D, rectilinear, mirrored, NaN" << what;
        const GridShape s4 = shape_of({6, 5, 4, 5});
        const auto v4 = test::random_values<double>(s4, 8);
        const ScalarField f4 = lifted(s4, v4.data(), ScalarType::f64, 2);
        const ExtractOptions o4{.layer_levels = two, .layers_below = below};
        ASSERT_NO_THROW(gpu.extract(f4, o4, got)) << what;
        ASSERT_TRUE(same_mesh(got, extract_cpu(f4, o4))) << "4D (5D lifted)" << what;
    }
    Mesh refused;
    EXPECT_THROW(extractor().extract(lifted(rect, holed.data(), ScalarType::f32, 2), {.layer_levels = two}, refused), std::invalid_argument);
}

}  // namespace
}  // namespace isohull
