#include <isohull/io/mesh_writers.hpp>
#include <isohull/io/mesh_parts.hpp>

#include <algorithm>
#include <bit>
#include <cstring>
#include <functional>
#include <sstream>
#include <memory>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <isohull/support/atomic_write.hpp>
#include <isohull/support/piece_pool.hpp>

#include "io_support.hpp"
#include "text_format.hpp"

namespace isohull {

using io_detail::lower_extension;
using io_detail::put_float;
using io_detail::put_uint;

// The binary formats are written as the machine holds the numbers.
static_assert(std::endian::native == std::endian::little, "the .ply, .vtu and .npy writers write little-endian numbers as they are in memory");

namespace {

static_assert(MeshSink::kFormatScratch >= io_detail::kScratch);

// The whole mesh in order into a stream: records formatted in chunks on a pool and written in
// chunk order, so that the bytes do not depend on the thread count: one write a chunk (up to a
// quarter of a megabyte) instead of a stream insertion a number. While the pool formats a round
// of chunks, one of its threads writes the round before, so that the copy into the page cache
// overlaps the formatting. A round has four chunks a thread, and two: at a round's end the
// threads wait for the slowest, which costs less the more and the smaller the chunks are;
// smaller chunks would take more write calls.
class StreamSink final : public MeshSink {
public:
    StreamSink(std::ostream& out, int threads) : out_(out), pool_(threads), per_round_(4 * std::max(threads, 1) + 2) {
        for (auto& r : rounds_) r.resize(per_round_);
    }

    void common(std::string_view bytes) override { own(bytes.data(), bytes.size()); }
    void own(const void* data, size_t size) override { out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(size)); }

    void own_records(size_t n, size_t max_bytes, const Format& format) override {
        const size_t per_chunk = std::max<size_t>(1, kChunkBytes / max_bytes);
        const size_t chunks = (n + per_chunk - 1) / per_chunk, capacity = per_chunk * max_bytes + kFormatScratch;
        for (size_t first = 0, round = 0;; first += per_round_, ++round) {
            const size_t count = first < chunks ? std::min(per_round_, chunks - first) : 0;
            auto& fill = rounds_[round % 2];
            auto& drain = rounds_[(round + 1) % 2];
            // Task 0 writes the previous round; it comes first so that it overlaps the formatting.
            pool_.run(static_cast<int64_t>(count + 1), [&](int64_t b, int64_t e, bool) {
                for (auto t = static_cast<size_t>(b); t < static_cast<size_t>(e); ++t) {
                    if (t == 0) {
                        for (Chunk& c : drain) own(c.data.get(), std::exchange(c.size, 0));
                        continue;
                    }
                    Chunk& c = fill[t - 1];
                    if (c.capacity < capacity) c.data.reset(new char[capacity]), c.capacity = capacity;
                    const size_t begin = (first + t - 1) * per_chunk, end = std::min(n, begin + per_chunk);
                    c.size = static_cast<size_t>(format(c.data.get(), begin, end) - c.data.get());
                }
            });
            if (count == 0) return;
        }
    }

private:
    static constexpr size_t kChunkBytes = size_t(256) << 10;  // the most a chunk may need
    struct Chunk {
        std::unique_ptr<char[]> data;
        size_t capacity = 0, size = 0;
    };
    std::ostream& out_;
    PiecePool pool_;
    size_t per_round_;
    std::vector<Chunk> rounds_[2];
};

// A Format for MeshSink::own_records from one that writes record i at p.
template <class One>
auto each(const One& one) {
    return [one](char* p, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) p = one(p, i);
        return p;
    };
}

std::string npy_base(const std::string& path) { return path.substr(0, path.size() - 4); }

// The most text n coordinates or n indices take, with a separator after each.
constexpr size_t point_chars(int n) { return static_cast<size_t>(n) * (io_detail::kMaxFloatChars + 1); }
constexpr size_t index_chars(int n) { return static_cast<size_t>(n) * (io_detail::kMaxUintChars + 1); }

// The first n coordinates of a vertex, space-separated, from its dim coordinates at x; 0 past
// them (for the formats that always hold three). The loops copy the mesh's pointers and
// dimension into locals first: the char stores could alias them, so that they would be loaded
// again after every number.
char* put_point(char* p, const float* x, int dim, int n) {
    for (int j = 0; j < n; ++j) {
        if (j) *p++ = ' ';
        p = put_float(p, j < dim ? x[j] : 0.0f);
    }
    return p;
}

// A run of a part's records (vertices or simplices): where it starts among them, its length,
// and its first record's index in the whole mesh's array.
struct Run {
    size_t local = 0, count = 0;
    uint64_t first = 0;
};
std::vector<Run> runs_of(const std::vector<MeshRun>& runs, size_t n, uint64_t first) {
    if (runs.empty()) return {{0, n, first}};
    std::vector<Run> out;
    size_t at = 0;
    for (const MeshRun& r : runs) out.push_back({at, r.count, r.first}), at += r.count;
    return out;
}

// The part's bytes of an array of `record`-byte records, a run at a time (each at its place).
void own_runs(MeshSink& out, const std::vector<Run>& runs, const void* data, size_t record) {
    for (const Run& r : runs) out.own(static_cast<const char*>(data) + r.local * record, r.count * record);
}
// The same for records made by format(p, begin, end) (the part's own record indices).
template <class Format>
void own_record_runs(MeshSink& out, const std::vector<Run>& runs, size_t max_bytes, const Format& format) {
    for (const Run& r : runs)
        out.own_records(r.count, max_bytes, [&format, local = r.local](char* p, size_t begin, size_t end) { return format(p, local + begin, local + end); });
}

// What the writers read of a mesh: a surface (Mesh, dim vertices a simplex) or a
// full-dimensional one (SolidMesh, dim + 1, with its band labels); the part's own vertices and
// simplices (nv, ns), where they lie in the whole mesh, and their runs.
struct MeshView {
    int dim = 0, corners = 0;  // coordinates per vertex, vertices per simplex
    const float* positions = nullptr;
    const uint64_t* simplices = nullptr;
    size_t nv = 0, ns = 0;
    // A band per simplex (SolidMesh's band as long as its simplices, also where a part has none:
    // every rank of an MPI write must write the same arrays), or none.
    bool has_band = false;
    const int32_t* band = nullptr;
    MeshPart part;
    std::vector<Run> vruns, sruns;

    MeshView(const Mesh& m, const MeshPart& p)
        : dim(m.dim), corners(m.dim), positions(m.positions.data()), simplices(m.simplices.data()), nv(m.num_vertices()), ns(m.num_simplices()), part(p),
          vruns(runs_of(p.vertex_runs, nv, p.first_vertex)), sruns(runs_of(p.simplex_runs, ns, p.first_simplex)) {}
    MeshView(const SolidMesh& m, const MeshPart& p)
        : dim(m.dim), corners(m.dim + 1), positions(m.positions.data()), simplices(m.simplices.data()), nv(m.num_vertices()), ns(m.num_simplices()),
          has_band(m.band.size() == m.num_simplices()), band(m.band.data()), part(p), vruns(runs_of(p.vertex_runs, nv, p.first_vertex)),
          sruns(runs_of(p.simplex_runs, ns, p.first_simplex)) {}
};

void write_ply(MeshSink& out, const MeshView& m, std::span<const float> normals) {
    std::ostringstream header;
    header << "ply\nformat binary_little_endian 1.0\ncomment isohull\nelement vertex " << m.part.vertices
           << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (!normals.empty()) header << "property float nx\nproperty float ny\nproperty float nz\n";
    header << "element face " << m.part.simplices << "\nproperty list uchar uint vertex_indices\nend_header\n";
    out.common(header.str());
    const float* positions = m.positions;
    if (normals.empty()) {
        own_runs(out, m.vruns, positions, 3 * sizeof(float));
    } else {
        own_record_runs(out, m.vruns, 24, [&](char* p, size_t begin, size_t end) {
            for (size_t v = begin; v < end; ++v, p += 24) {
                std::memcpy(p, &positions[v * 3], 12);
                std::memcpy(p + 12, &normals[v * 3], 12);
            }
            return p;
        });
    }
    const uint64_t* simplices = m.simplices;
    own_record_runs(out, m.sruns, 13, [simplices](char* p, size_t begin, size_t end) {
        for (size_t s = begin; s < end; ++s, p += 13) {
            p[0] = 3;
            for (int j = 0; j < 3; ++j) {
                const auto i = static_cast<uint32_t>(simplices[s * 3 + j]);
                std::memcpy(p + 1 + 4 * j, &i, 4);
            }
        }
        return p;
    });
}

void write_obj(MeshSink& out, const MeshView& m, std::span<const float> normals) {
    out.common("# isohull\n");
    const float* positions = m.positions;
    const int dim = m.dim;
    own_record_runs(out, m.vruns, 3 + point_chars(3), each([positions, dim](char* p, size_t v) {
                        p[0] = 'v', p[1] = ' ';
                        p = put_point(p + 2, positions + v * dim, dim, 3);
                        *p = '\n';
                        return p + 1;
                    }));
    const float* normal = normals.data();
    out.own_records(normals.size() / 3, 3 + point_chars(3), each([normal](char* p, size_t v) {
                        p[0] = 'v', p[1] = 'n';
                        p += 2;
                        for (int j = 0; j < 3; ++j) *p++ = ' ', p = put_float(p, normal[v * 3 + j]);
                        *p = '\n';
                        return p + 1;
                    }));
    const char kind = m.dim == 2 ? 'l' : 'f';
    const bool with_normals = !normals.empty();
    const size_t face_chars = 2 + static_cast<size_t>(m.dim) * (3 + 2 * io_detail::kMaxUintChars);  // "f", " i//i" each, "\n"
    const uint64_t* simplices = m.simplices;
    // With the normals' indices or without, chosen once: the branch a number cost more than it
    // looks, as it doubled the loop's code.
    auto faces = [&](auto normal_indices) {
        own_record_runs(out, m.sruns, face_chars, each([kind, simplices, dim](char* p, size_t s) {
                            *p++ = kind;
                            for (int j = 0; j < dim; ++j) {
                                const uint64_t i = simplices[s * dim + j] + 1;
                                *p++ = ' ';
                                p = put_uint(p, i);
                                if constexpr (decltype(normal_indices)::value) p[0] = '/', p[1] = '/', p = put_uint(p + 2, i);
                            }
                            *p = '\n';
                            return p + 1;
                        }));
    };
    if (with_normals) faces(std::true_type{});
    else faces(std::false_type{});
}

// OFF by coordinates: OFF in 3D, 4OFF in 4D, nOFF otherwise; faces of `corners` vertices.
void write_off(MeshSink& out, const MeshView& m) {
    std::ostringstream header;
    if (m.dim == 3) header << "OFF\n";
    else if (m.dim == 4) header << "4OFF\n";
    else header << "nOFF\n" << m.dim << '\n';
    header << m.part.vertices << ' ' << m.part.simplices << " 0\n";
    out.common(header.str());
    const float* positions = m.positions;
    const uint64_t* simplices = m.simplices;
    const int dim = m.dim, corners = m.corners;
    own_record_runs(out, m.vruns, point_chars(dim), each([positions, dim](char* p, size_t v) {
                        p = put_point(p, positions + v * dim, dim, dim);
                        *p = '\n';
                        return p + 1;
                    }));
    // Each face starts with its vertex count, the same for all: its text once, copied.
    struct Count {
        char text[io_detail::kMaxUintChars + io_detail::kScratch];
        size_t chars;
    } count;
    count.chars = static_cast<size_t>(put_uint(count.text, static_cast<uint64_t>(corners)) - count.text);
    own_record_runs(out, m.sruns, 3 + index_chars(corners), each([simplices, corners, count](char* p, size_t s) {
                        std::memcpy(p, count.text, io_detail::kMaxUintChars);  // a fixed size: no call (the record has room)
                        p += count.chars;
                        for (int j = 0; j < corners; ++j) *p++ = ' ', p = put_uint(p, simplices[s * corners + j]);
                        *p = '\n';
                        return p + 1;
                    }));
}

// One array of a .vtu file: its DataArray element's attributes (type, name, components) and,
// in the appended data, its byte count (the whole mesh's) as a UInt64 before the bytes that
// write gives (the part's).
struct VtuArray {
    std::string attributes;
    uint64_t size;
    std::function<void(MeshSink&)> write;
};

// The XML, up to the '_' that starts the appended data: the arrays past the third coordinate
// as point data, the band as cell data, then the points and the cells' three arrays.
std::string vtu_xml(const MeshView& m, const std::vector<VtuArray>& arrays) {
    std::ostringstream out;
    uint64_t offset = 0;  // from the byte after the '_'
    size_t next = 0;
    auto elements = [&](size_t count) {
        for (const size_t end = next + count; next < end; ++next) {
            out << "<DataArray " << arrays[next].attributes << " format=\"appended\" offset=\"" << offset << "\"/>\n";
            offset += sizeof(uint64_t) + arrays[next].size;
        }
    };
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << m.part.vertices << "\" NumberOfCells=\"" << m.part.simplices << "\">\n";
    if (m.dim > 3) {
        out << "<PointData>\n";
        elements(static_cast<size_t>(m.dim - 3));
        out << "</PointData>\n";
    }
    if (m.has_band) {
        out << "<CellData Scalars=\"band\">\n";
        elements(1);
        out << "</CellData>\n";
    }
    out << "<Points>\n";
    elements(1);
    out << "</Points>\n<Cells>\n";
    elements(3);
    out << "</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
    return out.str();
}

// VTK XML with its arrays in raw appended data, as ParaView writes it: VTK reads it without
// parsing numbers, and it is a quarter smaller than the text for a triangle mesh (the indices
// take eight bytes each). The arrays that are the mesh's own bytes (3D points, the indices as
// Int64) are written straight from it.
void write_vtu(MeshSink& out, const MeshView& m) {
    // VTK cells by vertex count: vertex, line, triangle, tetrahedron; larger simplices as
    // poly-vertex cells (VTK has no 4-simplex).
    const char cell_type = m.corners == 1 ? 1 : m.corners == 2 ? 3 : m.corners == 3 ? 5 : m.corners == 4 ? 10 : 2;
    const size_t d = static_cast<size_t>(m.dim), c = static_cast<size_t>(m.corners);
    const uint64_t all_nv = m.part.vertices, all_ns = m.part.simplices;
    const float* positions = m.positions;
    std::vector<VtuArray> arrays;
    for (size_t j = 3; j < d; ++j) {
        arrays.push_back({"type=\"Float32\" Name=\"coordinate" + std::to_string(j) + "\"", all_nv * 4, [&m, positions, d, j](MeshSink& o) {
                              own_record_runs(o, m.vruns, 4, [=](char* p, size_t begin, size_t end) {
                                  for (size_t v = begin; v < end; ++v, p += 4) std::memcpy(p, &positions[v * d + j], 4);
                                  return p;
                              });
                          }});
    }
    if (m.has_band) arrays.push_back({"type=\"Int32\" Name=\"band\"", all_ns * 4, [&](MeshSink& o) { own_runs(o, m.sruns, m.band, 4); }});
    arrays.push_back({"type=\"Float32\" NumberOfComponents=\"3\"", all_nv * 12, [&m, positions, d](MeshSink& o) {
                          if (d == 3) {
                              own_runs(o, m.vruns, positions, 12);
                              return;
                          }
                          own_record_runs(o, m.vruns, 12, [=](char* p, size_t begin, size_t end) {
                              for (size_t v = begin; v < end; ++v, p += 12) {
                                  const float xyz[3] = {positions[v * d], d > 1 ? positions[v * d + 1] : 0.0f, d > 2 ? positions[v * d + 2] : 0.0f};
                                  std::memcpy(p, xyz, 12);
                              }
                              return p;
                          });
                      }});
    // Indices below 2^63: the same bytes as Int64.
    arrays.push_back({"type=\"Int64\" Name=\"connectivity\"", all_ns * c * 8, [&](MeshSink& o) { own_runs(o, m.sruns, m.simplices, c * 8); }});
    arrays.push_back({"type=\"Int64\" Name=\"offsets\"", all_ns * 8, [&m, c](MeshSink& o) {
                          for (const Run& r : m.sruns)  // each cell's end in the whole connectivity array
                              o.own_records(r.count, 8, [c, first = r.first](char* p, size_t begin, size_t end) {
                                  for (size_t s = begin; s < end; ++s, p += 8) {
                                      const auto offset = static_cast<int64_t>((first + s + 1) * c);
                                      std::memcpy(p, &offset, 8);
                                  }
                                  return p;
                              });
                      }});
    arrays.push_back({"type=\"UInt8\" Name=\"types\"", all_ns, [&m, cell_type](MeshSink& o) {
                          own_record_runs(o, m.sruns, 1, [=](char* p, size_t begin, size_t end) { return static_cast<char*>(std::memset(p, cell_type, end - begin)) + (end - begin); });
                      }});
    out.common(vtu_xml(m, arrays));
    for (const VtuArray& a : arrays) {
        out.common(std::string_view(reinterpret_cast<const char*>(&a.size), sizeof a.size));
        a.write(out);
    }
    out.common("\n</AppendedData>\n</VTKFile>\n");
}

// An .npy array of `rows` rows of `cols` (cols 0: one-dimensional), the part's runs of them
// (`record` bytes a row) from `data`.
void write_npy(MeshSink& out, const char* descr, uint64_t rows, int cols, const std::vector<Run>& runs, const void* data, size_t record) {
    const std::string shape = cols ? std::to_string(rows) + ", " + std::to_string(cols) : std::to_string(rows) + ",";
    std::string header = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': (" + shape + "), }";
    const size_t total = 10 + header.size() + 1;
    header.append((64 - total % 64) % 64, ' ');
    header += '\n';
    const auto len = static_cast<uint16_t>(header.size());
    std::string start("\x93NUMPY\x01\x00", 8);
    start.append(reinterpret_cast<const char*>(&len), 2);
    out.common(start + header);
    own_runs(out, runs, data, record);
}

// A thread for every 64 Ki vertices and simplices at most: a small file is written before
// more threads would have started.
int writer_threads(size_t vertices, size_t simplices, int threads) {
    return PiecePool::threads_for(threads, static_cast<int64_t>(vertices + simplices), 65536);
}

// The files, each to its temporary name, then renamed together.
void write_in_order(const std::vector<MeshFile>& files, int threads) {
    std::vector<std::pair<std::string, std::function<void(std::ostream&)>>> streams;
    for (const MeshFile& f : files)
        streams.emplace_back(f.path, [&f, threads](std::ostream& out) {
            StreamSink sink(out, threads);
            f.write(sink);
        });
    write_files_atomically(streams);
}

// Runs within the whole array, `n` records in all.
bool runs_fit(const std::vector<MeshRun>& runs, uint64_t first, size_t n, uint64_t whole) {
    if (runs.empty()) return first + n <= whole;
    uint64_t sum = 0;
    for (const MeshRun& r : runs) {
        if (r.first + r.count > whole) return false;
        sum += r.count;
    }
    return sum == n;
}

void check_part(const MeshPart& part, size_t nv, size_t ns) {
    if (!runs_fit(part.vertex_runs, part.first_vertex, nv, part.vertices) || !runs_fit(part.simplex_runs, part.first_simplex, ns, part.simplices))
        throw std::invalid_argument("a mesh part past the whole mesh's " + std::to_string(part.vertices) + " vertices and " + std::to_string(part.simplices) +
                                    " simplices");
}

std::string file_name(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

void write_mesh_files(const std::vector<MeshFile>& files, int threads) { write_in_order(files, threads); }

std::string pvtu_piece_path(const std::string& pvtu, int piece) { return pvtu.substr(0, pvtu.size() - 5) + "_" + std::to_string(piece) + ".vtu"; }

std::string pvtu_text(const std::string& pvtu, int dim, int pieces) {
    // The arrays as write_vtu's, by type and name alone.
    std::ostringstream out;
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "<PUnstructuredGrid GhostLevel=\"0\">\n";
    if (dim > 3) {
        out << "<PPointData>\n";
        for (int j = 3; j < dim; ++j) out << "<PDataArray type=\"Float32\" Name=\"coordinate" << j << "\"/>\n";
        out << "</PPointData>\n";
    }
    out << "<PPoints>\n<PDataArray type=\"Float32\" NumberOfComponents=\"3\"/>\n</PPoints>\n<PCells>\n"
        << "<PDataArray type=\"Int64\" Name=\"connectivity\"/>\n<PDataArray type=\"Int64\" Name=\"offsets\"/>\n<PDataArray type=\"UInt8\" Name=\"types\"/>\n"
        << "</PCells>\n";
    for (int k = 0; k < pieces; ++k) out << "<Piece Source=\"" << file_name(pvtu_piece_path(pvtu, k)) << "\"/>\n";
    out << "</PUnstructuredGrid>\n</VTKFile>\n";
    return out.str();
}

std::vector<std::string> mesh_output_files(const std::string& path) {
    if (lower_extension(path) == ".npy") return {npy_base(path) + ".vertices.npy", npy_base(path) + ".simplices.npy"};
    if (lower_extension(path) == ".pvtu") return {path, pvtu_piece_path(path, 0)};
    return {path};
}

std::vector<MeshFile> mesh_files(const std::string& path, const Mesh& m, const MeshPart& part, const std::vector<float>& normals) {
    const std::string ext = lower_extension(path);
    check_part(part, m.num_vertices(), m.num_simplices());
    if (!normals.empty() && (m.dim != 3 || normals.size() != m.num_vertices() * 3)) throw std::invalid_argument("normals need a 3D mesh, 3 per vertex");
    if (!normals.empty() && ext != ".ply" && ext != ".obj") throw std::runtime_error(path + ": normals are written to .ply and .obj only");
    if (!normals.empty() && (part.first_vertex != 0 || part.vertices != m.num_vertices())) throw std::invalid_argument("normals are written for the whole mesh only");
    const MeshView view(m, part);
    // The normals by a view: the writers outlive this call, and an empty default argument with it.
    const std::span<const float> normal_view = normals.empty() ? std::span<const float>() : std::span<const float>(normals);
    if (ext == ".ply") {
        if (m.dim != 3) throw std::runtime_error(path + ": .ply holds 3D triangle meshes; this mesh is " + std::to_string(m.dim) + "D (use .off, .vtu or .npy)");
        if (part.vertices > UINT32_MAX) throw std::runtime_error(path + ": more than 2^32 vertices for .ply's 32-bit indices");
        return {{path, [view, normal_view](MeshSink& out) { write_ply(out, view, normal_view); }}};
    }
    if (ext == ".obj") {
        if (m.dim != 2 && m.dim != 3) throw std::runtime_error(path + ": .obj holds 2D or 3D meshes; this mesh is " + std::to_string(m.dim) + "D (use .off, .vtu or .npy)");
        return {{path, [view, normal_view](MeshSink& out) { write_obj(out, view, normal_view); }}};
    }
    if (ext == ".off") return {{path, [view](MeshSink& out) { write_off(out, view); }}};
    if (ext == ".vtu") return {{path, [view](MeshSink& out) { write_vtu(out, view); }}};
    if (ext == ".pvtu") {  // one piece: the part as a .vtu of its own
        if (part.first_vertex != 0 || part.first_simplex != 0 || part.vertices != m.num_vertices())
            throw std::invalid_argument(path + ": a .pvtu's pieces are meshes of their own, not parts of one file");
        return {{path, [path, dim = m.dim](MeshSink& out) { out.common(pvtu_text(path, dim, 1)); }},
                {pvtu_piece_path(path, 0), [view](MeshSink& out) { write_vtu(out, view); }}};
    }
    if (ext == ".npy") {
        const auto names = mesh_output_files(path);
        return {{names[0], [view](MeshSink& out) { write_npy(out, "<f4", view.part.vertices, view.dim, view.vruns, view.positions, view.dim * sizeof(float)); }},
                {names[1], [view](MeshSink& out) { write_npy(out, "<u8", view.part.simplices, view.dim, view.sruns, view.simplices, view.dim * sizeof(uint64_t)); }}};
    }
    throw std::runtime_error(path + ": unknown output format '" + ext + "' (.ply, .obj, .off, .vtu, .pvtu, .npy)");
}

void write_mesh(const std::string& path, const Mesh& m, const std::vector<float>& normals, const MeshWriteOptions& options) {
    write_in_order(mesh_files(path, m, whole_mesh_part(m), normals), writer_threads(m.num_vertices(), m.num_simplices(), options.threads));
}

std::vector<std::string> solid_mesh_output_files(const std::string& path) {
    if (lower_extension(path) == ".npy") return {npy_base(path) + ".vertices.npy", npy_base(path) + ".simplices.npy", npy_base(path) + ".band.npy"};
    return {path};
}

void check_solid_mesh_output(const std::string& path, int dim) {
    const std::string ext = lower_extension(path);
    if (ext == ".vtu" || ext == ".npy") return;
    if (ext == ".off") {
        if (dim == 2) return;
        throw std::runtime_error(path + ": .off holds polygons, the triangles of a 2D interval volume; this one is " + std::to_string(dim) + "D (use .vtu or .npy)");
    }
    if (ext == ".ply" || ext == ".obj")
        throw std::runtime_error(path + ": " + ext + " holds surfaces, not " + std::to_string(dim) + "-simplices (use .vtu, .npy, or .off in 2D)");
    throw std::runtime_error(path + ": unknown output format '" + ext + "' (.vtu, .npy, .off)");
}

std::vector<MeshFile> solid_mesh_files(const std::string& path, const SolidMesh& m, const MeshPart& part) {
    check_solid_mesh_output(path, m.dim);
    check_part(part, m.num_vertices(), m.num_simplices());
    if (!m.band.empty() && m.band.size() != m.num_simplices()) throw std::invalid_argument("a band per simplex: " + std::to_string(m.band.size()) + " for " + std::to_string(m.num_simplices()));
    const std::string ext = lower_extension(path);
    const MeshView view(m, part);
    if (ext == ".off") return {{path, [view](MeshSink& out) { write_off(out, view); }}};
    if (ext == ".vtu") return {{path, [view](MeshSink& out) { write_vtu(out, view); }}};
    const auto names = solid_mesh_output_files(path);
    return {{names[0], [view](MeshSink& out) { write_npy(out, "<f4", view.part.vertices, view.dim, view.vruns, view.positions, view.dim * sizeof(float)); }},
            {names[1], [view](MeshSink& out) { write_npy(out, "<u8", view.part.simplices, view.corners, view.sruns, view.simplices, view.corners * sizeof(uint64_t)); }},
            // Without bands, every simplex in band 0: the three files always go together.
            {names[2], [view](MeshSink& out) {
                 if (view.has_band) {
                     write_npy(out, "<i4", view.part.simplices, 0, view.sruns, view.band, sizeof(int32_t));
                     return;
                 }
                 const std::vector<int32_t> zeros(view.ns, 0);
                 write_npy(out, "<i4", view.part.simplices, 0, view.sruns, zeros.data(), sizeof(int32_t));
             }}};
}

void write_solid_mesh(const std::string& path, const SolidMesh& m, const MeshWriteOptions& options) {
    write_in_order(solid_mesh_files(path, m, whole_mesh_part(m)), writer_threads(m.num_vertices(), m.num_simplices(), options.threads));
}

}  // namespace isohull
