// Time series: frames stacked as a last axis, in name order, at given times; frames that do not
// match, bad times and empty patterns are one-line errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include <isohull/cpu/extract.hpp>
#include <isohull/io/volume.hpp>

#include "support/mesh_compare.hpp"
#include "support/npy_bytes.hpp"
#include "support/temp_files.hpp"

namespace isohull {
namespace {

class TimeSeries : public test::TempFiles {
protected:
    // A float .npy of the given numpy shape (C order) or of its transpose stored in Fortran order.
    std::string npy(const std::string& name, const std::vector<int64_t>& shape, const std::vector<float>& values, bool fortran = false) {
        return write(name, test::npy_bytes("<f4", test::npy_shape(shape), fortran, test::float_bytes(values)));
    }
};

// A sphere moving along x over time, sampled at (x, y, z, t) on 9 x 8 x 7 x 5 vertices.
float moving_sphere(int x, int y, int z, int t) {
    const float cx = 2.0f + 0.9f * static_cast<float>(t);
    return (x - cx) * (x - cx) + (y - 3.5f) * (y - 3.5f) + (z - 3.0f) * (z - 3.0f);
}

TEST_F(TimeSeries, FramesStackInNameOrderAsTheLastAxis) {
    std::vector<float> all;
    for (int t = 0; t < 5; ++t) {
        std::vector<float> frame;
        for (int z = 0; z < 7; ++z)
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 9; ++x) frame.push_back(moving_sphere(x, y, z, t));
        all.insert(all.end(), frame.begin(), frame.end());
        if (t == 3) {  // stored in Fortran order: the series must still come out dense
            std::vector<float> f(frame.size());
            for (int z = 0; z < 7; ++z)
                for (int y = 0; y < 8; ++y)
                    for (int x = 0; x < 9; ++x) f[(x * 8 + y) * 7 + z] = frame[(z * 8 + y) * 9 + x];
            npy("f" + std::to_string(t) + ".npy", {7, 8, 9}, f, true);
        } else {
            npy("f" + std::to_string(t) + ".npy", {7, 8, 9}, frame);
        }
    }
    const auto files = time_series_files((dir / "f*.npy").string());
    ASSERT_EQ(files.size(), 5u);
    EXPECT_EQ(std::filesystem::path(files[0]).filename(), "f0.npy");
    for (int threads : {1, 3}) {
        const Volume series = read_time_series(files, {0, 0.5, 1, 2, 4}, {.threads = threads});
        ASSERT_EQ(series.shape.dim, 4);
        EXPECT_EQ(series.shape.size[3], 5);
        ASSERT_EQ(series.data.size(), all.size() * 4);
        EXPECT_EQ(std::memcmp(series.data.data(), all.data(), all.size() * 4), 0) << threads << " threads";
        EXPECT_EQ(series.shape.coordinates[3], (std::vector<double>{0, 0.5, 1, 2, 4}));
        const Mesh m = extract_cpu(series.field(), {.isovalue = 6.0});
        EXPECT_TRUE(test::valid_mesh(m, series.shape));
        const Volume whole = read_npy(npy("whole.npy", {5, 7, 8, 9}, all));
        GridShape uneven = whole.shape;
        uneven.coordinates[3] = {0, 0.5, 1, 2, 4};
        EXPECT_TRUE(test::same_mesh(m, extract_cpu(ScalarField::dense(uneven, ScalarType::f32, whole.data.data()), {.isovalue = 6.0})));
        // ReadOptions::layers: frames 1 to 3 alone, the Fortran-order one among them.
        const Volume part = read_time_series(files, {0, 0.5, 1, 2, 4},
                                             {.threads = threads, .layers = [](const GridShape&) { return std::pair<int64_t, int64_t>(1, 3); }});
        EXPECT_EQ(part.first_layer, 1);
        EXPECT_EQ(part.held_layers, 3);
        ASSERT_EQ(part.data.size(), 3 * all.size() / 5 * 4);
        EXPECT_EQ(std::memcmp(part.data.data(), all.data() + all.size() / 5, part.data.size()), 0);
    }
}

TEST_F(TimeSeries, BadSeriesAreOneLineErrors) {
    const std::vector<float> a(9 * 8 * 7, 1.0f), b(9 * 8 * 6, 1.0f);
    const std::string p0 = npy("a0.npy", {7, 8, 9}, a), p1 = npy("a1.npy", {6, 8, 9}, b), p2 = npy("a2.npy", {7, 8, 9}, a);
    const std::string mismatch = error_of([&] { read_time_series({p0, p1}); });
    EXPECT_NE(mismatch.find("a1.npy: a 9x8x6 f32 frame, unlike the 9x8x7 f32 of"), std::string::npos) << mismatch;
    EXPECT_NE(error_of([&] { read_time_series({p0, p2}, {1, 1}); }).find("not strictly monotonic"), std::string::npos);
    EXPECT_NE(error_of([&] { read_time_series({p0, p2}, {1}); }).find("1 times for 2 frames"), std::string::npos);
    EXPECT_NE(error_of([&] { time_series_files((dir / "none*.nrrd").string()); }).find("no files match"), std::string::npos);
    for (const std::string& e : {mismatch, error_of([&] { time_series_files((dir / "x*").string()); })}) EXPECT_EQ(e.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace isohull
