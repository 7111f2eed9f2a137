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

// Exactly, for the whole parts below 10^9 that put_float asks for.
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

// The bits of the least float at or above 10^j, for -44 <= j <= 39 (at index j + 44; for
// 10^39, above every float, infinity's): a float x >= 0 is at least 10^j exactly when its bits
// are at least these. Made exactly with rational arithmetic (Python's fractions), by a binary
// search over the bit patterns.
inline constexpr uint32_t kPow10Floor[84] = {
    0x00000008, 0x00000048, 0x000002ca, 0x00001be1, 0x000116c3, 0x000ae398, 0x006ce3ef, 0x02081ceb,
    0x03aa2425, 0x0554ad2e, 0x0704ec3d, 0x08a6274c, 0x0a4fb11f, 0x0c01ceb4, 0x0da24260, 0x0f4ad2f8,
    0x10fd87b6, 0x129e74d2, 0x14461207, 0x15f79688, 0x179abe15, 0x19416d9b, 0x1af1c901, 0x1c971da1,
    0x1e3ce509, 0x1fec1e4b, 0x219392ef, 0x233877ab, 0x24e69595, 0x26901d7d, 0x283424dd, 0x29e12e14,
    0x2b8cbccd, 0x2d2fec00, 0x2edbe6ff, 0x30897060, 0x322bcc78, 0x33d6bf95, 0x358637be, 0x3727c5ad,
    0x38d1b718, 0x3a83126f, 0x3c23d70b, 0x3dcccccd, 0x3f800000, 0x41200000, 0x42c80000, 0x447a0000,
    0x461c4000, 0x47c35000, 0x49742400, 0x4b189680, 0x4cbebc20, 0x4e6e6b28, 0x501502f9, 0x51ba43b8,
    0x5368d4a6, 0x551184e8, 0x56b5e621, 0x58635faa, 0x5a0e1bca, 0x5bb1a2bd, 0x5d5e0b6c, 0x5f0ac724,
    0x60ad78ec, 0x6258d727, 0x64078679, 0x65a96817, 0x6753c21c, 0x69045952, 0x6aa56fa6, 0x6c4ecb90,
    0x6e013f3a, 0x6fa18f08, 0x7149f2ca, 0x72fc6f7d, 0x749dc5ae, 0x7645371a, 0x77f684e0, 0x799a130c,
    0x7b4097cf, 0x7cf0bdc3, 0x7e96769a, 0x7f800000};

// The nine significant digits of x = m * 2^e > 0 (of bits |x|) rounded as printf rounds them,
// and x's decimal exponent.
inline Decimal decimal(uint32_t magnitude, uint32_t m, int e) {
    // floor(log10(2^floor(log2 x))): x's decimal exponent or one less, which the bits of
    // 10^(k + 1) settle; then x * 10^(8 - k) has nine digits before the point, never ten (which
    // cost a division and a branch as random as the data).
    int k = (e + 31 - std::countl_zero(m)) * 78913 >> 18;
    k += magnitude >= kPow10Floor[k + 45];
    // Up when the rest is above half, or half and the digits odd (printf rounds ties to even);
    // without branches: which case comes is as random as the data.
    const int q = 8 - k;
    uint64_t n;
    if (q >= 0 && q <= 17 && e + q < 0) {  // most coordinates: scale's first case, below 2^-(e + q)
        const uint64_t p = m * static_cast<uint64_t>(kPow5[q]);
        const int sh = -(e + q);                                        // 0 < sh < 38: whole >= 10^8, p < 2^64
        const uint64_t whole = p >> sh, rest = p << (64 - sh);          // the rest's bits on top
        n = whole + (rest + (whole & 1) > (uint64_t(1) << 63));         // no overflow: rest <= 2^64 - 2^(64 - sh)
    } else {
        const Scaled s = scale(m, e, q);
        n = s.whole + (s.rest + (s.whole & 1) > s.half);
    }
    const bool carry = n == 1000000000;  // 999999999.5 and above: 10^9, one digit more
    n = carry ? 100000000 : n;
    return {static_cast<uint32_t>(n), k + carry};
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
    const auto [n, k] = decimal(bits & 0x7fffffff, biased ? fraction | (uint32_t(1) << 23) : fraction, (biased ? static_cast<int>(biased) : 1) - 150);
    const char first = static_cast<char>('0' + n / 100000000);
    const uint64_t rest = eight_digits(n % 100000000);
    const int digits = 9 - static_cast<int>(static_cast<unsigned>(std::countl_zero(rest)) / 8);  // without the trailing zeros, which %g drops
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
