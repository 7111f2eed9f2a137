#include "layer_signs.hpp"

#include <algorithm>
#include <atomic>
#include <string>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <isohull/core/memory_budget.hpp>
#include <isohull/core/threshold.hpp>
#include <isohull/support/piece_pool.hpp>

namespace isohull::extractor_detail {

namespace {

// out[i] = up where in[i * stride] >= value, down elsewhere; returns whether a value was NaN or
// infinite (missing: core/threshold.hpp).
// Floats at unit stride into bytes 16 at a time with SSE2 (GCC does not vectorize the
// float-to-byte select), the rest one at a time.
template <class T, class S>
bool signs_at(const T* __restrict in, int64_t stride, int64_t n, const T value, const S up, const S down, S* __restrict out) {
    bool nan = false;
    int64_t i = 0;
#if defined(__SSE2__)
    if constexpr (std::is_same_v<T, float> && sizeof(S) == 1) {
        if (stride == 1) {
            const __m128 th = _mm_set1_ps(value);
            const __m128i flip = _mm_set1_epi8(static_cast<char>(up ^ down)), base = _mm_set1_epi8(static_cast<char>(down));
            __m128 unordered = _mm_setzero_ps();
            for (; i + 16 <= n; i += 16) {
                __m128i m[4];
                for (int j = 0; j < 4; ++j) {
                    const __m128 v = _mm_loadu_ps(in + i + 4 * j);
                    m[j] = _mm_castps_si128(_mm_cmpge_ps(v, th));  // false for NaN, as v >= value
                    const __m128 d = _mm_sub_ps(v, v);  // NaN where v is NaN or infinite
                    unordered = _mm_or_ps(unordered, _mm_cmpunord_ps(d, d));
                }
                const __m128i bytes = _mm_packs_epi16(_mm_packs_epi32(m[0], m[1]), _mm_packs_epi32(m[2], m[3]));
                _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), _mm_xor_si128(base, _mm_and_si128(bytes, flip)));
            }
            nan = _mm_movemask_ps(unordered) != 0;
        }
    }
#endif
    for (; i < n; ++i) {
        const T v = in[i * stride];
        out[i] = v >= value ? up : down;
        if constexpr (std::is_floating_point_v<T>) nan |= v - v != 0;  // NaN or infinite
    }
    return nan;
}

// Rows [rows_begin, rows_end) along axis 0 of one layer's grid, every layer, into S: layer k is
// the k-th block of one layer's vertices. Returns whether a value was NaN (for int8_t the
// caller then fills floats instead).
template <class T, class S>
bool fill_signs(const ScalarField& f, const std::vector<Threshold<T>>& thresholds, bool below, int64_t rows_begin, int64_t rows_end, S* signs) {
    const GridShape& g = f.shape;
    const int last = g.dim - 1;
    const int64_t row = g.size[0], n = g.num_vertices() / g.size[last];
    const T* data = static_cast<const T*>(f.data);
    const S up = below ? S(-1) : S(1), down = below ? S(1) : S(-1);
    bool missing = false;
    for (int64_t r = rows_begin; r < rows_end; ++r) {
        int64_t offset = 0, rest = r;
        for (int a = 1; a < last; ++a) {
            offset += (rest % g.size[a]) * f.stride[a];
            rest /= g.size[a];
        }
        for (size_t k = 0; k < thresholds.size(); ++k) {
            const T* in = data + offset + static_cast<int64_t>(k) * f.stride[last];
            const Threshold<T>& th = thresholds[k];
            S* out = signs + static_cast<int64_t>(k) * n + r * row;
            if constexpr (std::is_floating_point_v<S>) {
                for (int64_t i = 0; i < row; ++i) {
                    const uint8_t sign = th.sign(in[i * f.stride[0]]);
                    out[i] = sign & kMissing ? S(NAN) : sign & kPositive ? up : down;
                }
            } else if (th.none || th.all) {
                std::fill(out, out + row, th.all ? up : down);
                if constexpr (std::is_floating_point_v<T>)
                    for (int64_t i = 0; i < row; ++i) missing |= in[i * f.stride[0]] - in[i * f.stride[0]] != 0;
            } else {
                // Threshold::sign's compare without its flags, in a loop the compiler vectorizes
                // for unit stride (signs_at's restrict pointers: int8 stores alias anything).
                const bool nan = f.stride[0] == 1 ? signs_at<T, S>(in, 1, row, th.value, up, down, out) : signs_at<T, S>(in, f.stride[0], row, th.value, up, down, out);
                missing |= nan;
            }
        }
    }
    return missing;
}

}  // namespace

LayerSigns layer_signs(const ScalarField& f, const ExtractOptions& options, int threads) {
    const std::span<const double> levels = options.layer_levels;
    const auto count = static_cast<size_t>(f.shape.num_vertices());
    const int64_t rows = f.shape.num_vertices() / f.shape.size[0] / f.shape.size[f.shape.dim - 1];
    PiecePool pool(threads);
    LayerSigns out;
    visit_scalar_type(f.type, [&]<class T>() {
        std::vector<Threshold<T>> th;
        for (double l : levels) th.emplace_back(l);
        check_memory(count, "the layered field's signs (" + std::to_string(levels.size()) + " levels)");
        out.small = LargeBuffer<int8_t>(count);
        std::atomic<bool> missing{false};
        pool.run(rows, [&](int64_t begin, int64_t end, bool) {
            if (fill_signs<T, int8_t>(f, th, options.layers_below, begin, end, out.small.data())) missing = true;
        });
        if (!missing) return;
        out.small = {};
        check_memory(count * sizeof(float), "the layered field's signs (" + std::to_string(levels.size()) + " levels, with missing values)");
        out.wide = LargeBuffer<float>(count);
        pool.run(rows, [&](int64_t begin, int64_t end, bool) { fill_signs<T, float>(f, th, options.layers_below, begin, end, out.wide.data()); });
    });
    return out;
}

}  // namespace isohull::extractor_detail
