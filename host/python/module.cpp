// The compiled half of the isohull package (isohull/__init__.py is the other half, and the
// documented API): thin functions over the library that take and return numpy arrays.
#include <pybind11/stl.h>

#include <isohull/io/volume.hpp>

#include "arrays.hpp"
#include "bindings.hpp"

namespace isohull::python {

namespace {

// Each axis's coordinates in numpy order: a float64 array, or None where the file gives none.
py::tuple coordinates_of(const Volume& v) {
    const int d = v.shape.dim;
    py::tuple out(d);
    for (int k = 0; k < d; ++k) {
        const std::vector<double>& c = v.coordinates[static_cast<size_t>(d - 1 - k)];
        out[k] = c.empty() ? py::object(py::none()) : py::object(py::array_t<double>(static_cast<py::ssize_t>(c.size()), c.data()));
    }
    return out;
}

// The volume's samples as a numpy array (no copy: read-only where the file is mapped), its
// spacing and origin in numpy order, and with return_coordinates its axes' coordinates.
// The reader's errors (one line naming the file) become OSError.
py::tuple read_volume(const std::string& path, const std::optional<std::vector<int64_t>>& shape, const std::optional<py::dtype>& dtype,
                      const std::string& variable, bool return_coordinates) {
    if (shape.has_value() != dtype.has_value()) throw std::invalid_argument("a raw volume needs both shape and dtype");
    std::vector<int64_t> dims;
    std::string type;
    if (shape) {
        dims.assign(shape->rbegin(), shape->rend());
        type = scalar_type_name(scalar_type_of(*dtype, "dtype"));
    }
    auto volume = std::make_unique<Volume>();
    try {
        py::gil_scoped_release unlocked;
        *volume = isohull::read_volume(path, dims, type, {.variable = variable});
    } catch (const std::runtime_error& e) {
        PyErr_SetString(PyExc_OSError, e.what());
        throw py::error_already_set();
    }
    const Volume& v = *volume;
    const int d = v.shape.dim;
    const auto item = static_cast<py::ssize_t>(scalar_type_size(v.type));
    std::vector<py::ssize_t> sizes(d), strides(d);
    py::tuple spacing(d), origin(d);
    for (int k = 0; k < d; ++k) {
        const int a = d - 1 - k;
        sizes[k] = v.shape.size[a];
        strides[k] = v.stride[a] * item;
        spacing[k] = v.shape.spacing[a];
        origin[k] = v.shape.origin[a];
    }
    const bool mapped = v.data.mapped();
    py::capsule base = owner(std::move(volume));
    PyCapsule_SetName(base.ptr(), kVolumeCapsule);  // read_volume_data finds it by this name
    py::array array(dtype_of(v.type), sizes, strides, v.data.data(), base);
    // A mapping is read-only memory: numpy must refuse writes rather than fault on them.
    if (mapped) py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    if (return_coordinates) return py::make_tuple(array, spacing, origin, coordinates_of(v));
    return py::make_tuple(array, spacing, origin);
}

}  // namespace

void bind_io(py::module_& m) {
    m.def("_read_volume", &read_volume, py::arg("path"), py::arg("shape"), py::arg("dtype"), py::arg("variable"), py::arg("return_coordinates"));
}

}  // namespace isohull::python

PYBIND11_MODULE(_isohull, m) {
    using namespace isohull::python;
    m.doc() = "isohull's compiled extension; use the isohull package";
    bind_extract(m);
    bind_interval(m);
    bind_marching_cubes(m);
    bind_tables(m);
    bind_io(m);
}
