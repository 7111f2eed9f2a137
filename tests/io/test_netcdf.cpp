// The NetCDF reader on files written here with libnetcdf's C API, in the classic format and
// as NetCDF-4/HDF5 (CDF-5 where classic lacks a type): axis order against the same array as a
// .npy, every numeric type, CF's missing and packed values, the choice of variable,
// coordinate variables, damaged files; and the two climate files of tests/data/fetch.sh when
// they are there (ISOHULL_DATA or ~/.cache/isohull-data).
#include <gtest/gtest.h>
#include <netcdf.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <isohull/cpu/extract.hpp>
#include <isohull/core/axis_coordinates.hpp>
#include <isohull/io/volume.hpp>
#include <isohull/slice/slice.hpp>

#include "slice/slice_support.hpp"
#include "support/climate_files.hpp"
#include "support/fields.hpp"
#include "support/mesh_compare.hpp"
#include "support/npy_bytes.hpp"
#include "support/temp_files.hpp"

namespace isohull {
namespace {

// A NetCDF file being written; closed (and so complete) by close() or the destructor.
class NcFile {
public:
    NcFile(const std::string& path, int mode) { expect(nc_create(path.c_str(), NC_CLOBBER | mode, &id_)); }
    ~NcFile() { close(); }
    void close() {
        if (id_ >= 0) nc_close(id_);
        id_ = -1;
    }
    int dim(const std::string& name, size_t length) {
        int d = -1;
        expect(nc_def_dim(id_, name.c_str(), length, &d));
        return d;
    }
    int var(const std::string& name, nc_type type, const std::vector<int>& dims) {
        int v = -1;
        expect(nc_def_var(id_, name.c_str(), type, static_cast<int>(dims.size()), dims.data(), &v));
        return v;
    }
    // A numeric attribute, stored as `type` (libnetcdf converts the values).
    void att(int var, const std::string& name, nc_type type, const std::vector<double>& values) {
        expect(nc_put_att_double(id_, var, name.c_str(), type, values.size(), values.data()));
    }
    void text_att(int var, const std::string& name, const std::string& text) {
        expect(nc_put_att_text(id_, var, name.c_str(), text.size(), text.data()));
    }
    void end_definitions() { expect(nc_enddef(id_)); }
    template <class T>
    void put(int var, const std::vector<T>& values) {
        expect(nc_put_var(id_, var, values.data()));
    }
    int id() const { return id_; }

private:
    static void expect(int status) { ASSERT_EQ(status, NC_NOERR) << nc_strerror(status); }
    int id_ = -1;
};

class NetcdfFiles : public test::TempFiles {
protected:
    // An error of one line that names the file and says `what`.
    static ::testing::AssertionResult fails_with(const std::string& error, const std::string& file, const std::string& what) {
        if (error.empty()) return ::testing::AssertionFailure() << "no error";
        if (error.find('\n') != std::string::npos) return ::testing::AssertionFailure() << "more than one line: " << error;
        if (error.rfind(file + ": ", 0) != 0) return ::testing::AssertionFailure() << "does not start with the file: " << error;
        if (error.find(what) == std::string::npos) return ::testing::AssertionFailure() << "does not say '" << what << "': " << error;
        return ::testing::AssertionSuccess();
    }
};

// A C-order .npy of float32 with NumPy shape `shape`.
void write_npy(const std::string& path, const std::vector<size_t>& shape, const std::vector<float>& values) {
    std::ofstream(path, std::ios::binary) << test::npy_bytes("<f4", test::npy_shape(shape), false, test::float_bytes(values));
}

// A sphere-ish field on a NumPy-shaped (Z, Y, X) grid, in C order.
std::vector<float> ball(size_t nz, size_t ny, size_t nx) {
    std::vector<float> v;
    for (size_t z = 0; z < nz; ++z)
        for (size_t y = 0; y < ny; ++y)
            for (size_t x = 0; x < nx; ++x) {
                const double dx = (x - 0.45 * nx) / nx, dy = (y - 0.5 * ny) / ny, dz = (z - 0.55 * nz) / nz;
                v.push_back(static_cast<float>(dx * dx + 2 * dy * dy + 3 * dz * dz));
            }
    return v;
}

TEST_F(NetcdfFiles, AxesInFileOrderWithTheLastAsAxisZeroLikeANpy) {
    const size_t nz = 5, ny = 6, nx = 7;
    const std::vector<float> values = ball(nz, ny, nx);
    write_npy(path("b.npy"), {nz, ny, nx}, values);
    const Volume npy = read_npy(path("b.npy"));
    const Mesh want = extract_cpu(npy.field(), {.isovalue = 0.1});
    ASSERT_GT(want.num_simplices(), 0u);
    for (int mode : {0, NC_NETCDF4}) {
        const std::string p = path(mode ? "b4.nc" : "b.nc");
        {
            NcFile f(p, mode);
            const int v = f.var("ball", NC_FLOAT, {f.dim("z", nz), f.dim("y", ny), f.dim("x", nx)});
            f.end_definitions();
            f.put(v, values);
        }
        const Volume nc = read_netcdf(p, "");
        ASSERT_EQ(nc.shape.dim, 3);
        EXPECT_EQ(nc.shape.size[0], 7);
        EXPECT_EQ(nc.shape.size[2], 5);
        EXPECT_EQ(nc.type, ScalarType::f32);
        EXPECT_EQ(nc.data, npy.data);
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(nc.shape.origin[a], 0.0);  // no coordinate variables: index coordinates
            EXPECT_EQ(nc.shape.spacing[a], 1.0);
            EXPECT_TRUE(nc.coordinates[a].empty());
        }
        const Mesh got = extract_cpu(nc.field(), {.isovalue = 0.1});
        EXPECT_TRUE(test::same_mesh(got, want)) << p;
        EXPECT_TRUE(test::valid_mesh(got, nc.shape)) << p;
        EXPECT_EQ(read_volume(p).data, npy.data) << p;  // by extension
    }
}

// One variable of NetCDF type `type` holding `values` (of its C type T), read back.
template <class T>
Volume round_trip(const std::string& p, int mode, nc_type type, const std::vector<T>& values) {
    {
        NcFile f(p, mode);
        const int v = f.var("v", type, {f.dim("y", 2), f.dim("x", values.size() / 2)});
        f.end_definitions();
        f.put(v, values);
    }
    return read_netcdf(p, "v");
}

template <class T>
void expect_type_kept(const std::string& p, int mode, nc_type type, ScalarType want) {
    const GridShape s = test::shape_of({3, 2});
    const std::vector<T> values = test::random_values<T>(s, 7);
    const Volume v = round_trip(p, mode, type, values);
    EXPECT_EQ(v.type, want) << p;
    ASSERT_EQ(v.data.size(), values.size() * sizeof(T)) << p;
    EXPECT_EQ(std::memcmp(v.data.data(), values.data(), v.data.size()), 0) << p;
}

TEST_F(NetcdfFiles, EveryNumericTypeKeepsItsWidthAndInt64BecomesF64WhenExact) {
    for (int mode : {NC_64BIT_DATA, NC_NETCDF4}) {
        const std::string m = mode == NC_NETCDF4 ? "4" : "5";
        expect_type_kept<int8_t>(path("i8." + m + ".nc"), mode, NC_BYTE, ScalarType::i8);
        expect_type_kept<uint8_t>(path("u8." + m + ".nc"), mode, NC_UBYTE, ScalarType::u8);
        expect_type_kept<int16_t>(path("i16." + m + ".nc"), mode, NC_SHORT, ScalarType::i16);
        expect_type_kept<uint16_t>(path("u16." + m + ".nc"), mode, NC_USHORT, ScalarType::u16);
        expect_type_kept<int32_t>(path("i32." + m + ".nc"), mode, NC_INT, ScalarType::i32);
        expect_type_kept<uint32_t>(path("u32." + m + ".nc"), mode, NC_UINT, ScalarType::u32);
        expect_type_kept<float>(path("f32." + m + ".nc"), mode, NC_FLOAT, ScalarType::f32);
        expect_type_kept<double>(path("f64." + m + ".nc"), mode, NC_DOUBLE, ScalarType::f64);

        const int64_t big = int64_t(1) << 53;
        const Volume i64 = round_trip<int64_t>(path("i64." + m + ".nc"), mode, NC_INT64, {-big, -1, 0, 1, 2, big});
        EXPECT_EQ(i64.type, ScalarType::f64);
        EXPECT_EQ(i64.field().value({0, 0}), -std::ldexp(1.0, 53));
        EXPECT_EQ(i64.field().value({2, 1}), std::ldexp(1.0, 53));
        const Volume u64 = round_trip<uint64_t>(path("u64." + m + ".nc"), mode, NC_UINT64, {0, 1, 2, 3, 4, uint64_t(big)});
        EXPECT_EQ(u64.type, ScalarType::f64);
        EXPECT_EQ(u64.field().value({1, 0}), 1.0);
        const std::string p = path("i64big." + m + ".nc");
        EXPECT_TRUE(fails_with(error_of([&] { round_trip<int64_t>(p, mode, NC_INT64, {0, 0, 0, 0, 0, big + 1}); }), p, "beyond 2^53"));
    }
    const std::string p = path("char.nc");
    {
        NcFile f(p, 0);
        const int v = f.var("name", NC_CHAR, {f.dim("n", 4)});
        f.end_definitions();
        f.put(v, std::vector<char>{'a', 'b', 'c', 'd'});
    }
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p, "name"); }), p, "variable 'name' is of type char, not a numeric type isohull reads"));
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p, ""); }), p, "no variable to read"));
}

TEST_F(NetcdfFiles, FillAndMissingValuesBecomeNaNAndTheirCellsProduceNothing) {
    const size_t nz = 6, ny = 7, nx = 8;
    std::vector<float> values = ball(nz, ny, nx), with_nan = values;
    for (size_t i = 5; i < values.size(); i += 23) {
        values[i] = i % 2 ? -1e34f : (i % 3 ? -999.0f : -888.0f);
        with_nan[i] = std::numeric_limits<float>::quiet_NaN();
    }
    for (int mode : {0, NC_NETCDF4}) {
        const std::string p = path(mode ? "fill4.nc" : "fill.nc");
        {
            NcFile f(p, mode);
            const int v = f.var("t", NC_FLOAT, {f.dim("z", nz), f.dim("y", ny), f.dim("x", nx)});
            f.att(v, "_FillValue", NC_FLOAT, std::vector<double>{-1e34});
            f.att(v, "missing_value", NC_DOUBLE, std::vector<double>{-999, -888});  // an array, of another type
            f.end_definitions();
            f.put(v, values);
        }
        const Volume nc = read_netcdf(p, "");
        ASSERT_EQ(nc.type, ScalarType::f32);
        ASSERT_EQ(nc.data.size(), with_nan.size() * 4);
        const auto* got = reinterpret_cast<const float*>(nc.data.data());
        for (size_t i = 0; i < with_nan.size(); ++i)
            ASSERT_TRUE(std::isnan(with_nan[i]) ? std::isnan(got[i]) : got[i] == with_nan[i]) << p << " at " << i << ": " << got[i];
        const Mesh m = extract_cpu(nc.field(), {.isovalue = 0.1});
        const Mesh want = extract_cpu(ScalarField::dense(nc.shape, ScalarType::f32, with_nan.data()), {.isovalue = 0.1});
        EXPECT_TRUE(test::same_mesh(m, want)) << p;
        EXPECT_TRUE(test::valid_mesh(m, nc.shape, missing_vertices(nc.field()))) << p;
        const Mesh whole = extract_cpu(ScalarField::dense(nc.shape, ScalarType::f32, ball(nz, ny, nx).data()), {.isovalue = 0.1});
        EXPECT_LT(m.num_simplices(), whole.num_simplices()) << p;  // the missing cells' patches are gone
    }

    // Integers with a fill value: f32 up to 16 bits, f64 beyond (the values stay exact).
    const std::string p16 = path("fill16.nc"), p32 = path("fill32.nc");
    for (const auto& [p, type] : {std::pair{p16, NC_SHORT}, std::pair{p32, NC_INT}}) {
        NcFile f(p, 0);
        const int v = f.var("n", type, {f.dim("x", 4)});
        f.att(v, "_FillValue", type, {-7});
        f.end_definitions();
        if (type == NC_SHORT) f.put(v, std::vector<int16_t>{1, -7, 3, 32767});
        else f.put(v, std::vector<int32_t>{1, -7, 3, 2147483647});
    }
    const Volume s = read_netcdf(p16, "n"), i = read_netcdf(p32, "n");
    EXPECT_EQ(s.type, ScalarType::f32);
    EXPECT_EQ(i.type, ScalarType::f64);
    EXPECT_TRUE(std::isnan(s.field().value({1})));
    EXPECT_TRUE(std::isnan(i.field().value({1})));
    EXPECT_EQ(s.field().value({3}), 32767.0);
    EXPECT_EQ(i.field().value({3}), 2147483647.0);
}

TEST_F(NetcdfFiles, ScaleFactorAndAddOffsetUnpackAfterTheFillValue) {
    const std::vector<int16_t> packed = {0, 1, -2, 100, -32768, 7};
    for (nc_type attribute_type : {NC_FLOAT, NC_DOUBLE}) {
        const std::string p = path(attribute_type == NC_FLOAT ? "packed_f.nc" : "packed_d.nc");
        {
            NcFile f(p, NC_NETCDF4);
            const int v = f.var("sst", NC_SHORT, {f.dim("y", 2), f.dim("x", 3)});
            f.att(v, "scale_factor", attribute_type, std::vector<double>{0.01});
            f.att(v, "add_offset", attribute_type, std::vector<double>{20});
            f.att(v, "_FillValue", NC_SHORT, {-32768});
            f.end_definitions();
            f.put(v, packed);
        }
        const Volume v = read_netcdf(p, "");
        EXPECT_EQ(v.type, attribute_type == NC_FLOAT ? ScalarType::f32 : ScalarType::f64) << p;
        for (size_t i = 0; i < packed.size(); ++i) {
            const double got = v.field().value({static_cast<int64_t>(i % 3), static_cast<int64_t>(i / 3)});
            if (packed[i] == -32768) {
                EXPECT_TRUE(std::isnan(got)) << p;
                continue;
            }
            // f32 and f64: the nearest value of the type to packed * 0.01 + 20 (the attributes
            // rounded to their type first), computed in double.
            const double scale = attribute_type == NC_FLOAT ? double(0.01f) : 0.01;
            const double want = packed[i] * scale + 20;
            EXPECT_EQ(got, attribute_type == NC_FLOAT ? double(static_cast<float>(want)) : want) << p << " at " << i;
        }
    }
}

TEST_F(NetcdfFiles, TheVariableIsNamedOrTheOnlyCandidate) {
    const std::string p = path("several.nc");
    {
        NcFile f(p, NC_NETCDF4);
        const int z = f.dim("z", 2), y = f.dim("y", 3), x = f.dim("x", 4);
        const int xv = f.var("x", NC_DOUBLE, {x});  // a coordinate variable: not a candidate
        f.var("scalar", NC_INT, {});                  // 0-d: not a candidate
        f.var("label", NC_CHAR, {x});                 // text: not a candidate
        const int a = f.var("a", NC_FLOAT, {z, y, x});
        const int b = f.var("b", NC_FLOAT, {z, y, x});
        f.end_definitions();
        f.put(xv, std::vector<double>{0, 1, 2, 3});
        f.put(a, std::vector<float>(24, 1.0f));
        f.put(b, std::vector<float>(24, 2.0f));
    }
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p, ""); }), p, "2 variables, give the one to read (--var, or variable= in Python): a, b"));
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p, "c"); }), p, "no variable 'c' (candidates: a, b)"));
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p, "scalar"); }), p, "variable 'scalar' has 0 dimensions (isohull takes 1 to 6)"));
    EXPECT_EQ(read_netcdf(p, "b").field().value({1, 2, 1}), 2.0);
    EXPECT_EQ(read_volume(p, {}, "", {.variable = "a"}).field().value({0, 0, 0}), 1.0);
    const Volume x = read_netcdf(p, "x");  // a coordinate variable may be read when named
    EXPECT_EQ(x.shape.dim, 1);
    EXPECT_EQ(x.shape.spacing[0], 1.0);

    // 7 dimensions: named, it is refused; unnamed, it is no candidate.
    const std::string p7 = path("seven.nc");
    {
        NcFile f(p7, 0);
        std::vector<int> dims;
        for (char i = '0'; i < '7'; ++i) dims.push_back(f.dim(std::string{'d', i}, 2));
        f.var("big", NC_FLOAT, dims);
    }
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p7, "big"); }), p7, "variable 'big' has 7 dimensions (isohull takes 1 to 6)"));
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p7, ""); }), p7, "no variable to read (the file has none isohull reads"));
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p7, "small"); }), p7, "no variable 'small' (the file has none isohull reads"));

    // A variable name for a file that is not NetCDF is a mistake, not something to ignore.
    write_npy(path("v.npy"), {2}, {1, 2});
    EXPECT_TRUE(fails_with(error_of([&] { read_volume(path("v.npy"), {}, "", {.variable = "a"}); }), path("v.npy"), "NetCDF files only"));
}

// A 3-D variable t(z, y, x) with coordinate variables for the axes named in `coordinates`.
void write_with_coordinates(const std::string& p, const std::vector<std::pair<std::string, std::vector<double>>>& axes, nc_type coordinate_type) {
    NcFile f(p, NC_NETCDF4);
    std::vector<int> dims;
    size_t n = 1;
    for (const auto& [name, values] : axes) {
        dims.push_back(f.dim(name, values.size()));
        n *= values.size();
    }
    std::vector<int> vars;
    for (size_t i = 0; i < axes.size(); ++i)
        if (axes[i].first != "nocoord") vars.push_back(f.var(axes[i].first, coordinate_type, {dims[i]}));
        else vars.push_back(-1);
    const int t = f.var("t", NC_FLOAT, dims);
    f.end_definitions();
    for (size_t i = 0; i < axes.size(); ++i) {
        if (vars[i] >= 0) {
            ASSERT_EQ(nc_put_var_double(f.id(), vars[i], axes[i].second.data()), NC_NOERR);
        }
    }
    f.put(t, std::vector<float>(n, 0.0f));
}

TEST_F(NetcdfFiles, CoordinateVariablesPlaceEvenAxesAndMakeUnevenOnesRectilinear) {
    const std::string p = path("coords.nc");
    const std::vector<double> depth = {0, 10, 30, 60}, lat = {3, 2, 1}, lon = {5, 7, 9, 11, 13};
    write_with_coordinates(p, {{"depth", depth}, {"nocoord", {0, 0}}, {"lat", lat}, {"lon", lon}}, NC_DOUBLE);
    const Volume v = read_netcdf(p, "t");
    ASSERT_EQ(v.shape.dim, 4);
    EXPECT_EQ(v.shape.origin[0], 5.0);  // lon: even, increasing
    EXPECT_EQ(v.shape.spacing[0], 2.0);
    EXPECT_EQ(v.coordinates[0], lon);
    EXPECT_TRUE(v.shape.coordinates[0].empty());
    EXPECT_EQ(v.shape.coordinates[1], lat);  // lat: decreasing, a rectilinear axis
    EXPECT_EQ(v.coordinates[1], lat);
    EXPECT_TRUE(v.coordinates[2].empty());  // no coordinate variable
    EXPECT_TRUE(v.shape.coordinates[2].empty());
    EXPECT_EQ(v.shape.origin[2], 0.0);
    EXPECT_EQ(v.shape.spacing[2], 1.0);
    EXPECT_EQ(v.shape.coordinates[3], depth);  // depth: uneven, a rectilinear axis
    EXPECT_EQ(v.coordinates[3], depth);
    EXPECT_TRUE(mirrors_orientation(v.shape));  // one decreasing axis

    // A 0.1 degree grid stored as float is even, its rounding notwithstanding.
    std::vector<double> tenths;
    for (int i = 0; i < 50; ++i) tenths.push_back(static_cast<float>(-2.5 + 0.1 * i));
    write_with_coordinates(path("tenths.nc"), {{"y", {0, 1}}, {"x", tenths}}, NC_FLOAT);
    const Volume t = read_netcdf(path("tenths.nc"), "t");
    EXPECT_NEAR(t.shape.spacing[0], 0.1, 1e-6);
    EXPECT_FLOAT_EQ(static_cast<float>(t.shape.origin[0]), -2.5f);

    const std::string bad = path("bad.nc");
    write_with_coordinates(bad, {{"z", {0, 1}}, {"x", {0, 1, 1, 2}}}, NC_DOUBLE);
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(bad, "t"); }), bad, "coordinate variable 'x' is not strictly monotonic (1 then 1 at index 2)"));
    write_with_coordinates(bad, {{"z", {0, 1}}, {"x", {0, 1, 3, 2}}}, NC_DOUBLE);
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(bad, "t"); }), bad, "coordinate variable 'x' is not strictly monotonic"));
    write_with_coordinates(bad, {{"z", {0, NAN}}, {"x", {0, 1}}}, NC_DOUBLE);
    EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(bad, "t"); }), bad, "coordinate variable 'z' holds nan at index 1"));
}

TEST_F(NetcdfFiles, DamagedFilesGiveOneLineNamingTheFile) {
    const size_t nz = 6, ny = 30, nx = 40;
    for (int mode : {0, NC_64BIT_OFFSET, NC_NETCDF4}) {
        const std::string good = path("good" + std::to_string(mode) + ".nc");
        {
            NcFile f(good, mode);
            const int z = f.dim("z", nz), y = f.dim("y", ny), x = f.dim("x", nx);
            const int zv = f.var("z", NC_DOUBLE, {z});
            f.text_att(zv, "units", "m");
            const int v = f.var("t", NC_FLOAT, {z, y, x});
            f.end_definitions();
            f.put(zv, std::vector<double>{0, 1, 2, 3, 4, 5});
            f.put(v, ball(nz, ny, nx));
        }
        std::ifstream in(good, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        ASSERT_EQ(read_netcdf(good, "").shape.size[2], 6);
        // Cut in the header, in the data, and one byte short; then bytes flipped in the header.
        for (size_t keep : {size_t(12), size_t(100), bytes.size() / 2, bytes.size() - 1}) {
            const std::string p = path("cut" + std::to_string(mode) + "_" + std::to_string(keep) + ".nc");
            std::ofstream(p, std::ios::binary) << bytes.substr(0, keep);
            const std::string e = error_of([&] { read_netcdf(p, ""); });
            EXPECT_TRUE(fails_with(e, p, "")) << keep;
            if (std::getenv("SHOW")) std::printf("%s\n", e.c_str());
        }
        std::string flipped = bytes;
        for (size_t i = 8; i < std::min<size_t>(flipped.size(), 600); i += 5) flipped[i] = static_cast<char>(flipped[i] ^ 0x5a);
        const std::string p = path("flipped" + std::to_string(mode) + ".nc");
        std::ofstream(p, std::ios::binary) << flipped;
        const std::string e = error_of([&] { read_netcdf(p, ""); });
        EXPECT_TRUE(fails_with(e, p, ""));
        if (std::getenv("SHOW")) std::printf("%s\n", e.c_str());
    }
    // Found by fuzzing (tests/fuzz): a classic header whose variable has type 12 (NC_STRING,
    // not a classic type) made libnetcdf divide by its size, 0 (SIGFPE). The same header with
    // type 5 (float) reads.
    for (uint32_t type : {5u, 12u, 0u}) {
        std::string h = "CDF\x01";
        const auto be = [&](uint32_t w) { for (int s = 24; s >= 0; s -= 8) h += static_cast<char>(w >> s & 0xff); };
        be(0);                                   // numrecs
        be(0x0A), be(1), be(1), h += std::string("x\0\0\0", 4), be(3);  // one dimension x = 3
        be(0), be(0);                            // no global attributes
        be(0x0B), be(1), be(1), h += std::string("v\0\0\0", 4), be(1), be(0), be(0), be(0), be(type), be(12);  // v(x), no attributes
        be(static_cast<uint32_t>(h.size() + 4)); // begin: just after the header
        h += std::string(12, '\0');
        const std::string p = path("type" + std::to_string(type) + ".nc");
        std::ofstream(p, std::ios::binary) << h;
        if (type == 5) {
            EXPECT_EQ(read_netcdf(p, "").shape.size[0], 3);
        } else {
            EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p, ""); }), p, "corrupt NetCDF header (bad type of variable 0)"));
        }
    }
    // Found by fuzzing: a CDF-5 dimension of length 2^63 made libnetcdf's size check wrap its
    // product to 0 and divide by it (SIGFPE); lengths from 2^62 on, and variables of more than
    // 2^62 values, are refused before libnetcdf reads the header.
    for (uint64_t length : {uint64_t(3), uint64_t(1) << 63, uint64_t(1) << 62}) {
        std::string h = "CDF\x05";
        const auto be = [&](uint64_t w, int bytes = 8) { for (int s = 8 * (bytes - 1); s >= 0; s -= 8) h += static_cast<char>(w >> s & 0xff); };
        be(0);                                                                  // numrecs
        be(0x0A, 4), be(2), be(1), h += std::string("x\0\0\0", 4), be(length), be(1), h += std::string("y\0\0\0", 4), be(3);
        be(0, 4), be(0);                                                        // no global attributes
        be(0x0B, 4), be(1), be(1), h += std::string("v\0\0\0", 4), be(2), be(0), be(1), be(0, 4), be(0), be(5, 4), be(36);  // v(x, y)
        be(h.size() + 8);                                                       // begin: just after the header
        h += std::string(36, '\0');
        const std::string p = path("length" + std::to_string(length) + ".nc");
        std::ofstream(p, std::ios::binary) << h;
        if (length == 3) {
            EXPECT_EQ(read_netcdf(p, "").shape.size[1], 3);
        } else {
            EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p, ""); }), p, "corrupt NetCDF header (dimension 0 of length " + std::to_string(length) + ")"));
        }
    }
    // Found by fuzzing in CI: a dimension name longer than NC_MAX_NAME (256) made libnetcdf's
    // nc_inq_dimname copy it past the caller's 257 bytes (a stack overflow under ASan). Names
    // of up to 256 bytes read.
    for (uint32_t length : {256u, 257u, 512u}) {
        std::string h = "CDF\x01";
        const auto be = [&](uint32_t w) { for (int s = 24; s >= 0; s -= 8) h += static_cast<char>(w >> s & 0xff); };
        be(0);                                                          // numrecs
        be(0x0A), be(1), be(length), h += std::string(length, 'x'), be(3);  // one dimension (a name of `length` x's) = 3
        be(0), be(0);                                                   // no global attributes
        be(0x0B), be(1), be(1), h += std::string("v\0\0\0", 4), be(1), be(0), be(0), be(0), be(5), be(12);  // v(x), float
        be(static_cast<uint32_t>(h.size() + 4));                       // begin: just after the header
        h += std::string(12, '\0');
        const std::string p = path("name" + std::to_string(length) + ".nc");
        std::ofstream(p, std::ios::binary) << h;
        if (length == 256) {
            EXPECT_EQ(read_netcdf(p, "").shape.size[0], 3);
        } else {
            EXPECT_TRUE(fails_with(error_of([&] { read_netcdf(p, ""); }), p, "corrupt NetCDF header (a name of " + std::to_string(length) + " bytes at byte 20; at most 256)"));
        }
    }
    std::ofstream(path("text.nc")) << "this is not a NetCDF file\n";
    EXPECT_TRUE(fails_with(error_of([&] { read_volume(path("text.nc")); }), path("text.nc"), "NetCDF: Unknown file format (opening it as NetCDF)"));
    EXPECT_TRUE(fails_with(error_of([&] { read_volume(path("none.nc")); }), path("none.nc"), "cannot open file"));
}

TEST_F(NetcdfFiles, SlabsReportProgressAndUnpackTheSameOnAnyThreadCount) {
    // 7 x 512 x 1024 shorts, compressed in chunks of 3 along the slowest dimension, unpacked to
    // f32: more than one 16 MiB slab, each made of whole chunks.
    const size_t nz = 7, ny = 512, nx = 1024;
    const std::string p = path("slabs.nc");
    std::vector<int16_t> packed(nz * ny * nx);
    for (size_t i = 0; i < packed.size(); ++i) packed[i] = static_cast<int16_t>((i * 2654435761u) >> 16);
    {
        NcFile f(p, NC_NETCDF4);
        const int v = f.var("p", NC_SHORT, {f.dim("z", nz), f.dim("y", ny), f.dim("x", nx)});
        const size_t chunks[] = {3, ny, nx};
        ASSERT_EQ(nc_def_var_chunking(f.id(), v, NC_CHUNKED, chunks), NC_NOERR);
        ASSERT_EQ(nc_def_var_deflate(f.id(), v, 0, 1, 1), NC_NOERR);
        f.att(v, "scale_factor", NC_FLOAT, {0.5});
        f.att(v, "_FillValue", NC_SHORT, {static_cast<double>(packed[12345])});
        f.end_definitions();
        f.put(v, packed);
    }
    std::vector<std::pair<int64_t, int64_t>> calls;
    const Volume one = read_netcdf(p, "", {.threads = 1, .progress = [&](int64_t done, int64_t total) { calls.emplace_back(done, total); }});
    const Volume three = read_netcdf(p, "", {.threads = 3});
    EXPECT_EQ(one.type, ScalarType::f32);
    EXPECT_EQ(one.data, three.data);
    const int64_t total = static_cast<int64_t>(packed.size() * 4);
    ASSERT_EQ(calls.size(), 2u);  // 6 indices (two chunks, 12 MiB), then the last one
    EXPECT_EQ(calls[0].first, total / 7 * 6);
    EXPECT_EQ(calls[1], std::make_pair(total, total));
    EXPECT_TRUE(std::isnan(one.field().value({12345 % 1024, 12345 / 1024, 0})));
    const int16_t last = packed[(6 * ny + 500) * nx + 5];
    ASSERT_NE(last, packed[12345]);
    EXPECT_EQ(one.field().value({5, 500, 6}), 0.5 * last);
}

TEST_F(NetcdfFiles, LayersAskedForAreAHyperslabOfTheSlowestDimension) {
    // What a rank of an MPI job reads (ReadOptions::layers): those indices of the slowest
    // dimension alone, as stored and unpacked, contiguous and chunked: the whole file's values.
    const size_t nz = 9, ny = 6, nx = 7;
    std::vector<int16_t> packed(nz * ny * nx);
    for (size_t i = 0; i < packed.size(); ++i) packed[i] = static_cast<int16_t>((i * 2654435761u) >> 16);
    const ReadOptions layers{.layers = [](const GridShape&) { return std::pair<int64_t, int64_t>(3, 7); }};
    for (int mode : {0, NC_NETCDF4})
        for (bool scaled : {false, true}) {
            const std::string p = path(std::string(mode ? "h4" : "h") + (scaled ? "s" : "") + ".nc");
            SCOPED_TRACE(p);
            {
                NcFile f(p, mode);
                const int v = f.var("p", NC_SHORT, {f.dim("z", nz), f.dim("y", ny), f.dim("x", nx)});
                if (mode) {
                    const size_t chunks[] = {2, ny, nx};
                    ASSERT_EQ(nc_def_var_chunking(f.id(), v, NC_CHUNKED, chunks), NC_NOERR);
                }
                if (scaled) f.att(v, "scale_factor", NC_FLOAT, {0.25});
                f.end_definitions();
                f.put(v, packed);
            }
            const Volume whole = read_netcdf(p, ""), part = read_netcdf(p, "", layers);
            ASSERT_EQ(part.first_layer, 3);
            ASSERT_EQ(part.held_layers, 5);
            EXPECT_EQ(part.data.size(), 5 * ny * nx * scalar_type_size(part.type));  // the layers alone
            const ScalarField w = whole.field(), h = part.held_field();
            for (int64_t z = 0; z < 5; ++z)
                for (int64_t y = 0; y < int64_t(ny); ++y)
                    for (int64_t x = 0; x < int64_t(nx); ++x) ASSERT_EQ(h.value({x, y, z}), w.value({x, y, z + 3})) << x << " " << y << " " << z;
        }
}

TEST_F(NetcdfFiles, OceanTemperatureIn4DAndOneMonthIn3D) {
    const std::string p = test::climate_file("ocean_atlas_subset.nc");
    if (p.empty()) GTEST_SKIP() << "no ocean_atlas_subset.nc (tests/data/fetch.sh fetches it)";
    const Volume v = read_volume(p, {}, "", {.threads = 2, .variable = "TEMP"});
    ASSERT_EQ(v.shape.dim, 4);
    EXPECT_EQ(v.shape.size[0], 180);  // XAX_SUBSET, YAX_SUBSET, ZAXLEVIT19, TIME
    EXPECT_EQ(v.shape.size[3], 12);
    EXPECT_EQ(v.type, ScalarType::f32);
    EXPECT_EQ(v.shape.spacing[0], 2.0);
    EXPECT_EQ(v.shape.origin[1], -89.5);
    EXPECT_EQ(v.shape.coordinates[2], v.coordinates[2]);  // depths 0 to 1000 m, uneven: rectilinear
    ASSERT_EQ(v.coordinates[2].size(), 19u);
    EXPECT_EQ(v.coordinates[2].back(), 1000.0);
    EXPECT_NEAR(v.shape.spacing[3], 730.485, 1e-9);
    const auto* t = reinterpret_cast<const float*>(v.data.data());
    const int64_t land = std::count_if(t, t + v.shape.num_vertices(), [](float x) { return std::isnan(x); });
    EXPECT_GT(land, v.shape.num_vertices() / 4);  // land and sea floor
    const Mesh m = extract_cpu(v.field(), {.isovalue = 10}, {.threads = 2});
    EXPECT_EQ(m.num_vertices(), 161323u);
    EXPECT_EQ(m.num_simplices(), 841339u);
    EXPECT_TRUE(test::valid_mesh(m, v.shape, missing_vertices(v.field())));

    // January as a 3-D file of its own, written here with the file's coordinates: the same
    // samples and the same mesh as the first month of the 4-D volume.
    const std::string month = path("january.nc");
    {
        NcFile f(month, NC_NETCDF4);
        const char* names[] = {"ZAXLEVIT19", "YAX_SUBSET", "XAX_SUBSET"};
        std::vector<int> dims;
        for (int k = 0; k < 3; ++k) dims.push_back(f.dim(names[k], v.coordinates[2 - k].size()));
        std::vector<int> vars;
        for (int k = 0; k < 3; ++k) vars.push_back(f.var(names[k], NC_DOUBLE, {dims[k]}));
        const int temp = f.var("TEMP", NC_FLOAT, dims);
        f.att(temp, "_FillValue", NC_FLOAT, std::vector<double>{-1e34});
        f.end_definitions();
        for (int k = 0; k < 3; ++k) f.put(vars[k], v.coordinates[2 - k]);
        std::vector<float> values(t, t + 19 * 90 * 180);
        for (float& x : values)
            if (std::isnan(x)) x = -1e34f;
        f.put(temp, values);
    }
    const Volume j = read_netcdf(month, "");
    ASSERT_EQ(j.shape.dim, 3);
    ASSERT_EQ(j.data.size(), size_t(19 * 90 * 180 * 4));
    EXPECT_EQ(std::memcmp(j.data.data(), v.data.data(), j.data.size()), 0);  // NaN for NaN
    ScalarField first_month = v.field();
    first_month.shape.dim = 3;
    const Mesh m3 = extract_cpu(j.field(), {.isovalue = 10});
    EXPECT_TRUE(test::same_mesh(m3, extract_cpu(first_month, {.isovalue = 10})));
    EXPECT_GT(m3.num_simplices(), 0u);
    EXPECT_TRUE(test::valid_mesh(m3, j.shape, missing_vertices(j.field())));
}

// The paper's first application on real data: the 10 degree surface of a year of ocean
// temperature, sliced in time. At a stored month the slice is that month's own (pure-hull)
// extraction; mid-month it is a surface with holes where the land is.
TEST_F(NetcdfFiles, OceanTemperatureSlicedInTime) {
    const std::string p = test::climate_file("ocean_atlas_subset.nc");
    if (p.empty()) GTEST_SKIP() << "no ocean_atlas_subset.nc (tests/data/fetch.sh fetches it)";
    const Volume v = read_volume(p, {}, "", {.threads = 2, .variable = "TEMP"});
    // A float that is no sample of the file (10.01 and 10.0037 are): where a sample equals
    // float(iso) a crossing lies on its grid vertex, and on a time edge that is a mesh vertex on
    // the month's plane off its layer, which the slice perturbs away (cli/test_at_t_months.cpp).
    const double iso = 10.003701210021972656;
    const Mesh m = extract_cpu(v.field(), {.isovalue = iso}, {.threads = 2});
    const auto layers = layer_offsets(m, v.shape);
    const GridShape space = sliced_grid(v.shape, 3);
    for (int64_t month : {0, 4, 11}) {
        const Mesh at = slice_time(m, v.shape, layers, snap_to_grid(v.shape, 3, v.shape.coordinate(3, month)));
        const Mesh own = extract_cpu(test::facet_of(v.field(), 3, month), {.isovalue = iso, .pure_hull = true});
        EXPECT_GT(own.num_simplices(), 0u);
        EXPECT_TRUE(test::same_oriented_set(at, own)) << "month " << month;
    }
    const double mid_may = 0.5 * (v.shape.coordinate(3, 4) + v.shape.coordinate(3, 5));
    const Mesh may = slice_time(m, v.shape, layers, mid_may);
    EXPECT_GT(may.num_simplices(), 10000u);
    const MeshReport r = validate_mesh(may, space);  // the holes' boundary and pinches are the land's
    EXPECT_TRUE(r.simplicial_complex && r.pseudo_manifold && r.oriented) << r.problem;
    for (size_t i = 2; i < may.positions.size(); i += 3) {  // on the depth levels' range
        EXPECT_GE(may.positions[i], 0.0f);
        EXPECT_LE(may.positions[i], 1000.0f);
    }
}

TEST_F(NetcdfFiles, CoadsClimatologyNeedsAVariable) {
    const std::string p = test::climate_file("coads_climatology.cdf");
    if (p.empty()) GTEST_SKIP() << "no coads_climatology.cdf (tests/data/fetch.sh fetches it)";
    EXPECT_TRUE(fails_with(error_of([&] { read_volume(p); }), p,
                           "7 variables, give the one to read (--var, or variable= in Python): SST, AIRT, SPEH, WSPD, UWND, VWND, SLP"));
    const Volume sst = read_volume(p, {}, "", {.variable = "SST"});
    ASSERT_EQ(sst.shape.dim, 3);
    EXPECT_EQ(sst.shape.size[0], 180);
    EXPECT_EQ(sst.shape.size[1], 90);
    EXPECT_EQ(sst.shape.size[2], 12);
    EXPECT_EQ(sst.shape.origin[1], -89.0);
    const Mesh m = extract_cpu(sst.field(), {.isovalue = 20});
    EXPECT_GT(m.num_simplices(), 0u);
    EXPECT_TRUE(test::valid_mesh(m, sst.shape, missing_vertices(sst.field())));
}

}  // namespace
}  // namespace isohull
