#include "morph_command.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <isohull/extractor.hpp>
#include <isohull/io/volume.hpp>
#include <isohull/slice/slice.hpp>
#include <isohull/support/piece_pool.hpp>
#include "frames.hpp"
#include "parse.hpp"
#include "progress.hpp"
#include "timing.hpp"

namespace isohull::cli {

namespace {

struct MorphArgs {
    std::string a, b;
    std::string expr_a, expr_b;
    std::string dims, bounds;
    std::string iso;
    int64_t steps = 16;
    int64_t frames = 0;
    std::string out;
    bool stats = false;
    bool validate = false;
    bool quiet = false;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

// --iso A or A0,A1: the isovalues of the two fields (A alone is both).
std::pair<double, double> parse_isovalues(const std::string& text) {
    const std::vector<std::string> parts = split(text, ',');
    if (parts.size() == 1) {
        const double v = parse_number(parts[0], "--iso");
        return {v, v};
    }
    if (parts.size() != 2) throw std::invalid_argument("--iso '" + text + "' is not ALPHA or ALPHA0,ALPHA1");
    return {parse_number(parts[0], "--iso"), parse_number(parts[1], "--iso")};
}

std::string shape_text(const GridShape& g) {
    std::string s;
    for (int a = 0; a < g.dim; ++a) s += (a ? "x" : "") + std::to_string(g.size[a]);
    return s;
}

// The two fields: files A and B, or --expr-a and --expr-b on --dims within --bounds; of one
// shape, where A's placement of the vertices is the one kept.
std::pair<Volume, Volume> load_fields(const MorphArgs& m) {
    const bool files = !m.a.empty() || !m.b.empty(), exprs = !m.expr_a.empty() || !m.expr_b.empty();
    if (files == exprs) throw std::invalid_argument("give two files A B or --expr-a and --expr-b (one of them)");
    const ReadOptions options{.threads = m.threads};
    std::pair<Volume, Volume> v;
    if (files) {
        if (m.a.empty() || m.b.empty()) throw std::invalid_argument("morph needs two files, A and B");
        if (!m.dims.empty() || !m.bounds.empty()) throw std::invalid_argument("--dims and --bounds are for --expr-a and --expr-b; files carry their shape");
        v = {read_volume(m.a, {}, "", options), read_volume(m.b, {}, "", options)};
    } else {
        if (m.expr_a.empty() || m.expr_b.empty()) throw std::invalid_argument("--expr-a and --expr-b go together");
        if (m.dims.empty()) throw std::invalid_argument("--expr-a and --expr-b need --dims");
        const auto dims = parse_dims(m.dims);
        const auto bounds = parse_bounds(m.bounds);
        v = {expression_volume(m.expr_a, dims, bounds, options), expression_volume(m.expr_b, dims, bounds, options)};
    }
    const GridShape &sa = v.first.shape, &sb = v.second.shape;
    if (sa.dim != sb.dim || sa.size != sb.size)
        throw std::invalid_argument((files ? m.a + " and " + m.b : std::string("--expr-a and --expr-b")) + " differ in shape: " + shape_text(sa) + " and " + shape_text(sb));
    if (sa.dim >= kMaxGridDim) throw std::invalid_argument("morph adds a time axis: give fields of 1 to " + std::to_string(kMaxGridDim - 1) + " dimensions, not " + std::to_string(sa.dim));
    return v;
}

// F(x, t) = (1 - t)(f0(x) - a0) + t(f1(x) - a1) at `steps` times t = k / (steps - 1), in float,
// dense, t the last (slowest) axis: its isosurface at 0 sweeps from f0's at a0 to f1's at a1.
Volume morph_volume(const ScalarField& f0, const ScalarField& f1, double a0, double a1, int64_t steps, int threads) {
    GridShape shape = f0.shape;
    const int d = shape.dim;
    const int64_t n = shape.num_vertices();
    std::vector<float> g0(n), g1(n);  // the fields less their isovalues, read once
    // Each value is computed alone, so the result does not depend on the pieces.
    PiecePool pool(PiecePool::threads_for(threads, n, 65536));
    pool.run(n, [&](int64_t begin, int64_t end, bool) {
        std::array<int64_t, kMaxGridDim> index{};
        int64_t rest = begin;
        for (int a = 0; a < d; ++a) {
            index[a] = rest % shape.size[a];
            rest /= shape.size[a];
        }
        for (int64_t i = begin; i < end; ++i) {
            g0[i] = static_cast<float>(f0.value(index) - a0);
            g1[i] = static_cast<float>(f1.value(index) - a1);
            for (int a = 0; a < d && ++index[a] == shape.size[a]; ++a) index[a] = 0;
        }
    });
    shape.dim = d + 1;
    shape.size[d] = steps;
    shape.origin[d] = 0;
    shape.spacing[d] = 1.0 / double(steps - 1);
    shape.coordinates[d].clear();
    if (uint64_t(n) * uint64_t(steps) * sizeof(float) > kMaxVolumeBytes) throw std::invalid_argument("--steps " + std::to_string(steps) + ": the morph's volume would exceed 64 GiB");
    Volume v;
    v.shape = shape;
    v.type = ScalarType::f32;
    v.data = VolumeData::allocate(size_t(n) * size_t(steps) * sizeof(float), "the morph's " + std::to_string(f0.shape.dim + 1) + "D field");
    float* out = reinterpret_cast<float*>(v.data.writable());
    for (int64_t k = 0; k < steps; ++k) {
        const float t = static_cast<float>(double(k) / double(steps - 1));
        pool.run(n, [&](int64_t begin, int64_t end, bool) {
            for (int64_t i = begin; i < end; ++i) out[k * n + i] = (1 - t) * g0[i] + t * g1[i];
        });
    }
    int64_t stride = 1;
    for (int a = 0; a <= d; ++a) {
        v.stride[a] = stride;
        stride *= shape.size[a];
    }
    return v;
}

void print_stats(const MorphArgs& m, const Mesh& mesh, double seconds, double read_seconds, std::span<const TimeSlice> slices) {
    double slice_seconds = 0;
    for (const TimeSlice& s : slices) slice_seconds += s.seconds;
    std::printf("{\"dim\":%d,\"mesh_dim\":%d,\"mesh_vertices\":%zu,\"mesh_simplices\":%zu,\"steps\":%lld,\"seconds\":%.6f,\"read_seconds\":%.6f,\"slice_seconds\":%.6f,\"frames\":[",
                mesh.dim - 1, mesh.dim, mesh.num_vertices(), mesh.num_simplices(), static_cast<long long>(m.steps), seconds, read_seconds, slice_seconds);
    for (size_t k = 0; k < slices.size(); ++k) std::printf("%s{%s}", k ? "," : "", slice_json(slices[k]).c_str());
    std::printf("]}\n");
}

void run_morph(const MorphArgs& m) {
    const auto [a0, a1] = parse_isovalues(m.iso);
    if (m.steps < 2) throw std::invalid_argument("--steps " + std::to_string(m.steps) + ": give 2 or more");
    if (m.frames < 1) throw std::invalid_argument("--frames " + std::to_string(m.frames) + ": give 1 or more");
    const FramePattern pattern(m.out);  // a bad pattern stops the run before any work
    check_slice_output(pattern.file(0));
    check_frame_outputs(pattern, m.frames);

    const auto t_read = std::chrono::steady_clock::now();
    const Volume volume = [&] {  // the two fields are read into the blend and released
        const auto [fa, fb] = load_fields(m);
        Volume blend = morph_volume(fa.field(), fb.field(), a0, a1, m.steps, m.threads);
        if (!fa.data.intact() || !fb.data.intact()) throw std::runtime_error("an input file shrank while it was read; no output written");
        return blend;
    }();
    const double read_seconds = seconds_since(t_read);

    Progress progress("extract", m.quiet);
    Extractor extractor({.cpu = {.threads = m.threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }}});
    Mesh mesh;
    const auto t_extract = std::chrono::steady_clock::now();
    ScalarField field = volume.field();
    field.shape = slicing_grid(field.shape, frames_over(field.shape, m.frames));
    extractor.extract(field, {.isovalue = 0}, mesh);
    const double seconds = seconds_since(t_extract);

    const std::vector<TimeSlice> slices = write_frames(mesh, volume.shape, m.frames, pattern, {.validate = m.validate, .quiet = m.quiet, .threads = m.threads});
    if (m.stats) print_stats(m, mesh, seconds, read_seconds, slices);
    if (const std::string failed = first_failure(slices); !failed.empty()) throw std::runtime_error("validation failed: " + failed);
    if (!m.quiet && !m.stats)
        std::fprintf(stderr, "isohull: %zu simplices (%dD) in %.3f s, %lld frames -> %s\n", mesh.num_simplices(), mesh.dim, seconds,
                     static_cast<long long>(m.frames), frames_summary(pattern, m.out).c_str());
}

}  // namespace

void add_morph_command(CLI::App& app) {
    auto args = std::make_shared<MorphArgs>();
    CLI::App* cmd = app.add_subcommand("morph", "Morph one isosurface into another: slices of the isosurface of a blend of two fields over time");
    cmd->footer(
        "\nThe paper's §5.3: F(x, t) = (1 - t)(f0(x) - a0) + t(f1(x) - a1) sampled in float at --steps\n"
        "times t over [0, 1] (a last, time axis), its isosurface F = 0 extracted once, in d+1\n"
        "dimensions, and sliced at --frames times evenly spaced over [0, 1]: the surface changes its\n"
        "topology wherever the blend does, as the (d+1)-dimensional surface is a manifold. f0 and f1\n"
        "are the files A and B (of the same shape; A's vertex placement is kept) or --expr-a and\n"
        "--expr-b on --dims within --bounds. --iso A0,A1 (A alone for both). The frames go to the --out\n"
        "pattern (one %d or %0Nd), all or nothing, with a ParaView collection beside .vtu frames, as\n"
        "for extract --frames.\n"
        "Example (a sphere, a torus, two spheres: see README):\n"
        "  isohull morph --expr-a '(sqrt(x^2+y^2)-0.8)^2+z^2' --expr-b '0.85*(x^2+y^2+(abs(z)-0.7)^2)' \\\n"
        "    --dims 73,73,49 --bounds -1.8:1.8,-1.8:1.8,-1.2:1.2 --iso 0.73,0.053125 --frames 9 --out morph_%04d.vtu");
    cmd->add_option("A", args->a, "the first field (t = 0): a volume file");
    cmd->add_option("B", args->b, "the second field (t = 1), of A's shape");
    cmd->add_option("--expr-a", args->expr_a, "the first field as an expression (variables x, y, z, t, u, v)");
    cmd->add_option("--expr-b", args->expr_b, "the second field as an expression");
    cmd->add_option("--dims", args->dims, "for --expr-a/--expr-b: grid sizes, axis 0 first");
    cmd->add_option("--bounds", args->bounds, "for --expr-a/--expr-b: LO:HI per axis (default -1:1)");
    cmd->add_option("--iso", args->iso, "ALPHA0,ALPHA1: the isovalues of A and B (ALPHA alone for both)")->required();
    cmd->add_option("--steps", args->steps, "time samples of the blend over [0, 1]")->capture_default_str();
    cmd->add_option("--frames", args->frames, "slices written, evenly spaced over [0, 1]")->required();
    cmd->add_option("--out", args->out, "file pattern with one %d or %0Nd, e.g. morph_%04d.vtu; the format follows the extension")->required()->check(file_name_given());
    cmd->add_flag("--stats", args->stats, "print a JSON summary on stdout: the extracted mesh, and per frame its time, file, counts and checks");
    cmd->add_flag("--validate", args->validate, "check each frame (simplicial complex, manifold, orientation, boundary on the grid's); exit 1 if one fails");
    cmd->add_option("--threads", args->threads, "threads (the output does not depend on it)")->check(CLI::Range(1, 256))->capture_default_str();
    cmd->add_flag("--quiet", args->quiet, "no progress or summary line on stderr");
    cmd->callback([args] { run_morph(*args); });
}

}  // namespace isohull::cli
