// Time slices of an extracted mesh for the command line: one slice (`extract --at-t`) or an
// animation of evenly spaced slices written to numbered files with a ParaView collection
// (`extract --frames`, `morph`). The mesh is extracted once; the slices reuse one workspace and
// one output mesh, so a frame costs its layers' size, not the whole mesh's.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <isohull/core/grid.hpp>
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

private:
    std::string prefix_, suffix_;  // with %% already made '%'
    int width_ = 0;
    bool zero_pad_ = false;
};

// n evenly spaced times from first to last inclusive; n = 1 gives first alone.
std::vector<double> frame_times(double first, double last, int64_t n);

struct TimeSlice {
    double t = 0;  // as asked for; the slice is at snap_to_grid of it
    std::string file;
    size_t vertices = 0, simplices = 0;
    double seconds = 0, write_seconds = 0;
    std::optional<MeshReport> report;  // with validate: against sliced_grid(grid, d - 1)
};

struct TimeSliceOptions {
    bool validate = false;
    bool quiet = false;  // no progress line
    int threads = 1;     // for writing
};

// Slices `mesh` (extracted from `grid`, time its last axis) at times[k] and writes it to
// files[k] (write_mesh, by extension), one after the other; progress on stderr per frame.
// Throws std::invalid_argument for a grid of dimension below 2 or a time outside its range.
std::vector<TimeSlice> write_time_slices(const Mesh& mesh, const GridShape& grid, std::span<const double> times,
                                         std::span<const std::string> files, const TimeSliceOptions& options);

// The frames' ParaView collection (.pvd): one DataSet per slice, its timestep and its file name
// relative to the collection (the frames lie beside it). Written atomically.
void write_collection(const std::string& path, std::span<const TimeSlice> slices);

// The first failed check of the slices' reports as "FILE: problem", or empty when all pass.
std::string first_failure(std::span<const TimeSlice> slices);

// JSON members for one slice (no braces): its time, file, counts, slice_seconds and, when
// validated, the checks.
std::string slice_json(const TimeSlice& s);

// The time range of grid axis d - 1 (first and last vertex coordinates) and the frames of
// `--frames n` over it, written with their collection; the helper both commands share.
std::vector<TimeSlice> write_frames(const Mesh& mesh, const GridShape& grid, int64_t n, const FramePattern& pattern,
                                    const TimeSliceOptions& options);

// Refuses an output a slice cannot be written to (.ihmesh: a slice has no grid edges).
void check_slice_output(const std::string& path);

}  // namespace isohull::cli
