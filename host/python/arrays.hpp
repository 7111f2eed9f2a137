// numpy arrays to and from the library's types without copies: an input array becomes a
// ScalarField over its own memory; output buffers are moved into a capsule that the returned
// arrays keep alive.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <isohull/core/grid.hpp>
#include <isohull/validate/mesh_checks.hpp>
#include <isohull/io/volume_data.hpp>

namespace isohull::python {

namespace py = pybind11;

using Coordinates = std::optional<std::vector<double>>;
// Per numpy axis, none or that axis's vertex coordinates (isohull.extract's `coordinates`).
using AxisCoordinates = std::optional<std::vector<std::optional<std::vector<double>>>>;

// numpy axis k is isohull axis d-1-k (the last numpy axis, fastest in C order, is axis 0);
// spacing and origin are given in numpy axis order. Negative and zero strides are kept as they
// are (the library takes any strides); std::invalid_argument for an unsupported dtype, byte
// order, alignment, dimension or a stride that is not a multiple of the item size.
ScalarField field_of(const py::array& volume, const Coordinates& spacing = {}, const Coordinates& origin = {}, const char* what = "volume");

// field_of with a rectilinear grid's axes (numpy order, None for uniform ones) applied.
ScalarField field_with(const py::array& volume, const Coordinates& spacing, const Coordinates& origin, const AxisCoordinates& coordinates);

ScalarType scalar_type_of(const py::dtype& dtype, const char* what);
py::dtype dtype_of(ScalarType type);

// Takes ownership of `object`; the capsule deletes it when the last array over it goes.
template <class T>
py::capsule owner(std::unique_ptr<T> object) {
    py::capsule c(object.get(), [](void* p) { delete static_cast<T*>(p); });
    object.release();
    return c;
}

// A (rows, cols) C-order array over data, kept alive by base (no copy).
template <class T>
py::array_t<T> matrix_view(const T* data, size_t rows, size_t cols, py::handle base) {
    return py::array_t<T>({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)},
                          {static_cast<py::ssize_t>(cols * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))}, data, base);
}

// (vertices (V, d) float32, simplices (S, d) uint64[, edges (V,) uint64]) over the mesh's own
// buffers, which move into one capsule.
py::tuple mesh_arrays(Mesh&& mesh, bool with_edges);

// The grid of a numpy shape (reversed into isohull axis order).
GridShape grid_of(const std::vector<int64_t>& numpy_shape);

// The name of the capsules that own read_volume's Volumes (the base of the arrays it returns).
inline constexpr const char* kVolumeCapsule = "isohull.volume";
// The samples of the read_volume array that `array` is, or is a view of (through its chain of
// bases); nullptr for any other memory.
const VolumeData* read_volume_data(const py::array& array);

// validate_mesh's report as the dict isohull.validate returns.
py::dict report_dict(const MeshReport& report);

// Raises OSError: a file that read_volume mapped shrank while it was read.
[[noreturn]] void raise_shrunk_input();

// Made before a call that reads a volume; verify() raises OSError when a file that
// read_volume mapped shrank meanwhile (its lost pages read as zeros: the result is wrong).
class MappedInputCheck {
public:
    void verify() const;

private:
    uint64_t faults_before_ = mapped_input_faults();
};

}  // namespace isohull::python
