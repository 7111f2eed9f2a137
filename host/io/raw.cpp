#include <isohull/io/volume.hpp>

#include <bit>

#include "io_support.hpp"

namespace isohull {

using namespace io_detail;

Volume read_raw(const std::string& path, const std::vector<int64_t>& dims, ScalarType type, const ReadOptions& options) {
    Volume v;
    v.type = type;
    v.shape = checked_shape(path, dims, type);
    const uint64_t want = byte_count(v), have = file_size(path);
    if (have != want)
        fail(path, "file has " + std::to_string(have) + " bytes, expected " + std::to_string(want) + " for the given --dims and --type");
    uint64_t offset = 0, bytes = want;
    if (const auto layers = wanted_layers(path, v, options)) read_layers_only(v, *layers, offset, bytes);
    v.data = read_samples(path, offset, bytes, scalar_type_size(type), std::endian::native != std::endian::little, options);
    dense_strides(v);
    return v;
}

}  // namespace isohull
