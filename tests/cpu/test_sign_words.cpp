// The sign words of the CPU extractor against the definition: a value is missing when it is
// NaN or infinite, else positive when double(value) >= iso; each path (vectorized float rows, bytes packed
// into words, any stride) on lengths around the word size.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "host/cpu/sign_words.hpp"

namespace isohull {
namespace {

template <class T>
std::vector<T> values_around(double iso, size_t n, std::mt19937_64& rng) {
    std::vector<T> v(n);
    std::uniform_int_distribution<int> pick(0, 9);
    for (auto& x : v) {
        const int k = pick(rng);
        double d = iso + std::uniform_real_distribution<double>(-3, 3)(rng);
        if (k == 0) d = iso;  // on the isovalue
        if (k == 1) d = std::nextafter(iso, -1e300);
        if constexpr (std::is_floating_point_v<T>) {
            if (k == 2) d = std::numeric_limits<double>::quiet_NaN();
            if (k == 3) d = (rng() & 1) ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
            x = static_cast<T>(d);
        } else {
            const double lo = static_cast<double>(std::numeric_limits<T>::min()), hi = static_cast<double>(std::numeric_limits<T>::max());
            x = static_cast<T>(std::clamp(std::round(d), lo, hi));
        }
    }
    return v;
}

// Each vectorized float path the processor can run gives the words and state of classify_row
// (which the caller checks against the definition), whichever of them classify_row picked.
void expect_float_paths_agree(const float* data, int64_t n, const Threshold<float>& threshold, const RowSigns& expected,
                              const std::vector<uint64_t>& positive, const std::vector<uint64_t>& missing) {
    auto check = [&](const char* path, auto classify) {
        std::vector<uint64_t> p(positive.size(), ~uint64_t(0)), m(missing.size(), ~uint64_t(0));
        const RowSigns got = classify(data, n, threshold, p.data(), m.data());
        EXPECT_EQ(p, positive) << path << " n " << n;
        EXPECT_EQ(m, missing) << path << " n " << n;
        EXPECT_EQ(got.state, expected.state) << path;
        EXPECT_EQ(got.has_nan, expected.has_nan) << path;
    };
#if defined(__SSE2__)
    check("sse2", classify_float_row_sse2);
#endif
#if defined(ISOHULL_FLOAT_ROW_AVX2)
    if (processor_has_avx2()) check("avx2", classify_float_row_avx2);
#endif
}

template <class T>
void check_rows(double iso) {
    std::mt19937_64 rng(7);
    for (int64_t n : {1, 3, 4, 5, 63, 64, 65, 127, 130, 257}) {
        for (int64_t stride : {1, 3}) {
            for (int uniform = 0; uniform < 3; ++uniform) {
                std::vector<T> data = values_around<T>(iso, static_cast<size_t>(n * stride), rng);
                if (uniform == 1)  // all above the isovalue, where the type reaches it
                    for (auto& x : data)
                        x = static_cast<T>(std::clamp(iso + 1, static_cast<double>(std::numeric_limits<T>::lowest()), static_cast<double>(std::numeric_limits<T>::max())));
                if (uniform == 2)
                    for (auto& x : data) x = std::numeric_limits<T>::lowest();
                const int64_t words = (n + 63) / 64;
                std::vector<uint8_t> bytes(static_cast<size_t>(words) * 64, 0);
                std::vector<uint64_t> positive(words, ~uint64_t(0)), missing(words, ~uint64_t(0));
                const RowSigns got = classify_row(data.data(), n, stride, Threshold<T>(iso), bytes.data(), positive.data(), missing.data());
                if constexpr (std::is_same_v<T, float>)
                    if (stride == 1) expect_float_paths_agree(data.data(), n, Threshold<T>(iso), got, positive, missing);
                bool any_pos = false, any_neg = false, any_nan = false;
                for (int64_t x = 0; x < words * 64; ++x) {
                    const bool p = (positive[x / 64] >> (x % 64)) & 1;
                    if (x >= n) {
                        EXPECT_FALSE(p) << "bit past the row, n " << n << " x " << x;
                        continue;
                    }
                    const T v = data[x * stride];
                    const bool nan = !std::isfinite(static_cast<double>(v));
                    EXPECT_EQ(p, !nan && static_cast<double>(v) >= iso) << "n " << n << " stride " << stride << " x " << x << " value " << +v;
                    if constexpr (std::is_floating_point_v<T>) {
                        EXPECT_EQ(((missing[x / 64] >> (x % 64)) & 1) != 0, nan);
                    }
                    any_nan |= nan;
                    any_pos |= !nan && p;
                    any_neg |= !nan && !p;
                }
                EXPECT_EQ(got.has_nan, any_nan);
                EXPECT_EQ(got.state, any_nan || (any_pos && any_neg) ? kRowMixed : any_pos ? kPositive : kNegative) << "n " << n;
            }
        }
    }
}

TEST(SignWords, RowsOfEveryTypeMatchTheDefinition) {
    for (double iso : {0.0, 0.5, -2.25, 1e-30}) {
        check_rows<float>(iso);
        check_rows<double>(iso);
        check_rows<int16_t>(iso);
        check_rows<uint16_t>(iso);
        check_rows<uint8_t>(iso);
        check_rows<int8_t>(iso);
        check_rows<uint32_t>(iso);
        check_rows<int32_t>(iso);
    }
    check_rows<uint8_t>(300.0);  // past the type's range: nothing positive
    check_rows<int8_t>(-300.0);  // below it: everything positive
}

TEST(SignWords, NanIsovalueMakesNothingPositive) {
    const std::vector<float> v = {0.f, 1.f, -1.f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()};
    std::vector<uint8_t> bytes(64, 0);
    uint64_t positive = ~uint64_t(0), missing = 0;
    const RowSigns s = classify_row(v.data(), 5, 1, Threshold<float>(std::nan("")), bytes.data(), &positive, &missing);
    EXPECT_EQ(positive, 0u);
    EXPECT_EQ(missing, 3u << 3);  // infinity and NaN
    EXPECT_EQ(s.state, kRowMixed);
}

TEST(SignWords, ShiftsAcrossWords) {
    const uint64_t row[2] = {0x8000000000000001u, 0x3u};
    EXPECT_EQ(next_vertex_bits(row, 0, 2), 0xC000000000000000u);  // vertex 64 moves in at the top
    EXPECT_EQ(next_vertex_bits(row, 1, 2), 0x1u);
    EXPECT_EQ(previous_vertex_bits(row, 0), 0x2u);
    EXPECT_EQ(previous_vertex_bits(row, 1), 0x7u);  // vertex 63 moves in at the bottom
    EXPECT_EQ(bits_below(70, 0), ~uint64_t(0));
    EXPECT_EQ(bits_below(70, 1), 0x3Fu);
    EXPECT_EQ(bits_below(64, 1), 0u);
}

}  // namespace
}  // namespace isohull
