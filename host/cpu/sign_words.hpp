// Vertex signs as bits: the CPU extractor keeps each row of grid vertices (a line along
// axis 0) as 64-bit words, bit x of word w standing for vertex 64 w + x. Bipolar edges and
// non-uniform cells of 64 vertices are then a few word operations, and the scratch memory is
// a few bits per grid vertex instead of bytes.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <algorithm>
#include <cstring>
#include <limits>
#include <type_traits>

#include <isohull/core/threshold.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace isohull {

// The signs of n values `stride` apart into out[0, n), with the AND and the OR of them: a
// loop the compiler vectorizes for unit stride (the threshold is a copy, so that the byte
// stores cannot alias it).
template <class T>
void classify_values(const T* in, int64_t n, int64_t stride, const Threshold<T> threshold, uint8_t* __restrict out, uint8_t& all, uint8_t& any) {
    uint8_t a = 0xff, o = 0;
    auto run = [&](int64_t s) {
        for (int64_t x = 0; x < n; ++x) {
            const uint8_t v = threshold.sign(in[x * s]);
            out[x] = v;
            a &= v;
            o |= v;
        }
    };
    if (stride == 1) run(1);
    else run(stride);
    all = a;
    any = o;
}

// Bit `bit` of each of the 8 bytes of v gathered into one byte, byte i to bit i: one multiply
// moves each byte's bit to the top byte at its own place (no two partial products collide).
constexpr uint64_t gather_byte_bits(uint64_t v, int bit) {
    return (((v >> bit) & 0x0101010101010101u) * 0x0102040810204080u) >> 56;
}

static_assert([] {
    for (uint32_t b = 0; b < 256; ++b) {
        const uint32_t c = (b * 37 + 11) & 255;  // other bits in the bytes' bit 1
        uint64_t v = 0;
        for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(((b >> i) & 1) | (((c >> i) & 1) << 1)) << (8 * i);
        if (gather_byte_bits(v, 0) != b || gather_byte_bits(v, 1) != c) return false;
    }
    return true;
}());

// Packs 64 sign bytes (kNegative, kPositive, with kMissing or-ed in) into a word of positive
// vertices and a word of missing ones.
inline void pack_signs(const uint8_t* bytes, uint64_t& positive, uint64_t& missing) {
    positive = 0;
    missing = 0;
#if defined(__SSE2__)
    // 16 bytes at a time: the wanted bit moved to the top of each byte, then the bytes' top bits.
    for (int g = 0; g < 4; ++g) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bytes + 16 * g));
        positive |= static_cast<uint64_t>(static_cast<uint32_t>(_mm_movemask_epi8(_mm_slli_epi16(v, 7)))) << (16 * g);
        missing |= static_cast<uint64_t>(static_cast<uint32_t>(_mm_movemask_epi8(_mm_slli_epi16(v, 6)))) << (16 * g);
    }
#else
    for (int g = 0; g < 8; ++g) {
        uint64_t v = 0;
        if constexpr (std::endian::native == std::endian::little) {
            std::memcpy(&v, bytes + 8 * g, 8);
        } else {
            for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(bytes[8 * g + i]) << (8 * i);
        }
        positive |= gather_byte_bits(v, 0) << (8 * g);
        missing |= gather_byte_bits(v, 1) << (8 * g);
    }
#endif
}

// The bits x of word w with 64 w + x < limit.
constexpr uint64_t bits_below(int64_t limit, int64_t w) {
    const int64_t n = limit - 64 * w;
    return n >= 64 ? ~uint64_t(0) : n <= 0 ? 0 : (uint64_t(1) << n) - 1;
}

// Word w of a row shifted down by one vertex: bit x holds vertex x + 1 (the next word's first
// vertex moves in at the top).
constexpr uint64_t next_vertex_bits(const uint64_t* row, int64_t w, int64_t words) {
    return (row[w] >> 1) | (w + 1 < words ? row[w + 1] << 63 : 0);
}

// Word w of a row shifted up by one vertex: bit x holds vertex x - 1.
constexpr uint64_t previous_vertex_bits(const uint64_t* row, int64_t w) {
    return (row[w] << 1) | (w > 0 ? row[w - 1] >> 63 : 0);
}

// A row of n values `stride` apart classified into sign words (bit x of word w: value
// 64 w + x; bits past n clear). `bytes` is scratch of at least 64 * words bytes, zero past n;
// `missing` is written for floating-point types only.
// A row's state: kNegative or kPositive when all its values are, kRowMixed when they differ or
// one is NaN.
inline constexpr uint8_t kRowMixed = 2;
struct RowSigns {
    uint8_t state;
    bool has_nan;
};
// What both vectorized float paths share: the scalar tail of a row's last word, and the row's
// state gathered from its words.
struct FloatRowWords {
    const Threshold<float>& threshold;
    uint64_t* positive;
    uint64_t* missing;
    uint64_t all = ~uint64_t(0), any = 0, nan = 0;

    void tail(const float* v, int from, int count, uint64_t& p, uint64_t& m) const {
        for (int i = from; i < count; ++i) {
            p |= static_cast<uint64_t>(v[i] >= threshold.value) << i;
            m |= static_cast<uint64_t>(v[i] - v[i] != 0) << i;  // NaN or infinite
        }
    }
    void store(int64_t w, int count, uint64_t p, uint64_t m) {
        if (threshold.none) p = 0;
        p &= ~m;  // +inf compares >= the threshold, but is missing
        positive[w] = p;
        missing[w] = m;
        all &= p | ~bits_below(count, 0);
        any |= p;
        nan |= m;
    }
    RowSigns signs() const { return {nan ? kRowMixed : all == ~uint64_t(0) ? kPositive : any == 0 ? kNegative : kRowMixed, nan != 0}; }
};

#if defined(__SSE2__)
// A float row with unit stride straight into words: 4 values per compare.
inline RowSigns classify_float_row_sse2(const float* in, int64_t n, const Threshold<float>& threshold, uint64_t* positive, uint64_t* missing) {
    const __m128 t = _mm_set1_ps(threshold.value);
    FloatRowWords row{threshold, positive, missing};
    for (int64_t w = 0; w < (n + 63) / 64; ++w) {
        const float* v = in + 64 * w;
        const int count = static_cast<int>(std::min<int64_t>(64, n - 64 * w));
        uint64_t p = 0, m = 0;
        int i = 0;
        for (; i + 4 <= count; i += 4) {
            const __m128 x = _mm_loadu_ps(v + i);
            p |= static_cast<uint64_t>(_mm_movemask_ps(_mm_cmpge_ps(x, t))) << i;
            const __m128 d = _mm_sub_ps(x, x);  // NaN where x is NaN or infinite
            m |= static_cast<uint64_t>(_mm_movemask_ps(_mm_cmpunord_ps(d, d))) << i;
        }
        row.tail(v, i, count, p, m);
        row.store(w, count, p, m);
    }
    return row.signs();
}
#endif

#if defined(__x86_64__) && defined(__GNUC__)
#define ISOHULL_FLOAT_ROW_AVX2 1
// The same with AVX2, 8 values per compare, and the NaN words worked out only for words that
// hold a NaN (classification is compute-bound once the field sits in cache: this halves it).
// Chosen at run time where the processor has AVX2.
__attribute__((target("avx2"))) inline RowSigns classify_float_row_avx2(const float* in, int64_t n, const Threshold<float>& threshold,
                                                                        uint64_t* positive, uint64_t* missing) {
    const __m256 t = _mm256_set1_ps(threshold.value);
    FloatRowWords row{threshold, positive, missing};
    for (int64_t w = 0; w < (n + 63) / 64; ++w) {
        const float* v = in + 64 * w;
        const int count = static_cast<int>(std::min<int64_t>(64, n - 64 * w));
        uint64_t p = 0, m = 0;
        if (count == 64) {
            __m256 unordered = _mm256_setzero_ps();
            for (int g = 0; g < 8; ++g) {
                const __m256 x = _mm256_loadu_ps(v + 8 * g);
                p |= static_cast<uint64_t>(static_cast<uint32_t>(_mm256_movemask_ps(_mm256_cmp_ps(x, t, _CMP_GE_OQ)))) << (8 * g);
                const __m256 d = _mm256_sub_ps(x, x);  // NaN where x is NaN or infinite
                unordered = _mm256_or_ps(unordered, _mm256_cmp_ps(d, d, _CMP_UNORD_Q));
            }
            if (_mm256_movemask_ps(unordered))
                for (int g = 0; g < 8; ++g) {
                    const __m256 x = _mm256_loadu_ps(v + 8 * g), d = _mm256_sub_ps(x, x);
                    m |= static_cast<uint64_t>(static_cast<uint32_t>(_mm256_movemask_ps(_mm256_cmp_ps(d, d, _CMP_UNORD_Q)))) << (8 * g);
                }
        } else {
            row.tail(v, 0, count, p, m);
        }
        row.store(w, count, p, m);
    }
    return row.signs();
}

inline bool processor_has_avx2() {
    static const bool has = __builtin_cpu_supports("avx2");
    return has;
}
#endif

template <class T>
RowSigns classify_row(const T* in, int64_t n, int64_t stride, const Threshold<T>& threshold, uint8_t* bytes, uint64_t* positive, uint64_t* missing) {
    if constexpr (std::is_same_v<T, float>) {
        if (stride == 1) {  // the common case, straight into words
#if defined(ISOHULL_FLOAT_ROW_AVX2)
            if (processor_has_avx2()) return classify_float_row_avx2(in, n, threshold, positive, missing);
#endif
#if defined(__SSE2__)
            return classify_float_row_sse2(in, n, threshold, positive, missing);
#endif
        }
    }
    uint8_t all, any;
    classify_values(in, n, stride, threshold, bytes, all, any);
    for (int64_t w = 0; w < (n + 63) / 64; ++w) {
        uint64_t nan_word;
        pack_signs(bytes + 64 * w, positive[w], nan_word);
        if constexpr (std::is_floating_point_v<T>) missing[w] = nan_word;
    }
    return {all == any && any != kMissing ? any : kRowMixed, (any & kMissing) != 0};
}

}  // namespace isohull
