// extract --at-t on real data with large time coordinates (the ocean file's months are hours,
// thousands of them; the command extracts in index time, where float positions are finest): at
// every stored month the command's slice is that month's own (pure-hull) 3D extraction, the
// same vertices bit for bit and the same oriented triangles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <utility>
#include <vector>
#include <string>

#include <isohull/cpu/extract.hpp>
#include <isohull/io/volume.hpp>

#include "slice/slice_support.hpp"
#include "support/climate_files.hpp"
#include "support/temp_files.hpp"

namespace isohull {
namespace {

// A 3D OFF file as a mesh; "%.9g" text reads back as the same floats.
Mesh read_off(const std::string& path) {
    std::ifstream in(path);
    std::string magic;
    uint64_t nv = 0, nf = 0, ne = 0;
    in >> magic >> nv >> nf >> ne;
    Mesh m;
    m.dim = 3;
    m.positions.resize(nv * 3);
    for (float& x : m.positions) {
        std::string word;
        in >> word;
        x = std::strtof(word.c_str(), nullptr);
    }
    m.simplices.resize(nf * 3);
    for (uint64_t f = 0; f < nf; ++f) {
        int corners = 0;
        in >> corners >> m.simplices[3 * f] >> m.simplices[3 * f + 1] >> m.simplices[3 * f + 2];
        if (corners != 3) ADD_FAILURE() << path << ": a face of " << corners << " corners";
    }
    if (magic != "OFF" || !in) ADD_FAILURE() << path << ": not a readable OFF file";
    return m;
}

// A mesh up to the order of its vertices and simplices, as multisets: a vertex by its
// position's bits, a triangle by its corners' sorted and the parity of the sort. Multisets,
// since the month's own surface has crossings a hair from a grid vertex that round onto it:
// several vertices at one position, in the slice and in the 3D extraction alike.
struct MeshMultiset {
    std::multiset<test::PointBits> vertices;
    std::multiset<std::pair<std::vector<test::PointBits>, int>> triangles;
    bool operator==(const MeshMultiset&) const = default;
};

MeshMultiset multiset_of(const Mesh& m) {
    MeshMultiset s;
    for (uint64_t v = 0; v < m.num_vertices(); ++v) s.vertices.insert(test::point_bits(m, v));
    for (uint64_t t = 0; t < m.num_simplices(); ++t) {
        std::vector<test::PointBits> corners;
        for (int j = 0; j < 3; ++j) corners.push_back(test::point_bits(m, m.simplices[t * 3 + j]));
        int parity = 0;
        for (size_t a = 1; a < corners.size(); ++a)
            for (size_t b = a; b > 0 && corners[b - 1] > corners[b]; --b) std::swap(corners[b - 1], corners[b]), parity ^= 1;
        s.triangles.emplace(corners, parity);
    }
    return s;
}

// The first float at or above iso that no sample of v equals.
double isovalue_off(const Volume& v, double iso) {
    const auto* x = static_cast<const float*>(v.field().data);
    std::vector<float> values;
    for (int64_t i = 0; i < v.shape.num_vertices(); ++i)
        if (!std::isnan(x[i])) values.push_back(x[i]);
    std::sort(values.begin(), values.end());
    float f = static_cast<float>(iso);
    while (std::binary_search(values.begin(), values.end(), f)) f = std::nextafter(f, HUGE_VALF);
    return f;
}

using AtTMonths = test::TempFiles;

TEST_F(AtTMonths, OceanTemperatureAtEveryMonthIsThatMonthsOwnSurface) {
    const std::string p = test::climate_file("ocean_atlas_subset.nc");
    if (p.empty()) GTEST_SKIP() << "no ocean_atlas_subset.nc (tests/data/fetch.sh fetches it)";
    const Volume v = read_volume(p, {}, "", {.threads = 2, .variable = "TEMP"});
    ASSERT_EQ(v.shape.dim, 4);
    ASSERT_EQ(v.field().type, ScalarType::f32);
    ASSERT_GT(v.shape.coordinate(3, 11), 1000.0);  // the large times this is about
    // An isovalue whose float is no value of the file: where a value equals float(iso) the
    // extractor's float interpolation puts a crossing on that grid vertex exactly, though the
    // vertex is on one side of iso; on a time edge that is a mesh vertex on the plane t = t_k
    // off its grid layer, which the slice perturbs away (slice.hpp) while the month's own
    // extraction keeps it at the grid vertex. (10.0037 is such a value here; 10.01 is too.)
    const double iso = isovalue_off(v, 10.0037);
    for (int64_t month = 0; month < v.shape.size[3]; ++month) {
        char t[32];
        std::snprintf(t, sizeof t, "%.17g", v.shape.coordinate(3, month));
        const std::string out = path("month" + std::to_string(month) + ".off");
        char iso_text[32];
        std::snprintf(iso_text, sizeof iso_text, "%.17g", iso);
        const std::string command = std::string("'") + ISOHULL_CLI + "' extract '" + p + "' --var TEMP --iso " + iso_text + " --threads 2 --quiet --at-t " + t + " --out '" + out + "'";
        ASSERT_EQ(std::system(command.c_str()), 0) << command;
        const Mesh own = extract_cpu(test::facet_of(v.field(), 3, month), {.isovalue = iso, .pure_hull = true});
        const Mesh at = read_off(out);
        EXPECT_GT(own.num_simplices(), 0u);
        EXPECT_EQ(at.num_vertices(), own.num_vertices()) << "month " << month;
        EXPECT_TRUE(multiset_of(at) == multiset_of(own)) << "month " << month << " (t = " << t << ")";
    }
}

}  // namespace
}  // namespace isohull
