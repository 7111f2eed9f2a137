// The --expr front end: the input's first byte picks a tiny grid (1 to 3 axes of 1 to 5
// vertices, bounds from a few choices), the rest is the expression. expression_volume may
// refuse it (a std::exception: muparser's parse errors); when it samples it, every value must
// be the float that muparser evaluating the expression point by point gives, bit for bit
// (io/expression_sampler.hpp), and so must each of the sampler's ways alone (the hoisted plan,
// the whole expression by columns, muparser's bulk mode), whose differences the sampler's
// own check of a few hundred vertices would otherwise hide on a grid this small.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <muParser.h>

#include "expression_sampler.hpp"
#include "fuzz_support.hpp"
#include "support/muparser_reference.hpp"

namespace {

using namespace isohull;

void expect_same(const std::vector<float>& want, const float* got, const std::string& expression, const char* way) {
    for (size_t n = 0; n < want.size(); ++n)
        if (std::memcmp(&want[n], &got[n], sizeof(float)) != 0) {
            std::fprintf(stderr, "'%s' (%s): vertex %zu is %.9g, muparser gives %.9g\n", expression.c_str(), way, n, got[n], want[n]);
            std::abort();
        }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1 || size > 512) return -1;
    const uint8_t shape = data[0];
    const std::string expression(reinterpret_cast<const char*>(data) + 1, size - 1);
    const int dim = 1 + shape % 3;
    std::vector<int64_t> dims(dim);
    for (int a = 0; a < dim; ++a) dims[a] = 1 + (shape >> (2 + a)) % 5;
    static const std::pair<double, double> kBounds[4] = {{-1, 1}, {0, 1}, {-3.5, 2.25}, {1, -1}};
    const std::vector<std::pair<double, double>> bounds(dim, kBounds[(shape >> 6) & 3]);
    Volume v;
    try {
        v = expression_volume(expression, dims, bounds);
    } catch (const std::exception&) {
        return 0;  // refused in one line (muparser's parse errors)
    }
    std::vector<float> want;
    try {
        want = test::point_by_point(expression, v.shape);
    } catch (const mu::Parser::exception_type& e) {
        std::fprintf(stderr, "'%s': sampled, but muparser refuses it: %s\n", expression.c_str(), e.GetMsg().c_str());
        std::abort();
    }
    if (v.data.size() != want.size() * sizeof(float)) std::abort();
    expect_same(want, reinterpret_cast<const float*>(v.data.data()), expression, "expression_volume");
    std::vector<float> got(want.size());
    for (auto [way, name] : {std::pair(io_detail::SampleWay::hoisted, "hoisted plan"), std::pair(io_detail::SampleWay::whole, "whole expression"),
                             std::pair(io_detail::SampleWay::whole_muparser_only, "muparser alone")}) {
        std::fill(got.begin(), got.end(), 12345.0f);
        if (io_detail::sample_one_way(expression, v.shape, got.data(), 1, way)) expect_same(want, got.data(), expression, name);
    }
    return 0;
}
