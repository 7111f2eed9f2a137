// Numbers as text for the mesh writers, the same bytes as printf: floats as "%.9g" of the float
// widened to double (nine significant digits round-trip every float), and unsigned integers.
// A text file of a large mesh holds tens of millions of them: snprintf formats a float about
// ten times slower than put_float, and std::to_chars with a precision (Ryu printf, exact for
// doubles) about three times. put_float is exact too, but for floats only, whose 24-bit
// mantissas times a power of five fit in 64 bits for the common exponents (128 otherwise).
// Internal to isohull::io.
#pragma once

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>

namespace isohull::io_detail {

// The longest texts: "-1.17549435e-38" and "18446744073709551615". Both functions may write
// past their text (never past kScratch bytes from where they start), so that their copies have
// fixed sizes: a buffer holds the largest text it may receive plus kScratch.
inline constexpr int kMaxFloatChars = 15;
inline constexpr int kMaxUintChars = 20;
inline constexpr int kScratch = 32;

namespace text_detail {

using u128 = unsigned __int128;

template <int Base, size_t N>
constexpr std::array<u128, N> powers() {
    std::array<u128, N> p{};
    p[0] = 1;
    for (size_t i = 1; i < N; ++i) p[i] = p[i - 1] * Base;
    return p;
}
// The scalings put_float needs: 5^q for 0 <= q <= 53 and 10^q for 0 <= q <= 31, all below 2^128.
inline constexpr auto kPow5 = powers<5, 54>();
inline constexpr auto kPow10 = powers<10, 32>();

// m * 2^e * 10^q as its integer part and the rest below it, the rest as rest / (2 * half) (for
// the exact ties, which printf rounds to even). half is below 2^37, so that 20 * half fits.
struct Scaled {
    uint64_t whole, rest, half;
};

inline Scaled rest_of(uint64_t whole, bool zero, int cmp) { return {whole, zero ? 0u : cmp < 0 ? 1u : cmp == 0 ? 2u : 3u, 2}; }

// The integer part and rest below bit s of hi * 2^64 + lo, for 0 < s < 192.
inline Scaled shift_wide(u128 hi, uint64_t lo, int s) {
    if (s < 64) {
        const uint64_t r = lo & ((uint64_t(1) << s) - 1), half = uint64_t(1) << (s - 1);
        return rest_of(static_cast<uint64_t>(hi << (64 - s)) | (lo >> s), r == 0, r < half ? -1 : r == half ? 0 : 1);
    }
    if (s == 64) return rest_of(static_cast<uint64_t>(hi), lo == 0, lo < (uint64_t(1) << 63) ? -1 : lo == (uint64_t(1) << 63) ? 0 : 1);
    const u128 r = hi & ((u128(1) << (s - 64)) - 1), half = u128(1) << (s - 65);
    return rest_of(static_cast<uint64_t>(hi >> (s - 64)), r == 0 && lo == 0, r < half ? -1 : r == half && lo == 0 ? 0 : 1);
}

// Exactly, for the whole parts below 10^10 that put_float asks for.
inline Scaled scale(uint32_t m, int e, int q) {
    if (q >= 0 && q <= 17) {  // 5^17 < 2^40: m * 5^q in 64 bits, every float from 1e-9 up to 1e9
        const uint64_t p = m * static_cast<uint64_t>(kPow5[q]);
        const int sh = e + q;
        if (sh >= 0) return {p << sh, 0, 1};
        return {p >> -sh, p & ((uint64_t(1) << -sh) - 1), uint64_t(1) << (-sh - 1)};
    }
    if (q < 0) {  // only for x >= 2^30, where e >= 7: an integer divided by 10^-q
        const u128 x = u128(m) << e, d = kPow10[-q], r = x % d;
        return rest_of(static_cast<uint64_t>(x / d), r == 0, 2 * r < d ? -1 : 2 * r == d ? 0 : 1);
    }
    // m * 5^q (up to 24 + 124 bits) as hi * 2^64 + lo, times 2^(e + q) with e + q < 0 here.
    const u128 f = kPow5[q], low = u128(m) * static_cast<uint64_t>(f);
    const u128 hi = u128(m) * static_cast<uint64_t>(f >> 64) + (low >> 64);
    return shift_wide(hi, static_cast<uint64_t>(low), -(e + q));
}

// The eight decimal digits of r < 10^8 as byte values 0-9, the most significant in the lowest
// byte (first in memory), computed in a register: a digit buffer written bytewise and read back
// whole stalls store forwarding, which cost more than the rest of put_float.
inline uint64_t eight_digits(uint32_t r) {
    uint64_t v = (r / 10000) | (uint64_t(r % 10000) << 32);         // two 4-digit lanes
    const uint64_t hundreds = ((v * 10486) >> 20) & 0x0000007F0000007F;  // x / 100 for x < 43699
    v = hundreds | ((v - 100 * hundreds) << 16);                         // four 2-digit lanes
    const uint64_t tens = ((v * 103) >> 10) & 0x000F000F000F000F;        // x / 10 for x < 179
    return tens | ((v - 10 * tens) << 8);
}

inline constexpr uint64_t kZeros = 0x3030303030303030;  // '0' in every byte

struct Decimal {
    uint32_t digits;  // 10^8 <= digits < 10^9
    int exponent;
};

// The nine significant digits of x = m * 2^e > 0 rounded as printf rounds them, and x's decimal
// exponent.
inline Decimal decimal(uint32_t m, int e) {
    // k is x's decimal exponent or one less; x * 10^(8 - k) has nine or ten digits.
    int k = (e + 31 - std::countl_zero(m)) * 78913 >> 18;  // floor(log10(2^floor(log2 x)))
    const Scaled s = scale(m, e, 8 - k);
    // Ten digits: one more to drop, whose value joins the rest. Without branches: which case
    // comes is as random as the data.
    const bool ten = s.whole >= 1000000000;
    uint64_t n = ten ? s.whole / 10 : s.whole;
    const uint64_t dropped = s.whole - n * (ten ? 10 : 1), half = ten ? 10 * s.half : s.half;
    const bool up = 2 * s.half * dropped + s.rest + (n & 1) > half;  // above half, or half and odd
    k += ten;
    if (up && ++n == 1000000000) n = 100000000, ++k;
    return {static_cast<uint32_t>(n), k};
}

}  // namespace text_detail

// x as printf("%.9g", double(x)) writes it (in the default rounding mode), without the NUL.
inline char* put_float(char* out, float x) {
    using namespace text_detail;
    const auto bits = std::bit_cast<uint32_t>(x);
    *out = '-';
    out += bits >> 31;  // without a branch: signs are as random as the data
    const uint32_t biased = (bits >> 23) & 0xff, fraction = bits & 0x7fffff;
    if (biased == 0xff) return static_cast<char*>(std::memcpy(out, fraction ? "nan" : "inf", 3)) + 3;
    if (biased == 0 && fraction == 0) {
        *out = '0';
        return out + 1;
    }
    const auto [n, k] = decimal(biased ? fraction | (uint32_t(1) << 23) : fraction, (biased ? static_cast<int>(biased) : 1) - 150);
    const char first = static_cast<char>('0' + n / 100000000);
    const uint64_t rest = eight_digits(n % 100000000);
    const int digits = 9 - std::countl_zero(rest) / 8;  // without the trailing zeros, which %g drops
    const uint64_t text = rest + kZeros;
    if (k >= 0 && k < 9) {  // %f style: k + 1 digits, then the point and the rest if any
        out[0] = first;
        std::memcpy(out + 1, &text, 8);
        if (digits <= k + 1) return out + k + 1;
        const uint64_t after_point = text >> (8 * k);  // k < 8 here
        std::memcpy(out + k + 2, &after_point, 8);
        out[k + 1] = '.';
        return out + digits + 1;
    }
    if (k < 0 && k >= -4) {  // %f style: "0.", -k - 1 zeros, the digits
        std::memcpy(out, "0.000000", 8);
        out[1 - k] = first;
        std::memcpy(out + 2 - k, &text, 8);
        return out + 1 - k + digits;
    }
    out[0] = first;  // %e style, with an exponent of at least two digits
    out[1] = '.';
    std::memcpy(out + 2, &text, 8);
    out += digits > 1 ? digits + 1 : 1;
    out[0] = 'e';
    out[1] = k < 0 ? '-' : '+';
    const int exponent = k < 0 ? -k : k;
    out[2] = static_cast<char>('0' + exponent / 10);
    out[3] = static_cast<char>('0' + exponent % 10);
    return out + 4;
}

namespace text_detail {

inline constexpr char kPairs[201] = "0001020304050607080910111213141516171819202122232425262728293031323334353637383940414243444546474849"
                                    "5051525354555657585960616263646566676869707172737475767778798081828384858687888990919293949596979899";

// u < 100^(N + 1) < 2^27: its leading one or two digits, then N pairs, two digits a step
// (fmt's and jeaiii's way) from u / 100^N in fixed point with 57 bits after the point. The
// scale is rounded up, by less than one: the error, below u, grows by 100 a step and stays
// below 2^57 / 100 (10^8 * 100^3 < 2^57 / 100), too little to make any digit one too high
// (every u below 10^8 was compared with printf once). The leading group is one digit or two,
// copied from the pair table either way: one digit writes a byte too many, which the next
// pair overwrites or the caller ignores.
template <int N>
inline char* put_pairs(char* out, uint32_t u) {
    constexpr uint64_t one = uint64_t(1) << 57, mask = one - 1;
    constexpr uint64_t scale = [] {
        uint64_t p = 1;
        for (int i = 0; i < N; ++i) p *= 100;
        return one / p + (one % p != 0);
    }();
    uint64_t t = u * scale;
    const auto lead = static_cast<uint32_t>(t >> 57);
    const bool two = lead >= 10;
    std::memcpy(out, kPairs + 2 * lead + !two, 2);
    out += 1 + two;
    for (int i = 0; i < N; ++i) {
        t = (t & mask) * 100;
        std::memcpy(out, kPairs + 2 * (t >> 57), 2);
        out += 2;
    }
    return out;
}

}  // namespace text_detail

// v in decimal, as printf("%llu") writes it. A mesh's indices mostly have as many digits as
// the ones beside them, so that the branches on the length are predicted.
inline char* put_uint(char* out, uint64_t v) {
    using namespace text_detail;
    if (v >= 100000000) return std::to_chars(out, out + kMaxUintChars, v).ptr;  // beyond any mesh's indices
    const auto u = static_cast<uint32_t>(v);
    if (u < 10000) return u < 100 ? put_pairs<0>(out, u) : put_pairs<1>(out, u);
    return u < 1000000 ? put_pairs<2>(out, u) : put_pairs<3>(out, u);
}

}  // namespace isohull::io_detail
