// Volumes in memory and the readers that fill them: NRRD (.nrrd, .nhdr with detached data;
// raw or gzip encoding; either endianness), NumPy .npy (C or Fortran order), NetCDF (classic,
// 64-bit offset, CDF-5 and NetCDF-4/HDF5), raw files, and analytic fields from an expression. Errors are std::runtime_error with one line that names
// the file and the problem; sizes are checked against the file before anything large is
// allocated. Raw samples in native byte order and aligned to their size are mapped, not
// copied (see volume_data.hpp for what happens when such a file shrinks during a run).
#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <isohull/core/grid.hpp>
#include <isohull/io/volume_data.hpp>

namespace isohull {

// Refuse volumes beyond this many bytes (and 2^40 vertices) before allocating.
inline constexpr uint64_t kMaxVolumeBytes = uint64_t(64) << 30;

struct Volume {
    GridShape shape;  // the whole grid's, also where only some layers are held (ReadOptions::layers)
    ScalarType type = ScalarType::f32;
    VolumeData data;                         // native byte order
    std::array<int64_t, kMaxGridDim> stride{};  // in elements (Fortran-order .npy keeps its layout)
    // Per axis: the vertex coordinates as the file gives them (NetCDF coordinate variables),
    // else empty. What places the vertices is the shape: origin and spacing where they are even
    // and increasing, shape.coordinates (a rectilinear axis) where they are not.
    std::array<std::vector<double>, kMaxGridDim> coordinates;
    // ReadOptions::layers: the vertex layers of the last axis held, [first_layer, first_layer +
    // held_layers) (held_layers 0: all of them), and the layer `data` begins at (first_layer
    // where the reader read those layers alone, 0 where it read them all).
    int64_t first_layer = 0, held_layers = 0, data_first_layer = 0;

    // The whole grid; std::logic_error where only some layers are held.
    ScalarField field() const {
        if (held_layers) throw std::logic_error("Volume::field: only layers of the volume were read (held_field)");
        return held_field();
    }
    // The layers held: the last axis as long as they are, origin and spacing the whole grid's.
    ScalarField held_field() const {
        ScalarField f;
        f.shape = shape;
        f.type = type;
        f.data = data.data() + (first_layer - data_first_layer) * stride[shape.dim - 1] * static_cast<int64_t>(scalar_type_size(type));
        f.stride = stride;
        if (held_layers) f.shape.size[shape.dim - 1] = held_layers;
        return f;
    }
};

// Called now and then while a volume is read (bytes) or sampled (vertices): done, total.
using ReadProgress = std::function<void(int64_t done, int64_t total)>;

struct ReadOptions {
    int threads = 1;        // for byte swaps, decoding, unpacking NetCDF and sampling expressions
    ReadProgress progress;  // on the calling thread
    bool map = true;        // map raw samples in native byte order rather than copy them
    std::string variable;   // NetCDF: the variable to read; may be empty when the file has one candidate
    // Given the whole grid, the vertex layers [first, last] of its last axis to hold (an MPI
    // rank's slab and its ghost layers): raw files, C-order .npy, raw NRRD and --expr read those
    // alone; the other formats read everything and hold a view (Volume::held_field).
    std::function<std::pair<int64_t, int64_t>(const GridShape&)> layers;
};

ScalarType parse_scalar_type(const std::string& name);  // u8, i8, u16, i16, u32, i32, f32, f64 (and NRRD/C spellings)

Volume read_nrrd(const std::string& path, const ReadOptions& options = {});
Volume read_npy(const std::string& path, const ReadOptions& options = {});
// One variable of a NetCDF file (CF conventions), its dimensions in file order (e.g. TIME, Z,
// Y, X) with the last one as grid axis 0, as for a C-order .npy. `variable` may be empty when
// the file has one candidate: a numeric variable of 1 to 6 dimensions that is not a coordinate
// variable (a 1-D variable named like its dimension); otherwise the error lists them.
// - Types: byte, ubyte, short, ushort, int, uint, float, double keep their type and are read
//   into the volume's buffer as they are; int64 and uint64 become f64 (an error names the
//   variable if a value is beyond 2^53, which f64 cannot hold exactly); char, string and
//   user-defined types are refused.
// - _FillValue and missing_value (one value or several, compared in the stored type) become
//   NaN, and scale_factor / add_offset unpack the values (stored * scale_factor + add_offset,
//   computed in double). Such a variable is read as f64 when it is stored as int, uint, int64,
//   uint64 or double or when scale_factor or add_offset is a double, otherwise as f32 (byte
//   and short values are exact in f32, int values in f64). NaN fill values of float data are
//   already NaN and change nothing. valid_min, valid_max, valid_range and _Unsigned are not
//   applied.
// - Coordinate variables fill Volume::coordinates; they must be strictly monotonic. An axis
//   whose coordinates increase evenly (each step within 1e-9 of the mean step, plus what
//   rounding to their stored type explains) gets shape.origin = the first and shape.spacing =
//   the step; one that is uneven or decreasing becomes a rectilinear axis (shape.coordinates;
//   on a decreasing one the extractors keep the orientation towards lower values). Without a
//   coordinate variable an axis has index coordinates (origin 0, spacing 1).
// Only the root group of a NetCDF-4 file is searched.
Volume read_netcdf(const std::string& path, const std::string& variable, const ReadOptions& options = {});
// Raw little-endian samples, axis 0 fastest.
Volume read_raw(const std::string& path, const std::vector<int64_t>& dims, ScalarType type, const ReadOptions& options = {});
// By extension: .nrrd/.nhdr, .npy, .nc/.nc4/.cdf/.netcdf (options.variable); anything else
// needs dims and type (raw). options.variable is refused for formats other than NetCDF.
Volume read_volume(const std::string& path, const std::vector<int64_t>& raw_dims = {}, const std::string& raw_type = "",
                   const ReadOptions& options = {});

// The files a time-series pattern names (glob(3): *, ?, [..]), sorted by name; fails when none.
std::vector<std::string> time_series_files(const std::string& pattern);

// Frames of the same size, type and placement stacked into one volume of one more dimension,
// time as its last (slowest) axis: frame k at time times[k] (strictly monotonic, uneven
// allowed), or at k when times is empty. Frames are read by options.threads threads (each
// frame whole); progress counts frames.
Volume read_time_series(const std::vector<std::string>& files, const std::vector<double>& times = {}, const ReadOptions& options = {});

// One axis's vertex coordinates for a rectilinear grid (GridShape::coordinates): a 1-D .npy of
// numbers, or text with one number per line (or separated by blanks or commas; '#' starts a
// comment). Not checked for monotony here: check_grid_shape does that with the grid.
std::vector<double> read_axis_coordinates(const std::string& path);

// An analytic field sampled on a grid: variables x, y, z, t, u, v for axes 0..5, each axis
// from bounds[a].first to .second (default -1 to 1) over dims[a] vertices. f32 samples.
Volume expression_volume(const std::string& expression, const std::vector<int64_t>& dims,
                         const std::vector<std::pair<double, double>>& bounds = {}, const ReadOptions& options = {});

}  // namespace isohull
