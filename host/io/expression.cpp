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
    v.data = VolumeData::allocate(byte_count(v), "--expr's samples");
    sample_expression(expression, v.shape, reinterpret_cast<float*>(v.data.writable()), options.threads, options.progress);
    return v;
}

}  // namespace isohull
