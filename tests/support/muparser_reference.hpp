// The reference for the --expr sampler (host/io/expression_sampler.hpp), for its tests and its
// fuzz target: what expression_volume did before the sampler, one muparser Eval a vertex.
#pragma once

#include <muParser.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull::test {

// f(x, y, z, t, u, v) at every vertex of s, axis 0 fastest, as floats; muparser's exceptions pass.
inline std::vector<float> point_by_point(const std::string& expression, const GridShape& s) {
    double var[kMaxGridDim] = {};
    mu::Parser parser;
    const char* names[kMaxGridDim] = {"x", "y", "z", "t", "u", "v"};
    for (int a = 0; a < kMaxGridDim; ++a) parser.DefineVar(names[a], &var[a]);
    parser.SetExpr(expression);
    parser.Eval();
    std::vector<float> out(static_cast<size_t>(s.num_vertices()));
    std::array<int64_t, kMaxGridDim> i{};
    for (size_t n = 0; n < out.size(); ++n) {
        for (int a = 0; a < s.dim; ++a) var[a] = s.origin[a] + s.spacing[a] * static_cast<double>(i[a]);
        out[n] = static_cast<float>(parser.Eval());
        for (int a = 0; a < s.dim && ++i[a] == s.size[a]; ++a) i[a] = 0;
    }
    return out;
}

}  // namespace isohull::test
