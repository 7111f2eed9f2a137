// Layer levels (ExtractOptions::layer_levels): a d-dimensional field read as the paper's lifted
// field F(x, k) = f(x) - l_k over a last axis of stride 0, with none of it stored. Checked
// against the extraction of its signs written out (what the Vulkan backend is given), vertex
// positions against the documented rule, every mesh validated.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <isohull/core/axis_coordinates.hpp>
#include <isohull/cpu/extract.hpp>

#include "support/fields.hpp"
#include "support/mesh_compare.hpp"

namespace isohull {
namespace {

using test::layered_view;
using test::same_mesh;
using test::shape_of;
using test::valid_mesh;

// The signs of the layered field, stored: +1 / -1 by the documented rule, NaN where f is NaN or
// infinite (missing).
template <class T>
std::vector<double> stored_signs(const ScalarField& view, const std::vector<double>& levels, bool below) {
    const GridShape& s = view.shape;
    std::vector<double> out(static_cast<size_t>(s.num_vertices()));
    for (int64_t i = 0; i < s.num_vertices(); ++i) {
        int64_t rest = i, offset = 0, k = 0;
        for (int a = 0; a < s.dim; ++a) {
            const int64_t c = rest % s.size[a];
            rest /= s.size[a];
            offset += c * view.stride[a];
            if (a == s.dim - 1) k = c;
        }
        const auto v = static_cast<double>(static_cast<const T*>(view.data)[offset]);
        const bool positive = v >= levels[static_cast<size_t>(k)];
        out[static_cast<size_t>(i)] = !std::isfinite(v) ? NAN : positive != below ? 1.0 : -1.0;
    }
    return out;
}

// Where the documented rule puts vertex v: on an edge of layer k at level k, on a last-axis
// edge where value - level is 0; origin + spacing * (index + t).
template <class T>
std::vector<float> rule_position(const ScalarField& view, const std::vector<double>& levels, uint64_t edge) {
    const GridShape& s = view.shape;
    const int d = s.dim;
    const int axis = static_cast<int>(edge % static_cast<uint64_t>(d));
    std::array<int64_t, kMaxGridDim> index{};
    uint64_t rest = edge / static_cast<uint64_t>(d);
    int64_t offset = 0;
    for (int a = 0; a < d; ++a) {
        index[a] = static_cast<int64_t>(rest % static_cast<uint64_t>(s.size[a]));
        rest /= static_cast<uint64_t>(s.size[a]);
        offset += index[a] * view.stride[a];
    }
    const T* data = static_cast<const T*>(view.data);
    const auto k = static_cast<size_t>(index[d - 1]);
    const auto iso = static_cast<float>(levels[k]), a_val = static_cast<float>(data[offset]);
    const auto b_val = static_cast<float>(data[offset + view.stride[axis]]);
    float t;
    if (axis < d - 1) {
        t = (iso - a_val) / (b_val - a_val);
    } else {
        const float A = a_val - iso, B = b_val - static_cast<float>(levels[k + 1]);
        t = A != B ? A / (A - B) : 0.0f;
    }
    std::vector<float> p(static_cast<size_t>(d));
    for (int a = 0; a < d; ++a)
        p[static_cast<size_t>(a)] = static_cast<float>(s.origin[a]) + static_cast<float>(s.spacing[a]) * (static_cast<float>(index[a]) + (a == axis ? t : 0.0f));
    return p;
}

template <class T>
void expect_layers_match_stored_signs(const GridShape& shape, const std::vector<T>& values, const std::vector<double>& levels, bool below,
                                      const std::string& what) {
    const ScalarField view = layered_view(ScalarField::dense(shape, test::scalar_type_of<T>(), values.data()), static_cast<int64_t>(levels.size()));
    const ExtractOptions options{.layer_levels = levels, .layers_below = below};
    const Mesh m = extract_cpu(view, options);
    const std::vector<double> signs = stored_signs<T>(view, levels, below);
    const Mesh want = extract_cpu(ScalarField::dense(view.shape, ScalarType::f64, signs.data()), {.isovalue = 0});
    ASSERT_EQ(m.simplices, want.simplices) << what;
    ASSERT_EQ(m.edge_of_vertex, want.edge_of_vertex) << what;
    ASSERT_EQ(m.positions.size(), want.positions.size()) << what;
    const int d = view.shape.dim;
    for (size_t v = 0; v < m.num_vertices(); ++v) {
        const std::vector<float> p = rule_position<T>(view, levels, m.edge_of_vertex[v]);
        ASSERT_EQ(0, std::memcmp(p.data(), m.positions.data() + v * d, p.size() * sizeof(float))) << what << ": vertex " << v;
    }
    std::vector<uint8_t> missing;
    for (double s : signs) missing.push_back(std::isnan(s));
    EXPECT_TRUE(valid_mesh(m, view.shape, missing)) << what;
    EXPECT_TRUE(same_mesh(extract_cpu(view, options, {.threads = 3}), m)) << what << ": 3 threads";
}

std::vector<double> increasing_levels(size_t n, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<double> l(n);
    double at = -0.8;
    for (auto& x : l) x = at += std::uniform_real_distribution<double>(0.05, 0.6)(rng);
    return l;
}

TEST(LayerLevels, EqualTheExtractionOfTheirStoredSigns) {
    // Fewer levels in more dimensions: the 5D and 6D lifted meshes' validation is the cost.
    const std::vector<std::pair<GridShape, size_t>> cases = {{shape_of({29}), 4}, {shape_of({13, 11}, test::Placement::skewed), 4}, {shape_of({9, 8, 7}), 3},
                                                             {shape_of({5, 4, 6, 3}), 2}};
    for (const auto& [s, most] : cases)
        for (size_t n = 2; n <= most; ++n)
            for (bool below : {false, true}) {
                const uint64_t seed = static_cast<uint64_t>(s.dim) * 100 + n * 10 + below;
                const std::string what = std::to_string(s.dim) + "D, " + std::to_string(n) + " levels" + (below ? ", below" : "");
                const std::vector<double> levels = increasing_levels(n, seed);
                expect_layers_match_stored_signs(s, test::random_values<double>(s, seed), levels, below, what + ", f64");
                expect_layers_match_stored_signs(s, test::random_values<float>(s, seed), levels, below, what + ", f32");
                auto holed = test::random_values<float>(s, seed);
                test::punch_nan(holed, 3, 17);
                for (size_t i = 7; i < holed.size(); i += 19) holed[i] = i % 2 ? HUGE_VALF : -HUGE_VALF;
                expect_layers_match_stored_signs(s, holed, levels, below, what + ", f32 with NaN and infinities");
                std::vector<int16_t> ints;
                for (double v : test::random_values<double>(s, seed)) ints.push_back(static_cast<int16_t>(std::lround(v * 100)));
                std::vector<double> int_levels;
                for (double l : levels) int_levels.push_back(l * 100);
                expect_layers_match_stored_signs(s, ints, int_levels, below, what + ", i16");
            }
}

// Two levels that are one float (a bipolar last-axis edge at t = 0) and a level past every value.
TEST(LayerLevels, LevelsOfOneFloatAndLevelsPastTheValues) {
    const GridShape s = shape_of({7, 6, 5});
    auto v = test::random_values<float>(s, 5);
    v[17] = 0.25f;
    const double f = 0.25, next = std::nextafter(0.25, 1.0);  // float(next) == 0.25f, and 0.25f < next
    ASSERT_EQ(static_cast<float>(next), 0.25f);
    expect_layers_match_stored_signs(s, v, {std::nextafter(f, 0.0), next}, false, "one float");
    expect_layers_match_stored_signs(s, v, {-0.5, 0.0, 7.0}, false, "past the values");
}

TEST(LayerLevels, BadLevelsAreRefused) {
    const GridShape s = shape_of({5, 4, 3});
    const auto v = test::random_values<float>(s, 1);
    const ScalarField f = ScalarField::dense(s, ScalarType::f32, v.data());
    const double two[] = {0.0, 0.5}, three[] = {0.0, NAN, 0.5};
    auto message = [](auto&& call) {
        try {
            call();
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message([&] { extract_cpu(f, {.layer_levels = two}); }), "2 layer levels for 3 layers along the last axis");
    EXPECT_EQ(message([&] { extract_cpu(layered_view(f, 3), {.layer_levels = three}); }), "layer level 1 is not finite");
    const GridShape line = shape_of({4});
    const float four[] = {0, 1, 2, 3};
    const double four_levels[] = {0, 1, 2, 3};
    EXPECT_EQ(message([&] { extract_cpu(ScalarField::dense(line, ScalarType::f32, four), {.layer_levels = four_levels}); }),
              "layer levels need a grid of two axes or more, not 1");
    EXPECT_EQ(message([&] { extract_cpu(layered_view(f, 2), {.layer_levels = two}, {.direct = true}); }),
              "the direct construction takes one isovalue, not layer levels");
}

// Layers with values of their own (a stride along the last axis), rectilinear and decreasing
// axes: the layered signs and the world finish agree with the stored signs' extraction.
TEST(LayerLevels, LayersWithTheirOwnValuesOnARectilinearMirroredGrid) {
    GridShape s = shape_of({6, 5, 4});
    s.coordinates[0] = {0, 0.1, 0.15, 0.5, 0.9, 1.0};
    s.spacing[1] = -0.5;
    const auto v = test::random_values<float>(s, 9);
    const ScalarField f = ScalarField::dense(s, ScalarType::f32, v.data());
    const double levels[] = {-0.3, 0.0, 0.2, 0.4};
    const Mesh m = extract_cpu(f, {.layer_levels = levels});
    std::vector<double> signs(v.size());
    for (size_t i = 0; i < v.size(); ++i) signs[i] = v[i] >= levels[i / 30] ? 1 : -1;
    const Mesh want = extract_cpu(ScalarField::dense(s, ScalarType::f64, signs.data()), {.isovalue = 0});
    EXPECT_EQ(m.simplices, want.simplices);  // the same orientation flip
    EXPECT_EQ(m.edge_of_vertex, want.edge_of_vertex);
    EXPECT_TRUE(valid_mesh(m, s));
    // Axis 0's coordinates: off an edge along it, a vertex sits on one of them.
    for (size_t i = 0; i < m.num_vertices(); ++i)
        if (m.edge_of_vertex[i] % 3 != 0) {
            const float x = m.positions[i * 3];
            EXPECT_TRUE(std::find(s.coordinates[0].begin(), s.coordinates[0].end(), static_cast<double>(x)) != s.coordinates[0].end() ||
                        std::count_if(s.coordinates[0].begin(), s.coordinates[0].end(), [&](double c) { return static_cast<float>(c) == x; }) == 1)
                << i;
        }
}

}  // namespace
}  // namespace isohull
