#include "extract_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "host/cpu/extract.hpp"
#include "host/cpu/normals.hpp"
#include "host/io/mesh_writers.hpp"
#include "host/io/volume.hpp"
#include "host/validate/mesh_checks.hpp"
#include "progress.hpp"
#ifdef ISOHULL_HAVE_VULKAN
#include "host/vulkan/extract_vulkan.hpp"
#endif

namespace isohull::cli {

namespace {

struct ExtractArgs {
    std::string input;
    std::string expr;
    std::string dims;
    std::string bounds;
    std::string type;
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

void run_extract(const ExtractArgs& a) {
    if (a.iso.empty()) throw std::invalid_argument("--iso is required");
    const double iso = parse_number(a.iso, "isovalue");
    if (a.input.empty() == a.expr.empty()) throw std::invalid_argument("give an INPUT file or --expr (one of them)");

    const auto t_read = std::chrono::steady_clock::now();
    Volume volume;
    if (!a.expr.empty()) {
        if (a.dims.empty()) throw std::invalid_argument("--expr needs --dims");
        std::vector<std::pair<double, double>> bounds;
        if (!a.bounds.empty())
            for (const auto& range : split(a.bounds, ',')) {
                const auto parts = split(range, ':');
                if (parts.size() != 2) throw std::invalid_argument("--bounds range '" + range + "' is not LO:HI");
                bounds.emplace_back(parse_number(parts[0], "--bounds value"), parse_number(parts[1], "--bounds value"));
            }
        Progress progress("sample", a.quiet);
        volume = expression_volume(a.expr, parse_dims(a.dims), bounds, [&](int64_t done, int64_t total) { progress(done, total); });
    } else {
        Progress progress("read", a.quiet);
        volume = read_volume(a.input, a.dims.empty() ? std::vector<int64_t>{} : parse_dims(a.dims), a.type,
                             [&](int64_t done, int64_t total) { progress(done, total); });
    }
    const double read_seconds = seconds_since(t_read);

    // The backend: Vulkan when asked for, or with auto on a real GPU (lavapipe runs shaders on
    // the CPU, slower than the CPU path itself); otherwise the CPU.
    std::string backend = "cpu", device_name, times_json;
    ExtractStats es;
    Mesh mesh;
    ExtractOptions options{iso, a.threads, a.pure_hull, {}};
    if (a.backend != "cpu" && a.backend != "vulkan" && a.backend != "auto")
        throw std::invalid_argument("--backend must be cpu, vulkan or auto, not '" + a.backend + "'");
    double seconds = 0;
#ifdef ISOHULL_HAVE_VULKAN
    std::unique_ptr<VulkanExtractor> gpu;
    if (a.backend == "vulkan" || (a.backend == "auto" && vulkan_hardware_device_present())) {
        try {
            gpu = std::make_unique<VulkanExtractor>(VulkanOptions{a.device, false});
            if (a.backend == "auto" && gpu->software_device()) gpu.reset();
        } catch (const std::exception& e) {
            if (a.backend == "vulkan") throw std::runtime_error(std::string("--backend vulkan: ") + e.what());
        }
    }
    if (gpu) {
        VulkanPassTimes times;
        const auto t_extract = std::chrono::steady_clock::now();
        gpu->extract(volume.field(), options, mesh, &es, &times);
        seconds = seconds_since(t_extract);
        backend = "vulkan";
        device_name = gpu->device_name();
        char buf[256];
        std::snprintf(buf, sizeof buf, ",\"slabs\":%d,\"gpu_ms\":{\"classify\":%.3f,\"scan\":%.3f,\"compact\":%.3f,\"generate\":%.3f}",
                      times.slabs, times.classify, times.scan, times.compact, times.generate);
        times_json = buf;
    }
#else
    if (a.backend == "vulkan") throw std::runtime_error("--backend vulkan: this isohull was built without the Vulkan backend");
#endif
    if (backend == "cpu") {
        Progress progress("extract", a.quiet);
        options.progress = [&](int64_t done, int64_t total) { progress(done, total); };
        const auto t_extract = std::chrono::steady_clock::now();
        ExtractWorkspace workspace;
        extract_cpu(volume.field(), options, mesh, workspace, &es);
        seconds = seconds_since(t_extract);
    }

    MeshReport report;
    if (a.validate) report = validate_mesh(mesh, volume.shape);

    const auto t_write = std::chrono::steady_clock::now();
    if (a.normals && mesh.dim != 3) throw std::invalid_argument("--normals needs a 3D volume");
    if (!a.out.empty()) write_mesh(a.out, mesh, a.normals ? vertex_normals(volume.field(), mesh, iso) : std::vector<float>{});
    const double write_seconds = seconds_since(t_write);

    if (a.stats) {
        std::printf("{\"dim\":%d,\"cells\":%lld,\"active_cells\":%lld,\"vertices\":%zu,\"simplices\":%zu,\"isovalue\":%.17g,"
                    "\"threads\":%d,\"seconds\":%.6f,\"read_seconds\":%.6f,\"write_seconds\":%.6f",
                    mesh.dim, static_cast<long long>(es.cells), static_cast<long long>(es.active_cells), mesh.num_vertices(),
                    mesh.num_simplices(), iso, a.threads, seconds, read_seconds, write_seconds);
        std::printf(",\"backend\":\"%s\"", backend.c_str());
        if (!device_name.empty()) std::printf(",\"device\":\"%s\"%s", json_escape(device_name).c_str(), times_json.c_str());
        if (a.validate)
            std::printf(",\"simplicial_complex\":%s,\"manifold\":%s,\"oriented\":%s,\"boundary_on_grid_boundary\":%s,"
                        "\"boundary_ridges\":%lld,\"euler_characteristic\":%lld",
                        report.simplicial_complex ? "true" : "false", report.pseudo_manifold && report.vertex_links ? "true" : "false",
                        report.oriented ? "true" : "false", report.boundary_on_grid_boundary ? "true" : "false",
                        static_cast<long long>(report.boundary_ridges), static_cast<long long>(report.euler_characteristic));
        std::printf("}\n");
    }
    if (a.validate && !report.ok()) throw std::runtime_error("validation failed: " + report.problem);
    if (!a.quiet && !a.stats)
        std::fprintf(stderr, "isohull: %zu vertices, %zu simplices (%dD) in %.3f s%s%s\n", mesh.num_vertices(), mesh.num_simplices(), mesh.dim,
                     seconds, a.out.empty() ? "" : " -> ", a.out.c_str());
}

}  // namespace

void add_extract_command(CLI::App& app) {
    auto args = std::make_shared<ExtractArgs>();
    CLI::App* cmd = app.add_subcommand("extract", "Extract the isosurface of a d-dimensional volume (d = 1 to 6), on the CPU or with Vulkan compute");
    cmd->footer(
        "\nInput: NRRD (.nrrd, .nhdr; raw or gzip; either endianness), NumPy .npy (C or Fortran order),\n"
        "raw files with --dims and --type, or --expr with --dims (variables x, y, z, t, u, v for axes 0-5;\n"
        "muparser syntax: sin, cos, sqrt, ^, ...).\n"
        "A grid vertex is positive when its value is >= the isovalue; cells touching NaN produce nothing.\n"
        "Output by extension: .ply (3D), .obj (2D/3D), .off (OFF / 4OFF / nOFF), .vtu (any dimension),\n"
        ".npy (NAME.vertices.npy and NAME.simplices.npy). Vertices are ordered by grid edge (lower\n"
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
    cmd->add_option("INPUT", args->input, "volume file (.nrrd, .nhdr, .npy, or raw with --dims and --type)");
    cmd->add_option("--expr", args->expr, "analytic field instead of a file, e.g. 'x^2+y^2+z^2'");
    cmd->add_option("--dims", args->dims, "grid sizes, axis 0 first (for --expr and raw input), e.g. 64,64,64");
    cmd->add_option("--bounds", args->bounds, "for --expr: LO:HI per axis (default -1:1), e.g. -2:2,-2:2,0:1");
    cmd->add_option("--type", args->type, "raw input's scalar type: u8, i8, u16, i16, u32, i32, f32, f64 (little endian)");
    cmd->add_option("--iso", args->iso, "isovalue")->required();
    cmd->add_option("--out", args->out, "output mesh; the format follows the extension");
    cmd->add_flag("--stats", args->stats, "print a JSON summary on stdout (seconds: extraction only)");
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
