// The labeling rule, written once for every backend: a grid vertex is positive when
// double(value) >= isovalue (the paper's perturbation: no vertex lies on the surface), and a
// value that is not finite (NaN, +inf, -inf) is missing: an infinite value has no place to
// interpolate to (between -inf and +inf every crossing would be NaN), and in data it marks an
// overflow or a fill as often as NaN does. Each backend compares values in their own type against a threshold
// derived here, so that one compare gives exactly that rule.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace isohull {

// A vertex's sign: negative or positive, or missing (NaN or infinite; never positive then).
inline constexpr uint8_t kNegative = 0, kPositive = 1, kMissing = 2;

// The isovalue as a threshold of the values' own type: for floats the smallest float >= iso
// (a NaN isovalue gives a NaN threshold: nothing is positive), for integers ceil(iso), with
// `none` / `all` when it lies past the type's range.
template <class T>
struct Threshold {
    T value{};
    bool none = false, all = false;
    explicit Threshold(double iso) {
        if constexpr (std::is_same_v<T, double>) {
            value = iso;
        } else if constexpr (std::is_same_v<T, float>) {
            float f = static_cast<float>(iso);
            if (static_cast<double>(f) < iso) f = std::nextafter(f, std::numeric_limits<float>::infinity());
            value = f;
            none = std::isnan(iso);
        } else {
            const double c = std::ceil(iso);
            // c <= max, written so that it stays exact where max has no double (int64: 2^63 - 1).
            none = std::isnan(iso) || !(c < static_cast<double>(std::numeric_limits<T>::max()) + 1.0);
            all = !none && c <= static_cast<double>(std::numeric_limits<T>::min());
            if (!none && !all) value = static_cast<T>(c);
        }
    }
    uint8_t sign(T v) const {
        if constexpr (std::is_floating_point_v<T>) {
            // v - v is NaN for NaN and for either infinity, 0 for every finite v. A NaN
            // isovalue: nothing positive.
            if (v - v != 0) return kMissing;
            return !none && v >= value ? kPositive : kNegative;
        } else {
            return static_cast<uint8_t>(all || (!none && v >= value) ? kPositive : kNegative);
        }
    }
};

// For code that widens every integer type to 64 bits before comparing (the Vulkan shaders):
// `int64_t(value) >= widened_integer_threshold(iso)` is the rule above.
inline int64_t widened_integer_threshold(double iso) {
    const Threshold<int64_t> t(iso);
    return t.none ? std::numeric_limits<int64_t>::max() : t.all ? std::numeric_limits<int64_t>::min() : t.value;
}

}  // namespace isohull
