#include "extract_command.hpp"

#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <future>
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
#ifdef ISOHULL_HAVE_MPI
#include <isohull/mpi/extract_mpi.hpp>
#endif
#include <isohull/slice/mesh_file.hpp>
#include <isohull/slice/slice.hpp>
#include <isohull/validate/intersections.hpp>
#include <isohull/validate/mesh_checks.hpp>
#include "frames.hpp"
#include "ranks.hpp"
#include "input.hpp"
#include "parse.hpp"
#include "progress.hpp"
#include "step.hpp"
#include "timing.hpp"

namespace isohull::cli {

namespace {

struct ExtractArgs {
    InputArgs in;
    std::string iso;
    std::string out;
    std::string at_t;    // --at-t: write the time slice at T
    std::optional<int64_t> frames;  // --frames: write that many time slices to the --out pattern
    bool stats = false;
    bool validate = false;
    bool check_intersections = false;
    bool quiet = false;
    bool pure_hull = false;
    bool direct = false;  // --direct: the paper's basic algorithm (CpuOptions::direct)
    bool normals = false;
    std::string backend = "auto";
    std::string device;
    std::string slabs = "balanced";  // in an MPI job: the ranks' slabs balanced by active cells, or even in layers
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

// Whether path ends in `ext` (lower case, with its dot), in any case.
bool has_extension(const std::string& path, const std::string& ext) {
    const size_t dot = path.rfind('.');
    std::string e = dot == std::string::npos ? "" : path.substr(dot);
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e == ext;
}

bool is_sliceable(const std::string& path) { return has_extension(path, ".ihmesh"); }

// What --stats prints besides the mesh's counts.
struct RunSummary {
    double iso = 0, read_seconds = 0, seconds = 0, validate_seconds = 0, intersection_seconds = 0, write_seconds = 0;
    std::string backend, device;
    std::optional<VulkanPassTimes> gpu;
    ExtractStats extract;
    std::optional<DirectStats> direct;  // --direct
    int dim = 0;
    size_t vertices = 0, simplices = 0;
    std::optional<MeshReport> report;
    std::optional<IntersectionReport> intersections;  // --check-intersections, of the extracted mesh
    std::vector<TimeSlice> slices;  // --at-t, --frames: what was written instead of the mesh
    int ranks = 0;                  // an MPI job's, when the grid was split over them
    // Each rank's seconds; the write is its part of the gather to rank 0 instead where a step
    // needed the whole mesh (gathered).
    std::vector<std::array<double, 5>> rank_seconds;  // read, balance, extract, scan, write
    std::vector<int64_t> slabs;                        // the ranks' first cell layers, and the end
    bool gathered = false;
    bool follower = false;          // a rank other than 0: rank 0 reports
    // --iso with several values, or several INPUT files: this mesh's place in the batch, the
    // file it went to and (several INPUT files) the one it came from.
    int batch_index = -1, batch_size = 0;
    std::string file, input;
};


// The volume; in an MPI job, each rank's part (load_rank_part, for the even slabs). A rank that
// cannot read stops them all.
Volume load_for_ranks(const ExtractArgs& a) {
#ifdef ISOHULL_HAVE_MPI
    if (mpi::Job* job = job_of_ranks()) return load_even_parts(a.in, a.threads, a.quiet, *job, a.validate || a.normals);
#endif
    return load_volume(a.in, a.threads, a.quiet);
}

void print_stats(const ExtractArgs& a, const RunSummary& r) {
    const bool sliced = !r.slices.empty();
    std::printf("{\"dim\":%d,\"cells\":%lld,\"active_cells\":%lld", sliced ? r.dim - 1 : r.dim, static_cast<long long>(r.extract.cells),
                static_cast<long long>(r.extract.active_cells));
    // A slice's counts are the output's; the extracted mesh's are beside them.
    if (!sliced) std::printf(",\"vertices\":%zu,\"simplices\":%zu", r.vertices, r.simplices);
    else std::printf(",\"mesh_dim\":%d,\"mesh_vertices\":%zu,\"mesh_simplices\":%zu", r.dim, r.vertices, r.simplices);
    std::printf(",\"isovalue\":%.17g,\"threads\":%d,\"seconds\":%.6f,\"read_seconds\":%.6f,\"write_seconds\":%.6f,\"wall_seconds\":%.6f", r.iso,
                a.threads, r.seconds, r.read_seconds, r.write_seconds, seconds_since(g_process_start));
    if (!a.at_t.empty() && sliced) std::printf(",%s", slice_json(r.slices[0]).c_str());
    if (a.frames && sliced) {
        double slice_seconds = 0;
        for (const TimeSlice& s : r.slices) slice_seconds += s.seconds;
        std::printf(",\"slice_seconds\":%.6f,\"frames\":[", slice_seconds);
        for (size_t k = 0; k < r.slices.size(); ++k) std::printf("%s{%s}", k ? "," : "", slice_json(r.slices[k]).c_str());
        std::printf("]");
    }
    const MeshReport* report = r.report ? &*r.report : nullptr;
    std::printf(",\"backend\":\"%s\"", r.backend.c_str());
    if (!r.device.empty()) std::printf(",\"device\":\"%s\"", json_escape(r.device).c_str());
    if (r.ranks) {
        std::printf(",\"ranks\":%d,\"written_by\":\"%s\",\"rank_seconds\":%s", r.ranks, r.gathered ? "rank 0" : "ranks",
                    rank_seconds_json(r.rank_seconds, r.gathered).c_str());
        std::printf(",\"rank_layers\":[");
        for (size_t k = 0; k < r.slabs.size(); ++k) std::printf("%s%lld", k ? "," : "", static_cast<long long>(r.slabs[k]));
        std::printf("]");
    }
    if (r.gpu)
        std::printf(",\"slabs\":%d,\"uploads_ahead\":%d,\"submissions\":%d,\"gpu_ms\":{\"upload\":%.3f,\"classify\":%.3f,\"scan\":%.3f,\"compact\":%.3f,\"generate\":%.3f}",
                    r.gpu->slabs, r.gpu->uploads_ahead, r.gpu->submissions, r.gpu->upload, r.gpu->classify, r.gpu->scan, r.gpu->compact, r.gpu->generate);
    if (report)
        std::printf(",\"validate_seconds\":%.6f,\"simplicial_complex\":%s,\"manifold\":%s,\"oriented\":%s,\"boundary_on_grid_boundary\":%s,"
                    "\"boundary_ridges\":%lld,\"euler_characteristic\":%lld",
                    r.validate_seconds, report->simplicial_complex ? "true" : "false", report->pseudo_manifold && report->vertex_links ? "true" : "false",
                    report->oriented ? "true" : "false", report->boundary_on_grid_boundary ? "true" : "false",
                    static_cast<long long>(report->boundary_ridges), static_cast<long long>(report->euler_characteristic));
    if (const auto& x = r.direct)
        std::printf(",\"direct_cells\":%lld,\"direct_differing_cells\":%lld,\"direct_count_differs\":%lld,\"direct_table_cells\":%lld",
                    static_cast<long long>(x->cells), static_cast<long long>(x->differing_cells), static_cast<long long>(x->count_differs),
                    static_cast<long long>(x->table_cells));
    if (const auto& x = r.intersections)
        std::printf(",\"intersection_seconds\":%.6f,\"intersecting_pairs\":%lld,\"degenerate_simplices\":%lld", r.intersection_seconds,
                    static_cast<long long>(x->intersecting_pairs), static_cast<long long>(x->degenerate_simplices));
    if (r.batch_index >= 0)
        std::printf(",\"batch_index\":%d,\"batch_size\":%d,\"file\":\"%s\"", r.batch_index, r.batch_size, json_escape(r.file).c_str());
    if (!r.input.empty()) std::printf(",\"input\":\"%s\"", json_escape(r.input).c_str());
    std::printf("}\n");
}

double at_time(const ExtractArgs& a) { return parse_number(a.at_t, "--at-t"); }

// The time axis is the last: refuse a volume without one, or a time outside it, before the
// extraction rather than after.
void check_time_axis(const ExtractArgs& a, const GridShape& grid) {
    const int d = grid.dim;
    if (d < 2) throw std::invalid_argument(std::string(a.frames ? "--frames" : "--at-t") + ": a " + std::to_string(d) + "D volume has no time axis (the last axis, of 2D or more)");
    if (!a.at_t.empty()) time_on_axis(grid, a.at_t, "--at-t");
}

// --at-t, --frames: the mesh's time slices written in its place.
void write_slices(const ExtractArgs& a, const ExtractorOptions& backend, const Volume& volume, const Mesh& mesh, RunSummary& r) {
    const GridShape& grid = volume.shape;
    const std::vector<uint8_t> missing = a.validate ? missing_vertices(volume.field()) : std::vector<uint8_t>{};
    const TimeSliceOptions options{.validate = a.validate, .quiet = a.quiet, .threads = a.threads, .backend = backend, .missing = missing};
    if (a.frames) {
        r.slices = write_frames(mesh, grid, *a.frames, FramePattern(a.out), options);
    } else {
        const double t = at_time(a);
        r.slices = write_time_slices(mesh, grid, std::span(&t, 1), std::span(&a.out, 1), options);
    }
    r.write_seconds = 0;  // the writes alone; slice_seconds has the slicing
    for (const TimeSlice& s : r.slices) r.write_seconds += s.write_seconds;
}

#ifdef ISOHULL_HAVE_MPI
// Whether a step needs the whole mesh in one process (rank 0) rather than the ranks' parts.
bool needs_whole_mesh(const ExtractArgs& a) {
    return a.validate || a.normals || a.check_intersections || !a.at_t.empty() || a.frames || is_sliceable(a.out);
}

void keep_rank_times(mpi::Job& job, const mpi::RankTimes& mine, RunSummary& r) {
    for (const mpi::RankTimes& t : mpi::gather_times(job.comm(), mine)) r.rank_seconds.push_back({t.read, t.balance, t.extract, t.scan, t.write});
}

// Every rank extracts its slab of `grid`. Where a step needs the whole mesh, rank 0 gathers it
// into `mesh` and goes on as one process would (the others are r.follower); else the ranks
// write --out together (MPI-IO), the same bytes, and every rank is done.
void extract_on_ranks(mpi::Job& job, const ExtractArgs& a, const ExtractorOptions& options, const Volume& volume, const GridShape& grid, Mesh& mesh,
                      RunSummary& r, mpi::RankTimes times) {
    const auto started = std::chrono::steady_clock::now();
    mpi::RankMesh part;
    std::optional<Extractor> extractor;  // each rank's backend, made where its failure stops them all
    ExtractorOptions on_node = options;  // with no --device, the node's ranks take a GPU each
    on_node.vulkan.rank_on_node = job.rank_on_node();
    {
        const Step step("extracting the isosurface across " + std::to_string(job.size()) + " ranks");
        const HeldLayers held{volume.held_field(), volume.first_layer};
        const ExtractOptions extract{.isovalue = r.iso, .pure_hull = a.pure_hull};
        const mpi::SlabExtraction on_backend = [&](int64_t first_cell, int64_t end_cell, SlabMesh& slab, ExtractStats& stats) {
            extractor.emplace(on_node);
            extractor->extract_slab(grid, held, extract, first_cell, end_cell, slab, &stats);
        };
        mpi::extract(job.comm(), grid, r.slabs, on_backend, part, &r.extract, &times);
    }
    r.slabs = part.slabs;
    r.seconds = seconds_since(started);
    r.backend = backend_name(extractor->backend());
    r.device = extractor->device_name();
    r.ranks = job.size();
    r.dim = part.mesh.dim;
    r.vertices = part.part.vertices, r.simplices = part.part.simplices;
    r.follower = job.rank() != 0;
    const auto t_write = std::chrono::steady_clock::now();
    if (needs_whole_mesh(a)) {
        mpi::gather(job.comm(), part, mesh);
        r.gathered = true;
        times.write = seconds_since(t_write);
        keep_rank_times(job, times, r);
        return;
    }
    if (!a.out.empty()) {
        const Step step("writing " + a.out + " from " + std::to_string(job.size()) + " ranks");
        std::exception_ptr failure;
        std::vector<MeshFile> files;
        const bool pieces = has_extension(a.out, ".pvtu");
        try {
            // A mapped input that shrank during the run read as zeros past its new end.
            if (!volume.data.intact()) throw std::runtime_error(a.in.input + ": the file shrank while it was read; no output written");
            if (!pieces) files = mesh_files(a.out, part.mesh, part.part);
        } catch (...) {
            failure = std::current_exception();
        }
        mpi::agree(job.comm(), failure);
        if (pieces) mpi::write_pieces(job.comm(), a.out, part, a.threads);  // a piece a rank
        else mpi::write_files(job.comm(), files, a.threads);               // one file, MPI-IO
    }
    r.write_seconds = times.write = seconds_since(t_write);
    keep_rank_times(job, times, r);
}
#endif

// The isosurface of `volume` on `grid` (its own, or the slicing grid), by the Extractor.
void extract_mesh(const ExtractArgs& a, const ExtractorOptions& options, const Volume& volume, const GridShape& grid, Mesh& mesh, RunSummary& r) {
    ScalarField field = volume.field();
    field.shape = grid;
    Extractor extractor(options);
    const auto t_extract = std::chrono::steady_clock::now();  // the extraction alone, as interval's: not the backend's start
    {
        const Step step("extracting the isosurface");
        extractor.extract(field, {.isovalue = r.iso, .pure_hull = a.pure_hull}, mesh, &r.extract);
    }
    r.seconds = seconds_since(t_extract);
    r.backend = backend_name(extractor.backend());
    r.device = extractor.device_name();
    r.gpu = extractor.last_pass_times();
}

// --validate (of the mesh; a slice is validated instead, as it is written) and
// --check-intersections.
void check_mesh(const ExtractArgs& a, const Volume& volume, const Mesh& mesh, bool slicing, RunSummary& r) {
    if (a.validate && !slicing) {
        const auto t_validate = std::chrono::steady_clock::now();
        r.report = validate_mesh(mesh, volume.shape, missing_vertices(volume.field()), a.threads);
        r.validate_seconds = seconds_since(t_validate);
    }
    if (a.check_intersections) {
        const auto t_check = std::chrono::steady_clock::now();
        r.intersections = find_self_intersections(mesh, 1);
        r.intersection_seconds = seconds_since(t_check);
    }
}

// Reads, extracts, checks and writes; the volume and the mesh are released on return, so
// that wall_seconds includes their release.
void extract_and_write(const ExtractArgs& a, const ExtractorOptions& backend, RunSummary& r) {
    const auto t_read = std::chrono::steady_clock::now();
    Volume volume = load_for_ranks(a);
    r.read_seconds = seconds_since(t_read);
    const bool slicing = !a.at_t.empty() || a.frames;
    if (slicing) check_time_axis(a, volume.shape);
#ifdef ISOHULL_HAVE_MPI
    mpi::RankTimes rank_times{.read = r.read_seconds};
    // A slicing grid's layers are not the volume's: its slabs stay even.
    if (mpi::Job* job = job_of_ranks(); job && a.slabs == "balanced" && !slicing)
        r.slabs = balance_rank_slabs(*job, a.in, a.threads, a.quiet, a.validate || a.normals, r.iso, r.iso, volume, rank_times);
#endif

    Progress progress("extract", a.quiet);
    ExtractorOptions options = backend;
    options.cpu = {.threads = a.threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }};
    DirectStats direct;
    if (a.direct) {
        options.backend = Backend::cpu;  // run_extract refused --backend vulkan
        options.cpu.direct = true;
        options.cpu.direct_stats = &direct;
    }
    Mesh mesh;
    const GridShape grid = slicing ? slicing_grid(volume.shape, a.frames ? frames_over(volume.shape, *a.frames) : std::vector<double>{at_time(a)}) : volume.shape;
#ifdef ISOHULL_HAVE_MPI
    if (mpi::Job* job = job_of_ranks()) {
        extract_on_ranks(*job, a, options, volume, grid, mesh, r, rank_times);
        if (r.follower || !r.gathered) return;  // the ranks wrote --out
    } else
#endif
        extract_mesh(a, options, volume, grid, mesh, r);
    if (a.direct) r.direct = direct;
    r.dim = mesh.dim;
    r.vertices = mesh.num_vertices();
    r.simplices = mesh.num_simplices();
    check_mesh(a, volume, mesh, slicing, r);

    const auto t_write = std::chrono::steady_clock::now();
    const Step step(slicing ? "slicing and writing " + a.out : "writing " + a.out);
    if (a.normals && mesh.dim != 3) throw std::invalid_argument("--normals needs a 3D volume");
    const std::vector<float> normals = a.normals ? vertex_normals(volume.field(), mesh, r.iso, a.threads) : std::vector<float>{};
    // A mapped input that shrank during the run read as zeros past its new end: nothing of
    // this run can be trusted, so nothing is written.
    if (!volume.data.intact()) throw std::runtime_error(a.in.input + ": the file shrank while it was read; no output written");
    if (slicing) {
        write_slices(a, backend, volume, mesh, r);  // write_seconds: its writes alone
        return;
    }
    if (is_sliceable(a.out)) {
        // The sliceable format keeps the grid and the time layers beside the mesh (isohull slice).
        if (a.normals) throw std::runtime_error(a.out + ": normals are written to .ply and .obj only");
        write_sliceable_mesh(a.out, mesh, volume.shape);
    } else if (!a.out.empty()) {
        write_mesh(a.out, mesh, normals, {.threads = a.threads});
    }
    r.write_seconds = seconds_since(t_write);
}

// --at-t and --frames: the options they need and those they exclude, checked before any work.
void check_slicing(const ExtractArgs& a) {
    if (a.at_t.empty() && !a.frames) return;
    const std::string opt = a.frames ? "--frames" : "--at-t";
    if (!a.at_t.empty() && a.frames) throw std::invalid_argument("give --at-t or --frames, not both");
    if (a.frames && *a.frames < 1) throw std::invalid_argument("--frames " + std::to_string(*a.frames) + ": give 1 or more");
    if (a.out.empty()) throw std::invalid_argument(opt + " needs --out");
    if (a.normals) throw std::invalid_argument("--normals is for the extracted mesh, not " + opt + "'s slices");
    if (!a.at_t.empty()) at_time(a);
    if (a.frames) {
        const FramePattern pattern(a.out);
        check_slice_output(pattern.file(0));
        check_frame_outputs(pattern, *a.frames);
    } else {
        check_slice_output(a.out);
    }
}

// --check-intersections: the counts on stderr, and a failure (exit 1) naming the first pair.
void report_intersections(const IntersectionReport& x, bool quiet) {
    if (!quiet)
        std::fprintf(stderr, "isohull: %lld self-intersecting pairs of simplices, %lld degenerate simplices (%lld pairs tested)\n",
                     static_cast<long long>(x.intersecting_pairs), static_cast<long long>(x.degenerate_simplices),
                     static_cast<long long>(x.candidate_pairs));
    if (!x.pairs.empty())
        throw std::runtime_error("self-intersections: " + std::to_string(x.intersecting_pairs) + " pairs of simplices meet beyond their shared face (first: " +
                                 std::to_string(x.pairs[0].first) + " and " + std::to_string(x.pairs[0].second) + ")");
    if (!x.degenerate.empty())
        throw std::runtime_error("self-intersections: " + std::to_string(x.degenerate_simplices) + " degenerate simplices (first: " +
                                 std::to_string(x.degenerate[0]) + ")");
}

// One mesh of a batch (of isovalues or of INPUT files) to `path`, the temporary name of the
// pattern's `file` (write_numbered_files): in the sliceable format with its grid, else with
// --normals if asked for; its write time and file kept in r.
void write_numbered_mesh(const ExtractArgs& a, const std::string& path, const std::string& file, const Mesh& mesh, const Volume& volume, RunSummary& r) {
    const auto t_write = std::chrono::steady_clock::now();
    if (is_sliceable(path)) {
        write_sliceable_mesh(path, mesh, volume.shape);
    } else {
        const std::vector<float> normals = a.normals ? vertex_normals(volume.field(), mesh, r.iso, a.threads) : std::vector<float>{};
        write_mesh(path, mesh, normals, {.threads = a.threads});
    }
    r.write_seconds = seconds_since(t_write);
    r.file = file;
}

// --iso with several values: the meshes of one read of the volume (Extractor::extract_batch; on
// Vulkan one upload), each checked and written to the k-th file of the --out pattern, all or
// nothing (write_numbered_files). Every mesh is held until they are written.
std::vector<RunSummary> extract_batch_and_write(const ExtractArgs& a, const ExtractorOptions& backend, const std::vector<double>& isovalues) {
    const auto t_read = std::chrono::steady_clock::now();
    Volume volume = load_volume(a.in, a.threads, a.quiet);
    const double read_seconds = seconds_since(t_read);
    Progress progress("extract", a.quiet);
    ExtractorOptions options = backend;
    options.cpu = {.threads = a.threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }};
    Extractor extractor(options);
    const auto t_extract = std::chrono::steady_clock::now();
    std::vector<Mesh> meshes;
    std::vector<ExtractStats> stats;
    {
        const Step step("extracting " + std::to_string(isovalues.size()) + " isosurfaces");
        extractor.extract_batch(volume.field(), isovalues, {.pure_hull = a.pure_hull}, meshes, &stats);
    }
    const double seconds = seconds_since(t_extract);
    const int n = static_cast<int>(isovalues.size());
    std::vector<RunSummary> runs(isovalues.size());
    for (int k = 0; k < n; ++k) {
        RunSummary& r = runs[k];
        r.iso = isovalues[k], r.read_seconds = read_seconds, r.seconds = seconds;
        r.backend = backend_name(extractor.backend()), r.device = extractor.device_name(), r.gpu = extractor.last_pass_times();
        r.extract = stats[k];
        r.dim = meshes[k].dim, r.vertices = meshes[k].num_vertices(), r.simplices = meshes[k].num_simplices();
        r.batch_index = k, r.batch_size = n;
        check_mesh(a, volume, meshes[k], false, r);
    }
    if (a.normals && volume.shape.dim != 3) throw std::invalid_argument("--normals needs a 3D volume");
    if (!volume.data.intact()) throw std::runtime_error(a.in.input + ": the file shrank while it was read; no output written");
    if (a.out.empty()) return runs;
    const FramePattern pattern(a.out);
    const Step step("writing " + std::to_string(n) + " meshes to " + a.out);
    write_numbered_files(pattern, n, [&](int64_t k, const std::string& path) {
        write_numbered_mesh(a, path, pattern.file(k), meshes[k], volume, runs[k]);
    });
    return runs;
}

// The --out pattern of a run writing n meshes, if given: `without` is the error for a name with
// no %d, after "--out NAME: ".
void check_mesh_pattern(const ExtractArgs& a, int64_t n, const std::string& without) {
    if (a.out.empty()) return;
    if (a.out.find('%') == std::string::npos) throw std::invalid_argument("--out " + a.out + ": " + without);
    const FramePattern pattern(a.out);
    if (a.normals && is_sliceable(a.out)) throw std::invalid_argument("--out " + a.out + ": normals are written to .ply and .obj only");
    check_numbered_outputs(pattern, n, false, "a mesh");
}

// --iso with several values, before any work: the options that take one isovalue, and an --out
// pattern whose files can be written.
void check_batch(const ExtractArgs& a, size_t n) {
    const std::string what = "--iso with " + std::to_string(n) + " values (a mesh each)";
    if (!a.at_t.empty() || a.frames) throw std::invalid_argument(what + ": --at-t and --frames take one isovalue");
    if (a.direct) throw std::invalid_argument(what + ": --direct takes one isovalue");
#ifdef ISOHULL_HAVE_MPI
    if (job_of_ranks()) throw std::invalid_argument(what + " runs in one process, not across the ranks of an MPI job");
#endif
    check_mesh_pattern(a, static_cast<int64_t>(n), what + " needs a pattern with one %d (or %0Nd), the isovalue's place in the list, such as iso_%d.ply");
}

// Several INPUT files: a mesh each, checked and written to the k-th file of the --out pattern,
// all or nothing (write_numbered_files). A pipeline: input k + 2 is read on a thread of its own
// and input k + 1 goes to the backend ahead (Extractor::prefetch; on Vulkan its upload) while
// input k is extracted, so that at most three volumes and one mesh are held at a time.
std::vector<RunSummary> extract_inputs_and_write(const ExtractArgs& a, const ExtractorOptions& backend, double iso) {
    const auto n = static_cast<int64_t>(a.in.inputs.size());
    struct Loaded {
        Volume volume;
        double read_seconds = 0;
    };
    const auto read = [&a](int64_t k) {
        InputArgs in = a.in;
        in.input = a.in.inputs[static_cast<size_t>(k)];
        const auto started = std::chrono::steady_clock::now();
        try {
            Loaded l{load_volume(in, a.threads, true)};
            l.read_seconds = seconds_since(started);
            return l;
        } catch (const std::bad_alloc&) {  // this thread's step is not main's to name
            throw std::runtime_error(in.input + ": out of memory while reading it");
        }
    };
    const auto read_ahead = [&](int64_t k) { return std::async(std::launch::async, read, k); };
    Progress progress("extract", a.quiet);
    ExtractorOptions options = backend;
    options.cpu = {.threads = a.threads, .progress = [&](int64_t done, int64_t total) { progress(done, total); }};
    // Declared before the extractor, so that the volumes outlive a prefetch it may still be
    // making from them when an error ends the run.
    std::future<Loaded> reading = read_ahead(0);
    std::optional<Loaded> held, next;  // the volume extracted; the next one, read and prefetched
    Extractor extractor(options);
    std::vector<RunSummary> runs(static_cast<size_t>(n));
    const auto extract_one = [&](int64_t k, const std::string& path) {
        held.reset();
        held.emplace(next ? std::move(*next) : reading.get());
        next.reset();
        const Loaded& current = *held;
        if (k == 0 && n > 1) reading = read_ahead(1);
        if (k + 1 < n) {
            next.emplace(reading.get());
            extractor.prefetch(next->volume.field());
            if (k + 2 < n) reading = read_ahead(k + 2);
        }
        const std::string& input = a.in.inputs[static_cast<size_t>(k)];
        RunSummary& r = runs[static_cast<size_t>(k)];
        r.iso = iso, r.read_seconds = current.read_seconds, r.batch_index = static_cast<int>(k), r.batch_size = static_cast<int>(n), r.input = input;
        const Volume& volume = current.volume;
        if (a.normals && volume.shape.dim != 3) throw std::invalid_argument(input + ": --normals needs a 3D volume");
        Mesh mesh;
        const auto t_extract = std::chrono::steady_clock::now();
        {
            const Step step("extracting the isosurface of " + input);
            extractor.extract(volume.field(), {.isovalue = iso, .pure_hull = a.pure_hull}, mesh, &r.extract);
        }
        r.seconds = seconds_since(t_extract);
        r.backend = backend_name(extractor.backend()), r.device = extractor.device_name(), r.gpu = extractor.last_pass_times();
        r.dim = mesh.dim, r.vertices = mesh.num_vertices(), r.simplices = mesh.num_simplices();
        check_mesh(a, volume, mesh, false, r);
        if (!volume.data.intact()) throw std::runtime_error(input + ": the file shrank while it was read; no output written");
        if (!path.empty()) write_numbered_mesh(a, path, FramePattern(a.out).file(k), mesh, volume, r);
    };
    if (a.out.empty()) {
        for (int64_t k = 0; k < n; ++k) extract_one(k, "");
    } else {
        const FramePattern pattern(a.out);
        const Step step("extracting " + std::to_string(n) + " inputs to " + a.out);
        write_numbered_files(pattern, n, extract_one);
    }
    return runs;
}

// Several INPUT files, before any work: the options that take one volume, and an --out pattern
// whose files can be written.
void check_inputs(const ExtractArgs& a, size_t isovalues) {
    const std::string what = std::to_string(a.in.inputs.size()) + " INPUT files (a mesh each)";
    if (isovalues > 1) throw std::invalid_argument(what + ": give one isovalue (several isovalues are a batch of one INPUT)");
    if (!a.at_t.empty() || a.frames) throw std::invalid_argument(what + ": --at-t and --frames slice one INPUT");
    if (a.direct) throw std::invalid_argument(what + ": --direct takes one INPUT");
    // A missing file is refused before the others are read and extracted.
    for (const std::string& file : a.in.inputs) {
        std::error_code ec;
        if (!std::filesystem::exists(file, ec)) throw std::invalid_argument(file + ": cannot open file: No such file or directory");
    }
#ifdef ISOHULL_HAVE_MPI
    if (job_of_ranks()) throw std::invalid_argument(what + " run in one process, not across the ranks of an MPI job");
#endif
    check_mesh_pattern(a, static_cast<int64_t>(a.in.inputs.size()),
                       what + " need a pattern with one %d (or %0Nd), the INPUT's place in the list, such as mesh_%03d.ply");
}

// The isovalues of --iso: one number, or several separated by commas.
std::vector<double> parse_isovalues(const std::string& text) {
    std::vector<double> out;
    for (size_t at = 0;;) {
        const size_t comma = text.find(',', at);
        out.push_back(parse_number(text.substr(at, comma == std::string::npos ? std::string::npos : comma - at), "isovalue"));
        if (comma == std::string::npos) return out;
        at = comma + 1;
    }
}

// --iso with several values: each mesh's --stats line, then the checks' failures (the first
// names its isovalue and file) and the summary line.
void report_batch(const ExtractArgs& a, const std::vector<RunSummary>& runs) {
    if (a.stats)
        for (const RunSummary& r : runs) print_stats(a, r);
    char iso[32];
    for (const RunSummary& r : runs) {
        std::snprintf(iso, sizeof iso, "%.9g", r.iso);
        const std::string which = (r.input.empty() ? "isovalue " + std::string(iso) : r.input) + (r.file.empty() ? "" : " (" + r.file + ")");
        if (r.report && !r.report->ok()) throw std::runtime_error("validation failed: " + which + ": " + r.report->problem);
        if (r.intersections) {
            if (!a.quiet && !a.stats) std::fprintf(stderr, "isohull: %s:\n", which.c_str());
            report_intersections(*r.intersections, a.quiet || a.stats);
        }
    }
    if (a.quiet || a.stats) return;
    std::string counts;
    for (size_t k = 0; k < runs.size(); ++k) counts += (k ? ", " : "") + std::to_string(runs[k].simplices);
    // A batch's seconds are its one extraction's; several inputs' are their extractions' sum.
    double seconds = runs[0].seconds;
    if (!runs[0].input.empty())
        for (size_t k = 1; k < runs.size(); ++k) seconds += runs[k].seconds;
    std::fprintf(stderr, "isohull: %zu isosurfaces (%dD) of %s simplices in %.3f s%s%s\n", runs.size(), runs[0].dim, counts.c_str(), seconds,
                 a.out.empty() ? "" : " -> ", a.out.c_str());
}

void run_extract(const ExtractArgs& a) {
    if (a.iso.empty()) throw std::invalid_argument("--iso is required");
    RunSummary r;
    const std::vector<double> isovalues = parse_isovalues(a.iso);
    r.iso = isovalues[0];
    check_one_input(a.in);
    const ExtractorOptions backend = backend_options(a.backend, a.device);
    if (a.direct && backend.backend == Backend::vulkan) throw std::invalid_argument("--direct runs on the CPU only; give --backend cpu or auto");
    if (a.in.inputs.size() > 1) {
        check_inputs(a, isovalues.size());
        return report_batch(a, extract_inputs_and_write(a, backend, isovalues[0]));
    }
    if (isovalues.size() > 1) {
        check_batch(a, isovalues.size());
        return report_batch(a, extract_batch_and_write(a, backend, isovalues));
    }
    if (a.direct && (!a.at_t.empty() || a.frames)) throw std::invalid_argument("--direct is for the extracted mesh, not --at-t or --frames slices");
    check_slicing(a);
#ifdef ISOHULL_HAVE_MPI
    if (job_of_ranks()) {
        if (a.direct) throw std::invalid_argument("--direct runs in one process, not across the ranks of an MPI job");
    }
#endif
    extract_and_write(a, backend, r);
    if (r.follower) return;

    if (a.stats) print_stats(a, r);
    if (r.report && !r.report->ok()) throw std::runtime_error("validation failed: " + r.report->problem);
    if (const std::string failed = first_failure(r.slices); !failed.empty()) throw std::runtime_error("validation failed: " + failed);
    if (r.intersections) report_intersections(*r.intersections, a.quiet || a.stats);
    if (!a.quiet && !a.stats && a.frames)
        std::fprintf(stderr, "isohull: %zu vertices, %zu simplices (%dD) in %.3f s, %lld slices -> %s\n", r.vertices, r.simplices, r.dim, r.seconds,
                     static_cast<long long>(*a.frames), frames_summary(FramePattern(a.out), a.out).c_str());
    else if (!a.quiet && !a.stats && !a.at_t.empty())
        std::fprintf(stderr, "isohull: %zu vertices, %zu simplices (%dD) at t = %s -> %s\n", r.slices[0].vertices, r.slices[0].simplices, r.dim - 1,
                     a.at_t.c_str(), a.out.c_str());
    else if (!a.quiet && !a.stats)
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
        "--at-t T writes the time slice at T of the (d-1)-dimensional isosurface of the d-dimensional\n"
        "input (time the last axis, T snapped to a stored step within float rounding, as isohull slice\n"
        "--t does) instead of the mesh; --frames N writes N slices, evenly spaced from the first to the\n"
        "last time, to the --out pattern (one %d or %0Nd), all or nothing (a failure leaves none of\n"
        "them); for .vtu frames also a ParaView collection beside them, named by the pattern's prefix\n"
        "without trailing '_' or '-' (frame_%04d.vtu -> frame.pvd): ParaView's .pvd reader opens XML\n"
        "VTK only, so other formats get the numbered frames alone. --validate and --stats then check\n"
        "and count the slices.\n"
        "--iso A,B,C extracts a mesh for each isovalue from one read of the volume (on Vulkan one upload\n"
        "of it) and writes the k-th (from 0, in the order given) to the --out pattern's file k\n"
        "(iso_%d.ply -> iso_0.ply, iso_1.ply, ...), all or nothing; each mesh is the one --iso alone\n"
        "gives, byte for byte. --validate, --normals and --check-intersections apply to each; --stats\n"
        "prints a line each (JSON lines: seconds is the whole batch's extraction; batch_index, file).\n"
        "Several INPUT files (one isovalue) give a mesh each, to the --out pattern's file k for the k-th\n"
        "file, all or nothing, each what the file alone gives; the next file is read, and on Vulkan\n"
        "uploaded, while the one before is extracted (--stats: a line each, with input and uploads_ahead).\n"
        "Examples:\n"
        "  isohull extract --expr 'x^2+y^2+z^2' --dims 64,64,64 --iso 0.5 --out sphere.ply --stats\n"
        "  isohull extract ct_head.nhdr --iso 226 --out bone.ply --validate --stats\n"
        "  isohull extract ct_head.nhdr --iso 40,80,226 --out head_%d.ply\n"
        "  isohull extract scans/*.nrrd --iso 226 --out bone_%03d.ply\n"
        "  isohull extract --expr 'x^2+y^2+z^2+t^2' --dims 24,24,24,24 --iso 0.5 --out s3.off\n"
        "  isohull extract --expr '(x-0.5*t)^2+y^2+z^2' --dims 32,32,32,16 --bounds -1:1,-1:1,-1:1,0:1 --iso 0.2 --at-t 0.37 --out at.ply\n"
        "  isohull extract --time-series 'frames/*.nrrd' --iso 100 --frames 60 --out frame_%04d.vtu");
    add_input_options(*cmd, args->in, true);
    cmd->add_option("--iso", args->iso, "isovalue, or several separated by commas: a mesh each, to the --out pattern's files")->required();
    cmd->add_option("--out", args->out, "output mesh; the format follows the extension; with --frames or several isovalues a pattern such as frame_%04d.ply")
        ->check(file_name_given());
    cmd->add_option("--at-t", args->at_t, "write the time slice at T (the last axis's coordinate) instead: a (d-1)-D mesh");
    cmd->add_option("--frames", args->frames, "write N time slices evenly spaced over the last axis, first to last, to the --out pattern (and a .pvd collection for .vtu)");
    cmd->add_flag("--stats", args->stats, "print a JSON summary on stdout: counts, and seconds for reading (read_seconds), extraction (seconds), normals and writing (write_seconds) and the whole process (wall_seconds)");
    cmd->add_flag("--validate", args->validate, "check the mesh (simplicial complex, manifold, orientation, boundary); exit 1 if it fails");
    cmd->add_flag("--check-intersections", args->check_intersections,
                  "check exactly that no two simplices of the mesh meet beyond their shared face (nor is any flat); print the count, exit 1 if any");
    cmd->add_option("--threads", args->threads, "threads (the output does not depend on it)")->check(CLI::Range(1, 256))->capture_default_str();
    cmd->add_flag("--normals", args->normals, "3D: per-vertex normals (negated gradient) in .ply and .obj output");
    cmd->add_flag("--pure-hull", args->pure_hull, "tables without the opposite-corner exception (see README)");
    cmd->add_flag("--direct", args->direct,
                  "CPU only, slow: each cell's patch from the exact hull of its positive corners and its interpolated crossings (the "
                  "paper's basic algorithm) instead of table lookup; the same vertices, other triangulations within cells");
    cmd->add_flag("--quiet", args->quiet, "no progress or summary line on stderr");
    cmd->add_option("--backend", args->backend, "cpu, vulkan or auto")->capture_default_str();
    cmd->add_option("--device", args->device, "Vulkan device: index or a part of its name (see --backend)");
    cmd->add_option("--slabs", args->slabs,
                    "under mpirun: each rank's slab of the last axis, balanced (by a first pass counting each layer's active cells) or even (in layers); "
                    "the output is the same")
        ->check(CLI::IsMember({"balanced", "even"}))
        ->capture_default_str();
    cmd->callback([args] { run_extract(*args); });
}

}  // namespace isohull::cli
