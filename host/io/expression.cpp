#include <isohull/io/volume.hpp>

#include <muParser.h>

#include <stdexcept>

#include "io_support.hpp"

namespace isohull {

using namespace io_detail;

Volume expression_volume(const std::string& expression, const std::vector<int64_t>& dims, const std::vector<std::pair<double, double>>& bounds,
                         const ReadOptions& options) {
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
    v.data = VolumeData::allocate(byte_count(v));
    double var[kMaxGridDim] = {};
    mu::Parser parser;
    try {
        const char* names[kMaxGridDim] = {"x", "y", "z", "t", "u", "v"};
        for (int a = 0; a < kMaxGridDim; ++a) parser.DefineVar(names[a], &var[a]);
        parser.SetExpr(expression);
        parser.Eval();  // parse errors surface here, before the grid is walked
    } catch (const mu::Parser::exception_type& e) {
        throw std::runtime_error("--expr: " + e.GetMsg());
    }
    auto* out = reinterpret_cast<float*>(v.data.writable());
    const int d = v.shape.dim;
    std::array<int64_t, kMaxGridDim> i{};
    const int64_t total = v.shape.num_vertices();
    for (int64_t n = 0; n < total; ++n) {
        for (int a = 0; a < d; ++a) var[a] = v.shape.origin[a] + v.shape.spacing[a] * static_cast<double>(i[a]);
        out[n] = static_cast<float>(parser.Eval());
        for (int a = 0; a < d && ++i[a] == v.shape.size[a]; ++a) i[a] = 0;
        if (options.progress && ((n + 1) % 65536 == 0 || n + 1 == total)) options.progress(n + 1, total);
    }
    return v;
}

}  // namespace isohull
