#include "io_support.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace isohull::io_detail {

namespace {

// Progress reports come once per this many bytes read or decoded.
constexpr uint64_t kProgressChunk = uint64_t(64) << 20;

template <class T, class Parse>
std::optional<T> whole(const std::string& text, Parse parse) {
    try {
        size_t used = 0;
        const T x = parse(text, &used);
        if (used == text.size()) return x;
    } catch (const std::exception&) {  // std::invalid_argument, std::out_of_range
    }
    return std::nullopt;
}

}  // namespace

std::optional<double> whole_double(const std::string& text) {
    return whole<double>(text, [](const std::string& t, size_t* used) { return std::stod(t, used); });
}

std::optional<int64_t> whole_int(const std::string& text) {
    return whole<int64_t>(text, [](const std::string& t, size_t* used) { return std::stoll(t, used); });
}

void fail(const std::string& path, const std::string& what) { throw std::runtime_error(path + ": " + what); }

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::string lower_extension(const std::string& path) { return lower(std::filesystem::path(path).extension().string()); }

ScalarType scalar_type_in(const std::string& path, const std::string& name) {
    try {
        return parse_scalar_type(name);
    } catch (const std::invalid_argument& e) {
        fail(path, e.what());
    }
}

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
            // Output is full: one more byte coming out means the stream is longer than claimed.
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

}  // namespace isohull::io_detail
