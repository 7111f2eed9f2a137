#include "extract_command.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <isohull/cpu/normals.hpp>
#include <isohull/extractor.hpp>
#include <isohull/io/mesh_writers.hpp>
#include <isohull/io/volume.hpp>
#include <isohull/slice/mesh_file.hpp>
#include <isohull/validate/mesh_checks.hpp>
#include "progress.hpp"

namespace isohull::cli {

namespace {

struct ExtractArgs {
    std::string input;
    std::string expr;
    std::string dims;
    std::string bounds;
    std::string type;
    std::vector<std::string> coords;
    std::string time_series;
    std::string times;
    std::string var;
    std::string iso;
    std::string out;
    bool stats = false;
    bool validate = false;
    bool quiet = false;
    bool pure_hull = false;
    bool normals = false;
    std::string backend = "auto";
    std::string device;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

std::string json_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
    return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Taken while the program's statics are set up, before main: wall_seconds covers nearly the
// whole process, its start and the release of its buffers included.
const std::chrono::steady_clock::time_point g_process_start = std::chrono::steady_clock::now();

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, sep);) out.push_back(item);
    return out;
}

double parse_number(const std::string& text, const std::string& what) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size() || !std::isfinite(v)) throw std::invalid_argument(what + " '" + text + "' is not a number");
    return v;
}

std::vector<int64_t> parse_dims(const std::string& text) {
    std::vector<int64_t> dims;
    for (const auto& item : split(text, ',')) {
        const double v = parse_number(item, "--dims value");
        if (v != std::floor(v) || v < 1 || v > 1e12) throw std::invalid_argument("--dims value '" + item + "' is not a positive integer");
        dims.push_back(static_cast<int64_t>(v));
    }
    if (dims.empty() || dims.size() > 6) throw std::invalid_argument("--dims needs 1 to 6 sizes");
    return dims;
}

// --coords AXIS=FILE: that axis's vertex coordinates, checked against the grid.
void add_axis_coordinates(const std::string& arg, GridShape& shape) {
    const auto eq = arg.find('=');
    const std::string axis_text = arg.substr(0, eq == std::string::npos ? 0 : eq), file = eq == std::string::npos ? "" : arg.substr(eq + 1);
    const double axis = axis_text.empty() ? -1 : parse_number(axis_text, "--coords axis");
    if (file.empty() || axis != std::floor(axis) || axis < 0 || axis >= shape.dim)
        throw std::invalid_argument("--coords '" + arg + "' is not AXIS=FILE with AXIS from 0 to " + std::to_string(shape.dim - 1));
    shape.coordinates[static_cast<int>(axis)] = read_axis_coordinates(file);
    try {
        check_grid_shape(shape);
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(file + ": " + e.what());
    }
}

Volume load_volume(const ExtractArgs& a) {
    if (!a.expr.empty()) {
        if (!a.coords.empty()) throw std::invalid_argument("--coords is for input files; --expr samples evenly within --bounds");
        if (a.dims.empty()) throw std::invalid_argument("--expr needs --dims");
        if (!a.var.empty()) throw std::invalid_argument("--var is for NetCDF input, not --expr");
        std::vector<std::pair<double, double>> bounds;
        if (!a.bounds.empty())
            for (const auto& range : split(a.bounds, ',')) {
                const auto parts = split(range, ':');
                if (parts.size() != 2) throw std::invalid_argument("--bounds range '" + range + "' is not LO:HI");
                bounds.emplace_back(parse_number(parts[0], "--bounds value"), parse_number(parts[1], "--bounds value"));
            }
        Progress progress("sample", a.quiet);
        return expression_volume(a.expr, parse_dims(a.dims), bounds,
                                 {.threads = a.threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }});
    }
    if (!a.time_series.empty()) {
        std::vector<double> times;
        if (!a.times.empty())
            for (const auto& t : split(a.times, ',')) times.push_back(parse_number(t, "--times value"));
        Progress progress("frames", a.quiet);
        Volume v = read_time_series(time_series_files(a.time_series), times,
                                    {.threads = a.threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }});
        for (const std::string& c : a.coords) add_axis_coordinates(c, v.shape);
        return v;
    }
    if (!a.times.empty()) throw std::invalid_argument("--times goes with --time-series");
    Progress progress("read", a.quiet);
    Volume v = read_volume(a.input, a.dims.empty() ? std::vector<int64_t>{} : parse_dims(a.dims), a.type,
                           {.threads = a.threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }, .variable = a.var});
    for (const std::string& c : a.coords) add_axis_coordinates(c, v.shape);
    return v;
}

bool is_sliceable(const std::string& path) {
    const size_t dot = path.rfind('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".ihmesh";
}

// What --stats prints besides the mesh's counts.
struct RunSummary {
    double iso = 0, read_seconds = 0, seconds = 0, validate_seconds = 0, write_seconds = 0;
    std::string backend, device;
    std::optional<VulkanPassTimes> gpu;
    ExtractStats extract;
    int dim = 0;
    size_t vertices = 0, simplices = 0;
    std::optional<MeshReport> report;
};

void print_stats(const ExtractArgs& a, const RunSummary& r) {
    std::printf("{\"dim\":%d,\"cells\":%lld,\"active_cells\":%lld,\"vertices\":%zu,\"simplices\":%zu,\"isovalue\":%.17g,"
                "\"threads\":%d,\"seconds\":%.6f,\"read_seconds\":%.6f,\"write_seconds\":%.6f,\"wall_seconds\":%.6f",
                r.dim, static_cast<long long>(r.extract.cells), static_cast<long long>(r.extract.active_cells), r.vertices, r.simplices, r.iso,
                a.threads, r.seconds, r.read_seconds, r.write_seconds, seconds_since(g_process_start));
    const MeshReport* report = r.report ? &*r.report : nullptr;
    std::printf(",\"backend\":\"%s\"", r.backend.c_str());
    if (!r.device.empty()) std::printf(",\"device\":\"%s\"", json_escape(r.device).c_str());
    if (r.gpu)
        std::printf(",\"slabs\":%d,\"gpu_ms\":{\"classify\":%.3f,\"scan\":%.3f,\"compact\":%.3f,\"generate\":%.3f}", r.gpu->slabs,
                    r.gpu->classify, r.gpu->scan, r.gpu->compact, r.gpu->generate);
    if (report)
        std::printf(",\"validate_seconds\":%.6f,\"simplicial_complex\":%s,\"manifold\":%s,\"oriented\":%s,\"boundary_on_grid_boundary\":%s,"
                    "\"boundary_ridges\":%lld,\"euler_characteristic\":%lld",
                    r.validate_seconds, report->simplicial_complex ? "true" : "false", report->pseudo_manifold && report->vertex_links ? "true" : "false",
                    report->oriented ? "true" : "false", report->boundary_on_grid_boundary ? "true" : "false",
                    static_cast<long long>(report->boundary_ridges), static_cast<long long>(report->euler_characteristic));
    std::printf("}\n");
}

// Reads, extracts, checks and writes; the volume and the mesh are released on return, so
// that wall_seconds includes their release.
void extract_and_write(const ExtractArgs& a, const ExtractorOptions& backend_options, RunSummary& r) {
    const auto t_read = std::chrono::steady_clock::now();
    const Volume volume = load_volume(a);
    r.read_seconds = seconds_since(t_read);

    Progress progress("extract", a.quiet);
    ExtractorOptions options = backend_options;
    options.cpu = {.threads = a.threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }};
    Extractor extractor(options);
    Mesh mesh;
    const auto t_extract = std::chrono::steady_clock::now();
    extractor.extract(volume.field(), {.isovalue = r.iso, .pure_hull = a.pure_hull}, mesh, &r.extract);
    r.seconds = seconds_since(t_extract);
    r.backend = backend_name(extractor.backend());
    r.device = extractor.device_name();
    r.gpu = extractor.last_pass_times();
    r.dim = mesh.dim;
    r.vertices = mesh.num_vertices();
    r.simplices = mesh.num_simplices();
    if (a.validate) {
        const auto t_validate = std::chrono::steady_clock::now();
        r.report = validate_mesh(mesh, volume.shape);
        r.validate_seconds = seconds_since(t_validate);
    }

    const auto t_write = std::chrono::steady_clock::now();
    if (a.normals && mesh.dim != 3) throw std::invalid_argument("--normals needs a 3D volume");
    const std::vector<float> normals = a.normals ? vertex_normals(volume.field(), mesh, r.iso, a.threads) : std::vector<float>{};
    // A mapped input that shrank during the run read as zeros past its new end: nothing of
    // this run can be trusted, so nothing is written.
    if (!volume.data.intact()) throw std::runtime_error(a.input + ": the file shrank while it was read; no output written");
    if (is_sliceable(a.out)) {
        // The sliceable format keeps the grid and the time layers beside the mesh (isohull slice).
        if (a.normals) throw std::runtime_error(a.out + ": normals are written to .ply and .obj only");
        write_sliceable_mesh(a.out, mesh, volume.shape);
    } else if (!a.out.empty()) {
        write_mesh(a.out, mesh, normals, {.threads = a.threads});
    }
    r.write_seconds = seconds_since(t_write);
}

void run_extract(const ExtractArgs& a) {
    if (a.iso.empty()) throw std::invalid_argument("--iso is required");
    RunSummary r;
    r.iso = parse_number(a.iso, "isovalue");
    if (!a.input.empty() + !a.expr.empty() + !a.time_series.empty() != 1)
        throw std::invalid_argument("give an INPUT file, --time-series or --expr (one of them)");
    ExtractorOptions backend_options{.vulkan = {.device = a.device}};
    try {
        backend_options.backend = parse_backend(a.backend);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--") + e.what());
    }
    extract_and_write(a, backend_options, r);

    if (a.stats) print_stats(a, r);
    if (r.report && !r.report->ok()) throw std::runtime_error("validation failed: " + r.report->problem);
    if (!a.quiet && !a.stats)
        std::fprintf(stderr, "isohull: %zu vertices, %zu simplices (%dD) in %.3f s%s%s\n", r.vertices, r.simplices, r.dim, r.seconds,
                     a.out.empty() ? "" : " -> ", a.out.c_str());
}

}  // namespace

void add_extract_command(CLI::App& app) {
    auto args = std::make_shared<ExtractArgs>();
    CLI::App* cmd = app.add_subcommand("extract", "Extract the isosurface of a d-dimensional volume (d = 1 to 6), on the CPU or with Vulkan compute");
    cmd->footer(
        "\nInput: NRRD (.nrrd, .nhdr; raw or gzip; either endianness), NumPy .npy (C or Fortran order),\n"
        "NetCDF (.nc, .nc4, .cdf, .netcdf; --var picks the variable; the last dimension is axis 0;\n"
        "_FillValue and missing_value become NaN; scale_factor and add_offset are applied),\n"
        "raw files with --dims and --type, or --expr with --dims (variables x, y, z, t, u, v for axes 0-5;\n"
        "muparser syntax: sin, cos, sqrt, ^, ...).\n"
        "A grid vertex is positive when its value is >= the isovalue; cells touching NaN produce nothing.\n"
        "Output by extension: .ply (3D), .obj (2D/3D), .off (OFF / 4OFF / nOFF), .vtu (any dimension),\n"
        ".npy (NAME.vertices.npy and NAME.simplices.npy), .ihmesh (the mesh with its grid and time\n"
        "layers, for isohull slice). Vertices are ordered by grid edge (lower\n"
        "vertex's linear index, then axis), simplices by cell, then table order: the same bytes for\n"
        "any thread count and either backend.\n"
        "Backends: cpu; vulkan (compute shaders; the device by --device or the\n"
        "ISOHULL_VULKAN_DEVICE variable, else the first discrete GPU, else any, lavapipe included;\n"
        "ISOHULL_VULKAN_VALIDATION=1 turns on the Khronos validation layer); auto: vulkan on a real\n"
        "GPU, the CPU otherwise (also when no Vulkan device is there).\n"
        "Examples:\n"
        "  isohull extract --expr 'x^2+y^2+z^2' --dims 64,64,64 --iso 0.5 --out sphere.ply --stats\n"
        "  isohull extract ct_head.nhdr --iso 226 --out bone.ply --validate --stats\n"
        "  isohull extract --expr 'x^2+y^2+z^2+t^2' --dims 24,24,24,24 --iso 0.5 --out s3.off");
    cmd->add_option("INPUT", args->input, "volume file (.nrrd, .nhdr, .npy, .nc, or raw with --dims and --type)");
    cmd->add_option("--expr", args->expr, "analytic field instead of a file, e.g. 'x^2+y^2+z^2'");
    cmd->add_option("--dims", args->dims, "grid sizes, axis 0 first (for --expr and raw input), e.g. 64,64,64");
    cmd->add_option("--bounds", args->bounds, "for --expr: LO:HI per axis (default -1:1), e.g. -2:2,-2:2,0:1");
    cmd->add_option("--time-series", args->time_series,
                    "PATTERN: files of equal size (e.g. 'frames/*.nrrd', quoted), sorted by name, stacked as a last, time axis");
    cmd->add_option("--times", args->times, "with --time-series: the frames' times T0,T1,... (strictly monotonic; default 0,1,2,...)");
    cmd->add_option("--coords", args->coords, "AXIS=FILE: a rectilinear axis, its vertex coordinates from FILE (text or 1-D .npy; strictly monotonic, uneven allowed); repeatable");
    cmd->add_option("--type", args->type, "raw input's scalar type: u8, i8, u16, i16, u32, i32, f32, f64 (little endian)");
    cmd->add_option("--var", args->var, "NetCDF input: the variable to read (needed when the file has several)");
    cmd->add_option("--iso", args->iso, "isovalue")->required();
    cmd->add_option("--out", args->out, "output mesh; the format follows the extension");
    cmd->add_flag("--stats", args->stats, "print a JSON summary on stdout: counts, and seconds for reading (read_seconds), extraction (seconds), normals and writing (write_seconds) and the whole process (wall_seconds)");
    cmd->add_flag("--validate", args->validate, "check the mesh (simplicial complex, manifold, orientation, boundary); exit 1 if it fails");
    cmd->add_option("--threads", args->threads, "threads (the output does not depend on it)")->check(CLI::Range(1, 256))->capture_default_str();
    cmd->add_flag("--normals", args->normals, "3D: per-vertex normals (negated gradient) in .ply and .obj output");
    cmd->add_flag("--pure-hull", args->pure_hull, "tables without the opposite-corner exception (see README)");
    cmd->add_flag("--quiet", args->quiet, "no progress or summary line on stderr");
    cmd->add_option("--backend", args->backend, "cpu, vulkan or auto")->capture_default_str();
    cmd->add_option("--device", args->device, "Vulkan device: index or a part of its name (see --backend)");
    cmd->callback([args] { run_extract(*args); });
}

}  // namespace isohull::cli
