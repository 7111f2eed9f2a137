#include "view_command.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "../view/controls.hpp"
#include "../view/viewer.hpp"
#include "input.hpp"
#include "interval_command.hpp"
#include "parse.hpp"
#include "picture_options.hpp"

namespace isohull::cli {

namespace {

struct ViewArgs {
    InputArgs in;
    std::string iso, t, size = "960x720", camera = "35,25,2.8", scale, range, levels, script, screenshots = "isohull-view-";
    double density = 4;
    bool stats = false, quiet = false, headless = false;
    std::string backend = "auto", device;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

void run_view(const ViewArgs& a) {
    check_one_input(a.in);
    view::ViewOptions o;
    const bool volume = !a.range.empty() || !a.levels.empty();
    if (volume) {
        o.levels = parse_levels(a.range, a.levels);
        if (!a.iso.empty()) throw std::invalid_argument("view: --range or --levels shows an interval volume; --iso is for surfaces");
    } else {
        if (a.iso.empty()) throw std::invalid_argument("--iso: give the isovalue (it changes live in the window)");
        o.iso = parse_number(a.iso, "--iso");
    }
    if (!(a.density > 0) || !std::isfinite(a.density)) throw std::invalid_argument("--density: a positive number");
    std::tie(o.width, o.height) = parse_size(a.size);
    o.camera = parse_camera(a.camera);
    o.scale = parse_scale(a.scale);
    if (!a.t.empty()) o.t = parse_number(a.t, "--t");
    o.density = a.density;
    o.extractor = backend_options(a.backend, a.device);
    o.extractor.cpu.threads = a.threads;
    o.device = a.device;
    o.script = a.script;
    o.screenshot_prefix = a.screenshots;
    o.stats = a.stats;
    o.headless = a.headless;
    o.quiet = a.quiet;
    view::parse_script(o.script);  // a bad script is an error before anything is read
    const Volume volume_data = load_volume(a.in, a.threads, a.quiet);
    if (volume_data.shape.dim == 3 && o.t) throw std::invalid_argument("--t is for 4D volumes (time the last axis); this one is 3D");
    view::run_viewer(volume_data.field(), o);
}

}  // namespace

void add_view_command(CLI::App& app) {
    auto args = std::make_shared<ViewArgs>();
    CLI::App* cmd = app.add_subcommand("view", "Look at an isosurface in a window, the isovalue (and a 4D field's time) changed live");
    cmd->footer(
        "\nA window (GLFW, an X display) drawing the isosurface with Vulkan as isohull render draws\n"
        "it. A 3D surface is re-extracted on the window's GPU for each isovalue, straight into the\n"
        "buffers drawn (on lavapipe only with --backend vulkan: its CPU extractor is faster); a 4D\n"
        "volume (time the last axis) is extracted once an isovalue and sliced at the time shown,\n"
        "between stored steps too; --range or --levels shows a 3D volume's interval volume as a\n"
        "volume, each band a colour, with its levels, density and bands in the panel. --headless\n"
        "draws offscreen with no display, the script its input and its screenshots its output.\n"
        "Mouse: drag to orbit, right or middle drag to pan, the wheel to zoom. Keys: Up/Down the\n"
        "isovalue by 1/200 of the data's range (Page Up/Down by 1/20), Left/Right the time, Space\n"
        "play/pause, S a screenshot (PREFIX0001.png, without the panel: the picture isohull render\n"
        "--frame grid makes), R the camera back, H the panel, Q or Escape quit.\n"
        "--script runs commands one a frame, ';' between them (tests, demos):\n"
        "  iso V | t T | key up|down|pageup|pagedown|left|right|space|s|r|h|q | drag DX DY |\n"
        "  pan DX DY | scroll STEPS | resize WxH | frames N | screenshot FILE | capture FILE |\n"
        "  print | close   (capture: the window as shown, panel and all). screenshot, capture and\n"
        "print write a JSON line on stdout. With no display: a one-line error, exit 1.\n"
        "ISOHULL_VULKAN_VALIDATION=1: the validation layer, any message an error.\n"
        "Examples:\n"
        "  isohull view --expr 'sin(6*x)*cos(6*y)+sin(6*y)*cos(6*z)+sin(6*z)*cos(6*x)' --dims 96,96,96 --iso 0\n"
        "  isohull view ct_head.nhdr --iso 1200\n"
        "  isohull view --expr '(x-0.5*t)^2+y^2+z^2' --dims 40,40,40,9 --iso 0.2\n"
        "  isohull view ct_head.nhdr --levels 500,1200,3000 --density 6");
    add_input_options(*cmd, args->in);
    cmd->add_option("--iso", args->iso, "the first isovalue");
    cmd->add_option("--range", args->range, "A:B: show the interval volume A <= f <= B (3D) as a volume instead");
    cmd->add_option("--levels", args->levels, "L1,L2,...,Ln: the interval volume's n-1 bands, each its colour");
    cmd->add_option("--density", args->density, "interval volumes: light through this many bounding radii is dimmed by 1/e")->capture_default_str();
    cmd->add_option("--t", args->t, "4D: the first time shown (the last axis's coordinate; default its first)");
    cmd->add_option("--size", args->size, "the window's WxH")->capture_default_str();
    cmd->add_option("--camera", args->camera, "AZIMUTH,ELEVATION,DISTANCE: degrees, degrees, bounding radii of the grid")->capture_default_str();
    cmd->add_option("--scale", args->scale, "SX,SY,SZ: the axes' coordinates multiplied before drawing (default 1,1,1)");
    cmd->add_option("--script", args->script, "commands run one a frame (above)");
    cmd->add_option("--screenshots", args->screenshots, "key S writes PREFIX0001.png, PREFIX0002.png, ...")->capture_default_str();
    cmd->add_flag("--headless", args->headless,
                  "no window or display: frames drawn offscreen, --script all the input (its screenshots the output), its end the close");
    cmd->add_flag("--stats", args->stats, "print a JSON summary on stdout at the end: frames, seconds, fps, extractions, last_extract_ms, device, final (the state)");
    cmd->add_flag("--quiet", args->quiet, "no progress or summary line on stderr");
    cmd->add_option("--threads", args->threads, "threads for reading and extracting")->check(CLI::Range(1, 256))->capture_default_str();
    cmd->add_option("--backend", args->backend,
                    "the extraction's: vulkan (3D surfaces on the window's GPU, into the buffers drawn), cpu, or auto (vulkan on a GPU, cpu on lavapipe)")
        ->capture_default_str();
    cmd->add_option("--device", args->device, "Vulkan device: index or a part of its name (extraction and drawing)");
    cmd->callback([args] { run_view(*args); });
}

}  // namespace isohull::cli
