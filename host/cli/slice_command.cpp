#include "slice_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <isohull/io/mesh_writers.hpp>
#include <isohull/mesh_slicer.hpp>
#include <isohull/slice/mesh_file.hpp>
#include <isohull/slice/slice.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "parse.hpp"
#include "timing.hpp"

namespace isohull::cli {

namespace {

struct SliceArgs {
    std::string input;
    std::string t;
    std::optional<int> axis;
    std::string at;
    std::string hyperplane;
    std::string out;
    std::string backend = "auto";
    std::string device;
    bool stats = false;
    bool validate = false;
    bool quiet = false;
};

// "n0,n1,...:c" as a plane of the mesh's dimension.
Hyperplane parse_hyperplane(const std::string& text, int dim) {
    const size_t colon = text.rfind(':');
    if (colon == std::string::npos) throw std::invalid_argument("--hyperplane '" + text + "' is not N0,N1,...:C");
    std::vector<double> normal;
    for (const std::string& item : split(text.substr(0, colon), ',')) normal.push_back(parse_number(item, "--hyperplane component"));
    const double offset = parse_number(text.substr(colon + 1), "--hyperplane offset");
    if (static_cast<int>(normal.size()) != dim)
        throw std::invalid_argument("--hyperplane has " + std::to_string(normal.size()) + " normal components; the mesh is " + std::to_string(dim) + "D");
    try {
        return Hyperplane::through(dim, normal, offset);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--hyperplane: ") + e.what());
    }
}

// The plane the options name, its grid coordinate snapped to the stored layer it is within float
// rounding of (so that a stored time step slices exactly).
Hyperplane plane_of(const SliceArgs& a, const GridShape& grid) {
    const int given = !a.t.empty() + a.axis.has_value() + !a.hyperplane.empty();
    if (given != 1) throw std::invalid_argument("give one plane: --t T, --axis A --at V or --hyperplane N0,N1,...:C");
    if (a.axis.has_value() != !a.at.empty()) throw std::invalid_argument("--axis and --at go together");
    const int d = grid.dim;
    if (!a.t.empty()) return Hyperplane::axis(d, d - 1, snap_to_grid(grid, d - 1, parse_number(a.t, "--t")));
    if (a.axis) {
        if (*a.axis < 0 || *a.axis >= d) throw std::invalid_argument("--axis " + std::to_string(*a.axis) + " out of range for a " + std::to_string(d) + "D mesh (0 to " + std::to_string(d - 1) + ")");
        return Hyperplane::axis(d, *a.axis, snap_to_grid(grid, *a.axis, parse_number(a.at, "--at")));
    }
    return parse_hyperplane(a.hyperplane, d);
}

struct SliceRun {
    Hyperplane plane;
    size_t mesh_simplices = 0;
    double read_seconds = 0, seconds = 0, write_seconds = 0;
    Mesh slice;
    std::optional<MeshReport> report;
    bool grid_boundary = false;  // the slice's faces name a grid (an axis plane): boundary checked
    std::string backend, device;
    uint64_t cpu_slices = 0;     // on Vulkan: made on the CPU (a vertex on the plane off a grid layer, or no device memory)
    uint64_t out_of_memory_slices = 0;
};

// validate_mesh's checks; the boundary only where the slice's vertices name grid faces.
std::string failed_checks(const SliceRun& r) {
    const MeshReport& m = *r.report;
    std::string failed;
    auto add = [&](bool ok, const char* name) {
        if (!ok) failed += failed.empty() ? name : std::string(", ") + name;
    };
    add(m.simplicial_complex, "simplicial complex");
    add(m.pseudo_manifold && m.vertex_links, "manifold");
    add(m.oriented, "oriented");
    if (r.grid_boundary) add(m.boundary_on_grid_boundary, "boundary on the grid's boundary");
    return failed;
}

void print_stats(const SliceRun& r) {
    const Mesh& s = r.slice;
    std::printf("{\"dim\":%d,\"mesh_simplices\":%zu,\"vertices\":%zu,\"simplices\":%zu,\"normal\":[", s.dim, r.mesh_simplices, s.num_vertices(), s.num_simplices());
    for (int j = 0; j < r.plane.dim; ++j) std::printf("%s%.17g", j ? "," : "", r.plane.normal[j]);
    std::printf("],\"offset\":%.17g,\"seconds\":%.6f,\"read_seconds\":%.6f,\"write_seconds\":%.6f,\"wall_seconds\":%.6f", r.plane.offset, r.seconds,
                r.read_seconds, r.write_seconds, seconds_since(g_process_start));
    std::printf(",\"backend\":\"%s\"", r.backend.c_str());
    if (!r.device.empty())
        std::printf(",\"device\":\"%s\",\"cpu_slices\":%llu,\"out_of_memory_slices\":%llu", json_escape(r.device).c_str(), static_cast<unsigned long long>(r.cpu_slices),
                    static_cast<unsigned long long>(r.out_of_memory_slices));
    if (r.report) {
        const MeshReport& m = *r.report;
        std::printf(",\"simplicial_complex\":%s,\"manifold\":%s,\"oriented\":%s,\"boundary_on_grid_boundary\":%s,\"boundary_ridges\":%lld,\"euler_characteristic\":%lld",
                    m.simplicial_complex ? "true" : "false", m.pseudo_manifold && m.vertex_links ? "true" : "false", m.oriented ? "true" : "false",
                    !r.grid_boundary ? "null" : m.boundary_on_grid_boundary ? "true" : "false", static_cast<long long>(m.boundary_ridges),
                    static_cast<long long>(m.euler_characteristic));
    }
    std::printf("}\n");
}

void run_slice(const SliceArgs& a) {
    SliceRun r;
    MeshSlicer slicer(backend_options(a.backend, a.device));
    const auto t_read = std::chrono::steady_clock::now();
    const SliceableMesh m = read_sliceable_mesh(a.input);
    r.read_seconds = seconds_since(t_read);
    const GridShape& grid = m.grid;
    if (grid.dim < 2) throw std::invalid_argument(a.input + ": a " + std::to_string(grid.dim) + "D mesh has nothing to slice");
    r.plane = plane_of(a, grid);
    r.mesh_simplices = m.mesh.num_simplices();
    const int axis = r.plane.aligned_axis();
    slicer.set_mesh(m.mesh, grid);
    const auto t_slice = std::chrono::steady_clock::now();
    // A time plane reads the layers at that time alone; other planes the whole mesh.
    if (!a.t.empty()) {
        slicer.slice_time(m.layers, r.plane.offset, r.slice);
    } else {
        slicer.slice(r.plane, r.slice);
    }
    r.seconds = seconds_since(t_slice);
    r.backend = backend_name(slicer.backend());
    r.device = slicer.device_name();
    r.cpu_slices = slicer.cpu_slices();
    r.out_of_memory_slices = slicer.out_of_memory_slices();
    r.grid_boundary = axis >= 0;
    if (a.validate) {
        GridShape faces;  // an oblique slice names no grid faces: its boundary is not checked
        faces.dim = grid.dim - 1;
        r.report = validate_mesh(r.slice, axis >= 0 ? sliced_grid(grid, axis) : faces);
    }
    const auto t_write = std::chrono::steady_clock::now();
    write_mesh(a.out, r.slice);
    r.write_seconds = seconds_since(t_write);

    if (a.stats) print_stats(r);
    if (!a.quiet && r.out_of_memory_slices)
        std::fprintf(stderr, "isohull: note: %s ran out of memory: the slice was made on the CPU (the same output)\n", r.device.c_str());
    if (r.report && !failed_checks(r).empty()) throw std::runtime_error("validation failed: " + failed_checks(r) + " (" + r.report->problem + ")");
    if (!a.quiet && !a.stats)
        std::fprintf(stderr, "isohull: %zu vertices, %zu simplices (%dD) in %.3f s -> %s\n", r.slice.num_vertices(), r.slice.num_simplices(), r.slice.dim,
                     r.seconds, a.out.c_str());
}

}  // namespace

void add_slice_command(CLI::App& app) {
    auto args = std::make_shared<SliceArgs>();
    CLI::App* cmd = app.add_subcommand("slice", "Slice a sliceable mesh (.ihmesh) by a hyperplane: a time, an axis coordinate or any plane");
    cmd->footer(
        "\nThe intersection of a (d-1)-dimensional isosurface in R^d with a hyperplane, a (d-2)-dimensional\n"
        "mesh in R^(d-1): a 4D isosurface of 3D data over time sliced at a time is the surface at that\n"
        "time, between stored steps too. Make the input with `isohull extract ... --out X.ihmesh`.\n"
        "--t T slices at time T (the last axis, world coordinates), reading the mesh's layers at T only;\n"
        "--axis A --at V at coordinate V along axis A; --hyperplane N0,N1,...:C the points x with\n"
        "N . x = C. Output coordinates: the other axes in order for --t and --axis; for --hyperplane an\n"
        "orthonormal frame of the plane (see README). A time or coordinate within float rounding of a\n"
        "stored grid layer is that layer: the slice is then exactly that layer's own isosurface (the\n"
        "--pure-hull one). Output by extension: .off, .vtu, .npy, .obj (2D, 3D), .ply (3D).\n"
        "Backends as for extract (same bytes): on vulkan the mesh is uploaded and sliced by compute\n"
        "passes; a slice with a mesh vertex exactly on the plane off a grid layer, or one the device has\n"
        "no memory for (a note says so), is made on the CPU.\n"
        "Examples:\n"
        "  isohull extract --expr '(x-0.5*t)^2+y^2+z^2' --dims 48,48,48,32 --iso 0.2 --out moving.ihmesh\n"
        "  isohull slice moving.ihmesh --t 0.37 --out at.ply --validate --stats\n"
        "  isohull slice moving.ihmesh --hyperplane 1,0,0,1:0.2 --out tilted.off");
    cmd->add_option("MESH", args->input, "sliceable mesh (.ihmesh)")->required();
    cmd->add_option("--t", args->t, "time: the last axis's coordinate");
    cmd->add_option("--axis", args->axis, "axis to slice across (0 first), with --at");
    cmd->add_option("--at", args->at, "coordinate along --axis");
    cmd->add_option("--hyperplane", args->hyperplane, "N0,N1,...:C, the plane N . x = C");
    cmd->add_option("--out", args->out, "output mesh; the format follows the extension")->required()->check(file_name_given());
    cmd->add_option("--backend", args->backend, "cpu, vulkan or auto (see isohull extract --help)")->capture_default_str();
    cmd->add_option("--device", args->device, "Vulkan device: index or a part of its name");
    cmd->add_flag("--stats", args->stats, "print a JSON summary on stdout: counts, the plane, seconds for reading, slicing, writing and the whole process");
    cmd->add_flag("--validate", args->validate, "check the slice (simplicial complex, manifold, orientation; the boundary for --t and --axis); exit 1 if it fails");
    cmd->add_flag("--quiet", args->quiet, "no summary line on stderr");
    cmd->callback([args] { run_slice(*args); });
}

}  // namespace isohull::cli
