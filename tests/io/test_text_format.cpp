// The writers' number formatting (host/io/text_format.hpp) against printf, byte for byte: the
// text files must not change. Every one of the 2^32 float bit patterns was compared once with
// std::to_chars(double, general, 9) when put_float was written; these are the cases most likely
// to break, and a million random patterns, against snprintf itself.
#include <gtest/gtest.h>

#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "host/io/text_format.hpp"

namespace isohull::io_detail {
namespace {

std::string printf_text(float x) {
    char buf[64];
    return std::string(buf, static_cast<size_t>(std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x))));
}

// put_float's text; it checks on the way that nothing was written past kScratch.
std::string ours(float x) {
    char buf[kScratch + 8];
    std::memset(buf, '#', sizeof buf);
    const char* end = put_float(buf, x);
    for (size_t i = kScratch; i < sizeof buf; ++i) EXPECT_EQ(buf[i], '#') << "wrote past kScratch for " << printf_text(x);
    EXPECT_LE(end - buf, kMaxFloatChars);
    return std::string(buf, static_cast<size_t>(end - buf));
}

void expect_printf(float x) { ASSERT_EQ(ours(x), printf_text(x)) << "bits " << std::hex << std::bit_cast<uint32_t>(x); }

TEST(TextFormat, FloatsAsPrintfWritesThem) {
    for (float x : {0.0f, -0.0f, 1.0f, -1.0f, 0.1f, 1e-4f, 9.99999e-5f, 1e-5f, 123456789.0f, 999999999.0f, 1e9f, 0.5f, 100.0f, 1e38f,
                    std::numeric_limits<float>::max(), std::numeric_limits<float>::min(), std::numeric_limits<float>::denorm_min(),
                    std::numeric_limits<float>::lowest(), std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                    std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN()})
        expect_printf(x);
    for (int b = -149; b <= 127; ++b) {  // powers of two, and their neighbours: every binary exponent
        const float p = std::ldexp(1.0f, b);
        for (float x : {p, std::nextafter(p, 0.0f), std::nextafter(p, std::numeric_limits<float>::infinity())}) expect_printf(x), expect_printf(-x);
    }
    for (uint32_t bits = 0; bits < (1u << 23); bits += 997) expect_printf(std::bit_cast<float>(bits));  // denormals
    for (int i = 0; i <= 1 << 24; i += 4093) expect_printf(static_cast<float>(i));                       // integers
    for (float p = 1; p < 1e38f; p *= 10) {  // powers of ten and the floats beside them
        for (float x : {p, std::nextafter(p, 0.0f), std::nextafter(p, std::numeric_limits<float>::infinity()), 1 / p, std::nextafter(1 / p, 0.0f)}) expect_printf(x);
    }
    // Exact ties at the tenth digit (j / 8 above 10^6 ends in .125, .375, .625 or .875), which
    // printf rounds to even, and the values beside them.
    int ties = 0;
    for (int j = 8000000; j < 8000000 + 40000; ++j) {
        const float x = static_cast<float>(j) / 8;
        expect_printf(x);
        expect_printf(std::nextafter(x, 0.0f));
        ties += j % 2;
    }
    EXPECT_GT(ties, 0);
    std::mt19937 rng(7);
    for (int i = 0; i < 1000000; ++i) expect_printf(std::bit_cast<float>(static_cast<uint32_t>(rng())));
    std::uniform_real_distribution<float> coordinate(-300, 300);  // what mesh coordinates look like
    for (int i = 0; i < 200000; ++i) expect_printf(coordinate(rng));
}

TEST(TextFormat, UnsignedAsPrintfWritesThem) {
    auto expect = [](uint64_t v) {
        char want[32], got[kMaxUintChars + kScratch];
        const int n = std::snprintf(want, sizeof want, "%" PRIu64, v);
        ASSERT_EQ(std::string(got, static_cast<size_t>(put_uint(got, v) - got)), std::string(want, static_cast<size_t>(n))) << v;
    };
    for (uint64_t v = 0; v < 1000000; ++v) expect(v);
    for (uint64_t p = 1; p <= 1000000000000000000u; p *= 10) expect(p - 1), expect(p), expect(p + 1);
    for (int b = 0; b < 64; ++b) expect((uint64_t(1) << b) - 1), expect(uint64_t(1) << b);
    expect(std::numeric_limits<uint64_t>::max());
    std::mt19937_64 rng(3);
    for (int i = 0; i < 200000; ++i) expect(rng() >> (rng() % 64));
}

}  // namespace
}  // namespace isohull::io_detail
