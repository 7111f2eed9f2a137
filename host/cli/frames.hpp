// Time slices of an extracted mesh for the command line: one slice (`extract --at-t`) or an
// animation of evenly spaced slices written to numbered files with a ParaView collection
// (`extract --frames`, `morph`). The mesh is extracted once; the slices reuse one workspace and
// one output mesh, so a frame costs its layers' size, not the whole mesh's.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <isohull/core/grid.hpp>
#include <isohull/extractor.hpp>
#include <isohull/validate/mesh_checks.hpp>

namespace isohull::cli {

// A printf-style file pattern with exactly one integer conversion, %d or %0Nd (%Nd too), and
// %% for a literal '%'; the conversion must be in the file name, not in a folder's.
class FramePattern {
public:
    // Throws std::invalid_argument naming --out and the pattern when it is not such a pattern.
    explicit FramePattern(const std::string& pattern);
    std::string file(int64_t k) const;
    // The ParaView collection beside the frames: the prefix before the conversion, stripped of
    // trailing '_' or '-', + ".pvd" ("frame_%04d.ply" -> "frame.pvd"); "frames.pvd" in the
    // frames' folder when that leaves no file name ("%04d.ply" -> "frames.pvd").
    std::string collection() const;
    // The folder the frames and their collection go to ("." for none), with a trailing '/'
    // unless it is "." alone.
    std::string folder() const;

private:
    std::string prefix_, suffix_;  // with %% already made '%'
    int width_ = 0;
    bool zero_pad_ = false;
};

// n evenly spaced times from first to last inclusive; n = 1 gives first alone.
std::vector<double> frame_times(double first, double last, int64_t n);

// The times of `--frames n`: evenly spaced over grid's time axis, first to last vertex.
std::vector<double> frames_over(const GridShape& grid, int64_t n);

// The time `text` of option `option` (--at-t, --t) on grid's last axis, snapped to a stored step
// within float rounding (snap_to_grid). std::invalid_argument when the grid has no time axis
// (fewer than 2 axes) or the time is outside it: "OPTION TEXT is outside the time range, T0 to T1".
double time_on_axis(const GridShape& grid, const std::string& text, const std::string& option);

struct TimeSlice {
    double t = 0;  // as asked for; the slice is at index_time of it, in slicing_grid
    std::string file;
    size_t vertices = 0, simplices = 0;
    double seconds = 0, write_seconds = 0;
    std::optional<MeshReport> report;  // with validate: against sliced_grid(grid, d - 1)
};

struct TimeSliceOptions {
    bool validate = false;
    bool quiet = false;  // no progress line
    int threads = 1;     // for writing and --validate
    ExtractorOptions backend{.backend = Backend::cpu};  // the slicer's (MeshSlicer): the same bytes on each
    // With validate: the input's missing vertices (missing_vertices), empty when none are.
    std::span<const uint8_t> missing;
};

// The missing vertices of the slice at index time `index` (slicing_grid's time, from layer 0)
// for validate_mesh over the sliced grid: a vertex of one time step is missing where it is in
// either step of the layer whose cells make the slice (the one above the time; at the last
// step, the one below), since those cells are the slice's complete region.
std::vector<uint8_t> slice_missing(std::span<const uint8_t> missing, const GridShape& grid, double index);

// Slices `mesh` (extracted from slicing_grid(grid, times), time its last axis) at times[k] and writes it to
// files[k] (write_mesh, by extension), one after the other; progress on stderr per frame.
// Throws std::invalid_argument for a grid of dimension below 2 or a time outside its range.
std::vector<TimeSlice> write_time_slices(const Mesh& mesh, const GridShape& grid, std::span<const double> times,
                                         std::span<const std::string> files, const TimeSliceOptions& options);

// The frames' ParaView collection (.pvd): one DataSet per slice, its timestep and its file name
// relative to the collection (the frames lie beside it). Written atomically.
void write_collection(const std::string& path, std::span<const TimeSlice> slices);

// Whether frames written to pattern get a collection: ParaView's .pvd reader loads XML VTK
// datasets only, so .vtu frames do and the other formats do not.
bool has_collection(const FramePattern& pattern);

// The first failed check of the slices' reports as "FILE: problem", or empty when all pass.
std::string first_failure(std::span<const TimeSlice> slices);

// JSON members for one slice (no braces): its time, file, counts, slice_seconds and, when
// validated, the checks.
std::string slice_json(const TimeSlice& s);

// The frames of `--frames n` (frames_over; the mesh extracted from slicing_grid of those),
// written with their collection (has_collection); the helper both
// commands share. All or nothing: the files are written to a temporary folder beside them and
// moved into place once every one is written; on a failure none is left, and the error names
// the file.
std::vector<TimeSlice> write_frames(const Mesh& mesh, const GridShape& grid, int64_t n, const FramePattern& pattern,
                                    const TimeSliceOptions& options);

// Files of a pattern written all or nothing, as write_frames writes its frames: write(k, path)
// writes the k-th, pattern.file(k), to `path` (in a temporary folder beside them; every file
// its format makes, .npy's two, goes with it); once all n are written they are moved into place.
// On a failure none is left, and the error names the file.
void write_numbered_files(const FramePattern& pattern, int64_t n, const std::function<void(int64_t k, const std::string& path)>& write);

// Refuses an output a slice cannot be written to (.ihmesh: a slice has no grid edges).
void check_slice_output(const std::string& path);

// Before any work: refuses frames whose folder is missing or whose files (or collection) would
// replace a folder, so that the common failures cost no extraction.
void check_frame_outputs(const FramePattern& pattern, int64_t n);
// The same for any n files of a pattern (and its collection, with_collection), a refused one
// named as `what` ("a mesh").
void check_numbered_outputs(const FramePattern& pattern, int64_t n, bool with_collection, const std::string& what);

// What --frames wrote, for the summary line: the collection, or the pattern without one.
std::string frames_summary(const FramePattern& pattern, const std::string& out);

}  // namespace isohull::cli
