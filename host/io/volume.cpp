#include <isohull/io/volume.hpp>

#include <muParser.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace isohull {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw std::runtime_error(path + ": " + what); }

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// Shape from sizes (axis 0 fastest), refusing absurd sizes before anything is allocated.
GridShape checked_shape(const std::string& path, const std::vector<int64_t>& dims, ScalarType type) {
    if (dims.empty() || dims.size() > static_cast<size_t>(kMaxGridDim))
        fail(path, std::to_string(dims.size()) + " axes (isohull takes 1 to 6)");
    GridShape s;
    s.dim = static_cast<int>(dims.size());
    unsigned __int128 n = 1;
    for (size_t a = 0; a < dims.size(); ++a) {
        if (dims[a] < 1) fail(path, "axis " + std::to_string(a) + " has size " + std::to_string(dims[a]));
        s.size[a] = dims[a];
        n *= static_cast<unsigned __int128>(dims[a]);
        if (n > (unsigned __int128)1 << 40) fail(path, "more than 2^40 voxels claimed");
    }
    if (n * scalar_type_size(type) > kMaxVolumeBytes)
        fail(path, std::to_string(static_cast<uint64_t>(n)) + " voxels of " + std::string(scalar_type_name(type)) + " exceed the " +
                       std::to_string(kMaxVolumeBytes >> 30) + " GiB limit");
    return s;
}

void dense_strides(Volume& v) {
    int64_t st = 1;
    for (int a = 0; a < v.shape.dim; ++a) {
        v.stride[a] = st;
        st *= v.shape.size[a];
    }
}

uint64_t byte_count(const Volume& v) { return static_cast<uint64_t>(v.shape.num_vertices()) * scalar_type_size(v.type); }

void byteswap_all(Volume& v) {
    const size_t w = scalar_type_size(v.type);
    if (w == 1) return;
    for (size_t i = 0; i < v.data.size(); i += w) std::reverse(v.data.begin() + i, v.data.begin() + i + w);
}

uint64_t file_size(const std::string& path) {
    std::error_code ec;
    const auto n = std::filesystem::file_size(path, ec);
    if (ec) fail(path, "cannot open file: " + ec.message());
    return n;
}

// Progress reports come once per this many bytes read or decoded.
constexpr uint64_t kProgressChunk = uint64_t(64) << 20;

// Reads exactly n bytes at offset into out.
void read_exact(const std::string& path, uint64_t offset, uint64_t n, std::vector<std::byte>& out, const ReadProgress& progress) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot open file");
    in.seekg(static_cast<std::streamoff>(offset));
    out.resize(n);
    for (uint64_t done = 0; done < n;) {
        const uint64_t chunk = std::min(n - done, kProgressChunk);
        in.read(reinterpret_cast<char*>(out.data() + done), static_cast<std::streamsize>(chunk));
        if (static_cast<uint64_t>(in.gcount()) != chunk) fail(path, "read failed");
        done += chunk;
        if (progress) progress(static_cast<int64_t>(done), static_cast<int64_t>(n));
    }
}

// Inflates gzip (or zlib) data that must expand to exactly `expected` bytes.
void gunzip(const std::string& path, const std::vector<std::byte>& packed, uint64_t expected, std::vector<std::byte>& out,
            const ReadProgress& progress) {
    out.resize(expected);
    z_stream z{};
    if (inflateInit2(&z, 32 + MAX_WBITS) != Z_OK) fail(path, "cannot start gzip decoding");
    z.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(packed.data()));
    z.avail_in = static_cast<uInt>(packed.size());
    uint64_t produced = 0;
    int rc = Z_OK;
    while (rc == Z_OK) {
        z.next_out = reinterpret_cast<Bytef*>(out.data() + produced);
        const uint64_t room = std::min<uint64_t>(expected - produced, kProgressChunk);
        z.avail_out = static_cast<uInt>(room);
        if (room == 0) {
            unsigned char probe;
            z.next_out = &probe;
            z.avail_out = 1;
            rc = inflate(&z, Z_NO_FLUSH);
            if (z.avail_out == 0) {
                inflateEnd(&z);
                fail(path, "gzip data holds more than the " + std::to_string(expected) + " bytes the header claims");
            }
            break;
        }
        rc = inflate(&z, Z_NO_FLUSH);
        produced += room - z.avail_out;
        if (progress) progress(static_cast<int64_t>(produced), static_cast<int64_t>(expected));
    }
    inflateEnd(&z);
    if (rc == Z_BUF_ERROR) fail(path, "truncated gzip data: " + std::to_string(produced) + " bytes decoded, expected " + std::to_string(expected));
    if (rc != Z_STREAM_END && rc != Z_OK) fail(path, std::string("bad gzip data (") + (z.msg ? z.msg : "corrupt stream") + ")");
    if (produced != expected) fail(path, "gzip data holds " + std::to_string(produced) + " bytes, expected " + std::to_string(expected));
}

}  // namespace

ScalarType parse_scalar_type(const std::string& name) {
    static const std::map<std::string, ScalarType> names = {
        {"u8", ScalarType::u8},         {"uint8", ScalarType::u8},       {"uchar", ScalarType::u8},
        {"unsigned char", ScalarType::u8}, {"uint8_t", ScalarType::u8},  {"i8", ScalarType::i8},
        {"int8", ScalarType::i8},       {"signed char", ScalarType::i8}, {"int8_t", ScalarType::i8},
        {"u16", ScalarType::u16},       {"uint16", ScalarType::u16},     {"ushort", ScalarType::u16},
        {"unsigned short", ScalarType::u16}, {"unsigned short int", ScalarType::u16}, {"uint16_t", ScalarType::u16},
        {"i16", ScalarType::i16},       {"int16", ScalarType::i16},      {"short", ScalarType::i16},
        {"short int", ScalarType::i16}, {"signed short", ScalarType::i16}, {"signed short int", ScalarType::i16},
        {"int16_t", ScalarType::i16},   {"u32", ScalarType::u32},        {"uint32", ScalarType::u32},
        {"uint", ScalarType::u32},      {"unsigned int", ScalarType::u32}, {"uint32_t", ScalarType::u32},
        {"i32", ScalarType::i32},       {"int32", ScalarType::i32},      {"int", ScalarType::i32},
        {"signed int", ScalarType::i32}, {"int32_t", ScalarType::i32},   {"f32", ScalarType::f32},
        {"float", ScalarType::f32},     {"float32", ScalarType::f32},    {"f64", ScalarType::f64},
        {"double", ScalarType::f64},    {"float64", ScalarType::f64}};
    const auto it = names.find(lower(trim(name)));
    if (it == names.end()) throw std::invalid_argument("unknown scalar type '" + name + "' (u8, i8, u16, i16, u32, i32, f32, f64)");
    return it->second;
}

Volume read_raw(const std::string& path, const std::vector<int64_t>& dims, ScalarType type, const ReadProgress& progress) {
    Volume v;
    v.type = type;
    v.shape = checked_shape(path, dims, type);
    const uint64_t want = byte_count(v), have = file_size(path);
    if (have != want)
        fail(path, "file has " + std::to_string(have) + " bytes, expected " + std::to_string(want) + " for the given --dims and --type");
    read_exact(path, 0, want, v.data, progress);
    dense_strides(v);
    return v;
}

Volume read_npy(const std::string& path, const ReadProgress& progress) {
    const uint64_t size = file_size(path);
    std::ifstream in(path, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0) fail(path, "not a .npy file (bad magic)");
    const int major = static_cast<unsigned char>(magic[6]);
    if (major < 1 || major > 3) fail(path, "unsupported .npy version " + std::to_string(major));
    uint32_t header_len = 0;
    unsigned char len[4] = {};
    in.read(reinterpret_cast<char*>(len), major == 1 ? 2 : 4);
    header_len = major == 1 ? (len[0] | len[1] << 8) : (len[0] | len[1] << 8 | len[2] << 16 | static_cast<uint32_t>(len[3]) << 24);
    const uint64_t data_offset = 8 + (major == 1 ? 2 : 4) + static_cast<uint64_t>(header_len);
    if (!in || header_len > (1u << 20) || data_offset > size) fail(path, "truncated .npy header");
    std::string header(header_len, '\0');
    in.read(header.data(), header_len);
    auto field = [&](const std::string& key) {
        const auto k = header.find("'" + key + "'");
        if (k == std::string::npos) fail(path, ".npy header has no '" + key + "'");
        const auto colon = header.find(':', k);
        return header.substr(colon + 1);
    };
    std::string descr = field("descr");
    descr = descr.substr(descr.find('\'') + 1);
    descr = descr.substr(0, descr.find('\''));
    const bool fortran = trim(field("fortran_order")).rfind("True", 0) == 0;
    std::string shape_text = field("shape");
    shape_text = shape_text.substr(shape_text.find('(') + 1);
    shape_text = shape_text.substr(0, shape_text.find(')'));
    std::vector<int64_t> shape;
    std::stringstream ss(shape_text);
    for (std::string item; std::getline(ss, item, ',');) {
        item = trim(item);
        if (item.empty()) continue;
        try {
            size_t used = 0;
            shape.push_back(std::stoll(item, &used));
            if (used != item.size()) throw std::invalid_argument(item);
        } catch (const std::exception&) {
            fail(path, "bad .npy shape '" + shape_text + "'");
        }
    }
    if (descr.size() < 3) fail(path, "bad .npy dtype '" + descr + "'");
    const char order = descr[0];
    static const std::map<std::string, ScalarType> kinds = {{"u1", ScalarType::u8},  {"i1", ScalarType::i8},  {"u2", ScalarType::u16},
                                                            {"i2", ScalarType::i16}, {"u4", ScalarType::u32}, {"i4", ScalarType::i32},
                                                            {"f4", ScalarType::f32}, {"f8", ScalarType::f64}};
    const auto kind = kinds.find(descr.substr(1));
    if (kind == kinds.end() || (order != '<' && order != '>' && order != '|' && order != '='))
        fail(path, "unsupported .npy dtype '" + descr + "' (u1, i1, u2, i2, u4, i4, f4, f8)");
    Volume v;
    v.type = kind->second;
    // Grid axis a is NumPy axis d-1-a, so axis 0 is the fastest in C order.
    std::vector<int64_t> dims(shape.rbegin(), shape.rend());
    v.shape = checked_shape(path, dims, v.type);
    const uint64_t want = byte_count(v);
    if (size - data_offset < want) fail(path, "truncated data: " + std::to_string(size - data_offset) + " bytes, expected " + std::to_string(want));
    if (size - data_offset > want) fail(path, "file has " + std::to_string(size - data_offset - want) + " bytes after the array");
    read_exact(path, data_offset, want, v.data, progress);
    if (order == '>' && scalar_type_size(v.type) > 1) byteswap_all(v);
    if (!fortran) {
        dense_strides(v);
    } else {
        int64_t st = 1;  // NumPy axis i (grid axis d-1-i) has stride prod shape[0..i)
        for (size_t i = 0; i < shape.size(); ++i) {
            v.stride[shape.size() - 1 - i] = st;
            st *= shape[i];
        }
    }
    return v;
}

Volume read_nrrd(const std::string& path, const ReadProgress& progress) {
    const uint64_t size = file_size(path);
    std::ifstream in(path, std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || line.rfind("NRRD000", 0) != 0) fail(path, "not a NRRD file (no NRRD000x magic)");
    std::map<std::string, std::string> fields;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) break;  // end of header; attached data follows
        if (line[0] == '#') continue;
        const auto colon = line.find(": ");
        if (colon == std::string::npos) {
            if (line.find(":=") != std::string::npos) continue;  // key/value pairs
            fail(path, "bad header line '" + line + "'");
        }
        fields[lower(trim(line.substr(0, colon)))] = trim(line.substr(colon + 2));
    }
    const uint64_t header_end = in.eof() ? size : static_cast<uint64_t>(in.tellg());
    auto need = [&](const std::string& key) {
        const auto it = fields.find(key);
        if (it == fields.end()) fail(path, "header has no '" + key + "' field");
        return it->second;
    };
    auto numbers = [&](const std::string& key, const std::string& text) {
        std::vector<double> out;
        std::stringstream ss(text);
        for (std::string w; ss >> w;) {
            if (w == "nan" || w == "NaN") {
                out.push_back(std::nan(""));
                continue;
            }
            try {
                size_t used = 0;
                out.push_back(std::stod(w, &used));
                if (used != w.size()) throw std::invalid_argument(w);
            } catch (const std::exception&) {
                fail(path, "bad number '" + w + "' in '" + key + "'");
            }
        }
        return out;
    };
    Volume v;
    try {
        v.type = parse_scalar_type(need("type"));
    } catch (const std::invalid_argument& e) {
        fail(path, e.what());
    }
    const auto dim = numbers("dimension", need("dimension"));
    const auto sizes = numbers("sizes", need("sizes"));
    if (dim.size() != 1 || dim[0] != static_cast<double>(sizes.size())) fail(path, "'dimension' does not match 'sizes'");
    std::vector<int64_t> dims;
    for (double s : sizes) {
        if (s != std::floor(s) || s < 1 || s > 1e13) fail(path, "bad size in 'sizes'");
        dims.push_back(static_cast<int64_t>(s));
    }
    v.shape = checked_shape(path, dims, v.type);
    if (fields.count("spacings")) {
        const auto sp = numbers("spacings", fields["spacings"]);
        if (sp.size() != dims.size()) fail(path, "'spacings' has " + std::to_string(sp.size()) + " values for " + std::to_string(dims.size()) + " axes");
        for (size_t a = 0; a < sp.size(); ++a)
            if (std::isfinite(sp[a])) v.shape.spacing[a] = sp[a];
    }
    if (fields.count("space directions")) {
        // Axis-aligned directions only: the vector's length is the spacing.
        std::stringstream ss(fields["space directions"]);
        size_t a = 0;
        for (std::string w; ss >> w && a < dims.size(); ++a) {
            if (w == "none") continue;
            std::string vec = w;
            while (vec.back() != ')' && ss >> w) vec += w;
            for (char& c : vec)
                if (c == '(' || c == ')' || c == ',') c = ' ';
            double len2 = 0;
            for (double x : numbers("space directions", vec)) len2 += x * x;
            v.shape.spacing[a] = std::sqrt(len2);
        }
    }
    if (fields.count("space origin")) {
        std::string o = fields["space origin"];
        for (char& c : o)
            if (c == '(' || c == ')' || c == ',') c = ' ';
        const auto origin = numbers("space origin", o);
        for (size_t a = 0; a < origin.size() && a < dims.size(); ++a) v.shape.origin[a] = origin[a];
    }
    const std::string encoding = lower(fields.count("encoding") ? fields["encoding"] : "raw");
    const bool gzip = encoding == "gzip" || encoding == "gz";
    if (!gzip && encoding != "raw") fail(path, "unsupported encoding '" + encoding + "' (raw or gzip)");
    const std::string endian = lower(fields.count("endian") ? fields["endian"] : "little");
    if (endian != "little" && endian != "big") fail(path, "bad endian '" + endian + "'");
    const uint64_t want = byte_count(v);

    std::string data_path = path;
    uint64_t offset = header_end;
    if (fields.count("data file") || fields.count("datafile")) {
        const std::string name = fields.count("data file") ? fields["data file"] : fields["datafile"];
        const std::filesystem::path p(name);
        data_path = p.is_absolute() ? name : (std::filesystem::path(path).parent_path() / p).string();
        offset = 0;
    }
    const uint64_t data_size = file_size(data_path);
    if (offset > data_size) fail(data_path, "no data after the header");
    const uint64_t available = data_size - offset;
    if (fields.count("byte skip")) {
        const auto skip = numbers("byte skip", fields["byte skip"]);
        if (skip.size() != 1 || skip[0] < -1) fail(path, "bad 'byte skip'");
        if (skip[0] == -1) offset = data_size - std::min(data_size, want);  // the data ends the file
        else offset += static_cast<uint64_t>(skip[0]);
    }
    if (!gzip) {
        if (offset + want > data_size)
            fail(data_path, "truncated data: " + std::to_string(data_size > offset ? data_size - offset : 0) + " bytes, expected " + std::to_string(want));
        read_exact(data_path, offset, want, v.data, progress);
    } else {
        std::vector<std::byte> packed;
        read_exact(data_path, offset, available, packed, {});
        gunzip(data_path, packed, want, v.data, progress);
    }
    if ((endian == "big") == (std::endian::native == std::endian::little)) byteswap_all(v);
    dense_strides(v);
    return v;
}

Volume read_volume(const std::string& path, const std::vector<int64_t>& raw_dims, const std::string& raw_type, const ReadProgress& progress) {
    const std::string ext = lower(std::filesystem::path(path).extension().string());
    if (ext == ".nrrd" || ext == ".nhdr") return read_nrrd(path, progress);
    if (ext == ".npy") return read_npy(path, progress);
    if (raw_dims.empty() || raw_type.empty()) fail(path, "unknown format '" + ext + "': give --dims and --type for raw data, or use .nrrd, .nhdr, .npy");
    ScalarType t;
    try {
        t = parse_scalar_type(raw_type);
    } catch (const std::invalid_argument& e) {
        fail(path, e.what());
    }
    return read_raw(path, raw_dims, t, progress);
}

Volume expression_volume(const std::string& expression, const std::vector<int64_t>& dims, const std::vector<std::pair<double, double>>& bounds,
                         const ReadProgress& progress) {
    Volume v;
    v.type = ScalarType::f32;
    v.shape = checked_shape("--expr", dims, v.type);
    if (!bounds.empty() && bounds.size() != dims.size())
        throw std::runtime_error("--bounds: " + std::to_string(bounds.size()) + " ranges for " + std::to_string(dims.size()) + " axes");
    for (size_t a = 0; a < dims.size(); ++a) {
        const auto [lo, hi] = bounds.empty() ? std::pair(-1.0, 1.0) : bounds[a];
        v.shape.origin[a] = lo;
        v.shape.spacing[a] = dims[a] > 1 ? (hi - lo) / static_cast<double>(dims[a] - 1) : 1.0;
    }
    dense_strides(v);
    v.data.resize(byte_count(v));
    double var[kMaxGridDim] = {};
    mu::Parser parser;
    try {
        const char* names[kMaxGridDim] = {"x", "y", "z", "t", "u", "v"};
        for (int a = 0; a < kMaxGridDim; ++a) parser.DefineVar(names[a], &var[a]);
        parser.SetExpr(expression);
        parser.Eval();
    } catch (const mu::Parser::exception_type& e) {
        throw std::runtime_error("--expr: " + e.GetMsg());
    }
    auto* out = reinterpret_cast<float*>(v.data.data());
    const int d = v.shape.dim;
    std::array<int64_t, kMaxGridDim> i{};
    const int64_t total = v.shape.num_vertices();
    for (int64_t n = 0; n < total; ++n) {
        for (int a = 0; a < d; ++a) var[a] = v.shape.origin[a] + v.shape.spacing[a] * static_cast<double>(i[a]);
        out[n] = static_cast<float>(parser.Eval());
        for (int a = 0; a < d && ++i[a] == v.shape.size[a]; ++a) i[a] = 0;
        if (progress && ((n + 1) % 65536 == 0 || n + 1 == total)) progress(n + 1, total);
    }
    return v;
}

}  // namespace isohull
