// The arrays of skimage.measure.marching_cubes (scikit-image 0.19) from one isohull extraction;
// isohull/__init__.py checks the arguments as skimage does and orders the columns.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <isohull/cpu/normals.hpp>

#include "arrays.hpp"
#include "bindings.hpp"

namespace isohull::python {

namespace {

struct MarchingCubes {
    Mesh mesh;
    std::vector<int32_t> faces;
    std::vector<float> normals, values;
};

// skimage's `values`: for each vertex, the largest range of corner values (max - min, the
// level clamped into it) over the cells whose triangles use it, which are all the cells that
// hold its grid edge.
std::vector<float> vertex_values(const ScalarField& f, const Mesh& mesh, double level) {
    const auto& size = f.shape.size;
    std::vector<float> values(mesh.num_vertices());
    for (size_t v = 0; v < values.size(); ++v) {
        const int axis = static_cast<int>(mesh.edge_of_vertex[v] % 3);
        int64_t lin = static_cast<int64_t>(mesh.edge_of_vertex[v] / 3);
        std::array<int64_t, kMaxGridDim> i{};
        for (int a = 0; a < 3; ++a) i[a] = lin % size[a], lin /= size[a];
        double best = 0;
        for (int k = 0; k < 4; ++k) {  // the (up to) four cells around the edge
            std::array<int64_t, kMaxGridDim> cell = i;
            bool inside = true;
            for (int a = 0, bit = 0; a < 3; ++a) {
                if (a == axis) continue;
                cell[a] -= (k >> bit++) & 1;
                inside = inside && cell[a] >= 0 && cell[a] + 1 < size[a];
            }
            if (!inside) continue;
            double hi = 0, lo = 0;  // of value - level, clamped as skimage does
            for (int c = 0; c < 8; ++c) {
                auto corner = cell;
                for (int a = 0; a < 3; ++a) corner[a] += (c >> a) & 1;
                const double x = f.value(corner) - level;
                hi = std::max(hi, x), lo = std::min(lo, x);
            }
            best = std::max(best, hi - lo);
        }
        values[v] = static_cast<float>(best);
    }
    return values;
}

// skimage labels a vertex inside when value > level, isohull when value >= level: the next
// double above the level makes isohull's rule skimage's, with the same positions (the
// interpolation uses the level as a float).
py::tuple marching_cubes(const py::array& volume, double level, bool ascent, const std::string& backend, const std::optional<int>& threads) {
    if (volume.ndim() != 3) throw std::invalid_argument("Input volume should be a 3D numpy array.");
    const ScalarField field = field_of(volume);  // index space, as skimage's normals are
    PooledExtractor extractor(backend_of(backend), threads_of(threads));
    auto out = std::make_unique<MarchingCubes>();
    {
        py::gil_scoped_release unlocked;
        ExtractOptions options;
        options.isovalue = std::nextafter(level, std::numeric_limits<double>::infinity());
        extractor->extract(field, options, out->mesh);
        const Mesh& mesh = out->mesh;
        if (mesh.num_vertices() > static_cast<size_t>(std::numeric_limits<int32_t>::max()))
            throw std::length_error("the mesh has more vertices than int32 faces can name");
        out->faces.assign(mesh.simplices.begin(), mesh.simplices.end());
        // isohull's triangles face lower values in (x, y, z); in skimage's (z, y, x) that is
        // the other side, which is skimage's "descent". "ascent" turns them over.
        if (ascent)
            for (size_t s = 0; s < mesh.num_simplices(); ++s) std::swap(out->faces[3 * s + 1], out->faces[3 * s + 2]);
        out->normals = vertex_normals(field, mesh, level);
        out->values = vertex_values(field, mesh, level);
    }
    const MarchingCubes& r = *out;
    const size_t nv = r.mesh.num_vertices();
    py::capsule base = owner(std::move(out));
    return py::make_tuple(matrix_view(r.mesh.positions.data(), nv, 3, base), matrix_view(r.faces.data(), r.faces.size() / 3, 3, base),
                          matrix_view(r.normals.data(), nv, 3, base), matrix_view(r.values.data(), nv, 1, base));
}

}  // namespace

void bind_marching_cubes(py::module_& m) {
    m.def("_marching_cubes", &marching_cubes, py::arg("volume"), py::arg("level"), py::arg("ascent"), py::arg("backend"), py::arg("threads"));
}

}  // namespace isohull::python
