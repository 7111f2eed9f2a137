// A mesh file made of parts (io/mesh_parts.hpp, what the ranks of an MPI job write together):
// each part's bytes of each array, put after the parts before it, and the common bytes once,
// are write_mesh's file, byte for byte, for every format, dimension and split, without MPI.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/io/mesh_parts.hpp>
#include <isohull/io/mesh_writers.hpp>

#include "support/fields.hpp"
#include "support/temp_files.hpp"

namespace isohull {
namespace {

// What one part gives a sink, in order: common bytes and own bytes, one string each.
struct Segment {
    bool common;
    std::string bytes;
};

class RecordingSink final : public MeshSink {
public:
    std::vector<Segment> segments;
    void common(std::string_view b) override { segments.push_back({true, std::string(b)}); }
    void own(const void* data, size_t size) override { segments.push_back({false, std::string(static_cast<const char*>(data), size)}); }
    void own_records(size_t n, size_t max_bytes, const Format& format) override {
        // Formatted in uneven runs, as a sink may.
        std::string bytes;
        std::vector<char> chunk;
        for (size_t begin = 0, run = 1; begin < n; begin += run, run = run * 3 % 7 + 1) {
            const size_t end = std::min(n, begin + run);
            chunk.assign((end - begin) * max_bytes + kFormatScratch, '\0');
            const char* stop = format(chunk.data(), begin, end);
            bytes.append(chunk.data(), static_cast<size_t>(stop - chunk.data()));
        }
        own(bytes.data(), bytes.size());
    }
};

// The mesh's vertices [v0, v1) and simplices [s0, s1) as a part.
template <class M>
M part_of(const M& m, size_t v0, size_t v1, size_t s0, size_t s1) {
    M p;
    p.dim = m.dim;
    const size_t d = static_cast<size_t>(m.dim), corners = m.num_simplices() ? m.simplices.size() / m.num_simplices() : d;
    p.positions.assign(m.positions.begin() + static_cast<ptrdiff_t>(v0 * d), m.positions.begin() + static_cast<ptrdiff_t>(v1 * d));
    p.simplices.assign(m.simplices.begin() + static_cast<ptrdiff_t>(s0 * corners), m.simplices.begin() + static_cast<ptrdiff_t>(s1 * corners));
    if constexpr (requires { m.band; })
        if (!m.band.empty()) p.band.assign(m.band.begin() + static_cast<ptrdiff_t>(s0), m.band.begin() + static_cast<ptrdiff_t>(s1));
    return p;
}

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

class MeshParts : public test::TempFiles {
protected:
    // write_mesh's (or write_solid_mesh's) files against the parts' bytes joined, for parts cut
    // at vertex and simplex fractions that are not the same.
    template <class M, class Files, class Write>
    void expect_joined(const std::string& name, const M& m, const Files& files_of, const Write& write) {
        SCOPED_TRACE(name);
        const std::string out = path(name);
        write(out);
        const size_t nv = m.num_vertices(), ns = m.num_simplices();
        const std::vector<std::pair<size_t, size_t>> cuts = {{0, 0}, {nv / 3, ns / 2}, {nv / 3, ns / 2 + 1}, {nv * 4 / 5, ns * 3 / 4}, {nv, ns}};
        std::vector<std::vector<MeshFile>> parts_files;
        std::vector<M> parts;
        parts.reserve(cuts.size() - 1);
        for (size_t k = 0; k + 1 < cuts.size(); ++k) {
            parts.push_back(part_of(m, cuts[k].first, cuts[k + 1].first, cuts[k].second, cuts[k + 1].second));
            parts_files.push_back(files_of(out, parts.back(), MeshPart{cuts[k].first, cuts[k].second, nv, ns}));
        }
        expect_parts_join(parts_files);
    }

    // The parts' files written each to its sink and joined: each common segment once (the same
    // on every part), each own segment of every part in part order.
    static void expect_parts_join(const std::vector<std::vector<MeshFile>>& parts_files) {
        for (size_t f = 0; f < parts_files[0].size(); ++f) {
            std::vector<RecordingSink> sinks(parts_files.size());
            for (size_t k = 0; k < parts_files.size(); ++k) parts_files[k][f].write(sinks[k]);
            std::string joined;
            for (size_t i = 0; i < sinks[0].segments.size(); ++i) {
                for (const RecordingSink& s : sinks) ASSERT_EQ(s.segments.size(), sinks[0].segments.size());
                if (sinks[0].segments[i].common) {
                    for (const RecordingSink& s : sinks) ASSERT_EQ(s.segments[i].bytes, sinks[0].segments[i].bytes) << "common bytes differ";
                    joined += sinks[0].segments[i].bytes;
                } else {
                    for (const RecordingSink& s : sinks) joined += s.segments[i].bytes;
                }
            }
            EXPECT_TRUE(joined == file_bytes(parts_files[0][f].path)) << parts_files[0][f].path;
        }
    }
};

TEST_F(MeshParts, JoinedAreTheWholeFileInEveryFormat) {
    for (const auto& shape : {test::shape_of({31, 23}), test::shape_of({13, 11, 9}), test::shape_of({7, 6, 6, 5}), test::shape_of({5, 5, 4, 4, 4})}) {
        const std::vector<float> v = test::random_values<float>(shape, 3);
        const Mesh m = extract_cpu(ScalarField::dense(shape, ScalarType::f32, v.data()), {.isovalue = 0.05});
        ASSERT_GT(m.num_simplices(), 10u);
        std::vector<std::string> formats = {".off", ".vtu", ".npy"};
        if (shape.dim == 3) formats.push_back(".ply");
        if (shape.dim <= 3) formats.push_back(".obj");
        for (const std::string& ext : formats) {
            std::string name = "m0";
            name[1] = static_cast<char>('0' + shape.dim);
            expect_joined(name + ext, m, [](const std::string& p, const Mesh& part, const MeshPart& at) { return mesh_files(p, part, at); },
                          [&](const std::string& p) { write_mesh(p, m); });
        }
    }
}

TEST_F(MeshParts, SolidMeshesTooWithTheirBands) {
    SolidMesh m;
    m.dim = 3;
    for (int i = 0; i < 40; ++i) m.positions.insert(m.positions.end(), {0.1f * i, 0.2f * (i % 7), -0.3f * (i % 5)});
    for (uint64_t s = 0; s < 31; ++s) {
        m.simplices.insert(m.simplices.end(), {s, s + 1, s + 5, s + 9});
        m.band.push_back(static_cast<int32_t>(s % 3));
    }
    for (const std::string ext : {".vtu", ".npy"})
        expect_joined("s" + ext, m, [](const std::string& p, const SolidMesh& part, const MeshPart& at) { return solid_mesh_files(p, part, at); },
                      [&](const std::string& p) { write_solid_mesh(p, m); });
}

// Parts of several runs each (an interval volume's part across ranks: a run a level, a run a
// band): the arrays cut into blocks, each block into one piece a part (some empty), a part's
// runs its pieces in block order.
TEST_F(MeshParts, PartsOfSeveralRunsJoinToo) {
    SolidMesh m;
    m.dim = 3;
    for (int i = 0; i < 50; ++i) m.positions.insert(m.positions.end(), {0.1f * i, 0.2f * (i % 7), -0.3f * (i % 5)});
    for (uint64_t s = 0; s < 37; ++s) {
        m.simplices.insert(m.simplices.end(), {s, s + 1, s + 5, s + 13});
        m.band.push_back(static_cast<int32_t>(s / 13));
    }
    // Block boundaries, then each block's cuts between 3 parts: [block start, cut1, cut2, block end).
    const std::vector<std::vector<size_t>> vcuts = {{0, 4, 4, 11}, {11, 20, 31, 31}, {31, 33, 44, 50}};
    const std::vector<std::vector<size_t>> scuts = {{0, 0, 6, 13}, {13, 14, 20, 26}, {26, 30, 30, 37}};
    for (const std::string ext : {".vtu", ".npy"}) {
        const std::string out = path("runs" + ext);
        write_solid_mesh(out, m);
        std::vector<SolidMesh> parts(3);
        std::vector<MeshPart> at(3, MeshPart{.vertices = m.num_vertices(), .simplices = m.num_simplices()});
        for (size_t k = 0; k < 3; ++k) {
            parts[k].dim = 3;
            for (const auto& c : vcuts) {
                parts[k].positions.insert(parts[k].positions.end(), m.positions.begin() + static_cast<ptrdiff_t>(c[k] * 3),
                                          m.positions.begin() + static_cast<ptrdiff_t>(c[k + 1] * 3));
                at[k].vertex_runs.push_back({c[k], c[k + 1] - c[k]});
            }
            for (const auto& c : scuts) {
                parts[k].simplices.insert(parts[k].simplices.end(), m.simplices.begin() + static_cast<ptrdiff_t>(c[k] * 4),
                                          m.simplices.begin() + static_cast<ptrdiff_t>(c[k + 1] * 4));
                parts[k].band.insert(parts[k].band.end(), m.band.begin() + static_cast<ptrdiff_t>(c[k]), m.band.begin() + static_cast<ptrdiff_t>(c[k + 1]));
                at[k].simplex_runs.push_back({c[k], c[k + 1] - c[k]});
            }
        }
        std::vector<std::vector<MeshFile>> files;
        for (size_t k = 0; k < 3; ++k) files.push_back(solid_mesh_files(out, parts[k], at[k]));
        SCOPED_TRACE(ext);
        expect_parts_join(files);
    }
    // Runs that do not add up to the part, or pass the whole, are refused.
    SolidMesh one = m;
    EXPECT_THROW(solid_mesh_files(path("x.vtu"), one, {.vertices = 50, .simplices = 37, .vertex_runs = {{0, 49}}}), std::invalid_argument);
    EXPECT_THROW(solid_mesh_files(path("x.vtu"), one, {.vertices = 50, .simplices = 37, .simplex_runs = {{1, 37}}}), std::invalid_argument);
}

TEST_F(MeshParts, APvtuIsAnIndexOfVtuPieces) {
    const auto shape = test::shape_of({7, 6, 6, 5});
    const std::vector<float> v = test::random_values<float>(shape, 5);
    const Mesh m = extract_cpu(ScalarField::dense(shape, ScalarType::f32, v.data()), {.isovalue = 0.05});
    write_mesh(path("m.pvtu"), m);
    write_mesh(path("m.vtu"), m);
    EXPECT_EQ(mesh_output_files(path("m.pvtu")), (std::vector<std::string>{path("m.pvtu"), path("m_0.vtu")}));
    EXPECT_TRUE(file_bytes(path("m_0.vtu")) == file_bytes(path("m.vtu")));
    const std::string index = file_bytes(path("m.pvtu"));
    EXPECT_EQ(index, pvtu_text(path("m.pvtu"), 4, 1));
    // The pieces by name beside the index, and the arrays the pieces hold (coordinate3 in 4D).
    EXPECT_NE(index.find("<Piece Source=\"m_0.vtu\"/>"), std::string::npos) << index;
    EXPECT_NE(index.find("<PDataArray type=\"Float32\" Name=\"coordinate3\"/>"), std::string::npos) << index;
    EXPECT_NE(pvtu_text("out/x.pvtu", 3, 3).find("<Piece Source=\"x_2.vtu\"/>"), std::string::npos);
    EXPECT_EQ(pvtu_piece_path("out/x.pvtu", 2), "out/x_2.vtu");
}

TEST_F(MeshParts, APartPastTheWholeIsRefused) {
    Mesh m;
    m.dim = 3;
    m.positions.assign(9, 0.0f);
    m.simplices = {0, 1, 2};
    EXPECT_THROW(mesh_files(path("x.ply"), m, {.first_vertex = 1, .vertices = 3, .simplices = 1}), std::invalid_argument);
    EXPECT_NO_THROW(mesh_files(path("x.ply"), m, {.first_vertex = 2, .first_simplex = 4, .vertices = 5, .simplices = 5}));
    // Normals and .pvtu pieces are for a whole mesh.
    EXPECT_THROW(mesh_files(path("x.ply"), m, {.first_vertex = 2, .vertices = 5, .simplices = 1}, std::vector<float>(9, 0.0f)), std::invalid_argument);
    EXPECT_THROW(mesh_files(path("x.pvtu"), m, {.first_vertex = 2, .vertices = 5, .simplices = 1}), std::invalid_argument);
}

}  // namespace
}  // namespace isohull
