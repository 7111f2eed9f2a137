#include "interval_command.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <isohull/extractor.hpp>
#include <isohull/interval/interval_volume.hpp>
#include <isohull/interval/solid_slice.hpp>
#include <isohull/io/mesh_writers.hpp>
#include <isohull/support/piece_pool.hpp>
#include <isohull/validate/mesh_checks.hpp>
#ifdef ISOHULL_HAVE_MPI
#include <isohull/mpi/extract_mpi.hpp>
#endif
#include "frames.hpp"
#include "input.hpp"
#include "parse.hpp"
#include "progress.hpp"
#include "ranks.hpp"
#include "step.hpp"
#include "timing.hpp"

namespace isohull::cli {

namespace {

struct IntervalArgs {
    InputArgs in;
    std::string range;   // A:B
    std::string levels;  // L1,L2,...
    std::string out;
    std::string at_t;    // --at-t T: the slice at time T (the last axis) instead of the volume
    bool stats = false;
    bool validate = false;
    bool quiet = false;
    bool pure_hull = false;
    bool hull_below = false;
    std::string backend = "auto";
    std::string device;
    std::string slabs = "balanced";  // in an MPI job: the ranks' slabs balanced by active cells, or even in layers
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

struct Summary {
    std::vector<double> levels;
    ExtractStats extract;
    double read_seconds = 0, seconds = 0, validate_seconds = 0, write_seconds = 0, volume = 0;
    std::vector<int64_t> band_simplices;
    std::vector<double> band_volume;
    std::string backend, device;
    std::optional<SolidMeshReport> report;
    // --at-t: the sliced (d+1)-dimensional interval volume and the time
    std::optional<double> t;
    size_t mesh_vertices = 0, mesh_simplices = 0;
    double slice_seconds = 0;
    // The mesh written (of all ranks), and an MPI job's ranks and their seconds.
    int dim = 0;
    size_t vertices = 0, simplices = 0;
    int ranks = 0;
    bool gathered = false;
    std::vector<std::array<double, 5>> rank_seconds;
    std::vector<int64_t> slabs;  // the ranks' first cell layers, and the end
};

// The volumes a band, for the summary line or --stats, of simplices whose corner ids
// `corner(id)` turns into positions. The simplices' volumes are worked out on `threads` threads
// a chunk at a time, and summed in order on one, so that the sums are the same whatever the
// thread count (the 128^3 gyroid band's 1.27 M tetrahedra: about 25 ms on 2 threads).
template <class Corner>
void measure(int d, std::span<const uint64_t> simplices, std::span<const int32_t> band, const Corner& corner, int threads, Summary& r) {
    const size_t c = static_cast<size_t>(d + 1), ns = band.size();
    constexpr size_t kChunk = size_t(1) << 20;  // 8 MiB of volumes
    r.volume = 0;
    r.band_simplices.assign(r.levels.size() - 1, 0);
    r.band_volume.assign(r.levels.size() - 1, 0);
    std::vector<double> volume(std::min(ns, kChunk));
    PiecePool pool(PiecePool::threads_for(threads, static_cast<int64_t>(ns), 65536));
    for (size_t first = 0; first < ns; first += kChunk) {
        const size_t n = std::min(kChunk, ns - first);
        pool.run(static_cast<int64_t>(n), [&](int64_t b, int64_t e, bool) {
            std::array<const float*, kMaxGridDim + 1> corners{};
            for (auto s = static_cast<size_t>(b); s < static_cast<size_t>(e); ++s) {
                for (size_t i = 0; i < c; ++i) corners[i] = corner(simplices[(first + s) * c + i]);
                volume[s] = simplex_volume(d, corners.data());
            }
        });
        for (size_t s = 0; s < n; ++s) {
            const auto k = static_cast<size_t>(band[first + s]);
            ++r.band_simplices[k];
            r.band_volume[k] += volume[s];
            r.volume += volume[s];
        }
    }
}

void measure(const SolidMesh& m, int threads, Summary& r) {
    measure(m.dim, m.simplices, m.band, [&](uint64_t v) { return m.positions.data() + v * m.dim; }, threads, r);
}

void print_stats(const IntervalArgs& a, const Summary& r) {
    std::printf("{\"dim\":%d,\"cells\":%lld,\"active_cells\":%lld,\"vertices\":%zu,\"simplices\":%zu,\"volume\":%.17g,\"levels\":[", r.dim,
                static_cast<long long>(r.extract.cells), static_cast<long long>(r.extract.active_cells), r.vertices, r.simplices, r.volume);
    for (size_t k = 0; k < r.levels.size(); ++k) std::printf("%s%.17g", k ? "," : "", r.levels[k]);
    std::printf("],\"bands\":[");
    for (size_t k = 0; k < r.band_simplices.size(); ++k)
        std::printf("%s{\"simplices\":%lld,\"volume\":%.17g}", k ? "," : "", static_cast<long long>(r.band_simplices[k]), r.band_volume[k]);
    std::printf("],\"threads\":%d,\"seconds\":%.6f,\"read_seconds\":%.6f,\"write_seconds\":%.6f,\"wall_seconds\":%.6f,\"backend\":\"%s\"", a.threads, r.seconds,
                r.read_seconds, r.write_seconds, seconds_since(g_process_start), r.backend.c_str());
    if (!r.device.empty()) std::printf(",\"device\":\"%s\"", json_escape(r.device).c_str());
    if (r.t)
        std::printf(",\"t\":%.17g,\"mesh_dim\":%d,\"mesh_vertices\":%zu,\"mesh_simplices\":%zu,\"slice_seconds\":%.6f", *r.t, r.dim + 1, r.mesh_vertices, r.mesh_simplices,
                    r.slice_seconds);
    if (r.ranks) {
        std::printf(",\"ranks\":%d,\"written_by\":\"%s\",\"rank_seconds\":%s,\"rank_layers\":[", r.ranks, r.gathered ? "rank 0" : "ranks",
                    rank_seconds_json(r.rank_seconds, r.gathered).c_str());
        for (size_t k = 0; k < r.slabs.size(); ++k) std::printf("%s%lld", k ? "," : "", static_cast<long long>(r.slabs[k]));
        std::printf("]");
    }
    if (const SolidMeshReport* v = r.report ? &*r.report : nullptr) {
        const MeshReport& l = v->lifted;
        std::printf(",\"validate_seconds\":%.6f,\"simplicial_complex\":%s,\"manifold\":%s,\"oriented\":%s,\"boundary_on_grid_boundary\":%s,"
                    "\"negative_volume\":%lld,\"zero_volume\":%lld,\"first_level_ridges\":%lld,\"last_level_ridges\":%lld,\"grid_boundary_ridges\":%lld",
                    r.validate_seconds, l.simplicial_complex ? "true" : "false", l.pseudo_manifold && l.vertex_links ? "true" : "false",
                    l.oriented ? "true" : "false", l.boundary_on_grid_boundary ? "true" : "false", static_cast<long long>(v->negative_volume),
                    static_cast<long long>(v->zero_volume), static_cast<long long>(v->first_layer_ridges), static_cast<long long>(v->last_layer_ridges),
                    static_cast<long long>(v->other_boundary_ridges));
    }
    std::printf("}\n");
}

// --stats or the summary line, and a failed validation's error.
void report(const IntervalArgs& a, const Summary& r) {
    if (a.stats) print_stats(a, r);
    if (r.report && !r.report->ok()) throw std::runtime_error("validation failed: " + r.report->problem);
    if (!a.quiet && r.simplices == 0)
        std::fprintf(stderr, "isohull: note: no cell meets the levels %.9g to %.9g: the interval volume is empty\n", r.levels.front(), r.levels.back());
    else if (!a.quiet && !a.stats)
        std::fprintf(stderr, "isohull: %zu vertices, %zu simplices (%dD, %zu bands), volume %.9g, in %.3f s%s%s\n", r.vertices, r.simplices, r.dim,
                     r.levels.size() - 1, r.volume, r.seconds, a.out.empty() ? "" : " -> ", a.out.c_str());
}

#ifdef ISOHULL_HAVE_MPI
// The volumes and counts each rank measured of its slab, summed on rank 0 (the same sums as
// one process's in another order: the last bits of the volumes may differ).
void sum_over_ranks(const mpi::Job& job, Summary& r) {
    const size_t bands = r.band_simplices.size();
    std::vector<double> volumes(bands);
    std::vector<int64_t> counts(bands);
    double volume = 0;
    MPI_Reduce(r.band_volume.data(), volumes.data(), static_cast<int>(bands), MPI_DOUBLE, MPI_SUM, 0, job.comm());
    MPI_Reduce(r.band_simplices.data(), counts.data(), static_cast<int>(bands), MPI_INT64_T, MPI_SUM, 0, job.comm());
    MPI_Reduce(&r.volume, &volume, 1, MPI_DOUBLE, MPI_SUM, 0, job.comm());
    r.band_volume = volumes, r.band_simplices = counts, r.volume = volume;
}

// Each rank extracts its slab of `grid` (r.slabs of f's last axis, or even ones where empty) on
// its backend. Where --validate or --at-t need the whole mesh, rank 0 gathers it into `mesh`
// and goes on as one process would (true on rank 0); else the ranks write --out together
// (MPI-IO), the same bytes, and rank 0 reports (false: every rank is done).
bool interval_on_ranks(mpi::Job& job, const IntervalArgs& a, const ExtractorOptions& options, const Volume& volume, const GridShape& grid, Summary& r,
                       SolidMesh& mesh, mpi::RankTimes times) {
    const auto started = std::chrono::steady_clock::now();
    const bool gather = a.validate || !a.at_t.empty();
    mpi::RankSolidMesh part;
    std::optional<Extractor> extractor;  // each rank's backend, made where its failure stops them all
    ExtractorOptions on_node = options;  // with no --device, the node's ranks take a GPU each
    on_node.vulkan.rank_on_node = job.rank_on_node();
    {
        const Step step("extracting the interval volume across " + std::to_string(job.size()) + " ranks");
        const HeldLayers held{volume.held_field(), volume.first_layer};
        const IntervalOptions o{.pure_hull = a.pure_hull, .hull_below = a.hull_below, .threads = a.threads};
        const mpi::IntervalSlabExtraction on_backend = [&](int64_t first_cell, int64_t end_cell, IntervalSlab& slab, ExtractStats& stats) {
            extractor.emplace(on_node);
            interval_slab(*extractor, grid, held, r.levels, o, first_cell, end_cell, slab, &stats);
            // The volumes, for the summary line or --stats, from the slab's ids (the next slab's
            // vertices after its own).
            if ((a.stats || !a.quiet) && !gather) {
                const SolidMesh& m = slab.mesh;
                const uint64_t owned = slab.owned();
                measure(m.dim, m.simplices, m.band, [&](uint64_t v) {
                    return v < owned ? m.positions.data() + v * m.dim : slab.next_positions.data() + (v - owned) * m.dim;
                }, a.threads, r);
            }
        };
        mpi::interval(job.comm(), grid, r.slabs, r.levels.size(), on_backend, part, &r.extract, &times);
    }
    r.slabs = part.slabs;
    r.seconds = seconds_since(started);
    r.backend = backend_name(extractor->backend());
    r.device = extractor->device_name();
    r.ranks = job.size();
    const auto t_write = std::chrono::steady_clock::now();
    auto keep_times = [&] {
        for (const mpi::RankTimes& t : mpi::gather_times(job.comm(), times)) r.rank_seconds.push_back({t.read, t.balance, t.extract, t.scan, t.write});
    };
    if (gather) {
        mpi::gather(job.comm(), part, mesh);
        r.gathered = true;
        times.write = seconds_since(t_write);
        keep_times();
        return job.rank() == 0;
    }
    if (!a.out.empty()) {
        const Step step("writing " + a.out + " from " + std::to_string(job.size()) + " ranks");
        std::exception_ptr failure;
        std::vector<MeshFile> files;
        try {
            // A mapped input that shrank during the run read as zeros past its new end.
            if (!volume.data.intact()) throw std::runtime_error(a.in.input + ": the file shrank while it was read; no output written");
            files = solid_mesh_files(a.out, part.mesh, part.part);
        } catch (...) {
            failure = std::current_exception();
        }
        mpi::agree(job.comm(), failure);
        mpi::write_files(job.comm(), files, a.threads);
    }
    r.write_seconds = times.write = seconds_since(t_write);
    keep_times();
    if (a.stats || !a.quiet) sum_over_ranks(job, r);
    r.dim = grid.dim, r.vertices = part.part.vertices, r.simplices = part.part.simplices;
    if (job.rank() == 0) report(a, r);
    return false;
}
#endif

// In one process (or rank 0, the whole mesh gathered): the slice at --at-t, the volumes,
// --validate and the output file.
void finish(const IntervalArgs& a, const Volume& volume, const GridShape& grid, std::optional<double> at_t, SolidMesh& mesh, Summary& r) {
    const int d = volume.shape.dim;
    const auto n = static_cast<int64_t>(r.levels.size());
    std::vector<uint8_t> missing = a.validate ? missing_vertices(volume.field()) : std::vector<uint8_t>{};
    GridShape lifted = interval_grid(grid, n);
    if (at_t) {
        const auto t_slice = std::chrono::steady_clock::now();
        const double index = index_time(volume.shape, *at_t);
        r.mesh_vertices = mesh.num_vertices();
        r.mesh_simplices = mesh.num_simplices();
        mesh = slice_solid_mesh(mesh, Hyperplane::axis(d, d - 1, grid.origin[d - 1] + index), {.lifted_grid = lifted});
        r.slice_seconds = seconds_since(t_slice);
        r.t = *at_t;
        missing = slice_missing(missing, volume.shape, index);
        lifted = interval_grid(sliced_grid(grid, d - 1), n);
    }
    if (a.stats || !a.quiet) measure(mesh, a.threads, r);  // the volumes, for the summary line or --stats
    if (a.validate) {
        const auto t_validate = std::chrono::steady_clock::now();
        r.report = validate_solid_mesh(mesh, lifted, missing, a.threads);
        r.validate_seconds = seconds_since(t_validate);
    }
    // A mapped input that shrank during the run read as zeros past its new end: nothing of
    // this run can be trusted, so nothing is written.
    if (!volume.data.intact()) throw std::runtime_error(a.in.input + ": the file shrank while it was read; no output written");
    const auto t_write = std::chrono::steady_clock::now();
    if (!a.out.empty()) write_solid_mesh(a.out, mesh, {.threads = a.threads});
    r.write_seconds = seconds_since(t_write);
}

void run_interval(const IntervalArgs& a) {
    check_one_input(a.in);
    Summary r;
    r.levels = parse_levels(a.range, a.levels);
    ExtractorOptions options = backend_options(a.backend, a.device);
    if (!a.out.empty()) check_solid_mesh_output(a.out, 2);  // the format, before any work; its dimension below

    const auto t_read = std::chrono::steady_clock::now();
#ifdef ISOHULL_HAVE_MPI
    mpi::Job* job = job_of_ranks();
    // Each rank its even slab's layers; rank 0 all of them where --validate reads them.
    Volume volume = job ? load_even_parts(a.in, a.threads, a.quiet, *job, a.validate) : load_volume(a.in, a.threads, a.quiet);
#else
    Volume volume = load_volume(a.in, a.threads, a.quiet);
#endif
    r.read_seconds = seconds_since(t_read);
    const int d = volume.shape.dim;
    std::optional<double> at_t;
    if (!a.at_t.empty()) {
        at_t = time_on_axis(volume.shape, a.at_t, "--at-t");
    }
#ifdef ISOHULL_HAVE_MPI
    mpi::RankTimes rank_times{.read = r.read_seconds};
    // A slicing grid's layers are not the volume's: its slabs stay even.
    if (job && a.slabs == "balanced" && !at_t)
        r.slabs = balance_rank_slabs(*job, a.in, a.threads, a.quiet, a.validate, r.levels.front(), r.levels.back(), volume, rank_times);
#endif
    if (!a.out.empty()) check_solid_mesh_output(a.out, at_t ? d - 1 : d);

    Progress progress("extract", a.quiet);
    options.cpu = {.threads = a.threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }};
    // --at-t: in index time, as extract --at-t (float positions finest near the time), sliced at
    // the time's index by slice_solid_mesh; at a stored step that step's own interval volume.
    GridShape grid = volume.shape;
    if (at_t) grid = slicing_grid(volume.shape, std::vector<double>{*at_t});
    SolidMesh mesh;
#ifdef ISOHULL_HAVE_MPI
    if (job) {
        if (!interval_on_ranks(*job, a, options, volume, grid, r, mesh, rank_times)) return;
    } else
#endif
    {
        Extractor extractor(options);
        ScalarField field = volume.field();
        field.shape = grid;
        const auto t_extract = std::chrono::steady_clock::now();
        mesh = interval_volume(extractor, field, r.levels, {.pure_hull = a.pure_hull, .hull_below = a.hull_below, .threads = a.threads}, &r.extract);
        r.seconds = seconds_since(t_extract);
        r.backend = backend_name(extractor.backend());
        r.device = extractor.device_name();
    }
    finish(a, volume, grid, at_t, mesh, r);
    r.dim = mesh.dim, r.vertices = mesh.num_vertices(), r.simplices = mesh.num_simplices();
    report(a, r);
}

}  // namespace

std::vector<double> parse_levels(const std::string& range, const std::string& list) {
    if (range.empty() == list.empty()) throw std::invalid_argument("give --range A:B or --levels L1,L2,... (one of them)");
    std::vector<double> levels;
    if (!range.empty()) {
        const std::vector<std::string> ends = split(range, ':');
        if (ends.size() != 2) throw std::invalid_argument("--range '" + range + "' is not A:B");
        levels = {parse_number(ends[0], "--range end"), parse_number(ends[1], "--range end")};
        if (!(levels[0] < levels[1])) throw std::invalid_argument("--range " + range + ": A must be below B");
        return levels;
    }
    for (const std::string& l : split(list, ',')) levels.push_back(parse_number(l, "--levels value"));
    try {
        check_levels(levels);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--levels ") + list + ": " + e.what());
    }
    return levels;
}

void add_interval_command(CLI::App& app) {
    auto args = std::make_shared<IntervalArgs>();
    CLI::App* cmd = app.add_subcommand("interval", "Interval volume of a d-dimensional volume (d = 1 to 5) between levels: a d-simplicial mesh, banded");
    cmd->footer(
        "\nThe paper's §5.2: the region A <= f <= B (--range A:B), or the bands between --levels\n"
        "L1 < L2 < ... < Ln as one conforming mesh, as the isosurface of F(x, k) = f(x) - L_k over a\n"
        "last axis k, extracted in d+1 dimensions on --backend (the same bytes on every backend) and\n"
        "projected to R^d: triangles in 2D, tetrahedra in 3D, 4-simplices in 4D, each with its band\n"
        "(0 for the first). Its boundary on the first and last levels is f's isosurface there, vertex\n"
        "for vertex (the --pure-hull one). Input as for extract (files, --expr, --time-series).\n"
        "Output by extension: .vtu (cell data 'band'), .npy (NAME.vertices.npy, NAME.simplices.npy with\n"
        "d+1 columns, NAME.band.npy int32), .off (2D only). --hull-below builds the lifted hull around\n"
        "the values below each level, as the paper's counts were made. --stats prints vertices,\n"
        "simplices, the total volume and each band's simplices and volume; --validate checks the mesh\n"
        "(the lifted surface's manifold checks, positive volumes) and exits 1 if it fails.\n"
        "--at-t T writes the slice at time T (the last axis) instead: the (d-1)-dimensional interval\n"
        "volume at T, between stored steps too; at a stored step exactly that step's own.\n"
        "Under mpirun each rank extracts an even slab of the last axis and the ranks write the file\n"
        "together, the same bytes (--stats adds ranks and rank_seconds).\n"
        "Examples:\n"
        "  isohull interval --expr '(x-.5)^2+(y-.5)^2+(z-.5)^2' --dims 14,14,14 --bounds 0:1,0:1,0:1 --range .35:.37 --hull-below --stats\n"
        "  isohull interval ct_head.nhdr --levels 500,900,1200 --out bands.vtu --validate\n"
        "  isohull interval --expr 'x^2+y^2' --dims 64,64 --range 0.2:0.5 --out ring.off\n"
        "  isohull interval ocean_atlas_subset.nc --var TEMP --range 10:12 --at-t 4000 --out t4000.vtu --validate");
    add_input_options(*cmd, args->in);
    cmd->add_option("--range", args->range, "A:B, A < B: the interval volume A <= f <= B (one band)");
    cmd->add_option("--levels", args->levels, "L1,L2,...,Ln, strictly increasing: n-1 bands in one mesh");
    cmd->add_option("--out", args->out, "output mesh: .vtu, .npy or (2D) .off");
    cmd->add_option("--at-t", args->at_t, "T: write the interval volume's slice at time T (the last axis): one dimension less");
    cmd->add_flag("--stats", args->stats, "print a JSON summary on stdout: counts, volume, bands, seconds");
    cmd->add_flag("--validate", args->validate, "check the mesh (simplicial complex, manifold, orientation, positive volumes, boundary); exit 1 if it fails");
    cmd->add_option("--threads", args->threads, "threads (the output does not depend on it)")->check(CLI::Range(1, 256))->capture_default_str();
    cmd->add_flag("--pure-hull", args->pure_hull, "tables without the opposite-corner exception (the same mesh: no lifted cube has it)");
    cmd->add_flag("--hull-below", args->hull_below, "the lifted hull around the values below each level (the paper's side)");
    cmd->add_flag("--quiet", args->quiet, "no progress or summary line on stderr");
    cmd->add_option("--backend", args->backend, "cpu, vulkan or auto")->capture_default_str();
    cmd->add_option("--device", args->device, "Vulkan device: index or a part of its name");
    cmd->add_option("--slabs", args->slabs,
                    "under mpirun: each rank's slab of the last axis, balanced (by a first pass counting each layer's cells between the levels) or "
                    "even (in layers); the output is the same")
        ->check(CLI::IsMember({"balanced", "even"}))
        ->capture_default_str();
    cmd->callback([args] { run_interval(*args); });
}

}  // namespace isohull::cli
