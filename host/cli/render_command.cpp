#include "render_command.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <isohull/extractor.hpp>
#include <isohull/interval/interval_volume.hpp>
#include <isohull/render/render.hpp>
#include <isohull/slice/slice.hpp>

#include "frames.hpp"
#include "input.hpp"
#include "interval_command.hpp"
#include "parse.hpp"
#include "picture_options.hpp"
#include "timing.hpp"

namespace isohull::cli {

namespace {

struct RenderArgs {
    InputArgs in;
    std::string iso, t, png, size = "800x600", camera = "35,25,2.8", scale, range, levels, frame = "surface";
    double density = 4;
    bool stats = false, quiet = false;
    std::string backend = "auto", device;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

// What both kinds of picture share: the extractor, the axes' scale, and the image written only
// if the input stayed whole.
Extractor make_extractor(const RenderArgs& a) {
    ExtractorOptions options = backend_options(a.backend, a.device);
    options.cpu.threads = a.threads;
    return Extractor(options);
}

void write_image(const RenderArgs& a, const Volume& volume, const RenderedImage& image) {
    if (!volume.data.intact()) throw std::runtime_error(a.in.input + ": the file shrank while it was read; no image written");
    write_png(a.png, image);
}

// --frame grid: the camera frames the grid's box, as the viewer does.
RenderOptions framed(const RenderArgs& a, const RenderOptions& options, const GridShape& grid, const std::array<float, 3>& scale) {
    RenderOptions o = options;
    if (a.frame == "grid") o.frame = grid_frame(grid, scale);
    return o;
}

// --range / --levels: the 3D volume's interval volume, drawn as a volume.
void render_interval(const RenderArgs& a, const RenderOptions& options, const std::array<float, 3>& scale) {
    const std::vector<double> levels = parse_levels(a.range, a.levels);
    if (!(a.density > 0) || !std::isfinite(a.density)) throw std::invalid_argument("--density: a positive number");
    if (!a.iso.empty() || !a.t.empty()) throw std::invalid_argument("render: --range or --levels draws an interval volume; --iso and --t are for surfaces");
    const Volume volume = load_volume(a.in, a.threads, a.quiet);
    if (volume.shape.dim != 3) throw std::invalid_argument("render: interval volumes of 3D volumes are drawn, not of a " + std::to_string(volume.shape.dim) + "D one");
    Extractor extractor = make_extractor(a);
    const auto t_extract = std::chrono::steady_clock::now();
    SolidMesh mesh = interval_volume(extractor, volume.field(), levels, {.threads = a.threads});
    const double extract_seconds = seconds_since(t_extract);
    scale_positions(mesh.positions, scale);
    const auto t_render = std::chrono::steady_clock::now();
    const RenderedImage image = render_volume(mesh, static_cast<int>(levels.size()) - 1, {.density = a.density}, framed(a, options, volume.shape, scale));
    const double render_seconds = seconds_since(t_render);
    write_image(a, volume, image);
    const double fraction = static_cast<double>(image.surface_pixels) / (static_cast<double>(options.width) * options.height);
    if (a.stats)
        std::printf("{\"dim\":3,\"vertices\":%zu,\"tetrahedra\":%zu,\"bands\":%zu,\"width\":%u,\"height\":%u,\"covered_pixels\":%llu,\"covered_fraction\":%.6f,"
                    "\"extract_seconds\":%.6f,\"render_seconds\":%.6f,\"backend\":\"%s\",\"png\":\"%s\"}\n",
                    mesh.num_vertices(), mesh.num_simplices(), levels.size() - 1, options.width, options.height, static_cast<unsigned long long>(image.surface_pixels),
                    fraction, extract_seconds, render_seconds, backend_name(extractor.backend()).data(), a.png.c_str());
    else if (!a.quiet)
        std::fprintf(stderr, "isohull: %zu tetrahedra in %zu bands drawn at %ux%u -> %s\n", mesh.num_simplices(), levels.size() - 1, options.width, options.height,
                     a.png.c_str());
}

// --iso: the isosurface, of a 3D volume or of a 4D one at --t.
void render_surface(const RenderArgs& a, const RenderOptions& options, const std::array<float, 3>& scale) {
    if (a.iso.empty()) throw std::invalid_argument("--iso: give the isovalue");
    const double iso = parse_number(a.iso, "--iso");
    const uint32_t width = options.width, height = options.height;
    const Volume volume = load_volume(a.in, a.threads, a.quiet);
    const int d = volume.shape.dim;
    if (d != 3 && d != 4) throw std::invalid_argument("render: a 3D volume, or a 4D one with --t, not a " + std::to_string(d) + "D one");
    if (d == 4 && a.t.empty()) throw std::invalid_argument("render: a 4D volume is drawn at one time: give --t T (the last axis's coordinate)");
    if (d == 3 && !a.t.empty()) throw std::invalid_argument("--t is for 4D volumes (time the last axis); this one is 3D");

    Extractor extractor = make_extractor(a);
    ScalarField field = volume.field();
    double index = 0;
    if (d == 4) {
        const double t = time_on_axis(volume.shape, a.t, "--t");
        field.shape = slicing_grid(volume.shape, std::vector<double>{t});
        index = field.shape.origin[3] + index_time(volume.shape, t);
    }
    const auto t_extract = std::chrono::steady_clock::now();
    Mesh mesh = extractor.extract(field, {.isovalue = iso});
    if (d == 4) mesh = slice_time(mesh, field.shape, layer_offsets(mesh, field.shape), index);
    const double extract_seconds = seconds_since(t_extract);
    scale_positions(mesh.positions, scale);
    const auto t_render = std::chrono::steady_clock::now();
    RenderOptions o = framed(a, options, volume.shape, scale);
    o.cell_diagonal = cell_diagonal(volume.shape, scale);  // as the viewer's: the same normals
    const RenderedImage image = render_mesh(mesh, o);
    const double render_seconds = seconds_since(t_render);
    write_image(a, volume, image);
    const double fraction = static_cast<double>(image.surface_pixels) / (static_cast<double>(width) * height);
    if (a.stats)
        std::printf("{\"dim\":%d,\"vertices\":%zu,\"triangles\":%zu,\"width\":%u,\"height\":%u,\"surface_pixels\":%llu,\"surface_fraction\":%.6f,"
                    "\"extract_seconds\":%.6f,\"render_seconds\":%.6f,\"backend\":\"%s\",\"png\":\"%s\"}\n",
                    d, mesh.num_vertices(), mesh.num_simplices(), width, height, static_cast<unsigned long long>(image.surface_pixels), fraction,
                    extract_seconds, render_seconds, backend_name(extractor.backend()).data(), a.png.c_str());
    else if (!a.quiet)
        std::fprintf(stderr, "isohull: %zu triangles drawn at %ux%u (%.1f%% of the image) -> %s\n", mesh.num_simplices(), width, height, 100 * fraction,
                     a.png.c_str());
}

void run_render(const RenderArgs& a) {
    check_one_input(a.in);
    if (a.png.empty()) throw std::invalid_argument("--png: give the image's file name");
    if (a.frame != "surface" && a.frame != "grid") throw std::invalid_argument("--frame " + a.frame + ": surface or grid");
    const auto [width, height] = parse_size(a.size);
    const RenderOptions options{.width = width, .height = height, .camera = parse_camera(a.camera), .device = a.device};
    const std::array<float, 3> scale = parse_scale(a.scale);
    if (!a.range.empty() || !a.levels.empty()) render_interval(a, options, scale);
    else render_surface(a, options, scale);
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* cmd = app.add_subcommand("render", "Draw an isosurface offscreen to a PNG (3D, or 4D at a time), with no window or X server");
    cmd->footer(
        "\nThe isosurface at --iso (extracted on --backend), lit by a headlight and shaded by its\n"
        "vertex normals, drawn with Vulkan on the first device with graphics (lavapipe included, so\n"
        "it runs headless) and written as a PNG. The camera looks at the centre of the surface's\n"
        "bounding box (--frame grid: the grid's, as isohull view does), z up, from --camera\n"
        "AZIMUTH,ELEVATION,DISTANCE (degrees from +x towards +y, degrees above the xy plane, radii\n"
        "of the bounding sphere), a 35-degree perspective. A 4D\n"
        "volume (time the last axis) is drawn at --t T, between stored steps too (its time slice).\n"
        "With --range A:B or --levels L1,..,Ln a 3D volume's interval volume is drawn as a volume\n"
        "instead: its tetrahedra sorted back to front, each integrating the ray through it, each\n"
        "band a colour (blue, green, yellow, red over the bands), --density its opacity.\n"
        "ISOHULL_VULKAN_VALIDATION=1: the validation layer, any message an error.\n"
        "Examples:\n"
        "  isohull render --expr 'sin(6*x)*cos(6*y)+sin(6*y)*cos(6*z)+sin(6*z)*cos(6*x)' --dims 96,96,96 --iso 0 --png gyroid.png\n"
        "  isohull render ct_head.nhdr --iso 1200 --camera -90,10,2.4 --size 1024x1024 --png bone.png\n"
        "  isohull render --expr '(x-0.5*t)^2+y^2+z^2' --dims 40,40,40,9 --iso 0.2 --t 0.35 --png moving.png\n"
        "  isohull render ocean_atlas_subset.nc --var TEMP --iso 10 --t 4383 --scale 1,1,-0.02 --png ocean.png\n"
        "  isohull render ct_head.nhdr --levels 300,700,1200,2000 --density 3 --png bands.png");
    add_input_options(*cmd, args->in);
    cmd->add_option("--iso", args->iso, "isovalue");
    cmd->add_option("--range", args->range, "A:B: draw the interval volume A <= f <= B (3D) as a volume instead");
    cmd->add_option("--levels", args->levels, "L1,L2,...,Ln: the interval volume's n-1 bands, each its colour");
    cmd->add_option("--density", args->density, "interval volumes: light through this many bounding radii is dimmed by 1/e")->capture_default_str();
    cmd->add_option("--png", args->png, "the image to write (PNG)");
    cmd->add_option("--t", args->t, "4D: the time to draw (the last axis's coordinate)");
    cmd->add_option("--size", args->size, "WxH pixels, 16 to 8192 each")->capture_default_str();
    cmd->add_option("--camera", args->camera, "AZIMUTH,ELEVATION,DISTANCE: degrees, degrees, bounding radii")->capture_default_str();
    cmd->add_option("--frame", args->frame, "what the camera frames: surface (its bounding box) or grid (the grid's box, as isohull view)")->capture_default_str();
    cmd->add_option("--scale", args->scale, "SX,SY,SZ: the axes' coordinates multiplied before drawing (default 1,1,1)");
    cmd->add_flag("--stats", args->stats,
                  "print a JSON summary on stdout: dim, vertices, triangles (tetrahedra, bands), width, height, surface_pixels (covered_pixels) and "
                  "their fraction, extract_seconds, render_seconds, backend, png");
    cmd->add_flag("--quiet", args->quiet, "no progress or summary line on stderr");
    cmd->add_option("--threads", args->threads, "threads for reading and extracting")->check(CLI::Range(1, 256))->capture_default_str();
    cmd->add_option("--backend", args->backend, "the extraction's: cpu, vulkan or auto")->capture_default_str();
    cmd->add_option("--device", args->device, "Vulkan device: index or a part of its name (extraction and drawing)");
    cmd->callback([args] { run_render(*args); });
}

}  // namespace isohull::cli
