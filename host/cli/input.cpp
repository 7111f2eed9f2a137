#include "input.hpp"

#include <cmath>
#include <stdexcept>

#include "parse.hpp"
#include "progress.hpp"
#include "step.hpp"

namespace isohull::cli {

namespace {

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

}  // namespace

Volume load_volume(const InputArgs& a, int threads, bool quiet, const std::function<std::pair<int64_t, int64_t>(const GridShape&)>& layers) {
    const Step step(!a.expr.empty() ? "sampling --expr" : !a.time_series.empty() ? "reading the time series " + a.time_series : "reading " + a.input);
    if (!a.expr.empty()) {
        if (!a.coords.empty()) throw std::invalid_argument("--coords is for input files; --expr samples evenly within --bounds");
        if (a.dims.empty()) throw std::invalid_argument("--expr needs --dims");
        if (!a.var.empty()) throw std::invalid_argument("--var is for NetCDF input, not --expr");
        const std::vector<std::pair<double, double>> bounds = parse_bounds(a.bounds);
        Progress progress("sample", quiet);
        return expression_volume(a.expr, parse_dims(a.dims), bounds,
                                 {.threads = threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }, .layers = layers});
    }
    if (!a.time_series.empty()) {
        std::vector<double> times;
        if (!a.times.empty())
            for (const auto& t : split(a.times, ',')) times.push_back(parse_number(t, "--times value"));
        Progress progress("frames", quiet);
        Volume v = read_time_series(time_series_files(a.time_series), times,
                                    {.threads = threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }, .layers = layers});
        for (const std::string& c : a.coords) add_axis_coordinates(c, v.shape);
        return v;
    }
    if (!a.times.empty()) throw std::invalid_argument("--times goes with --time-series");
    Progress progress("read", quiet);
    Volume v = read_volume(a.input, a.dims.empty() ? std::vector<int64_t>{} : parse_dims(a.dims), a.type,
                           {.threads = threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }, .variable = a.var, .layers = layers});
    for (const std::string& c : a.coords) add_axis_coordinates(c, v.shape);
    return v;
}

void check_one_input(const InputArgs& in) {
    if (!in.input.empty() + !in.expr.empty() + !in.time_series.empty() != 1)
        throw std::invalid_argument("give an INPUT file, --time-series or --expr (one of them)");
}

void add_input_options(CLI::App& cmd, InputArgs& in, bool several_inputs) {
    if (several_inputs)
        cmd.add_option_function<std::vector<std::string>>(
            "INPUT",
            [&in](const std::vector<std::string>& files) {
                in.inputs = files;
                in.input = files.empty() ? "" : files.front();
            },
            "volume file (.nrrd, .nhdr, .npy, .nc, or raw with --dims and --type); several: a mesh each, to the --out pattern's files");
    else
        cmd.add_option("INPUT", in.input, "volume file (.nrrd, .nhdr, .npy, .nc, or raw with --dims and --type)");
    cmd.add_option("--expr", in.expr, "analytic field instead of a file, e.g. 'x^2+y^2+z^2'");
    cmd.add_option("--dims", in.dims, "grid sizes, axis 0 first (for --expr and raw input), e.g. 64,64,64");
    cmd.add_option("--bounds", in.bounds, "for --expr: LO:HI per axis (default -1:1), e.g. -2:2,-2:2,0:1");
    cmd.add_option("--time-series", in.time_series,
                    "PATTERN: files of equal size (e.g. 'frames/*.nrrd', quoted), sorted by name, stacked as a last, time axis");
    cmd.add_option("--times", in.times, "with --time-series: the frames' times T0,T1,... (strictly monotonic; default 0,1,2,...)");
    cmd.add_option("--coords", in.coords, "AXIS=FILE: a rectilinear axis, its vertex coordinates from FILE (text or 1-D .npy; strictly monotonic, uneven allowed); repeatable");
    cmd.add_option("--type", in.type, "raw input's scalar type: u8, i8, u16, i16, u32, i32, f32, f64 (little endian)");
    cmd.add_option("--var", in.var, "NetCDF input: the variable to read (needed when the file has several)");
}

}  // namespace isohull::cli
