// Volume readers (NRRD, .npy, raw, expressions) on good and malformed files, and the mesh
// writers.
#include <gtest/gtest.h>
#include <zlib.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include <isohull/cpu/extract.hpp>
#include <isohull/cpu/normals.hpp>
#include <isohull/io/mesh_writers.hpp>
#include <isohull/io/volume.hpp>

#include "support/mesh_compare.hpp"
#include "support/npy_bytes.hpp"
#include "support/temp_files.hpp"

namespace isohull {
namespace {

class IoFiles : public test::TempFiles {};

std::string bytes_of(const void* p, size_t n) { return std::string(static_cast<const char*>(p), n); }

std::vector<int16_t> sample_i16(size_t n) {
    std::vector<int16_t> v(n);
    std::mt19937 rng(1);
    for (auto& x : v) x = static_cast<int16_t>(static_cast<int>(rng() % 4000) - 2000);
    return v;
}

// `raw` as one gzip member.
std::string gzip_of(const std::string& raw) {
    std::vector<Bytef> packed(compressBound(raw.size()) + 64);
    z_stream z{};
    deflateInit2(&z, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
    z.avail_in = static_cast<uInt>(raw.size());
    z.next_out = packed.data();
    z.avail_out = static_cast<uInt>(packed.size());
    deflate(&z, Z_FINISH);
    packed.resize(z.total_out);
    deflateEnd(&z);
    return std::string(packed.begin(), packed.end());
}

TEST_F(IoFiles, NrrdAttachedDetachedGzipAndBigEndian) {
    const auto v = sample_i16(5 * 4 * 3);
    const std::string raw = bytes_of(v.data(), v.size() * 2);
    const std::string header = "NRRD0004\n# a comment\ntype: short\ndimension: 3\nsizes: 5 4 3\nspacings: 0.5 1 2\nspace origin: (1,2,3)\n";
    const Volume a = read_nrrd(write("a.nrrd", header + "endian: little\nencoding: raw\n\n" + raw));
    EXPECT_EQ(a.shape.dim, 3);
    EXPECT_EQ(a.shape.size[0], 5);
    EXPECT_EQ(a.shape.spacing[2], 2.0);
    EXPECT_EQ(a.shape.origin[1], 2.0);
    EXPECT_EQ(a.type, ScalarType::i16);
    ASSERT_EQ(a.data.size(), raw.size());
    EXPECT_EQ(std::memcmp(a.data.data(), raw.data(), raw.size()), 0);

    write("d.raw", raw);
    const Volume b = read_nrrd(write("d.nhdr", header + "endian: little\nencoding: raw\ndata file: d.raw\n"));
    EXPECT_EQ(b.data, a.data);

    const std::string gz = gzip_of(raw);
    const Volume c = read_nrrd(write("c.nrrd", header + "endian: little\nencoding: gzip\n\n" + gz));
    EXPECT_EQ(c.data, a.data);

    // line skip: lines of the data file before the samples (then byte skip); for gzip, byte
    // skip counts decoded bytes (Teem's reading).
    const Volume lines = read_nrrd(write("lines.nrrd", header + "endian: little\nencoding: raw\nline skip: 2\nbyte skip: 3\n\nfirst\nsecond\nxyz" + raw));
    EXPECT_EQ(lines.data, a.data);
    write("vtk.raw", "# vtk DataFile\nsome header\n" + raw);
    const Volume detached = read_nrrd(write("vtk.nhdr", header + "endian: little\nencoding: raw\ndata file: vtk.raw\nline skip: 2\n"));
    EXPECT_EQ(detached.data, a.data);
    const Volume skipped_gz = read_nrrd(write("skip.nrrd", header + "endian: little\nencoding: gzip\nbyte skip: 7\n\n" + gzip_of("1234567" + raw)));
    EXPECT_EQ(skipped_gz.data, a.data);

    std::string swapped = raw;
    for (size_t i = 0; i < swapped.size(); i += 2) std::swap(swapped[i], swapped[i + 1]);
    const Volume d = read_nrrd(write("big.nrrd", header + "endian: big\nencoding: raw\n\n" + swapped));
    EXPECT_EQ(d.data, a.data);

    // Malformed files: one line naming the file and the problem.
    const std::string base = header + "endian: little\n";
    struct Case {
        std::string name, content, expect;
    };
    const std::vector<Case> cases = {
        {"trunc.nrrd", base + "encoding: raw\n\n" + raw.substr(0, 50), "truncated data"},
        {"badgz.nrrd", base + "encoding: gzip\n\n" + gz.substr(0, gz.size() / 2), "gzip"},
        {"junkgz.nrrd", base + "encoding: gzip\n\nthis is not gzip", "gzip"},
        {"type.nrrd", "NRRD0004\ntype: complex\ndimension: 1\nsizes: 4\n\n", "unknown scalar type"},
        {"huge.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 10000 10000 10000\nencoding: raw\n\n", "exceed the"},
        {"huger.nrrd", "NRRD0004\ntype: float\ndimension: 4\nsizes: 10000 10000 10000 10000\nencoding: raw\n\n", "2^40"},
        {"dims.nrrd", "NRRD0004\ntype: float\ndimension: 2\nsizes: 4 4 4\n\n", "'dimension' does not match"},
        {"magic.nrrd", "NRRX0004\n", "not a NRRD file"},
        {"enc.nrrd", base + "encoding: bzip2\n\n", "unsupported encoding"},
        {"nofile.nhdr", base + "encoding: raw\ndata file: missing.raw\n", "missing.raw"},
        {"halfskip.nrrd", base + "encoding: raw\nbyte skip: 1.5\n\n" + raw, "bad 'byte skip: 1.5' (a whole number of bytes, or -1)"},
        {"gzend.nrrd", base + "encoding: gzip\nbyte skip: -1\n\n" + gz, "'byte skip: -1' needs raw encoding"},
        {"gzpast.nrrd", base + "encoding: gzip\nbyte skip: 10\n\n" + gz, "gzip data holds"},
        {"linepast.nrrd", base + "encoding: raw\nline skip: 5\n\nno newline here", "'line skip: 5' passes the end of the file"},
        {"badlines.nrrd", base + "encoding: raw\nline skip: -2\n\n" + raw, "bad 'line skip: -2' (a whole number of lines)"},
        {"infsp.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\nspacings: 0.5 inf 2\nencoding: raw\n\n" + raw, "axis 1 has spacing inf"},
        {"zerosp.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\nspacings: 0 1 2\nencoding: raw\n\n" + raw, "axis 0 has spacing 0"},
        {"oblique.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\nspace directions: (1,0,0) (0,1,1) (0,0,1)\nencoding: raw\n\n" + raw,
         "axis 1 is not along a coordinate axis"},
        {"zerodir.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\nspace directions: (1,0,0) (0,0,0) (0,0,1)\nencoding: raw\n\n" + raw,
         "axis 1 has a zero direction"},
        {"claim.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 512 512 512\nencoding: gzip\n\n" + gz, "cannot hold the 536870912 bytes"},
        {"longline.nrrd", "NRRD0004\n" + std::string(100000, 'x') + "\n\n", "bad header line 'xxxxx"},
        {"noheader.nrrd", "NRRD0004\n" + std::string(1100000, 'x'), "a header line longer than 1 MiB"},
    };
    for (const auto& k : cases) {
        const std::string path = write(k.name, k.content);
        const std::string e = error_of([&] { read_volume(path); });
        EXPECT_NE(e.find(k.expect), std::string::npos) << k.name << ": " << e;
        EXPECT_NE(e.find(k.name == "nofile.nhdr" ? "missing.raw" : k.name), std::string::npos) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
        EXPECT_LT(e.size(), 300u) << k.name;
    }
}


TEST_F(IoFiles, NpyCAndFortranOrder) {
    // A 3 x 4 x 5 array A[i][j][k] = 100 i + 10 j + k, saved in both orders.
    std::vector<float> c_order, f_order(60);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 5; ++k) c_order.push_back(100.0f * i + 10.0f * j + k);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 5; ++k) f_order[i + 3 * (j + 4 * k)] = 100.0f * i + 10.0f * j + k;
    const Volume c = read_npy(write("c.npy", test::npy_bytes("<f4", "3, 4, 5", false, bytes_of(c_order.data(), 240))));
    const Volume f = read_npy(write("f.npy", test::npy_bytes("<f4", "3, 4, 5", true, bytes_of(f_order.data(), 240))));
    ASSERT_EQ(c.shape.dim, 3);
    EXPECT_EQ(c.shape.size[0], 5);  // axis 0 is NumPy's last axis
    EXPECT_EQ(c.shape.size[2], 3);
    for (int64_t x = 0; x < 5; ++x)
        for (int64_t y = 0; y < 4; ++y)
            for (int64_t z = 0; z < 3; ++z) {
                const std::array<int64_t, kMaxGridDim> at{x, y, z};
                EXPECT_EQ(c.field().value(at), 100.0 * z + 10.0 * y + x);
                EXPECT_EQ(f.field().value(at), 100.0 * z + 10.0 * y + x);
            }
    std::vector<uint16_t> u(6, 0x0102);
    std::string be = bytes_of(u.data(), 12);
    const Volume b = read_npy(write("be.npy", test::npy_bytes(">u2", "6,", false, be)));
    EXPECT_EQ(b.field().value({0}), 0x0201);

    EXPECT_NE(error_of([&] { read_npy(write("t.npy", test::npy_bytes("<f4", "3, 4, 5", false, bytes_of(c_order.data(), 100)))); }).find("truncated"), std::string::npos);
    EXPECT_NE(error_of([&] { read_npy(write("x.npy", test::npy_bytes("<c8", "2,", false, std::string(16, '\0')))); }).find("unsupported .npy dtype"), std::string::npos);
    EXPECT_NE(error_of([&] { read_npy(write("m.npy", "not numpy at all")); }).find("bad magic"), std::string::npos);
    std::string yes = test::npy_bytes("<f4", "3, 4, 5", true, bytes_of(f_order.data(), 240));
    yes.replace(yes.find("True"), 4, "Yes ");
    EXPECT_NE(error_of([&] { read_npy(write("yes.npy", yes)); }).find("bad .npy fortran_order (True or False)"), std::string::npos);
    EXPECT_NE(error_of([&] { read_npy(write("h.npy", test::npy_bytes("<f4", "100000, 100000, 100000", false, ""))); }).find("2^40"), std::string::npos);
}

TEST_F(IoFiles, RawAndExpressions) {
    const auto v = sample_i16(24);
    const std::string p = write("v.raw", bytes_of(v.data(), 48));
    const Volume r = read_volume(p, {4, 3, 2}, "i16");
    EXPECT_EQ(r.field().value({1, 2, 1}), v[1 + 4 * (2 + 3 * 1)]);
    EXPECT_NE(error_of([&] { read_volume(p, {4, 3, 3}, "i16"); }).find("expected 72"), std::string::npos);
    EXPECT_NE(error_of([&] { read_volume(p, {4, 3, 2}, "complex"); }).find("unknown scalar type"), std::string::npos);
    EXPECT_NE(error_of([&] { read_volume(p); }).find("--dims and --type"), std::string::npos);
    EXPECT_NE(error_of([&] { read_volume((dir / "none.nrrd").string()); }).find("cannot open"), std::string::npos);

    const Volume e = expression_volume("x^2 + 2*y - z", {3, 3, 5}, {{0, 2}, {-1, 1}, {0, 4}});
    EXPECT_FLOAT_EQ(static_cast<float>(e.field().value({2, 0, 4})), 4.0f - 2.0f - 4.0f);
    EXPECT_EQ(e.shape.spacing[2], 1.0);
    EXPECT_NE(error_of([&] { expression_volume("x^^2", {3}); }).find("--expr"), std::string::npos);
    EXPECT_NE(error_of([&] { expression_volume("x", {3, 3}, {{0, 1}}); }).find("--bounds"), std::string::npos);
}

// ReadOptions::layers: each reader's held layers are the whole read's, value for value (the
// formats that read their layers alone and those that read all and keep a view), and the
// whole field is refused while only some layers are held.
TEST_F(IoFiles, LayersAreTheWholeReadsLayers) {
    std::vector<float> values(6 * 5 * 7);
    for (size_t i = 0; i < values.size(); ++i) values[i] = std::sin(0.37f * static_cast<float>(i));
    const std::string raw = bytes_of(values.data(), values.size() * 4);
    const std::string nrrd = "NRRD0004\ntype: float\ndimension: 3\nsizes: 6 5 7\nspacings: 0.5 1 2\nendian: little\nencoding: ";
    std::vector<float> fortran(values.size());
    for (int64_t z = 0; z < 7; ++z)
        for (int64_t y = 0; y < 5; ++y)
            for (int64_t x = 0; x < 6; ++x) fortran[static_cast<size_t>(z + 7 * (y + 5 * x))] = values[static_cast<size_t>(x + 6 * (y + 5 * z))];
    const std::vector<std::string> files = {write("l.raw", raw), write("l.npy", test::npy_bytes("<f4", "7, 5, 6", false, raw)),
                                            write("lf.npy", test::npy_bytes("<f4", "7, 5, 6", true, bytes_of(fortran.data(), raw.size()))),
                                            write("l.nrrd", nrrd + "raw\n\n" + raw), write("lz.nrrd", nrrd + "gzip\n\n" + gzip_of(raw))};
    const ReadOptions layers{.layers = [](const GridShape& g) { return std::pair<int64_t, int64_t>(2, g.size[2] - 2); }};
    auto same_layers = [](const Volume& whole, const Volume& part) {
        ASSERT_EQ(part.first_layer, 2);
        ASSERT_EQ(part.held_layers, 4);
        EXPECT_THROW(part.field(), std::logic_error);
        const ScalarField w = whole.field(), h = part.held_field();
        EXPECT_EQ(h.shape.size[2], 4);
        EXPECT_EQ(h.shape.origin[2], w.shape.origin[2]);
        for (int64_t z = 0; z < 4; ++z)
            for (int64_t y = 0; y < 5; ++y)
                for (int64_t x = 0; x < 6; ++x) {
                    const double a = w.value({x, y, z + 2}), b = h.value({x, y, z});
                    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << x << " " << y << " " << z;
                }
    };
    for (const std::string& f : files) {
        SCOPED_TRACE(f);
        const std::vector<int64_t> dims = f.ends_with(".raw") ? std::vector<int64_t>{6, 5, 7} : std::vector<int64_t>{};
        const std::string type = f.ends_with(".raw") ? "f32" : "";
        same_layers(read_volume(f, dims, type), read_volume(f, dims, type, layers));
    }
    // The raw readers read those layers alone: 4 layers of 6 x 5 floats; so does gzip, which
    // decodes up to their end and drops the bytes before them.
    EXPECT_EQ(read_volume(files[1], {}, "", layers).data.size(), 4u * 30 * 4);
    EXPECT_EQ(read_volume(files[4], {}, "", layers).data.size(), 4u * 30 * 4);
    // Concatenated gzip members hold one stream; one cut short fails for the layers past its end.
    const std::string two = write("l2z.nrrd", nrrd + "gzip\n\n" + gzip_of(raw.substr(0, 400)) + gzip_of(raw.substr(400)));
    same_layers(read_volume(files[0], {6, 5, 7}, "f32"), read_volume(two, {}, "", layers));
    const std::string cut = write("lcut.nrrd", nrrd + "gzip\n\n" + gzip_of(raw).substr(0, gzip_of(raw).size() / 2));
    EXPECT_NE(error_of([&] { read_volume(cut, {}, "", layers); }).find("gzip data"), std::string::npos);
    // Fortran order: the layers are a piece of every row of its first axis, gathered (with a
    // byte swap, and row by row where the pieces are large).
    EXPECT_EQ(read_volume(files[2], {}, "", layers).data.size(), 4u * 30 * 4);
    std::vector<float> swapped(fortran);
    for (float& x : swapped) {
        uint32_t w;
        std::memcpy(&w, &x, 4);
        w = __builtin_bswap32(w);
        std::memcpy(&x, &w, 4);
    }
    same_layers(read_volume(files[0], {6, 5, 7}, "f32"),
                read_volume(write("lfb.npy", test::npy_bytes(">f4", "7, 5, 6", true, bytes_of(swapped.data(), raw.size()))), {}, "", layers));
    std::vector<float> long_rows(2 * 2 * 140000);
    for (size_t i = 0; i < long_rows.size(); ++i) long_rows[i] = static_cast<float>(i % 9973);
    const std::string lr = write("lr.npy", test::npy_bytes("<f4", "140000, 2, 2", true, bytes_of(long_rows.data(), long_rows.size() * 4)));
    const ReadOptions most{.layers = [](const GridShape&) { return std::pair<int64_t, int64_t>(2, 131074); }};
    const Volume all = read_volume(lr, {}, ""), part = read_volume(lr, {}, "", most);
    ASSERT_EQ(part.data.size(), 131073u * 4 * 4);
    const ScalarField w = all.field(), h = part.held_field();
    for (const int64_t z : {int64_t(0), int64_t(1), int64_t(777), int64_t(131072)})
        for (int64_t y = 0; y < 2; ++y)
            for (int64_t x = 0; x < 2; ++x) EXPECT_EQ(w.value({x, y, z + 2}), h.value({x, y, z})) << x << " " << y << " " << z;
    same_layers(expression_volume("sin(3*x)*cos(2*y)+z*z*z", {6, 5, 7}, {{0, 1}, {-1, 2}, {-0.3, 1.7}}),
                expression_volume("sin(3*x)*cos(2*y)+z*z*z", {6, 5, 7}, {{0, 1}, {-1, 2}, {-0.3, 1.7}}, layers));
    const ReadOptions too_many{.layers = [](const GridShape&) { return std::pair<int64_t, int64_t>(3, 9); }};
    EXPECT_NE(error_of([&] { read_volume(files[1], {}, "", too_many); }).find("layers 3 to 9 asked for, of 7"), std::string::npos);
}

TEST_F(IoFiles, ReadingAndSamplingReportProgress) {
    auto recorder = [](std::vector<std::pair<int64_t, int64_t>>& calls) {
        return [&calls](int64_t done, int64_t total) { calls.emplace_back(done, total); };
    };
    auto check = [](const std::vector<std::pair<int64_t, int64_t>>& calls, int64_t total) {
        ASSERT_FALSE(calls.empty());
        for (size_t i = 1; i < calls.size(); ++i) EXPECT_LT(calls[i - 1].first, calls[i].first);
        EXPECT_EQ(calls.back().first, total);
        EXPECT_EQ(calls.back().second, total);
    };
    std::vector<std::pair<int64_t, int64_t>> sampled, raw, packed;
    expression_volume("x*y", {100, 100, 10}, {}, {.progress = recorder(sampled)});
    check(sampled, 100000);
    EXPECT_EQ(sampled.size(), 2u);  // every 65,536 vertices, and at the end
    const auto v = sample_i16(24);
    read_volume(write("p.raw", bytes_of(v.data(), 48)), {4, 3, 2}, "i16", {.progress = recorder(raw)});
    check(raw, 48);
    uLongf n = compressBound(48);
    std::string z(n, '\0');
    ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(v.data()), 48, 6), Z_OK);
    z.resize(n);
    read_volume(write("p.nrrd", "NRRD0004\ntype: short\ndimension: 1\nsizes: 24\nendian: little\nencoding: gzip\n\n" + z), {}, "", {.progress = recorder(packed)});
    check(packed, 48);
}

TEST_F(IoFiles, MeshWriters) {
    const Volume v = expression_volume("x^2+y^2+z^2", {12, 11, 10});
    const Mesh m = extract_cpu(v.field(), {.isovalue = 0.5});
    ASSERT_GT(m.num_simplices(), 0u);
    ASSERT_TRUE(test::valid_mesh(m, v.shape));
    const std::string ply = (dir / "m.ply").string();
    write_mesh(ply, m);
    std::ifstream in(ply, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto end = text.find("end_header\n") + 11;
    EXPECT_NE(text.find("element face " + std::to_string(m.num_simplices())), std::string::npos);
    EXPECT_EQ(text.size() - end, m.num_vertices() * 12 + m.num_simplices() * 13);

    const std::string off = (dir / "m.off").string();
    write_mesh(off, m);
    std::ifstream o(off);
    std::string magic;
    size_t nv, ns, ne;
    o >> magic >> nv >> ns >> ne;
    EXPECT_EQ(magic, "OFF");
    EXPECT_EQ(nv, m.num_vertices());
    float x;
    o >> x;
    EXPECT_EQ(x, m.positions[0]);  // %.9g round-trips a float

    write_mesh((dir / "m.npy").string(), m);
    const Volume verts = read_npy((dir / "m.vertices.npy").string());
    EXPECT_EQ(verts.shape.size[0], 3);
    EXPECT_EQ(static_cast<size_t>(verts.shape.size[1]), m.num_vertices());
    write_mesh((dir / "m.vtu").string(), m);
    write_mesh((dir / "m.obj").string(), m);

    const Volume v4 = expression_volume("x^2+y^2+z^2+t^2", {5, 5, 5, 5});
    const Mesh m4 = extract_cpu(v4.field(), {.isovalue = 0.5});
    ASSERT_TRUE(test::valid_mesh(m4, v4.shape));
    EXPECT_NE(error_of([&] { write_mesh((dir / "m4.ply").string(), m4); }).find(".ply holds 3D"), std::string::npos);
    write_mesh((dir / "m4.off").string(), m4);
    EXPECT_NE(error_of([&] { write_mesh((dir / "m.xyz").string(), m); }).find("unknown output format"), std::string::npos);
    // No temporaries are left behind.
    for (const auto& f : std::filesystem::directory_iterator(dir)) EXPECT_EQ(f.path().string().find(".tmp."), std::string::npos);
}

// A mesh as .npy arrays is one output: when the simplices cannot be written (a folder has their
// name), the vertices are not left behind either, nor any temporary.
TEST_F(IoFiles, NpyArraysAreWrittenTogetherOrNotAtAll) {
    const Volume v = expression_volume("x^2+y^2+z^2", {9, 9, 9});
    const Mesh m = extract_cpu(v.field(), {.isovalue = 0.5});
    std::filesystem::create_directory(dir / "m.simplices.npy");
    const std::string e = error_of([&] { write_mesh(path("m.npy"), m); });
    EXPECT_NE(e.find("m.simplices.npy"), std::string::npos) << e;
    EXPECT_FALSE(std::filesystem::exists(dir / "m.vertices.npy"));
    for (const auto& f : std::filesystem::directory_iterator(dir)) EXPECT_EQ(f.path().string().find(".tmp."), std::string::npos) << f.path();
    std::filesystem::remove(dir / "m.simplices.npy");
    write_mesh(path("m.npy"), m);
    EXPECT_TRUE(std::filesystem::exists(dir / "m.vertices.npy") && std::filesystem::exists(dir / "m.simplices.npy"));
}

// A reader for the .vtu files write_mesh writes (raw appended data, UInt64 headers), enough to
// check that their arrays hold the mesh: each DataArray element's attributes, and its bytes.
struct VtuFile {
    struct Array {
        std::map<std::string, std::string> attributes;
        std::string bytes;
    };
    std::string points, cells;  // NumberOfPoints, NumberOfCells
    std::vector<Array> arrays;  // in the order of their elements
    std::string problem;        // empty when the file was read

    const Array* named(const std::string& name) const {
        for (const Array& a : arrays)
            if (a.attributes.count("Name") && a.attributes.at("Name") == name) return &a;
        return nullptr;
    }
};

// name="value" pairs of an XML element.
std::map<std::string, std::string> xml_attributes(const std::string& element) {
    std::map<std::string, std::string> out;
    for (size_t eq = element.find("=\""); eq != std::string::npos; eq = element.find("=\"", eq)) {
        const size_t name = element.rfind(' ', eq) + 1, end = element.find('"', eq + 2);
        out[element.substr(name, eq - name)] = element.substr(eq + 2, end - eq - 2);
        eq = end;
    }
    return out;
}

VtuFile read_vtu(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    VtuFile f;
    auto fail = [&](const char* why) {
        f.problem = why;
        return f;
    };
    const std::string start = "<AppendedData encoding=\"raw\">\n_", trailer = "\n</AppendedData>\n</VTKFile>\n";
    const size_t data = text.find(start);
    if (data == std::string::npos) return fail("no raw appended data");
    const std::string xml = text.substr(0, data), header = "header_type=\"UInt64\"";
    if (xml.find(header) == std::string::npos || xml.find("byte_order=\"LittleEndian\"") == std::string::npos) return fail("not UInt64 little endian");
    const size_t piece = xml.find("<Piece ");
    const auto piece_attributes = xml_attributes(xml.substr(piece, xml.find('>', piece) - piece));
    f.points = piece_attributes.at("NumberOfPoints");
    f.cells = piece_attributes.at("NumberOfCells");
    const size_t base = data + start.size();
    size_t end_of_data = base;
    for (size_t at = 0; (at = xml.find("<DataArray ", at)) != std::string::npos; ++at) {
        VtuFile::Array a;
        a.attributes = xml_attributes(xml.substr(at, xml.find("/>", at) - at));
        if (a.attributes["format"] != "appended") return fail("an array not appended");
        const size_t offset = base + std::stoull(a.attributes["offset"]);
        uint64_t size = 0;
        if (offset + 8 > text.size()) return fail("an offset past the end");
        std::memcpy(&size, text.data() + offset, 8);
        if (offset + 8 + size > text.size()) return fail("an array past the end");
        a.bytes = text.substr(offset + 8, size);
        end_of_data = std::max(end_of_data, offset + 8 + size);
        f.arrays.push_back(std::move(a));
    }
    if (text.compare(end_of_data, std::string::npos, trailer) != 0) return fail("no trailer after the last array");
    return f;
}

template <class T>
std::vector<T> values_of(const VtuFile::Array* a) {
    std::vector<T> v(a ? a->bytes.size() / sizeof(T) : 0);
    if (a && !v.empty()) std::memcpy(v.data(), a->bytes.data(), v.size() * sizeof(T));
    return v;
}

// Binary .vtu read back: points (three coordinates, zero past the mesh's dimension), the
// coordinates past the third as point data, connectivity, offsets and cell types, from 1D to
// 6D and for an empty mesh.
TEST_F(IoFiles, VtuArraysReadBack) {
    struct Case {
        std::string expr;
        std::vector<int64_t> dims;
        double iso;
        uint8_t cell_type;
    };
    for (const Case& c : {Case{"sin(9*x)", {50}, 0.2, 1}, Case{"x^2+y^2", {31, 29}, 0.3, 3}, Case{"x^2+y^2+z^2", {12, 11, 10}, 0.5, 5},
                          Case{"x^2+y^2+z^2", {6, 6, 6}, 100, 5}, Case{"x^2+y^2+z^2+t^2", {7, 6, 6, 5}, 0.6, 10},
                          Case{"x^2+y^2+z^2+t^2+u^2", {5, 5, 4, 4, 4}, 0.7, 2}, Case{"sin(3*x)+cos(2*y)+z*t-u+v", {4, 4, 4, 3, 3, 3}, 0.1, 2}}) {
        const Volume v = expression_volume(c.expr, c.dims);
        const Mesh m = extract_cpu(v.field(), {.isovalue = c.iso});
        const std::string path = (dir / "r.vtu").string();
        write_mesh(path, m);
        const VtuFile f = read_vtu(path);
        SCOPED_TRACE(std::to_string(m.dim) + "D, " + std::to_string(m.num_simplices()) + " simplices");
        ASSERT_EQ(f.problem, "");
        EXPECT_EQ(f.points, std::to_string(m.num_vertices()));
        EXPECT_EQ(f.cells, std::to_string(m.num_simplices()));
        ASSERT_EQ(f.arrays.size(), static_cast<size_t>(std::max(m.dim - 3, 0)) + 4);
        const VtuFile::Array& points = f.arrays[f.arrays.size() - 4];
        EXPECT_EQ(points.attributes.at("type"), "Float32");
        EXPECT_EQ(points.attributes.at("NumberOfComponents"), "3");
        const auto xyz = values_of<float>(&points);
        ASSERT_EQ(xyz.size(), m.num_vertices() * 3);
        for (size_t i = 0; i < m.num_vertices(); ++i)
            for (int j = 0; j < 3; ++j) ASSERT_EQ(xyz[i * 3 + j], j < m.dim ? m.positions[i * m.dim + j] : 0.0f);
        for (int j = 3; j < m.dim; ++j) {
            const auto* a = f.named("coordinate" + std::to_string(j));
            ASSERT_TRUE(a);
            EXPECT_EQ(a->attributes.at("type"), "Float32");
            const auto coordinate = values_of<float>(a);
            ASSERT_EQ(coordinate.size(), m.num_vertices());
            for (size_t i = 0; i < m.num_vertices(); ++i) ASSERT_EQ(coordinate[i], m.positions[i * m.dim + j]);
        }
        const auto connectivity = values_of<int64_t>(f.named("connectivity"));
        EXPECT_TRUE(std::equal(connectivity.begin(), connectivity.end(), m.simplices.begin(), m.simplices.end()));
        const auto offsets = values_of<int64_t>(f.named("offsets"));
        ASSERT_EQ(offsets.size(), m.num_simplices());
        for (size_t s = 0; s < offsets.size(); ++s) ASSERT_EQ(offsets[s], static_cast<int64_t>((s + 1) * m.dim));
        const auto types = values_of<uint8_t>(f.named("types"));
        EXPECT_EQ(types, std::vector<uint8_t>(m.num_simplices(), c.cell_type));
        for (const char* name : {"connectivity", "offsets"}) EXPECT_EQ(f.named(name)->attributes.at("type"), "Int64");
        EXPECT_EQ(f.named("types")->attributes.at("type"), "UInt8");
    }
}

// The writers format their files in chunks on a pool: a mesh of many chunks and rounds of them
// gives the same bytes on any number of threads, in every format, with normals too.
TEST_F(IoFiles, MeshWritersAnyThreadCount) {
    const Volume v = expression_volume("sin(9*x)*cos(9*y)+sin(9*y)*cos(9*z)+sin(9*z)*cos(9*x)", {90, 90, 90});
    const Mesh m = extract_cpu(v.field(), {.isovalue = 0.1});
    ASSERT_GT(m.num_simplices(), 200000u);
    const std::vector<float> normals = vertex_normals(v.field(), m, 0.1);
    const Volume v4 = expression_volume("x^2+y^2+z^2+t^2", {16, 15, 14, 13});
    const Mesh m4 = extract_cpu(v4.field(), {.isovalue = 0.5});
    auto bytes = [&](const std::string& name, const Mesh& mesh, const std::vector<float>& n, int threads) {
        const std::string path = (dir / name).string();
        write_mesh(path, mesh, n, {.threads = threads});
        std::string all;
        for (const auto& file : mesh_output_files(path)) {
            std::ifstream in(file, std::ios::binary);
            all.append(std::istreambuf_iterator<char>(in), {});
        }
        return all;
    };
    struct Case {
        std::string name;
        const Mesh& mesh;
        std::vector<float> normals;
    };
    for (const Case& c : {Case{"m.ply", m, {}}, Case{"n.ply", m, normals}, Case{"m.obj", m, {}}, Case{"n.obj", m, normals},
                          Case{"m.off", m, {}}, Case{"m.vtu", m, {}}, Case{"m.npy", m, {}}, Case{"m4.off", m4, {}}, Case{"m4.vtu", m4, {}}}) {
        const std::string one = bytes(c.name, c.mesh, c.normals, 1);
        EXPECT_GT(one.size(), c.mesh.num_simplices()) << c.name;
        for (int threads : {2, 3, 8}) EXPECT_TRUE(bytes(c.name, c.mesh, c.normals, threads) == one) << c.name << " on " << threads << " threads";
    }
}

}  // namespace
}  // namespace isohull
