// NetCDF variables as volumes, through libnetcdf's C API (classic, 64-bit offset, CDF-5 and
// NetCDF-4/HDF5 files alike), following the CF conventions for missing and packed values and
// for coordinate variables. The steps (read_netcdf, at the end): choose the variable, work out
// what its attributes ask (packing_of) and so its type, check its size, read its axes'
// coordinates, then its samples in slabs along its slowest dimension (into the volume's buffer
// as stored, or unpacked on options.threads threads).
#include <netcdf.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <type_traits>

#include <isohull/support/piece_pool.hpp>

#include "io_support.hpp"
#include "netcdf_classic.hpp"

namespace isohull {

using namespace io_detail;

namespace {

// libnetcdf is not thread-safe (its table of open files, and HDF5 below it, are shared): one
// NetCDF read at a time in the process, Python threads included.
std::mutex g_netcdf;

// Each slab read at once holds about this many bytes of samples (at least one index of the
// slowest dimension): progress is reported after each, and unpacking goes through it in cache.
constexpr uint64_t kSlabBytes = uint64_t(16) << 20;
constexpr size_t kMaxListedNames = 20;

struct OpenFile {
    int id = -1;
    ~OpenFile() {
        if (id >= 0) nc_close(id);
    }
};

// A libnetcdf status as one line naming the file and what was being done.
void check(const std::string& path, int status, const std::string& doing) {
    if (status != NC_NOERR) fail(path, std::string(nc_strerror(status)) + " (" + doing + ")");
}

struct Variable {
    int id = -1;
    std::string name;
    nc_type type = NC_NAT;
    std::vector<int> dims;  // file order: the slowest first
};

Variable inquire(const std::string& path, int file, int id) {
    char name[NC_MAX_NAME + 1] = {};
    int ndims = 0;
    Variable v;
    v.id = id;
    check(path, nc_inq_var(file, id, name, &v.type, &ndims, nullptr, nullptr), "reading the header");
    v.name = name;
    v.dims.resize(static_cast<size_t>(ndims));
    check(path, nc_inq_vardimid(file, id, v.dims.data()), "reading the header");
    return v;
}

std::string dimension_name(const std::string& path, int file, int dim) {
    char name[NC_MAX_NAME + 1] = {};
    check(path, nc_inq_dimname(file, dim, name), "reading the header");
    return name;
}

bool numeric(nc_type t) { return (t >= NC_BYTE && t <= NC_DOUBLE && t != NC_CHAR) || (t >= NC_UBYTE && t <= NC_UINT64); }

// Calls f.template operator()<C>() with the C type that holds NetCDF numeric type t.
template <class F>
decltype(auto) visit_stored_type(nc_type t, F&& f) {
    switch (t) {
        case NC_BYTE: return f.template operator()<int8_t>();
        case NC_UBYTE: return f.template operator()<uint8_t>();
        case NC_SHORT: return f.template operator()<int16_t>();
        case NC_USHORT: return f.template operator()<uint16_t>();
        case NC_INT: return f.template operator()<int32_t>();
        case NC_UINT: return f.template operator()<uint32_t>();
        case NC_INT64: return f.template operator()<int64_t>();
        case NC_UINT64: return f.template operator()<uint64_t>();
        case NC_FLOAT: return f.template operator()<float>();
        default: break;
    }
    return f.template operator()<double>();
}

// CF's coordinate variable: one dimension, and the same name as it.
bool coordinate_variable(const std::string& path, int file, const Variable& v) {
    return v.dims.size() == 1 && dimension_name(path, file, v.dims[0]) == v.name;
}

bool candidate(const std::string& path, int file, const Variable& v) {
    return numeric(v.type) && !v.dims.empty() && v.dims.size() <= static_cast<size_t>(kMaxGridDim) && !coordinate_variable(path, file, v);
}

std::string listed(const std::vector<Variable>& vars) {
    std::string s;
    for (size_t i = 0; i < vars.size() && i < kMaxListedNames; ++i) s += (i ? ", " : "") + vars[i].name;
    if (vars.size() > kMaxListedNames) s += ", ... (" + std::to_string(vars.size() - kMaxListedNames) + " more)";
    return s;
}

// The variable called `name`, or the file's only candidate when name is empty.
Variable choose_variable(const std::string& path, int file, const std::string& name) {
    int count = 0;
    check(path, nc_inq_nvars(file, &count), "reading the header");
    std::vector<Variable> candidates;
    for (int id = 0; id < count; ++id) {
        Variable v = inquire(path, file, id);
        if (!name.empty() && v.name == name) return v;
        if (candidate(path, file, v)) candidates.push_back(std::move(v));
    }
    const std::string none = "the file has none isohull reads: numeric, of 1 to 6 dimensions, not a coordinate variable";
    if (!name.empty()) fail(path, "no variable '" + name + "' (" + (candidates.empty() ? none : "candidates: " + listed(candidates)) + ")");
    if (candidates.empty()) fail(path, "no variable to read (" + none + ")");
    if (candidates.size() > 1)
        fail(path, std::to_string(candidates.size()) + " variables, give the one to read (--var, or variable= in Python): " + listed(candidates));
    return candidates.front();
}

// What the CF attributes ask of the stored values.
struct Packing {
    std::vector<double> missing;  // _FillValue and missing_value
    double scale = 1, offset = 0;
    bool scaled = false;
    bool double_attributes = false;  // scale_factor or add_offset is a double
};

// The values of numeric attribute `name` of the variable (none when it is absent).
std::vector<double> attribute(const std::string& path, int file, const Variable& v, const char* name, nc_type* type = nullptr) {
    nc_type t = NC_NAT;
    size_t n = 0;
    const int status = nc_inq_att(file, v.id, name, &t, &n);
    if (status == NC_ENOTATT) return {};
    check(path, status, "reading attribute " + v.name + ":" + name);
    if (!numeric(t)) fail(path, "attribute " + v.name + ":" + name + " is not a number");
    std::vector<double> values(n);
    check(path, nc_get_att_double(file, v.id, name, values.data()), "reading attribute " + v.name + ":" + name);
    if (type) *type = t;
    return values;
}

double one_value(const std::string& path, int file, const Variable& v, const char* name, double otherwise, Packing& p) {
    nc_type t = NC_NAT;
    const std::vector<double> values = attribute(path, file, v, name, &t);
    if (values.empty()) return otherwise;
    if (values.size() != 1) fail(path, "attribute " + v.name + ":" + name + " has " + std::to_string(values.size()) + " values (one expected)");
    p.scaled = true;
    p.double_attributes |= t == NC_DOUBLE;
    return values[0];
}

Packing packing_of(const std::string& path, int file, const Variable& v) {
    Packing p;
    for (const char* name : {"_FillValue", "missing_value"})
        for (double m : attribute(path, file, v, name)) p.missing.push_back(m);
    p.scale = one_value(path, file, v, "scale_factor", 1.0, p);
    p.offset = one_value(path, file, v, "add_offset", 0.0, p);
    return p;
}

// The missing values as stored values of type P: floats rounded to P (the writer meant that
// value), integers only when exactly representable (others can match nothing). NaN is dropped:
// NaN data is missing anyway.
template <class P>
std::vector<P> stored_missing(const std::vector<double>& missing) {
    std::vector<P> out;
    for (double m : missing) {
        if (std::isnan(m)) continue;
        if constexpr (std::is_floating_point_v<P>) {
            out.push_back(static_cast<P>(m));
        } else if (m == std::floor(m) && m >= static_cast<double>(std::numeric_limits<P>::min()) &&
                   m < std::ldexp(1.0, std::numeric_limits<P>::digits)) {
            out.push_back(static_cast<P>(m));
        }
    }
    return out;
}

// The indices of the slowest dimension read, [from, to): all of them, or the layers a rank of
// an MPI job asked for (ReadOptions::layers: the grid's last axis is the slowest dimension).
struct IndexRange {
    size_t from = 0, to = 0;
    size_t count() const { return to - from; }
};

// Calls slab(start, count, first element, elements) for each slab of the variable's range in
// order (elements counted from the range's first): k indices of the slowest dimension at a time
// (whole chunks of a chunked variable), then reports progress in bytes of `element_bytes` each.
template <class Slab>
void for_each_slab(const std::string& path, int file, const Variable& v, const std::vector<size_t>& lengths, IndexRange range, size_t element_bytes,
                   const ReadOptions& options, const Slab& slab) {
    uint64_t per_index = element_bytes;
    for (size_t i = 1; i < lengths.size(); ++i) per_index *= lengths[i];
    size_t k = static_cast<size_t>(std::max<uint64_t>(1, kSlabBytes / per_index));
    int storage = NC_CONTIGUOUS;
    std::vector<size_t> chunks(lengths.size());
    check(path, nc_inq_var_chunking(file, v.id, &storage, chunks.data()), "reading the header");
    if (storage == NC_CHUNKED && chunks[0] > 0) k = std::max<size_t>(1, k / chunks[0]) * chunks[0];
    std::vector<size_t> start(lengths.size(), 0), count = lengths;
    const uint64_t total = per_index * range.count();
    for (size_t at = range.from; at < range.to; at += k) {
        start[0] = at;
        count[0] = std::min(k, range.to - at);
        const uint64_t done = at - range.from;
        slab(start.data(), count.data(), done * (per_index / element_bytes), count[0] * (per_index / element_bytes));
        if (options.progress) options.progress(static_cast<int64_t>((done + count[0]) * per_index), static_cast<int64_t>(total));
    }
}

// The bytes of the range's layers of the volume.
uint64_t range_bytes(const Volume& volume, const std::vector<size_t>& lengths, IndexRange range) {
    return byte_count(volume) / lengths[0] * range.count();
}

// Stored values of type P to O: NaN where missing, unpacked where scaled; an unscaled 64-bit
// integer must fit f64's 53 bits.
template <class P, class O>
void unpack(const std::string& path, const Variable& v, const Packing& p, const std::vector<P>& missing, const std::byte* in, std::byte* out,
            int64_t n) {
    for (int64_t i = 0; i < n; ++i) {
        P x;
        std::memcpy(&x, in + i * int64_t(sizeof(P)), sizeof x);
        O y;
        bool gap = false;
        for (P m : missing) gap |= x == m;
        if (gap) {
            y = std::numeric_limits<O>::quiet_NaN();
        } else if (p.scaled) {
            y = static_cast<O>(static_cast<double>(x) * p.scale + p.offset);
        } else {
            if constexpr (std::is_integral_v<P> && sizeof(P) == 8) {
                constexpr P limit = P(1) << 53;
                bool beyond = x > limit;
                if constexpr (std::is_signed_v<P>) beyond |= x < -limit;
                if (beyond) fail(path, "variable '" + v.name + "' holds " + std::to_string(x) + ", beyond 2^53: not exact as f64");
            }
            y = static_cast<O>(x);
        }
        std::memcpy(out + i * int64_t(sizeof(O)), &y, sizeof y);
    }
}

// Reads the stored values (into the output itself when P and O are as wide, else through a
// slab-sized buffer) and unpacks each slab on options.threads threads.
template <class P, class O>
void read_unpacked(const std::string& path, int file, const Variable& v, const std::vector<size_t>& lengths, IndexRange range, const Packing& p,
                   const std::vector<P>& missing, const ReadOptions& options, Volume& volume) {
    volume.data = VolumeData::allocate(range_bytes(volume, lengths, range), path + ": variable " + v.name);
    std::byte* out = volume.data.writable();
    std::vector<P> staging;
    PiecePool pool(options.threads);
    for_each_slab(path, file, v, lengths, range, sizeof(O), options, [&](const size_t* start, const size_t* count, uint64_t first, uint64_t n) {
        std::byte* o = out + first * sizeof(O);
        if constexpr (sizeof(P) != sizeof(O)) staging.resize(n);
        std::byte* in = sizeof(P) == sizeof(O) ? o : reinterpret_cast<std::byte*>(staging.data());
        check(path, nc_get_vara(file, v.id, start, count, in), "reading variable '" + v.name + "'");
        pool.run(static_cast<int64_t>(n), [&](int64_t b, int64_t e, bool) {
            unpack<P, O>(path, v, p, missing, in + b * int64_t(sizeof(P)), o + b * int64_t(sizeof(O)), e - b);
        });
    });
}

// The samples as stored, straight into the volume's buffer.
void read_stored(const std::string& path, int file, const Variable& v, const std::vector<size_t>& lengths, IndexRange range, const ReadOptions& options,
                 Volume& volume) {
    volume.data = VolumeData::allocate(range_bytes(volume, lengths, range), path + ": variable " + v.name);
    std::byte* out = volume.data.writable();
    const size_t width = scalar_type_size(volume.type);
    for_each_slab(path, file, v, lengths, range, width, options, [&](const size_t* start, const size_t* count, uint64_t first, uint64_t) {
        check(path, nc_get_vara(file, v.id, start, count, out + first * width), "reading variable '" + v.name + "'");
    });
}

ScalarType stored_scalar_type(nc_type t) {
    switch (t) {
        case NC_BYTE: return ScalarType::i8;
        case NC_UBYTE: return ScalarType::u8;
        case NC_SHORT: return ScalarType::i16;
        case NC_USHORT: return ScalarType::u16;
        case NC_INT: return ScalarType::i32;
        case NC_UINT: return ScalarType::u32;
        case NC_FLOAT: return ScalarType::f32;
        default: return ScalarType::f64;  // double, and int64 / uint64 once unpacked
    }
}

std::vector<size_t> lengths_of(const std::string& path, int file, const Variable& v) {
    std::vector<size_t> n(v.dims.size());
    for (size_t i = 0; i < n.size(); ++i) check(path, nc_inq_dimlen(file, v.dims[i], &n[i]), "reading the header");
    return n;
}

// Bytes per index of a variable's slowest dimension (per record, for a record variable).
uint64_t bytes_per_index(const Variable& v, const std::vector<size_t>& lengths) {
    uint64_t bytes = visit_stored_type(v.type, []<class C>() { return sizeof(C); });
    for (size_t i = 1; i < lengths.size(); ++i) bytes *= lengths[i];
    return bytes;
}

// Where each variable's data starts in a classic-format file (empty for other formats), from a
// header checked before libnetcdf sees it: libnetcdf 4.9 crashes on some damaged classic
// headers (counts far beyond the file's size), and takes one cut short for one with fewer
// entries.
std::vector<uint64_t> classic_offsets(const std::string& path) {
    char magic[4] = {};
    std::ifstream(path, std::ios::binary).read(magic, 4);
    if (std::memcmp(magic, "CDF", 3) != 0) return {};
    return classic_data_offsets(path, file_size(path));
}

// libnetcdf reads what lies past the end of a truncated classic file as zeros, so the file must
// reach the end of each variable's data: of its last record, for a record variable, counting
// the record's parts unpadded (a bound below the true end, so a whole file always passes).
void check_classic_extents(const std::string& path, int file, const std::vector<uint64_t>& begins, const std::vector<Variable>& vars) {
    int format = 0, mode = 0, count = 0, unlimited = -1;
    check(path, nc_inq_format_extended(file, &format, &mode), "reading the header");
    if (format != NC_FORMATX_NC3) return;
    check(path, nc_inq_nvars(file, &count), "reading the header");
    if (begins.size() != static_cast<size_t>(count)) fail(path, "corrupt NetCDF header (" + std::to_string(begins.size()) + " variables)");
    check(path, nc_inq_unlimdim(file, &unlimited), "reading the header");
    uint64_t record = 0;  // the bytes of one record, all record variables together
    for (size_t id = 0; id < begins.size(); ++id) {
        const Variable w = inquire(path, file, static_cast<int>(id));
        if (!w.dims.empty() && w.dims[0] == unlimited && numeric(w.type)) record += bytes_per_index(w, lengths_of(path, file, w));
    }
    const uint64_t size = file_size(path);
    for (const Variable& v : vars) {
        const std::vector<size_t> n = lengths_of(path, file, v);
        if (n.empty() || n[0] == 0) continue;
        const uint64_t step = v.dims[0] == unlimited ? record : bytes_per_index(v, n);
        const auto end = begins[static_cast<size_t>(v.id)] + static_cast<unsigned __int128>(step) * (n[0] - 1) + bytes_per_index(v, n);
        if (end > size)
            fail(path, "truncated: variable '" + v.name + "' ends at byte " + std::to_string(static_cast<uint64_t>(end)) + ", the file has " +
                           std::to_string(size) + " bytes");
    }
}

std::string number(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", x);
    return text;
}

// Dimension `dim`'s coordinate variable, if it has one: numeric, on that dimension alone.
std::optional<Variable> coordinate_variable_of(const std::string& path, int file, int dim) {
    int id = -1;
    if (nc_inq_varid(file, dimension_name(path, file, dim).c_str(), &id) != NC_NOERR) return std::nullopt;
    Variable var = inquire(path, file, id);
    if (var.dims.size() != 1 || var.dims[0] != dim || !numeric(var.type)) return std::nullopt;
    return var;
}

// An axis's coordinates as stored (values empty when it has no coordinate variable).
struct Coordinates {
    nc_type type = NC_DOUBLE;
    std::vector<double> values;
};

// The values of a coordinate variable, checked to be strictly monotonic.
Coordinates coordinates_of(const std::string& path, int file, const Variable& var, size_t length) {
    std::vector<double> c(length);
    check(path, nc_get_var_double(file, var.id, c.data()), "reading coordinate variable '" + var.name + "'");
    const bool decreasing = length > 1 && c[1] < c[0];
    for (size_t i = 0; i < length; ++i) {
        if (!std::isfinite(c[i])) fail(path, "coordinate variable '" + var.name + "' holds " + number(c[i]) + " at index " + std::to_string(i));
        if (i > 0 && !(decreasing ? c[i] < c[i - 1] : c[i] > c[i - 1]))
            fail(path, "coordinate variable '" + var.name + "' is not strictly monotonic (" + number(c[i - 1]) + " then " + number(c[i]) +
                           " at index " + std::to_string(i) + ")");
    }
    return {var.type, std::move(c)};
}

// Steps all equal to within 1e-9 of a step, beyond what rounding to the stored type explains.
bool evenly_spaced(const std::vector<double>& c, nc_type type) {
    const size_t n = c.size();
    const double step = (c[n - 1] - c[0]) / static_cast<double>(n - 1);
    const double eps = type == NC_FLOAT ? FLT_EPSILON : DBL_EPSILON;
    const double slack = 1e-9 * std::abs(step) + 4 * eps * std::max(std::abs(c[0]), std::abs(c[n - 1]));
    for (size_t i = 1; i < n; ++i)
        if (std::abs(c[i] - c[i - 1] - step) > slack) return false;
    return true;
}

// Axis a's coordinates, origin and spacing (the rules are in volume.hpp, at read_netcdf).
void set_axis(Coordinates c, Volume& v, int a) {
    const size_t n = c.values.size();
    if (n == 0) return;
    v.shape.origin[a] = c.values[0];
    if (n == 1 || (c.values[1] > c.values[0] && evenly_spaced(c.values, c.type)))
        v.shape.spacing[a] = n > 1 ? (c.values[n - 1] - c.values[0]) / static_cast<double>(n - 1) : 1.0;
    else
        v.shape.coordinates[a] = c.values;
    v.coordinates[a] = std::move(c.values);
}

// Whether values stored as P are unpacked (to f32 or f64) rather than kept as they are.
template <class P>
bool unpacks(const Packing& p) {
    return p.scaled || !stored_missing<P>(p.missing).empty() || (std::is_integral_v<P> && sizeof(P) == 8);
}

// The volume's type (the rule is in volume.hpp, at read_netcdf).
ScalarType volume_type(nc_type stored, const Packing& p) {
    return visit_stored_type(stored, [&]<class P>() {
        if (!unpacks<P>(p)) return stored_scalar_type(stored);
        const bool wide = (sizeof(P) >= 4 && !std::is_same_v<P, float>) || p.double_attributes;
        return wide ? ScalarType::f64 : ScalarType::f32;
    });
}

// The variable's samples into v (whose type and shape are set), as stored or unpacked.
void read_values(const std::string& path, int file, const Variable& var, const std::vector<size_t>& lengths, IndexRange range, const Packing& packing,
                 const ReadOptions& options, Volume& v) {
    visit_stored_type(var.type, [&]<class P>() {
        const std::vector<P> missing = stored_missing<P>(packing.missing);
        if (!unpacks<P>(packing)) read_stored(path, file, var, lengths, range, options, v);
        else if (v.type == ScalarType::f64) read_unpacked<P, double>(path, file, var, lengths, range, packing, missing, options, v);
        else read_unpacked<P, float>(path, file, var, lengths, range, packing, missing, options, v);
    });
}

// The variable to read, checked to be one isohull can.
Variable readable_variable(const std::string& path, int file, const std::string& name) {
    const Variable var = choose_variable(path, file, name);
    if (!numeric(var.type)) {
        char type[NC_MAX_NAME + 1] = "?";
        nc_inq_type(file, var.type, type, nullptr);
        fail(path, "variable '" + var.name + "' is of type " + type + ", not a numeric type isohull reads");
    }
    if (var.dims.empty() || var.dims.size() > static_cast<size_t>(kMaxGridDim))
        fail(path, "variable '" + var.name + "' has " + std::to_string(var.dims.size()) + " dimensions (isohull takes 1 to 6)");
    return var;
}

}  // namespace

Volume read_netcdf(const std::string& path, const std::string& variable, const ReadOptions& options) {
    file_size(path);  // a missing file is "cannot open file", as for the other formats
    const std::vector<uint64_t> begins = classic_offsets(path);
    std::lock_guard lock(g_netcdf);
    OpenFile file;
    check(path, nc_open(path.c_str(), NC_NOWRITE, &file.id), "opening it as NetCDF");
    const Variable var = readable_variable(path, file.id, variable);
    const std::vector<size_t> lengths = lengths_of(path, file.id, var);
    const Packing packing = packing_of(path, file.id, var);
    Volume v;
    v.type = volume_type(var.type, packing);
    v.shape = checked_shape(path, std::vector<int64_t>(lengths.rbegin(), lengths.rend()), v.type);
    dense_strides(v);

    // Grid axis a is dimension d-1-a. The coordinates are read first: a bad one stops the read
    // before the samples are.
    const size_t d = lengths.size();
    std::vector<std::optional<Variable>> coordinate_vars;
    std::vector<Variable> stored = {var};
    for (size_t a = 0; a < d; ++a) {
        coordinate_vars.push_back(coordinate_variable_of(path, file.id, var.dims[d - 1 - a]));
        if (coordinate_vars.back()) stored.push_back(*coordinate_vars.back());
    }
    check_classic_extents(path, file.id, begins, stored);
    std::vector<Coordinates> axes(d);
    for (size_t a = 0; a < d; ++a)
        if (coordinate_vars[a]) axes[a] = coordinates_of(path, file.id, *coordinate_vars[a], lengths[d - 1 - a]);
    // A hyperslab of the slowest dimension where only some layers are asked for.
    IndexRange range{0, lengths[0]};
    if (const auto layers = wanted_layers(path, v, options)) {
        range = {static_cast<size_t>(layers->first), static_cast<size_t>(layers->second) + 1};
        hold_read_layers(v, *layers);
    }
    read_values(path, file.id, var, lengths, range, packing, options, v);
    for (size_t a = 0; a < d; ++a) set_axis(std::move(axes[a]), v, static_cast<int>(a));
    return v;
}

}  // namespace isohull
