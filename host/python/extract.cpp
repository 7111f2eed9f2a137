#include <pybind11/stl.h>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <span>
#include <thread>
#include <utility>
#include <vector>

#include <isohull/mesh_slicer.hpp>
#include <isohull/slice/slice.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "arrays.hpp"
#include "bindings.hpp"

namespace isohull::python {

namespace {

// Only touched with the GIL held. Emptied at interpreter exit, while the Vulkan loader is
// still there, rather than by static destructors.
std::map<std::pair<Backend, int>, std::vector<std::unique_ptr<Extractor>>>& pool() {
    static auto* p = new std::map<std::pair<Backend, int>, std::vector<std::unique_ptr<Extractor>>>;
    return *p;
}
constexpr size_t kPooledPerKey = 4;

}  // namespace

Backend backend_of(const std::string& name) { return parse_backend(name); }

int threads_of(const std::optional<int>& threads) {
    if (!threads) return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (*threads < 1 || *threads > 1024) throw std::invalid_argument("threads must be from 1 to 1024 (or None for all), not " + std::to_string(*threads));
    return *threads;
}

PooledExtractor::PooledExtractor(Backend backend, int threads) : backend_(backend), threads_(threads) {
    auto& free = pool()[{backend, threads}];
    if (!free.empty()) {
        extractor_ = std::move(free.back());
        free.pop_back();
        return;
    }
    ExtractorOptions options;
    options.backend = backend;
    options.cpu.threads = threads;
    py::gil_scoped_release unlocked;  // creating a Vulkan device compiles pipelines
    extractor_ = std::make_unique<Extractor>(options);
}

PooledExtractor::~PooledExtractor() {
    auto& free = pool()[{backend_, threads_}];
    if (free.size() < kPooledPerKey) free.push_back(std::move(extractor_));
}

namespace {

// A mesh a level, one batch (Extractor::extract_batch: on Vulkan one upload of the volume).
py::list extract(const py::array& volume, const std::vector<double>& levels, const Coordinates& spacing, const Coordinates& origin,
                 const std::string& backend, const std::optional<int>& threads, bool pure_hull, bool return_edges, const AxisCoordinates& coordinates) {
    const ScalarField field = field_with(volume, spacing, origin, coordinates);
    PooledExtractor extractor(backend_of(backend), threads_of(threads));
    std::vector<Mesh> meshes;
    const MappedInputCheck check;
    {
        py::gil_scoped_release unlocked;
        extractor->extract_batch(field, levels, {.pure_hull = pure_hull}, meshes);
    }
    check.verify();
    py::list out;
    for (Mesh& m : meshes) out.append(mesh_arrays(std::move(m), return_edges));
    return out;
}

// A list of volumes pipelined (isohull.extract_each): the upload of volume k + 1 overlaps the
// extraction of volume k (Extractor::prefetch). One extractor, out of the pool, for the whole
// list; the volumes prefetched are referenced here until their extraction, and close() (or
// destruction) waits for any prefetch still reading one before letting them go.
class Pipeline {
public:
    Pipeline(const std::string& backend, const std::optional<int>& threads, bool pure_hull, bool return_edges)
        : extractor_(backend_of(backend), threads_of(threads)), pure_hull_(pure_hull), return_edges_(return_edges) {}
    ~Pipeline() { close(); }
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;

    // Whether prefetch() can start anything: on the CPU, which reads each volume where it is,
    // reading the list ahead would gain nothing.
    bool uploads_ahead() { return extractor_->backend() == Backend::vulkan; }

    // Starts the upload of `volume`, its extraction coming after those of the volumes before
    // it; false where nothing was started (the CPU, or a volume of several slabs).
    bool prefetch(const py::array& volume, const Coordinates& spacing, const Coordinates& origin, const AxisCoordinates& coordinates) {
        const ScalarField field = field_with(volume, spacing, origin, coordinates);
        pending_.reserve(pending_.size() + 1);  // no allocation can fail once a copy runs
        bool started = false;
        {
            py::gil_scoped_release unlocked;
            started = extractor_->prefetch(field);
        }
        if (started) pending_.push_back(volume);
        return started;
    }

    // The meshes of `levels`, as isohull.extract gives them (one extract_batch).
    py::list extract(const py::array& volume, const std::vector<double>& levels, const Coordinates& spacing, const Coordinates& origin,
                     const AxisCoordinates& coordinates) {
        const ScalarField field = field_with(volume, spacing, origin, coordinates);
        // A shrunk file is told by its own mapping's damage: the process-wide count of faults
        // (MappedInputCheck) would also count those of the next volume's upload, running now.
        const VolumeData* mapped = read_volume_data(volume);
        std::vector<Mesh> meshes;
        {
            py::gil_scoped_release unlocked;
            extractor_->extract_batch(field, levels, {.pure_hull = pure_hull_}, meshes);
        }
        // Its prefetch has been taken: it reads the volume no more. One not taken (the slabs
        // planned again, smaller, after the device ran out of memory) may still be reading it,
        // and is dropped with the others.
        for (auto p = pending_.begin(); p != pending_.end(); ++p)
            if (p->is(volume)) {
                pending_.erase(p);
                if (const auto times = extractor_->last_pass_times(); times && times->uploads_ahead == 0) close();
                break;
            }
        if (mapped && !mapped->intact()) raise_shrunk_input();
        py::list out;
        for (Mesh& m : meshes) out.append(mesh_arrays(std::move(m), return_edges_));
        return out;
    }

    // No prefetch reads a volume after this; the volumes are let go.
    void close() {
        {
            py::gil_scoped_release unlocked;
            extractor_->drop_prefetches();
        }
        pending_.clear();
    }

private:
    PooledExtractor extractor_;
    bool pure_hull_, return_edges_;
    std::vector<py::array> pending_;
};

// Throws std::invalid_argument for a time outside grid's time axis (beyond float rounding).
void check_time(const GridShape& grid, double t) {
    const int a = grid.dim - 1;
    const double s = snap_to_grid(grid, a, t), t0 = grid.coordinate(a, 0), t1 = grid.coordinate(a, grid.size[a] - 1);
    if (!(s >= std::min(t0, t1) && s <= std::max(t0, t1)))
        throw std::invalid_argument("time " + std::to_string(t) + " is outside the volume's times, " + std::to_string(t0) + " to " + std::to_string(t1));
}

// The isosurface of a field over time (isohull's last axis, numpy's first) sliced at each of
// `times`, as extract --at-t does: one extraction on the index-time grid, then its slices.
py::list slice_time(const py::array& volume, double level, const std::vector<double>& times, const Coordinates& spacing, const Coordinates& origin,
                    const std::string& backend, const std::optional<int>& threads, bool pure_hull, bool return_edges, const AxisCoordinates& coordinates) {
    ScalarField field = field_with(volume, spacing, origin, coordinates);
    const GridShape grid = field.shape;
    const int d = grid.dim;
    if (d < 2) throw std::invalid_argument("slice_time needs a volume of 2 or more axes, time the first");
    for (double t : times) check_time(grid, t);
    field.shape = slicing_grid(grid, times);
    PooledExtractor extractor(backend_of(backend), threads_of(threads));
    Mesh mesh;
    std::vector<Mesh> slices(times.size());
    const MappedInputCheck check;
    {
        py::gil_scoped_release unlocked;
        extractor->extract(field, {.isovalue = level, .pure_hull = pure_hull}, mesh);
        const std::vector<uint64_t> offsets = layer_offsets(mesh, field.shape);
        MeshSlicer slicer({.backend = extractor->backend()});
        slicer.set_mesh(mesh, field.shape);
        for (size_t k = 0; k < times.size(); ++k) slicer.slice_time(offsets, field.shape.origin[d - 1] + index_time(grid, times[k]), slices[k]);
    }
    check.verify();
    py::list out;
    for (Mesh& s : slices) out.append(mesh_arrays(std::move(s), return_edges));
    return out;
}

// The mesh as the library's validate_mesh sees it, copied out of the arrays.
Mesh mesh_of(const py::array_t<float, py::array::c_style | py::array::forcecast>& vertices,
             const py::array_t<uint64_t, py::array::c_style | py::array::forcecast>& simplices,
             const py::array_t<uint64_t, py::array::c_style | py::array::forcecast>& edges, int d) {
    if (vertices.ndim() != 2 || vertices.shape(1) != d) throw std::invalid_argument("vertices must have shape (V, " + std::to_string(d) + ")");
    if (simplices.ndim() != 2 || simplices.shape(1) != d) throw std::invalid_argument("simplices must have shape (S, " + std::to_string(d) + ")");
    if (edges.ndim() != 1 || edges.shape(0) != vertices.shape(0)) throw std::invalid_argument("edges must have shape (V,), one per vertex");
    Mesh mesh;
    mesh.dim = d;
    mesh.positions.assign(vertices.data(), vertices.data() + vertices.size());
    mesh.simplices.assign(simplices.data(), simplices.data() + simplices.size());
    mesh.edge_of_vertex.assign(edges.data(), edges.data() + edges.size());
    return mesh;
}

py::dict validate(const py::array_t<float, py::array::c_style | py::array::forcecast>& vertices,
                  const py::array_t<uint64_t, py::array::c_style | py::array::forcecast>& simplices,
                  const py::array_t<uint64_t, py::array::c_style | py::array::forcecast>& edges, const std::vector<int64_t>& shape,
                  const std::optional<py::array_t<uint8_t, py::array::c_style | py::array::forcecast>>& missing) {
    const GridShape grid = grid_of(shape);
    const Mesh mesh = mesh_of(vertices, simplices, edges, grid.dim);
    // In C order the last numpy axis is fastest, as the library's axis 0 is.
    std::span<const uint8_t> flags;
    if (missing) {
        if (std::vector<int64_t>(missing->shape(), missing->shape() + missing->ndim()) != shape) throw std::invalid_argument("missing must have the volume's shape");
        flags = std::span<const uint8_t>(missing->data(), static_cast<size_t>(missing->size()));
    }
    const uint64_t edge_count = static_cast<uint64_t>(grid.num_vertices()) * grid.dim;
    for (size_t v = 0; v < mesh.edge_of_vertex.size(); ++v)
        if (mesh.edge_of_vertex[v] >= edge_count) throw std::invalid_argument("edges[" + std::to_string(v) + "] names no edge of this grid");
    MeshReport r;
    {
        py::gil_scoped_release unlocked;
        r = validate_mesh(mesh, grid, flags);
    }
    return report_dict(r);
}

}  // namespace

void bind_extract(py::module_& m) {
    m.def("_extract", &extract, py::arg("volume"), py::arg("levels"), py::arg("spacing"), py::arg("origin"), py::arg("backend"), py::arg("threads"),
          py::arg("pure_hull"), py::arg("return_edges"), py::arg("coordinates"));
    m.def("_slice_time", &slice_time, py::arg("volume"), py::arg("level"), py::arg("times"), py::arg("spacing"), py::arg("origin"), py::arg("backend"),
          py::arg("threads"), py::arg("pure_hull"), py::arg("return_edges"), py::arg("coordinates"));
    m.def("_validate", &validate, py::arg("vertices"), py::arg("simplices"), py::arg("edges"), py::arg("shape"), py::arg("missing"));
    py::class_<Pipeline>(m, "_Pipeline")
        .def(py::init<const std::string&, const std::optional<int>&, bool, bool>(), py::arg("backend"), py::arg("threads"), py::arg("pure_hull"),
             py::arg("return_edges"))
        .def("prefetch", &Pipeline::prefetch, py::arg("volume"), py::arg("spacing"), py::arg("origin"), py::arg("coordinates"))
        .def("extract", &Pipeline::extract, py::arg("volume"), py::arg("levels"), py::arg("spacing"), py::arg("origin"), py::arg("coordinates"))
        .def_property_readonly("uploads_ahead", &Pipeline::uploads_ahead)
        .def("close", &Pipeline::close);
    m.def("_vulkan_built", &vulkan_backend_built);
    m.def("_clear_pool", [] { pool().clear(); });
    m.def("_backend_in_use", [](const std::string& backend, const std::optional<int>& threads) {
        PooledExtractor e(backend_of(backend), threads_of(threads));
        return std::make_pair(std::string(backend_name(e->backend())), e->device_name());
    });
}

}  // namespace isohull::python
