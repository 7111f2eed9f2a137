// The arrays of skimage.measure.marching_cubes (scikit-image 0.19) from one isohull extraction;
// isohull/__init__.py checks the arguments as skimage does and orders the columns.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>


#include "arrays.hpp"
#include "bindings.hpp"

namespace isohull::python {

namespace {

struct MarchingCubes {
    Mesh mesh;
    OutputVector<float> normals, values;  // written in full: no zero fill
};

// Normals and skimage's `values` in one visit of each vertex's neighbourhood: the 3 x 3 x 2
// samples around its grid edge, read once and in their own type (this pass would otherwise
// cost more than the extraction). Normals: isohull::vertex_normals' formula (central
// differences at the edge's ends, one-sided on the boundary, interpolated, negated,
// normalized) in index space, as skimage's are. Values: for each vertex, the largest range of
// corner values (max - min, the level clamped into it) over the cells whose triangles use
// it, which are all the cells that hold its grid edge.
template <class T>
void vertex_attributes(const ScalarField& f, const Mesh& mesh, double level, size_t begin, size_t end, float* normals, float* values) {
    const T* data = static_cast<const T*>(f.data);
    const int64_t* n = f.shape.size.data();
    const int64_t* st = f.stride.data();
    constexpr size_t kAhead = 32;
    int64_t row = -1, i[3] = {};  // the grid row (axis 0) of the last vertex, and its coordinates
    for (size_t v = begin; v < end; ++v) {
        const int a = static_cast<int>(mesh.edge_of_vertex[v] % 3);
        const int b = a == 0 ? 1 : 0, c = a == 2 ? 1 : 2;  // the other two axes
        const int64_t lin = static_cast<int64_t>(mesh.edge_of_vertex[v] / 3);
        // Vertices come in grid order, several to a row: a division per row, not per vertex.
        if (lin < row * n[0] || lin >= (row + 1) * n[0]) row = lin / n[0], i[1] = row % n[1], i[2] = row / n[1];
        i[0] = lin - row * n[0];
        // The neighbourhoods of later vertices reach slices the extraction read long ago
        // (out of cache): the two slices above, where their new cache lines are, are asked
        // for ahead (4x faster on a 256^3 sphere).
        if (v + kAhead < end) {
            const int64_t ahead = static_cast<int64_t>(mesh.edge_of_vertex[v + kAhead] / 3), r = ahead / n[0];
            const T* p = data + (ahead - r * n[0]) * st[0] + (r % n[1]) * st[1] + (r / n[1]) * st[2];
            for (int dz = 1; dz <= 2; ++dz)
                for (int dy = -1; dy <= 1; ++dy) __builtin_prefetch(p + dz * st[2] + dy * st[1]);
        }
        const T* base = data + i[0] * st[0] + i[1] * st[1] + i[2] * st[2];
        const bool in_b[3] = {i[b] > 0, true, i[b] + 1 < n[b]}, in_c[3] = {i[c] > 0, true, i[c] + 1 < n[c]};
        double w[3][3][2] = {};  // w[p][q][r]: at i + (p - 1) e_b + (q - 1) e_c + r e_a
        for (int p = 0; p < 3; ++p)
            for (int q = 0; q < 3; ++q)
                if (in_b[p] && in_c[q]) {
                    const T* s = base + (p - 1) * st[b] + (q - 1) * st[c];
                    w[p][q][0] = static_cast<double>(s[0]), w[p][q][1] = static_cast<double>(s[st[a]]);
                }
        double best = 0;
        for (int p0 = 0; p0 < 2; ++p0)
            for (int q0 = 0; q0 < 2; ++q0) {
                if (!in_b[2 * p0] || !in_c[2 * q0]) continue;
                double hi = 0, lo = 0;  // of value - level
                for (int k = 0; k < 8; ++k) {
                    const double x = w[p0 + (k & 1)][q0 + ((k >> 1) & 1)][k >> 2] - level;
                    hi = std::max(hi, x), lo = std::min(lo, x);
                }
                best = std::max(best, hi - lo);
            }
        values[v] = static_cast<float>(best);

        const double fa = w[1][1][0], fb = w[1][1][1], t = (level - fa) / (fb - fa);
        const double below = i[a] > 0 ? static_cast<double>(base[-st[a]]) : fa;
        const double above = i[a] + 2 < n[a] ? static_cast<double>(base[2 * st[a]]) : fb;
        double g[3][2];  // gradient at the edge's two ends
        for (int r = 0; r < 2; ++r) {
            g[b][r] = (w[in_b[2] ? 2 : 1][1][r] - w[in_b[0] ? 0 : 1][1][r]) / std::max(1, in_b[0] + in_b[2]);
            g[c][r] = (w[1][in_c[2] ? 2 : 1][r] - w[1][in_c[0] ? 0 : 1][r]) / std::max(1, in_c[0] + in_c[2]);
        }
        g[a][0] = (fb - below) / (i[a] > 0 ? 2 : 1);
        g[a][1] = (above - fa) / (i[a] + 2 < n[a] ? 2 : 1);
        double normal[3], length = 0;
        for (int x = 0; x < 3; ++x) normal[x] = -((1 - t) * g[x][0] + t * g[x][1]), length += normal[x] * normal[x];
        length = std::sqrt(length);
        for (int x = 0; x < 3; ++x) normals[3 * v + x] = length > 0 ? static_cast<float>(normal[x] / length) : 0.0f;
    }
}

// The attributes of every vertex, on `threads` threads.
void vertex_attributes(const ScalarField& f, const Mesh& mesh, double level, int threads, float* normals, float* values) {
    auto run = [&](size_t begin, size_t end) {
        switch (f.type) {
            case ScalarType::u8: return vertex_attributes<uint8_t>(f, mesh, level, begin, end, normals, values);
            case ScalarType::i8: return vertex_attributes<int8_t>(f, mesh, level, begin, end, normals, values);
            case ScalarType::u16: return vertex_attributes<uint16_t>(f, mesh, level, begin, end, normals, values);
            case ScalarType::i16: return vertex_attributes<int16_t>(f, mesh, level, begin, end, normals, values);
            case ScalarType::u32: return vertex_attributes<uint32_t>(f, mesh, level, begin, end, normals, values);
            case ScalarType::i32: return vertex_attributes<int32_t>(f, mesh, level, begin, end, normals, values);
            case ScalarType::f32: return vertex_attributes<float>(f, mesh, level, begin, end, normals, values);
            case ScalarType::f64: return vertex_attributes<double>(f, mesh, level, begin, end, normals, values);
        }
    };
    const size_t nv = mesh.num_vertices();
    const size_t parts = std::min<size_t>(static_cast<size_t>(threads), std::max<size_t>(1, nv / 16384));
    std::vector<std::thread> pool;
    for (size_t k = 1; k < parts; ++k) pool.emplace_back(run, nv * k / parts, nv * (k + 1) / parts);
    run(0, nv / parts);
    for (auto& t : pool) t.join();
}

// skimage's int32 faces, written over the first half of the uint64 simplices (fresh memory
// costs more than the conversion): entry k goes to bytes 4k, whose uint64 (k / 2) was read
// before. isohull's triangles face lower values in (x, y, z); in skimage's (z, y, x) that is
// the other side, which is skimage's "descent". "ascent" turns them over.
const int32_t* narrow_in_place(OutputVector<uint64_t>& simplices, bool ascent) {
    auto* bytes = reinterpret_cast<std::byte*>(simplices.data());
    for (size_t s = 0; s < simplices.size() / 3; ++s) {
        const uint64_t* in = simplices.data() + 3 * s;
        const int32_t face[3] = {static_cast<int32_t>(in[0]), static_cast<int32_t>(in[ascent ? 2 : 1]), static_cast<int32_t>(in[ascent ? 1 : 2])};
        std::memcpy(bytes + 12 * s, face, sizeof face);
    }
    return reinterpret_cast<const int32_t*>(bytes);
}

// skimage labels a vertex inside when value > level, isohull when value >= level: the next
// double above the level makes isohull's rule skimage's, with the same positions (the
// interpolation uses the level as a float).
py::tuple marching_cubes(const py::array& volume, double level, bool ascent, const std::string& backend, const std::optional<int>& threads) {
    if (volume.ndim() != 3) throw std::invalid_argument("Input volume should be a 3D numpy array.");
    const ScalarField field = field_of(volume);  // index space, as skimage's normals are
    const int nthreads = threads_of(threads);
    PooledExtractor extractor(backend_of(backend), nthreads);
    auto out = std::make_unique<MarchingCubes>();
    const int32_t* faces = nullptr;
    {
        py::gil_scoped_release unlocked;
        ExtractOptions options;
        options.isovalue = std::nextafter(level, std::numeric_limits<double>::infinity());
        extractor->extract(field, options, out->mesh);
        const Mesh& mesh = out->mesh;
        if (mesh.num_vertices() > static_cast<size_t>(std::numeric_limits<int32_t>::max()))
            throw std::length_error("the mesh has more vertices than int32 faces can name");
        faces = narrow_in_place(out->mesh.simplices, ascent);
        out->normals.resize(3 * mesh.num_vertices());
        out->values.resize(mesh.num_vertices());
        vertex_attributes(field, mesh, level, nthreads, out->normals.data(), out->values.data());
    }
    const MarchingCubes& r = *out;
    const size_t nv = r.mesh.num_vertices();
    py::capsule base = owner(std::move(out));
    return py::make_tuple(matrix_view(r.mesh.positions.data(), nv, 3, base), matrix_view(faces, r.mesh.num_simplices(), 3, base),
                          matrix_view(r.normals.data(), nv, 3, base), matrix_view(r.values.data(), nv, 1, base));
}

}  // namespace

void bind_marching_cubes(py::module_& m) {
    m.def("_marching_cubes", &marching_cubes, py::arg("volume"), py::arg("level"), py::arg("ascent"), py::arg("backend"), py::arg("threads"));
}

}  // namespace isohull::python
