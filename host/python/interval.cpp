// isohull.interval_volume: the bands between levels of a numpy volume as one d-simplicial mesh
// (isohull/interval), with validate_solid_mesh's checks on request.
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <isohull/interval/interval_volume.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "arrays.hpp"
#include "bindings.hpp"

namespace isohull::python {

namespace {

// The lifted surface's report (isohull.validate's keys) with the solid's own checks, whose
// verdict (ok, problem) it takes.
py::dict report_of(const SolidMeshReport& r) {
    py::dict out = report_dict(r.lifted);
    out["ok"] = r.ok();
    out["problem"] = r.problem;
    out["volume"] = r.volume;
    out["negative_volume"] = r.negative_volume;
    out["zero_volume"] = r.zero_volume;
    out["first_level_ridges"] = r.first_layer_ridges;
    out["last_level_ridges"] = r.last_layer_ridges;
    out["other_boundary_ridges"] = r.other_boundary_ridges;
    return out;
}

// (vertices (V, d) float32, simplices (S, d + 1) uint64, band (S,) int32[, report]) over the
// mesh's own buffers, which move into one capsule.
py::tuple interval_volume(const py::array& volume, const std::vector<double>& levels, const Coordinates& spacing, const Coordinates& origin,
                          const std::string& backend, const std::optional<int>& threads, bool hull_below, bool validate,
                          const AxisCoordinates& coordinates) {
    const ScalarField field = field_with(volume, spacing, origin, coordinates);
    const int d = field.shape.dim;
    check_levels(levels);
    const int workers = threads_of(threads);
    PooledExtractor extractor(backend_of(backend), workers);
    auto mesh = std::make_unique<SolidMesh>();
    std::optional<SolidMeshReport> report;
    const MappedInputCheck check;
    {
        py::gil_scoped_release unlocked;
        *mesh = isohull::interval_volume(*extractor, field, levels, {.hull_below = hull_below, .threads = workers});
        if (validate) report = validate_solid_mesh(*mesh, interval_grid(field.shape, static_cast<int64_t>(levels.size())), missing_vertices(field), workers);
    }
    check.verify();
    OutputVector<uint64_t>().swap(mesh->edge_of_vertex);  // the checks' alone
    const SolidMesh& m = *mesh;
    const size_t vertices = m.num_vertices(), simplices = m.num_simplices();
    py::capsule base = owner(std::move(mesh));
    py::tuple out = py::make_tuple(matrix_view(m.positions.data(), vertices, static_cast<size_t>(d), base),
                                   matrix_view(m.simplices.data(), simplices, static_cast<size_t>(d) + 1, base),
                                   py::array_t<int32_t>({static_cast<py::ssize_t>(simplices)}, {static_cast<py::ssize_t>(sizeof(int32_t))}, m.band.data(), base));
    if (!report) return out;
    return py::make_tuple(out[0], out[1], out[2], report_of(*report));
}

}  // namespace

void bind_interval(py::module_& m) {
    m.def("_interval_volume", &interval_volume, py::arg("volume"), py::arg("levels"), py::arg("spacing"), py::arg("origin"), py::arg("backend"),
          py::arg("threads"), py::arg("hull_below"), py::arg("validate"), py::arg("coordinates"));
}

}  // namespace isohull::python
