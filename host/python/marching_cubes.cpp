// The arrays of skimage.measure.marching_cubes (scikit-image 0.19) from one isohull extraction;
// isohull/__init__.py checks the arguments as skimage does and orders the columns.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <isohull/cpu/normals.hpp>

#include "arrays.hpp"
#include "bindings.hpp"

namespace isohull::python {

namespace {

struct MarchingCubes {
    Mesh mesh;
    OutputVector<float> normals, values;  // written in full: no zero fill
};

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
    const MappedInputCheck check;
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
        // skimage's normals are in index space; its `values` are the local value ranges.
        vertex_attributes(field, mesh, level,
                          {.normals = out->normals.data(), .value_ranges = out->values.data(), .index_space = true, .threads = nthreads});
    }
    check.verify();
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
