#include <isohull/io/volume.hpp>

#include <bit>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "io_support.hpp"

namespace isohull {

using namespace io_detail;

namespace {

// What the header dictionary says, and where the array starts.
struct NpyHeader {
    ScalarType type = ScalarType::u8;
    char order = '<';            // '<', '>', '|' or '='
    bool fortran = false;
    std::vector<int64_t> shape;  // NumPy's order: the last axis is the fastest in C order
    uint64_t data_offset = 0;
};

// The magic, the version and the header dictionary's text; sets h.data_offset.
std::string header_text(const std::string& path, uint64_t size, NpyHeader& h) {
    std::ifstream in(path, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0) fail(path, "not a .npy file (bad magic)");
    const int major = static_cast<unsigned char>(magic[6]);
    if (major < 1 || major > 3) fail(path, "unsupported .npy version " + std::to_string(major));
    // Version 1 has a 2-byte header length, later versions a 4-byte one (little endian).
    unsigned char len[4] = {};
    in.read(reinterpret_cast<char*>(len), major == 1 ? 2 : 4);
    const uint32_t header_len =
        major == 1 ? (len[0] | len[1] << 8) : (len[0] | len[1] << 8 | len[2] << 16 | static_cast<uint32_t>(len[3]) << 24);
    h.data_offset = 8 + (major == 1 ? 2 : 4) + static_cast<uint64_t>(header_len);
    if (!in || header_len > (1u << 20) || h.data_offset > size) fail(path, "truncated .npy header");
    std::string text(header_len, '\0');
    in.read(text.data(), header_len);
    return text;
}

// The dictionary is a Python literal; the three keys are found by name rather than parsed.
NpyHeader parse_header(const std::string& path, uint64_t size) {
    NpyHeader h;
    const std::string text = header_text(path, size, h);
    auto field = [&](const std::string& key) {
        const auto k = text.find("'" + key + "'");
        if (k == std::string::npos) fail(path, ".npy header has no '" + key + "'");
        return text.substr(text.find(':', k) + 1);
    };
    std::string descr = field("descr");
    descr = descr.substr(descr.find('\'') + 1);
    descr = descr.substr(0, descr.find('\''));
    const std::string order = trim(field("fortran_order"));
    if (order.rfind("True", 0) != 0 && order.rfind("False", 0) != 0) fail(path, "bad .npy fortran_order (True or False)");
    h.fortran = order.rfind("True", 0) == 0;
    std::string shape_text = field("shape");
    shape_text = shape_text.substr(shape_text.find('(') + 1);
    shape_text = shape_text.substr(0, shape_text.find(')'));
    std::stringstream ss(shape_text);
    for (std::string item; std::getline(ss, item, ',');) {
        item = trim(item);
        if (item.empty()) continue;  // the trailing comma of a 1-tuple
        const auto n = whole_int(item);
        if (!n) fail(path, "bad .npy shape '" + shape_text + "'");
        h.shape.push_back(*n);
    }
    if (descr.size() < 3) fail(path, "bad .npy dtype '" + descr + "'");
    h.order = descr[0];
    static const std::map<std::string, ScalarType> kinds = {{"u1", ScalarType::u8},  {"i1", ScalarType::i8},  {"u2", ScalarType::u16},
                                                            {"i2", ScalarType::i16}, {"u4", ScalarType::u32}, {"i4", ScalarType::i32},
                                                            {"f4", ScalarType::f32}, {"f8", ScalarType::f64}};
    const auto kind = kinds.find(descr.substr(1));
    if (kind == kinds.end() || (h.order != '<' && h.order != '>' && h.order != '|' && h.order != '='))
        fail(path, "unsupported .npy dtype '" + descr + "' (u1, i1, u2, i2, u4, i4, f4, f8)");
    h.type = kind->second;
    return h;
}

}  // namespace

Volume read_npy(const std::string& path, const ReadOptions& options) {
    const uint64_t size = file_size(path);
    const NpyHeader h = parse_header(path, size);
    Volume v;
    v.type = h.type;
    // Grid axis a is NumPy axis d-1-a, so axis 0 is the fastest in C order.
    const std::vector<int64_t> dims(h.shape.rbegin(), h.shape.rend());
    v.shape = checked_shape(path, dims, v.type);
    const uint64_t want = byte_count(v), have = size - h.data_offset;
    if (have < want) fail(path, "truncated data: " + std::to_string(have) + " bytes, expected " + std::to_string(want));
    if (have > want) fail(path, "file has " + std::to_string(have - want) + " bytes after the array");
    const bool swap = h.order == (std::endian::native == std::endian::little ? '>' : '<');
    uint64_t offset = h.data_offset, bytes = want;
    const auto layers = wanted_layers(path, v, options);
    const size_t width = scalar_type_size(v.type);
    if (!h.fortran) {
        if (layers) read_layers_only(v, *layers, offset, bytes);
        v.data = read_samples(path, offset, bytes, width, swap, options);
        dense_strides(v);
    } else {
        // Fortran order: the grid's last axis (NumPy's first) is the fastest, so the layers
        // asked for are a piece of every row along it, gathered into a buffer of their own.
        const auto n0 = static_cast<uint64_t>(h.shape[0]);
        int64_t kept = static_cast<int64_t>(n0);
        if (layers) {
            kept = layers->second - layers->first + 1;
            const uint64_t rows = want / width / n0;
            v.data = read_row_pieces(path, offset, rows, n0 * width, static_cast<uint64_t>(layers->first) * width, static_cast<uint64_t>(kept) * width, width,
                                     swap, options);
            hold_read_layers(v, *layers);
        } else {
            v.data = read_samples(path, offset, bytes, width, swap, options);
        }
        int64_t st = 1;  // NumPy axis i (grid axis d-1-i) has stride prod shape[0..i), axis 0 as held
        for (size_t i = 0; i < h.shape.size(); ++i) {
            v.stride[h.shape.size() - 1 - i] = st;
            st *= i == 0 ? kept : h.shape[i];
        }
    }
    hold_layers(path, v, options);
    return v;
}

}  // namespace isohull
