#include "arrays.hpp"

#include <isohull/io/volume.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include <stdexcept>
#include <string>

namespace isohull::python {

ScalarType scalar_type_of(const py::dtype& dtype, const char* what) {
    const std::string name = py::str(static_cast<const py::handle&>(dtype));
    if (!dtype.attr("isnative").cast<bool>())
        throw std::invalid_argument(std::string(what) + ": dtype " + name + " is not in native byte order (use .astype(dtype.newbyteorder('=')))");
    const char kind = dtype.kind();
    const auto size = dtype.itemsize();
    if (kind == 'u' && size == 1) return ScalarType::u8;
    if (kind == 'i' && size == 1) return ScalarType::i8;
    if (kind == 'u' && size == 2) return ScalarType::u16;
    if (kind == 'i' && size == 2) return ScalarType::i16;
    if (kind == 'u' && size == 4) return ScalarType::u32;
    if (kind == 'i' && size == 4) return ScalarType::i32;
    if (kind == 'f' && size == 4) return ScalarType::f32;
    if (kind == 'f' && size == 8) return ScalarType::f64;
    throw std::invalid_argument(std::string(what) + ": dtype " + name + " is not supported (uint8, int8, uint16, int16, uint32, int32, float32, float64)");
}

py::dtype dtype_of(ScalarType type) {
    return visit_scalar_type(type, []<class C>() { return py::dtype::of<C>(); });
}

namespace {

// Per-axis values in numpy order, reversed into isohull order; `fallback` where not given.
void set_axes(std::array<double, kMaxGridDim>& out, const Coordinates& given, int d, double fallback, const char* name) {
    if (given && static_cast<int>(given->size()) != d)
        throw std::invalid_argument(std::string(name) + " has " + std::to_string(given->size()) + " values for a " + std::to_string(d) + "-dimensional volume");
    for (int a = 0; a < d; ++a) out[a] = given ? (*given)[d - 1 - a] : fallback;
}

}  // namespace

ScalarField field_of(const py::array& volume, const Coordinates& spacing, const Coordinates& origin, const char* what) {
    const int d = static_cast<int>(volume.ndim());
    if (d < 1 || d > kMaxGridDim)
        throw std::invalid_argument(std::string(what) + " has " + std::to_string(d) + " dimensions (1 to " + std::to_string(kMaxGridDim) + " supported)");
    ScalarField f;
    f.type = scalar_type_of(volume.dtype(), what);
    const auto item = static_cast<py::ssize_t>(scalar_type_size(f.type));
    f.shape.dim = d;
    for (int a = 0; a < d; ++a) {
        const int k = d - 1 - a;
        if (volume.strides(k) % item)
            throw std::invalid_argument(std::string(what) + ": stride " + std::to_string(volume.strides(k)) + " of axis " + std::to_string(k) +
                                        " is not a multiple of the item size " + std::to_string(item) + " (pass a copy: np.array(volume))");
        f.shape.size[a] = volume.shape(k);
        f.stride[a] = volume.strides(k) / item;
    }
    if (reinterpret_cast<uintptr_t>(volume.data()) % item)
        throw std::invalid_argument(std::string(what) + ": the data is not aligned to its item size (pass a copy: np.array(volume))");
    set_axes(f.shape.spacing, spacing, d, 1.0, "spacing");
    set_axes(f.shape.origin, origin, d, 0.0, "origin");
    check_grid_shape(f.shape);
    f.data = volume.data();
    return f;
}

py::tuple mesh_arrays(Mesh&& mesh, bool with_edges) {
    auto owned = std::make_unique<Mesh>(std::move(mesh));
    if (!with_edges) OutputVector<uint64_t>().swap(owned->edge_of_vertex);  // not kept alive for nothing
    const Mesh& m = *owned;
    const size_t d = static_cast<size_t>(m.dim);
    py::capsule base = owner(std::move(owned));
    auto vertices = matrix_view(m.positions.data(), m.num_vertices(), d, base);
    auto simplices = matrix_view(m.simplices.data(), m.num_simplices(), d, base);
    if (!with_edges) return py::make_tuple(vertices, simplices);
    auto edges = py::array_t<uint64_t>({static_cast<py::ssize_t>(m.num_vertices())}, {static_cast<py::ssize_t>(sizeof(uint64_t))}, m.edge_of_vertex.data(), base);
    return py::make_tuple(vertices, simplices, edges);
}

ScalarField field_with(const py::array& volume, const Coordinates& spacing, const Coordinates& origin, const AxisCoordinates& coordinates) {
    ScalarField field = field_of(volume, spacing, origin);
    if (coordinates) {
        const int d = field.shape.dim;
        for (int k = 0; k < d; ++k)
            if ((*coordinates)[k]) field.shape.coordinates[d - 1 - k] = *(*coordinates)[k];
        check_grid_shape(field.shape);
    }
    return field;
}

GridShape grid_of(const std::vector<int64_t>& numpy_shape) {
    GridShape g;
    g.dim = static_cast<int>(numpy_shape.size());
    if (g.dim < 1 || g.dim > kMaxGridDim) throw std::invalid_argument("a grid shape has 1 to " + std::to_string(kMaxGridDim) + " axes, not " + std::to_string(g.dim));
    for (int a = 0; a < g.dim; ++a) g.size[a] = numpy_shape[g.dim - 1 - a];
    check_grid_shape(g);
    return g;
}

const VolumeData* read_volume_data(const py::array& array) {
    py::handle base = array.base();
    while (base && py::isinstance<py::array>(base)) base = py::reinterpret_borrow<py::array>(base).base();
    if (!base || !PyCapsule_CheckExact(base.ptr()) || !PyCapsule_IsValid(base.ptr(), kVolumeCapsule)) return nullptr;
    return &static_cast<const Volume*>(PyCapsule_GetPointer(base.ptr(), kVolumeCapsule))->data;
}

py::dict report_dict(const MeshReport& r) {
    py::dict out;
    out["ok"] = r.ok();
    out["simplicial_complex"] = r.simplicial_complex;
    out["pseudo_manifold"] = r.pseudo_manifold;
    out["vertex_links"] = r.vertex_links;
    out["boundary_on_grid_boundary"] = r.boundary_on_grid_boundary;
    out["oriented"] = r.oriented;
    out["in_complete_cells"] = r.in_complete_cells;
    out["boundary_ridges"] = r.boundary_ridges;
    out["euler_characteristic"] = r.euler_characteristic;
    out["problem"] = r.problem;
    return out;
}

void raise_shrunk_input() {
    PyErr_SetString(PyExc_OSError, "a file mapped by isohull.read_volume shrank while it was read; the result is discarded");
    throw py::error_already_set();
}

void MappedInputCheck::verify() const {
    if (mapped_input_faults() != faults_before_) raise_shrunk_input();
}

}  // namespace isohull::python
