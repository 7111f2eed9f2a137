#include <isohull/io/volume.hpp>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io_support.hpp"

namespace isohull {

using namespace io_detail;

namespace {

// The "key: value" fields of a header (keys lower-case, values trimmed) and the offset just
// past the blank line that ends it, where attached data starts.
struct NrrdHeader {
    std::map<std::string, std::string> fields;
    uint64_t end = 0;

    bool has(const std::string& key) const { return fields.count(key) != 0; }
    const std::string& at(const std::string& key) const { return fields.at(key); }
    std::string get(const std::string& key, const std::string& otherwise) const { return has(key) ? at(key) : otherwise; }
};

// A header's text in an error: its start, so that a line of a megabyte stays a line.
std::string clipped(const std::string& text) { return text.size() <= 60 ? text : text.substr(0, 60) + "..."; }

// The next line of the header, without its newline; false at the end of the file. A header
// line is short: one past 1 MiB (a data file given as a header, say) is an error, not a read
// of the whole file.
bool header_line(const std::string& path, std::istream& in, std::string& line) {
    constexpr size_t kLongest = 1 << 20;
    line.clear();
    for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
        if (c == '\n') return true;
        if (line.size() == kLongest) fail(path, "a header line longer than 1 MiB (not a NRRD header?)");
        line += static_cast<char>(c);
    }
    return !line.empty();
}

NrrdHeader read_header(const std::string& path, uint64_t size) {
    std::ifstream in(path, std::ios::binary);
    char magic[7] = {};
    in.read(magic, sizeof magic);
    std::string line;
    if (!in || std::memcmp(magic, "NRRD000", sizeof magic) != 0 || !header_line(path, in, line)) fail(path, "not a NRRD file (no NRRD000x magic)");
    NrrdHeader h;
    while (header_line(path, in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) break;
        if (line[0] == '#') continue;
        const auto colon = line.find(": ");
        if (colon == std::string::npos) {
            if (line.find(":=") != std::string::npos) continue;  // key/value pairs: nothing isohull uses
            fail(path, "bad header line '" + clipped(line) + "'");
        }
        h.fields[lower(trim(line.substr(0, colon)))] = trim(line.substr(colon + 2));
    }
    h.end = in.eof() ? size : static_cast<uint64_t>(in.tellg());
    return h;
}

const std::string& need(const std::string& path, const NrrdHeader& h, const std::string& key) {
    if (!h.has(key)) fail(path, "header has no '" + key + "' field");
    return h.at(key);
}

// Whitespace-separated numbers of field `key`; "nan" is allowed (NRRD's unknown spacing).
std::vector<double> numbers(const std::string& path, const std::string& key, const std::string& text) {
    std::vector<double> out;
    std::stringstream ss(text);
    for (std::string w; ss >> w;) {
        if (w == "nan" || w == "NaN") {
            out.push_back(std::nan(""));
            continue;
        }
        const auto x = whole_double(w);
        if (!x) fail(path, "bad number '" + clipped(w) + "' in '" + key + "'");
        out.push_back(*x);
    }
    return out;
}

// Vectors are written "(x,y,z)"; with the punctuation blanked they read as plain numbers.
std::string unbracketed(std::string s) {
    for (char& c : s)
        if (c == '(' || c == ')' || c == ',') c = ' ';
    return s;
}

std::vector<int64_t> sizes_of(const std::string& path, const NrrdHeader& h) {
    const auto dim = numbers(path, "dimension", need(path, h, "dimension"));
    const auto sizes = numbers(path, "sizes", need(path, h, "sizes"));
    if (dim.size() != 1 || dim[0] != static_cast<double>(sizes.size())) fail(path, "'dimension' does not match 'sizes'");
    std::vector<int64_t> dims;
    for (double s : sizes) {
        if (s != std::floor(s) || s < 1 || s > 1e13) fail(path, "bad size in 'sizes'");
        dims.push_back(static_cast<int64_t>(s));
    }
    return dims;
}

// Spacing and origin; a NaN spacing (unknown) keeps the default of 1.
void read_geometry(const std::string& path, const NrrdHeader& h, GridShape& shape) {
    const size_t d = static_cast<size_t>(shape.dim);
    if (h.has("spacings")) {
        const auto sp = numbers(path, "spacings", h.at("spacings"));
        if (sp.size() != d) fail(path, "'spacings' has " + std::to_string(sp.size()) + " values for " + std::to_string(d) + " axes");
        for (size_t a = 0; a < sp.size(); ++a) {
            if (std::isnan(sp[a])) continue;
            if (!std::isfinite(sp[a]) || sp[a] == 0)
                fail(path, "'spacings': axis " + std::to_string(a) + " has spacing " + (sp[a] == 0 ? "0" : sp[a] > 0 ? "inf" : "-inf") +
                               "; a spacing is finite and non-zero (nan: unknown)");
            shape.spacing[a] = sp[a];
        }
    }
    if (h.has("space directions")) {
        // Axis-aligned directions only: the vector's length is the spacing.
        std::stringstream ss(h.at("space directions"));
        size_t a = 0;
        for (std::string w; ss >> w && a < d; ++a) {
            if (w == "none") continue;
            std::string vec = w;
            while (vec.back() != ')' && ss >> w) vec += w;
            double len2 = 0;
            int along = 0;
            for (double x : numbers(path, "space directions", unbracketed(vec))) {
                if (!std::isfinite(x)) fail(path, "'space directions': axis " + std::to_string(a) + " has a non-finite component");
                len2 += x * x;
                along += x != 0;
            }
            if (along != 1)
                fail(path, "'space directions': axis " + std::to_string(a) + (along == 0 ? " has a zero direction" : " is not along a coordinate axis (oblique grids are not supported)"));
            shape.spacing[a] = std::sqrt(len2);
        }
    }
    if (h.has("space origin")) {
        const auto origin = numbers(path, "space origin", unbracketed(h.at("space origin")));
        for (size_t a = 0; a < origin.size() && a < d; ++a) shape.origin[a] = origin[a];
    }
}

// The file holding the samples, where they start and how many bytes follow the header there;
// for gzip, the decoded bytes before the samples ("byte skip" counts in the decoded stream).
struct DataSpan {
    std::string path;
    uint64_t offset = 0, size = 0, available = 0;
    uint64_t decoded_skip = 0;
};

// A whole number of field `key`, at least `least`.
int64_t whole_field(const std::string& path, const NrrdHeader& h, const std::string& key, int64_t least) {
    if (!h.has(key)) return 0;
    const auto x = whole_int(h.at(key));
    if (!x || *x < least)
        fail(path, "bad '" + key + ": " + clipped(h.at(key)) + "' (a whole number" + (least < 0 ? " of bytes, or -1)" : " of lines)"));
    return *x;
}

// The offset past `lines` newlines from `offset` in the file.
uint64_t past_lines(const std::string& path, uint64_t offset, int64_t lines) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(offset));
    for (int64_t k = 0; k < lines; ++k) {
        in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
        if (!in) fail(path, "'line skip: " + std::to_string(lines) + "' passes the end of the file");
    }
    return static_cast<uint64_t>(in.tellg());
}

DataSpan locate_data(const std::string& path, const NrrdHeader& h, uint64_t want, bool gzip) {
    DataSpan s{path, h.end};
    if (h.has("data file") || h.has("datafile")) {
        const std::string name = h.has("data file") ? h.at("data file") : h.at("datafile");
        const std::filesystem::path p(name);
        s.path = p.is_absolute() ? name : (std::filesystem::path(path).parent_path() / p).string();
        s.offset = 0;
    }
    s.size = file_size(s.path);
    if (s.offset > s.size) fail(s.path, "no data after the header");
    const int64_t lines = whole_field(path, h, "line skip", 0), bytes = whole_field(path, h, "byte skip", -1);
    if (lines > 0) s.offset = past_lines(s.path, s.offset, lines);  // lines of the file, compressed or not
    if (gzip) {
        if (bytes == -1) fail(path, "'byte skip: -1' needs raw encoding");
        s.decoded_skip = static_cast<uint64_t>(bytes);
    } else if (bytes == -1) {
        s.offset = s.size - std::min(s.size, want);  // the data ends the file
    } else {
        s.offset += static_cast<uint64_t>(bytes);
    }
    s.available = s.size - std::min(s.size, s.offset);
    return s;
}

// The decoded bytes the header asks for, refused before anything is allocated when the
// compressed bytes cannot hold them: deflate expands at most 1032 to 1.
uint64_t checked_decoded_size(const DataSpan& data, uint64_t want) {
    const uint64_t decoded = want + data.decoded_skip;
    if (decoded < want || decoded / 1032 > data.available + 1)
        fail(data.path, std::to_string(data.available) + " bytes of gzip data cannot hold the " + std::to_string(decoded) + " bytes the header claims");
    return decoded;
}

// The decoded samples past a byte skip.
VolumeData skipped(const std::string& path, VolumeData decoded, uint64_t skip) {
    if (skip == 0) return decoded;
    if (decoded.size() < skip) fail(path, "'byte skip' passes the decoded data");
    VolumeData samples = VolumeData::allocate(decoded.size() - skip, path + ": the data past 'byte skip'");
    std::memcpy(samples.writable(), decoded.data() + skip, samples.size());
    return samples;
}

}  // namespace

Volume read_nrrd(const std::string& path, const ReadOptions& options) {
    const NrrdHeader h = read_header(path, file_size(path));
    Volume v;
    v.type = scalar_type_in(path, need(path, h, "type"));
    v.shape = checked_shape(path, sizes_of(path, h), v.type);
    read_geometry(path, h, v.shape);
    const std::string encoding = lower(h.get("encoding", "raw"));
    const bool gzip = encoding == "gzip" || encoding == "gz";
    if (!gzip && encoding != "raw") fail(path, "unsupported encoding '" + encoding + "' (raw or gzip)");
    const std::string endian = lower(h.get("endian", "little"));
    if (endian != "little" && endian != "big") fail(path, "bad endian '" + endian + "'");
    const uint64_t want = byte_count(v);
    const DataSpan data = locate_data(path, h, want, gzip);
    const bool swap = (endian == "big") == (std::endian::native == std::endian::little);
    const size_t width = scalar_type_size(v.type);
    if (!gzip) {
        if (data.offset + want > data.size)
            fail(data.path, "truncated data: " + std::to_string(data.size > data.offset ? data.size - data.offset : 0) + " bytes, expected " +
                                 std::to_string(want));
        uint64_t offset = data.offset, bytes = want;
        if (const auto layers = wanted_layers(path, v, options)) read_layers_only(v, *layers, offset, bytes);
        v.data = read_samples(data.path, offset, bytes, width, swap, options);
    } else {
        const VolumeData packed = VolumeData::map_file(data.path, data.offset, data.available);
        const uint64_t decoded = checked_decoded_size(data, want);
        if (const auto layers = wanted_layers(path, v, options)) {  // those layers' bytes alone
            uint64_t offset = 0, bytes = want;
            read_layers_only(v, *layers, offset, bytes);
            v.data = gunzip_range(data.path, packed.data(), packed.size(), data.decoded_skip + offset, bytes, options.progress);
        } else {
            v.data = skipped(data.path, gunzip(data.path, packed.data(), packed.size(), decoded, options.progress), data.decoded_skip);
        }
        if (!packed.intact()) fail(data.path, "file shrank while it was read");
        if (swap) swap_samples(v.data, width, options);
    }
    dense_strides(v);
    hold_layers(path, v, options);  // (a no-op where the layers alone were read)
    return v;
}

}  // namespace isohull
