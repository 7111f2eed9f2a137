#include "io_support.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace isohull::io_detail {

namespace {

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

std::optional<std::pair<int64_t, int64_t>> wanted_layers(const std::string& path, const Volume& v, const ReadOptions& options) {
    if (!options.layers) return std::nullopt;
    const auto range = options.layers(v.shape);
    const int64_t n = v.shape.size[v.shape.dim - 1];
    if (!(0 <= range.first && range.first <= range.second && range.second < n))
        fail(path, "layers " + std::to_string(range.first) + " to " + std::to_string(range.second) + " asked for, of " + std::to_string(n));
    return range;
}

void read_layers_only(Volume& v, const std::pair<int64_t, int64_t>& layers, uint64_t& offset, uint64_t& bytes) {
    const uint64_t layer_bytes = bytes / static_cast<uint64_t>(v.shape.size[v.shape.dim - 1]);
    offset += static_cast<uint64_t>(layers.first) * layer_bytes;
    bytes = static_cast<uint64_t>(layers.second - layers.first + 1) * layer_bytes;
    hold_read_layers(v, layers);
}
void hold_read_layers(Volume& v, const std::pair<int64_t, int64_t>& layers) {
    v.first_layer = v.data_first_layer = layers.first;
    v.held_layers = layers.second - layers.first + 1;
}

void hold_layers(const std::string& path, Volume& v, const ReadOptions& options) {
    if (v.held_layers || !options.layers) return;
    const auto range = *wanted_layers(path, v, options);
    v.first_layer = range.first;
    v.held_layers = range.second - range.first + 1;
    v.data_first_layer = 0;
}

uint64_t file_size(const std::string& path) {
    std::error_code ec;
    const auto n = std::filesystem::file_size(path, ec);
    if (ec) fail(path, "cannot open file: " + ec.message());
    return n;
}

}  // namespace isohull::io_detail
