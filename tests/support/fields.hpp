// Grids and scalar fields shared by the test suites (CPU, Vulkan, I/O, validation).
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull::test {

template <class T>
constexpr ScalarType scalar_type_of() {
    if constexpr (std::is_same_v<T, uint8_t>) return ScalarType::u8;
    else if constexpr (std::is_same_v<T, int8_t>) return ScalarType::i8;
    else if constexpr (std::is_same_v<T, uint16_t>) return ScalarType::u16;
    else if constexpr (std::is_same_v<T, int16_t>) return ScalarType::i16;
    else if constexpr (std::is_same_v<T, uint32_t>) return ScalarType::u32;
    else if constexpr (std::is_same_v<T, int32_t>) return ScalarType::i32;
    else if constexpr (std::is_same_v<T, float>) return ScalarType::f32;
    else return ScalarType::f64;
}

// Unit: origin 0, spacing 1. Skewed: origin and spacing differ per axis, so that a backend
// that mixed up axes or ignored the placement would write other positions.
enum class Placement { unit, skewed };

inline GridShape shape_of(std::initializer_list<int64_t> sizes, Placement placement = Placement::unit) {
    GridShape s;
    s.dim = static_cast<int>(sizes.size());
    int a = 0;
    for (int64_t n : sizes) {
        if (placement == Placement::skewed) {
            s.origin[a] = -0.5 * a;
            s.spacing[a] = 0.25 + 0.5 * a;
        }
        s.size[a++] = n;
    }
    return s;
}

// The cube [-1, 1]^d with n vertices per axis.
inline GridShape centered_cube(int dim, int64_t n) {
    GridShape s;
    s.dim = dim;
    for (int a = 0; a < dim; ++a) {
        s.size[a] = n;
        s.spacing[a] = 2.0 / static_cast<double>(n - 1);
        s.origin[a] = -1;
    }
    return s;
}

// Values uniform in [lo, hi) for floating types; for integer types, uniform over the whole type.
template <class T>
std::vector<T> random_values(const GridShape& s, uint64_t seed, double lo = -1, double hi = 1) {
    std::mt19937_64 rng(seed);
    std::vector<T> v(static_cast<size_t>(s.num_vertices()));
    for (auto& x : v) {
        if constexpr (std::is_floating_point_v<T>) x = std::uniform_real_distribution<T>(static_cast<T>(lo), static_cast<T>(hi))(rng);
        else x = static_cast<T>(rng());
    }
    return v;
}

// NaN at every `step`th value from `first`: cells around them are missing data.
template <class T>
void punch_nan(std::vector<T>& v, size_t first, size_t step) {
    for (size_t i = first; i < v.size(); i += step) v[i] = std::numeric_limits<T>::quiet_NaN();
}

// The squared distance of each vertex's position (origin + spacing * index) from `center`,
// in linear order (axis 0 fastest), over the axes from `first_axis` on. Its level sets are
// spheres, far from which whole rows have one sign; with first_axis = 1, cylinders along the
// rows, which have one sign each.
template <class T = double>
std::vector<T> squared_distance(const GridShape& s, const std::vector<double>& center = {}, int first_axis = 0) {
    std::vector<T> v(static_cast<size_t>(s.num_vertices()));
    for (int64_t i = 0; i < s.num_vertices(); ++i) {
        double r2 = 0;
        int64_t rest = i;
        for (int a = 0; a < s.dim; ++a) {
            const double x = s.origin[a] + s.spacing[a] * static_cast<double>(rest % s.size[a]) - (a < static_cast<int>(center.size()) ? center[a] : 0.0);
            rest /= s.size[a];
            if (a >= first_axis) r2 += x * x;
        }
        v[static_cast<size_t>(i)] = static_cast<T>(r2);
    }
    return v;
}

// f read as the lifted field of an interval volume (ExtractOptions::layer_levels): its grid
// with one more axis of `layers` (origin 0, spacing 1) and stride 0 along it.
inline ScalarField layered_view(const ScalarField& f, int64_t layers) {
    ScalarField v = f;
    const int d = f.shape.dim;
    v.shape.dim = d + 1;
    v.shape.size[d] = layers;
    v.shape.origin[d] = 0;
    v.shape.spacing[d] = 1;
    v.stride[d] = 0;
    return v;
}

}  // namespace isohull::test
