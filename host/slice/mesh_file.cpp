// The .ihmesh format (layout in mesh_file.hpp): writing and reading with its checks.
#include <isohull/slice/mesh_file.hpp>

#include <sys/stat.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <isohull/slice/slice.hpp>
#include <isohull/support/atomic_write.hpp>

namespace isohull {

static_assert(std::endian::native == std::endian::little, "the .ihmesh format is little endian");

namespace {

constexpr char kMagic[8] = {'I', 'S', 'O', 'H', 'U', 'L', 'L', 'M'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeaderBytes = 192;

struct Header {
    char magic[8];
    uint32_t version;
    uint32_t dim;
    int64_t size[kMaxGridDim];
    double spacing[kMaxGridDim];
    double origin[kMaxGridDim];
    uint64_t vertices, simplices, layers, rectilinear;
};
static_assert(sizeof(Header) == kHeaderBytes);

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw std::runtime_error(path + ": " + what); }

// The positions' bytes, rounded up to keep the coordinates after them 8-byte aligned.
unsigned __int128 position_bytes(const Header& h) { return ((unsigned __int128)h.vertices * h.dim * 4 + 7) / 8 * 8; }

// The body's size for the header's counts and grid.
unsigned __int128 body_bytes(const Header& h) {
    const unsigned __int128 d = h.dim;
    unsigned __int128 n = (unsigned __int128)h.layers * 8 + (unsigned __int128)h.simplices * d * 8 + (unsigned __int128)h.vertices * 8 + position_bytes(h);
    for (uint32_t a = 0; a < h.dim && a < kMaxGridDim; ++a)
        if ((h.rectilinear >> a) & 1) n += (unsigned __int128)h.size[a] * 8;
    return n;
}

template <class V>
void put(std::ostream& out, const V& v) {
    out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(v[0])));
}

// The header's grid, checked: a dimension from 1 to 6, sizes from 1 (at most 2^40 vertices in
// all), finite spacing and origin.
GridShape grid_of(const std::string& path, const Header& h) {
    if (h.dim < 1 || h.dim > kMaxGridDim) fail(path, "dimension " + std::to_string(h.dim) + " out of range (1 to 6)");
    GridShape g;
    g.dim = static_cast<int>(h.dim);
    double vertices = 1;
    for (int a = 0; a < g.dim; ++a) {
        if (h.size[a] < 1 || h.size[a] > (int64_t(1) << 40)) fail(path, "grid axis " + std::to_string(a) + " has " + std::to_string(h.size[a]) + " vertices");
        if (!std::isfinite(h.spacing[a]) || !std::isfinite(h.origin[a])) fail(path, "grid axis " + std::to_string(a) + " has a spacing or origin that is not finite");
        g.size[a] = h.size[a];
        g.spacing[a] = h.spacing[a];
        g.origin[a] = h.origin[a];
        vertices *= static_cast<double>(h.size[a]);
    }
    if (vertices > std::ldexp(1.0, 40)) fail(path, "the grid has more than 2^40 vertices");
    if (h.rectilinear >> g.dim) fail(path, "rectilinear axes beyond the dimension");
    return g;
}

template <class T>
void take(std::ifstream& in, const std::string& path, T* data, uint64_t count) {
    in.read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(count * sizeof(T)));
    if (!in) fail(path, "read failed");
}

// Every vertex id and edge in range, the offsets those of the simplices' layers.
void check_structure(const std::string& path, const SliceableMesh& m) {
    const uint64_t nv = m.mesh.num_vertices();
    for (uint64_t v : m.mesh.simplices)
        if (v >= nv) fail(path, "a simplex names vertex " + std::to_string(v) + " of " + std::to_string(nv));
    const uint64_t edges = static_cast<uint64_t>(m.grid.num_vertices()) * static_cast<uint64_t>(m.grid.dim);
    for (uint64_t e : m.mesh.edge_of_vertex)
        if (e >= edges) fail(path, "a vertex names grid edge " + std::to_string(e) + ", outside the grid");
    std::vector<uint64_t> layers;
    try {
        layers = layer_offsets(m.mesh, m.grid);
    } catch (const std::invalid_argument& e) {
        fail(path, e.what());
    }
    if (layers != m.layers) fail(path, "the layer offsets do not match the simplices");
}

}  // namespace

void write_sliceable_mesh(const std::string& path, const Mesh& mesh, const GridShape& grid) {
    const std::vector<uint64_t> layers = layer_offsets(mesh, grid);
    Header h{};
    std::memcpy(h.magic, kMagic, sizeof kMagic);
    h.version = kVersion;
    h.dim = static_cast<uint32_t>(grid.dim);
    for (int a = 0; a < grid.dim; ++a) {
        h.size[a] = grid.size[a];
        h.spacing[a] = grid.spacing[a];
        h.origin[a] = grid.origin[a];
        if (!grid.coordinates[a].empty()) h.rectilinear |= uint64_t(1) << a;
    }
    h.vertices = mesh.num_vertices();
    h.simplices = mesh.num_simplices();
    h.layers = layers.size();
    if (mesh.edge_of_vertex.size() != mesh.num_vertices()) throw std::invalid_argument("the mesh has " + std::to_string(mesh.edge_of_vertex.size()) + " vertex edges for " + std::to_string(mesh.num_vertices()) + " vertices");
    write_file_atomically(path, [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(&h), sizeof h);
        put(out, layers);
        put(out, mesh.simplices);
        put(out, mesh.edge_of_vertex);
        put(out, mesh.positions);
        out.write("\0\0\0\0", static_cast<std::streamsize>(position_bytes(h) - mesh.positions.size() * 4));
        for (int a = 0; a < grid.dim; ++a) put(out, grid.coordinates[a]);
    });
}

SliceableMesh read_sliceable_mesh(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    struct stat st{};
    if (!in || ::stat(path.c_str(), &st) != 0) fail(path, std::string("cannot open file: ") + std::strerror(errno));
    const auto file_bytes = static_cast<uint64_t>(st.st_size);
    if (file_bytes < kHeaderBytes) fail(path, "truncated: " + std::to_string(file_bytes) + " bytes, shorter than the 192-byte header");
    Header h{};
    in.read(reinterpret_cast<char*>(&h), sizeof h);
    if (!in) fail(path, "cannot read the header");
    if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) fail(path, "not an isohull mesh file (bad magic)");
    if (h.version != kVersion) fail(path, "format version " + std::to_string(h.version) + " (this build reads version 1)");
    SliceableMesh m;
    m.grid = grid_of(path, h);
    if (h.layers != static_cast<uint64_t>(m.grid.size[m.grid.dim - 1]) + 1)
        fail(path, std::to_string(h.layers) + " layer offsets for " + std::to_string(m.grid.size[m.grid.dim - 1]) + " time steps");
    if (body_bytes(h) != file_bytes - kHeaderBytes)
        fail(path, "the header's " + std::to_string(h.vertices) + " vertices and " + std::to_string(h.simplices) + " simplices need another file size than " +
                       std::to_string(file_bytes) + " bytes (truncated or damaged)");
    const int d = m.grid.dim;
    m.mesh.dim = d;
    m.layers.resize(h.layers);
    m.mesh.simplices.resize(h.simplices * d);
    m.mesh.edge_of_vertex.resize(h.vertices);
    m.mesh.positions.resize(h.vertices * d);
    take(in, path, m.layers.data(), h.layers);
    take(in, path, m.mesh.simplices.data(), h.simplices * d);
    take(in, path, m.mesh.edge_of_vertex.data(), h.vertices);
    take(in, path, m.mesh.positions.data(), h.vertices * d);
    in.ignore(static_cast<std::streamsize>(position_bytes(h) - h.vertices * d * 4));
    for (int a = 0; a < d; ++a) {
        if (!((h.rectilinear >> a) & 1)) continue;
        m.grid.coordinates[a].resize(static_cast<size_t>(h.size[a]));
        take(in, path, m.grid.coordinates[a].data(), static_cast<uint64_t>(h.size[a]));
    }
    try {
        check_grid_shape(m.grid);
    } catch (const std::invalid_argument& e) {
        fail(path, e.what());
    }
    check_structure(path, m);
    return m;
}

}  // namespace isohull
