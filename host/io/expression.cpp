#include <isohull/io/volume.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "expression_sampler.hpp"
#include "io_support.hpp"

namespace isohull {

using namespace io_detail;

namespace {

std::string number_text(double v) {
    char text[48];
    std::snprintf(text, sizeof text, "%.9g", v);
    return text;
}

}  // namespace

Volume expression_volume(const std::string& expression, const std::vector<int64_t>& dims, const std::vector<std::pair<double, double>>& bounds,
                         const ReadOptions& options) {
    Volume v;
    v.type = ScalarType::f32;
    v.shape = checked_shape("--expr", dims, v.type);
    if (!bounds.empty() && bounds.size() != dims.size())
        throw std::runtime_error("--bounds: " + std::to_string(bounds.size()) + " ranges for " + std::to_string(dims.size()) + " axes");
    for (size_t a = 0; a < dims.size(); ++a) {
        const auto [lo, hi] = bounds.empty() ? std::pair(-1.0, 1.0) : bounds[a];
        if (dims[a] > 1 && !(lo != hi && std::isfinite(hi - lo)))
            throw std::runtime_error("--bounds: axis " + std::to_string(a) + " runs from " + number_text(lo) + " to " + number_text(hi) + " (" +
                                     std::to_string(dims[a]) + " samples need two different, finite ends)");
        v.shape.origin[a] = lo;
        v.shape.spacing[a] = dims[a] > 1 ? (hi - lo) / static_cast<double>(dims[a] - 1) : 1.0;
    }
    dense_strides(v);
    GridShape sampled = v.shape;
    uint64_t offset = 0, bytes = byte_count(v);
    if (const auto layers = wanted_layers("--expr", v, options)) {
        // Those layers alone, at the whole grid's coordinates, double for double.
        read_layers_only(v, *layers, offset, bytes);
        const int last = v.shape.dim - 1;
        sampled.size[last] = v.held_layers;
        sampled.coordinates[last].resize(static_cast<size_t>(v.held_layers));
        for (int64_t k = 0; k < v.held_layers; ++k)
            sampled.coordinates[last][static_cast<size_t>(k)] = v.shape.origin[last] + v.shape.spacing[last] * static_cast<double>(v.first_layer + k);
    }
    v.data = VolumeData::allocate(bytes, "--expr's samples");
    sample_expression(expression, sampled, reinterpret_cast<float*>(v.data.writable()), options.threads, options.progress);
    return v;
}

}  // namespace isohull
