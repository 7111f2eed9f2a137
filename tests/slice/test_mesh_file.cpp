// The sliceable mesh file (.ihmesh): round trips, and damaged files refused with one line that
// names the file, before anything is allocated.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <isohull/cpu/extract.hpp>
#include <isohull/slice/mesh_file.hpp>
#include <isohull/slice/slice.hpp>

#include "support/fields.hpp"
#include "support/mesh_compare.hpp"
#include "support/temp_files.hpp"

namespace isohull {
namespace {

class MeshFile : public test::TempFiles {
protected:
    static std::string bytes_of(const std::string& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }
};

Mesh random_mesh(const GridShape& s, uint64_t seed) {
    const auto v = test::random_values<float>(s, seed);
    return extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.05});
}

TEST_F(MeshFile, RoundTripsEveryDimensionAndSlicesAlike) {
    for (const GridShape& s : {test::shape_of({9, 8}), test::shape_of({6, 5, 7, 4}, test::Placement::skewed), test::shape_of({4, 3, 4, 3, 4})}) {
        const Mesh m = random_mesh(s, 3);
        const std::string p = path(std::to_string(s.dim) + "d.ihmesh");  // "m" + to_string draws GCC 12's -Wrestrict false alarm
        write_sliceable_mesh(p, m, s);
        EXPECT_EQ(std::filesystem::file_size(p),
                  192 + 8 * (s.size[s.dim - 1] + 1) + 8 * m.simplices.size() + 8 * m.num_vertices() + (4 * m.positions.size() + 7) / 8 * 8);
        const SliceableMesh r = read_sliceable_mesh(p);
        EXPECT_TRUE(test::same_mesh(r.mesh, m)) << s.dim;
        EXPECT_EQ(r.grid.dim, s.dim);
        for (int a = 0; a < s.dim; ++a) {
            EXPECT_EQ(r.grid.size[a], s.size[a]);
            EXPECT_EQ(r.grid.spacing[a], s.spacing[a]);
            EXPECT_EQ(r.grid.origin[a], s.origin[a]);
        }
        EXPECT_EQ(r.layers, layer_offsets(m, s));
        const double t = s.origin[s.dim - 1] + 1.3 * s.spacing[s.dim - 1];
        EXPECT_TRUE(test::same_mesh(slice_time(r.mesh, r.grid, r.layers, t), slice_time(m, s, layer_offsets(m, s), t)));
    }
    // Rectilinear axes travel with the file: the slices at uneven times are the same.
    GridShape r = test::shape_of({6, 5, 7, 5}, test::Placement::skewed);
    r.coordinates[3] = {0, 0.5, 2, 2.25, 7};
    r.coordinates[0] = {9, 8, 6, 5, 1, 0};
    const Mesh rm = random_mesh(r, 5);
    write_sliceable_mesh(path("r.ihmesh"), rm, r);
    const SliceableMesh back = read_sliceable_mesh(path("r.ihmesh"));
    EXPECT_EQ(back.grid.coordinates, r.coordinates);
    EXPECT_TRUE(test::same_mesh(slice_time(back.mesh, back.grid, back.layers, 2.1), slice_time(rm, r, layer_offsets(rm, r), 2.1)));
    // An empty mesh (no crossing) is a file too.
    const GridShape s = test::shape_of({3, 3, 3});
    Mesh empty;
    empty.dim = 3;
    write_sliceable_mesh(path("empty.ihmesh"), empty, s);
    EXPECT_EQ(read_sliceable_mesh(path("empty.ihmesh")).mesh.num_simplices(), 0u);
}

TEST_F(MeshFile, DamagedFilesGiveOneLineNamingThem) {
    const GridShape s = test::shape_of({6, 5, 7, 4});
    const Mesh m = random_mesh(s, 5);
    const std::string good = path("good.ihmesh");
    write_sliceable_mesh(good, m, s);
    const std::string bytes = bytes_of(good);
    auto damaged = [&](const std::string& name, size_t at, const void* value, size_t n) {
        std::string b = bytes;
        std::memcpy(b.data() + at, value, n);
        return write(name, b);
    };
    const uint32_t version = 2, dim = 7;
    const uint64_t huge = uint64_t(1) << 60, layers = 9, bad_vertex = m.num_vertices();
    const int64_t no_vertices = 0;
    const uint64_t simplices_at = 192 + 8 * 5;
    const uint64_t edges_at = simplices_at + 8 * m.simplices.size();
    const struct {
        std::string file, message;
    } cases[] = {
        {write("truncated.ihmesh", bytes.substr(0, bytes.size() - 5)), "need another file size"},
        {write("short.ihmesh", bytes.substr(0, 100)), "shorter than the 192-byte header"},
        {write("empty.ihmesh", ""), "shorter than the 192-byte header"},
        {write("magic.ihmesh", "XSOHULLM" + bytes.substr(8)), "bad magic"},
        {damaged("version.ihmesh", 8, &version, 4), "format version 2"},
        {damaged("dim.ihmesh", 12, &dim, 4), "dimension 7 out of range"},
        {damaged("axis.ihmesh", 16 + 8, &no_vertices, 8), "grid axis 1 has 0 vertices"},
        {damaged("huge.ihmesh", 160, &huge, 8), "need another file size"},
        {damaged("layers.ihmesh", 176, &layers, 8), "9 layer offsets for 4 time steps"},
        {damaged("vertex.ihmesh", simplices_at + 8, &bad_vertex, 8), "names vertex"},
        {damaged("edge.ihmesh", edges_at, &huge, 8), "outside the grid"},
        {damaged("offsets.ihmesh", 192 + 8, &huge, 8), "layer offsets do not match"},
        {path("missing.ihmesh"), "cannot open"},
    };
    for (const auto& c : cases) {
        const std::string e = error_of([&] { read_sliceable_mesh(c.file); });
        EXPECT_EQ(e.rfind(c.file + ": ", 0), 0u) << e;
        EXPECT_NE(e.find(c.message), std::string::npos) << c.file << ": " << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
}

TEST_F(MeshFile, AFailedWriteLeavesNoFile) {
    const GridShape s = test::shape_of({4, 4, 4});
    const Mesh m = random_mesh(s, 1);
    const std::string p = path("no/such/dir/m.ihmesh");
    const std::string e = error_of([&] { write_sliceable_mesh(p, m, s); });
    EXPECT_EQ(e.rfind(p + ": ", 0), 0u) << e;
    EXPECT_FALSE(std::filesystem::exists(p));
    // A mesh that does not fit the grid is refused before anything is written.
    EXPECT_THROW(write_sliceable_mesh(path("x.ihmesh"), m, test::shape_of({4, 4})), std::invalid_argument);
    EXPECT_FALSE(std::filesystem::exists(path("x.ihmesh")));
    for (const auto& f : std::filesystem::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << f.path();
}

}  // namespace
}  // namespace isohull
