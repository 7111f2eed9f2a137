#include <isohull/interval/interval_volume.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <isohull/core/large_buffer.hpp>
#include <isohull/core/threshold.hpp>
#include <isohull/core/memory_budget.hpp>
#include <isohull/support/piece_pool.hpp>

#include "grid_index.hpp"

namespace isohull {

namespace {

using interval_detail::grid_index;
using interval_detail::Index;

// The lifted field is at most n floats a grid vertex (with NaN): refused past this, as the
// readers refuse a volume past it.
constexpr uint64_t kMaxLiftedBytes = uint64_t(64) << 30;

// out[i] = up where in[i * stride] >= value, down elsewhere; returns whether a value was NaN.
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
                    unordered = _mm_or_ps(unordered, _mm_cmpunord_ps(v, v));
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
        if constexpr (std::is_floating_point_v<T>) nan |= v != v;
    }
    return nan;
}

// The signs of F(x, k) = f(x) - l_k as the extractor labels them: +1 where double(f) >= l_k
// (Threshold<T>, the extractor's own compare), -1 below, NaN where f is missing; `below` the
// other way round (+1 where f < l_k). Layer k is the k-th block of the grid's vertices. Row by
// row along axis 0, in f's own type, into S: int8_t (a quarter of the floats' memory, which is
// most of this pass's time: fresh pages) unless f has NaN, float then. Returns whether a value
// was NaN (for int8_t the caller then fills floats instead).
template <class T, class S>
bool fill_signs(const ScalarField& f, std::span<const Threshold<T>> thresholds, bool below, int64_t rows_begin, int64_t rows_end, S* signs) {
    const GridShape& g = f.shape;
    const int64_t n = g.num_vertices(), row = g.size[0], layers = static_cast<int64_t>(thresholds.size());
    const T* data = static_cast<const T*>(f.data);
    const S up = below ? S(-1) : S(1), down = below ? S(1) : S(-1);
    bool missing = false;
    for (int64_t r = rows_begin; r < rows_end; ++r) {
        int64_t offset = 0, rest = r;
        for (int a = 1; a < g.dim; ++a) {
            offset += (rest % g.size[a]) * f.stride[a];
            rest /= g.size[a];
        }
        const T* in = data + offset;
        for (int64_t k = 0; k < layers; ++k) {
            const Threshold<T>& th = thresholds[static_cast<size_t>(k)];
            S* out = signs + k * n + r * row;
            if constexpr (std::is_floating_point_v<S>) {
                for (int64_t i = 0; i < row; ++i) {
                    const uint8_t sign = th.sign(in[i * f.stride[0]]);
                    out[i] = sign & kMissing ? S(NAN) : sign & kPositive ? up : down;
                }
            } else if (th.none || th.all) {
                std::fill(out, out + row, th.all ? up : down);
                if constexpr (std::is_floating_point_v<T>)
                    for (int64_t i = 0; i < row; ++i) missing |= in[i * f.stride[0]] != in[i * f.stride[0]];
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

// The lifted sign field: int8 when f has no NaN (the extractor's mesh depends on the signs
// alone, so any type that holds them gives the same bytes), float otherwise.
struct LiftedSigns {
    LargeBuffer<int8_t> small;
    LargeBuffer<float> wide;
    ScalarField field(const GridShape& lifted) const {
        return small.size() ? ScalarField::dense(lifted, ScalarType::i8, small.data()) : ScalarField::dense(lifted, ScalarType::f32, wide.data());
    }
};

LiftedSigns lifted_signs(const ScalarField& f, std::span<const double> levels, bool below, PiecePool& pool) {
    const int64_t n = f.shape.num_vertices(), rows = n / f.shape.size[0];
    const auto count = static_cast<size_t>(n) * levels.size();
    LiftedSigns out;
    visit_scalar_type(f.type, [&]<class T>() {
        std::vector<Threshold<T>> th;
        for (double l : levels) th.emplace_back(l);
        check_memory(count, "the lifted field's signs (" + std::to_string(levels.size()) + " levels)");
        out.small = LargeBuffer<int8_t>(count);
        std::atomic<bool> missing{false};
        pool.run(rows, [&](int64_t begin, int64_t end, bool) {
            if (fill_signs<T, int8_t>(f, th, below, begin, end, out.small.data())) missing = true;
        });
        if (!missing) return;
        out.small = {};
        check_memory(count * sizeof(float), "the lifted field (" + std::to_string(levels.size()) + " levels, with missing values)");
        out.wide = LargeBuffer<float>(count);
        pool.run(rows, [&](int64_t begin, int64_t end, bool) { fill_signs<T, float>(f, th, below, begin, end, out.wide.data()); });
    });
    return out;
}

// Band k is lifted layer k, and the simplices come in lifted cell order, so the bands are
// runs: each boundary found by bisection on a simplex's layer (the lowest layer of its
// vertices' edges), not by a pass over the mesh.
std::vector<int32_t> bands(const Mesh& lifted, const GridShape& grid, size_t layers) {
    const int c = lifted.dim;
    const size_t ns = lifted.num_simplices();
    const auto frame = static_cast<uint64_t>(grid.num_vertices());
    auto layer = [&](size_t s) {
        uint64_t k = UINT64_MAX;
        for (int j = 0; j < c; ++j) k = std::min(k, lifted.edge_of_vertex[lifted.simplices[s * c + j]] / static_cast<uint64_t>(c) / frame);
        return k;
    };
    std::vector<int32_t> band(ns, 0);
    size_t begin = 0;
    for (size_t k = 1; k + 1 < layers && begin < ns; ++k) {
        size_t lo = begin, hi = ns;  // the first simplex of layer k or above
        while (lo < hi) {
            const size_t mid = lo + (hi - lo) / 2;
            if (layer(mid) < k) lo = mid + 1;
            else hi = mid;
        }
        std::fill(band.begin() + static_cast<int64_t>(lo), band.end(), static_cast<int32_t>(k));
        begin = lo;
    }
    return band;
}

// Where the extractor puts f's vertices, per axis, as floats (cpu/extract.cpp's place_vertices,
// core/axis_coordinates.cpp for rectilinear axes): origin + spacing * (index + t), or the axis's
// own coordinates.
struct Placement {
    const ScalarField& f;
    std::array<float, kMaxGridDim> origin{}, spacing{};
    std::array<std::vector<float>, kMaxGridDim> c;  // rectilinear axes' coordinates as floats

    explicit Placement(const ScalarField& field) : f(field) {
        for (int a = 0; a < f.shape.dim; ++a) {
            origin[a] = static_cast<float>(f.shape.origin[a]);
            spacing[a] = static_cast<float>(f.shape.spacing[a]);
            c[a].assign(f.shape.coordinates[a].begin(), f.shape.coordinates[a].end());
        }
    }

    // The coordinate along axis a of a point at index[a] + t (t = 0 off the edge's axis).
    float at(int a, int64_t i, float t, bool on_edge) const {
        if (c[a].empty()) return origin[a] + spacing[a] * (static_cast<float>(i) + (on_edge ? t : 0.0f));
        const float lo = c[a][static_cast<size_t>(i)];
        if (!on_edge) return lo;
        const float hi = c[a][static_cast<size_t>(i + 1)];
        return lo + (hi - lo) * t;
    }

    // The vertices on lifted edges edges[0, count) (increasing, as the extraction orders them)
    // into pos: f's crossing of level l_k on a spatial edge of layer k, or the grid vertex itself
    // on a last-axis edge. One division a vertex: the row along axis 0 is decoded once for its
    // run of vertices.
    template <class T>
    void place(const uint64_t* edges, size_t count, std::span<const double> levels, float* pos) const {
        const int d = f.shape.dim;
        const T* data = static_cast<const T*>(f.data);
        const auto D = static_cast<uint64_t>(d + 1), n0 = static_cast<uint64_t>(f.shape.size[0]), frame = static_cast<uint64_t>(f.shape.num_vertices());
        uint64_t row_lo = 1, row_hi = 0;  // lifted vertices [row_lo, row_hi): the current row
        Index index{};
        int64_t row_data = 0;
        float iso = 0;
        for (size_t v = 0; v < count; ++v, pos += d) {
            const uint64_t edge = edges[v], lower = edge / D;
            const int axis = static_cast<int>(edge - lower * D);
            if (lower < row_lo || lower >= row_hi) {
                index = grid_index(f.shape, lower % frame);
                row_lo = lower - static_cast<uint64_t>(index[0]);
                row_hi = row_lo + n0;
                row_data = 0;
                for (int a = 1; a < d; ++a) row_data += index[a] * f.stride[a];
                iso = static_cast<float>(levels[lower / frame]);
            }
            index[0] = static_cast<int64_t>(lower - row_lo);
            float t = 0;
            if (axis < d) {
                const int64_t at_lower = row_data + index[0] * f.stride[0];
                const auto a_val = static_cast<float>(static_cast<double>(data[at_lower])), b_val = static_cast<float>(static_cast<double>(data[at_lower + f.stride[axis]]));
                t = (iso - a_val) / (b_val - a_val);
            }
            for (int a = 0; a < d; ++a) pos[a] = at(a, index[a], t, a == axis);
        }
    }
};

}  // namespace

GridShape interval_grid(const GridShape& grid, int64_t levels) {
    check_grid_shape(grid);
    if (grid.dim >= kMaxGridDim)
        throw std::invalid_argument("an interval volume adds an axis: give a field of 1 to " + std::to_string(kMaxGridDim - 1) + " dimensions, not " + std::to_string(grid.dim));
    if (levels < 2) throw std::invalid_argument("an interval volume needs two levels or more, not " + std::to_string(levels));
    GridShape lifted = grid;
    const int d = grid.dim;
    lifted.dim = d + 1;
    lifted.size[d] = levels;
    lifted.origin[d] = 0;
    lifted.spacing[d] = 1;
    lifted.coordinates[d].clear();
    return lifted;
}

void check_levels(std::span<const double> levels) {
    if (levels.size() < 2) throw std::invalid_argument("an interval volume needs two levels or more, not " + std::to_string(levels.size()));
    for (size_t k = 0; k < levels.size(); ++k) {
        if (!std::isfinite(levels[k])) throw std::invalid_argument("level " + std::to_string(k) + " is not finite");
        if (k && !(levels[k - 1] < levels[k]))
            throw std::invalid_argument("levels must increase strictly: level " + std::to_string(k - 1) + " (" + std::to_string(levels[k - 1]) + ") is not below level " +
                                        std::to_string(k) + " (" + std::to_string(levels[k]) + ")");
    }
}

SolidMesh interval_volume(Extractor& extractor, const ScalarField& field, std::span<const double> levels, const IntervalOptions& options, ExtractStats* stats) {
    check_levels(levels);
    const GridShape lifted = interval_grid(field.shape, static_cast<int64_t>(levels.size()));
    const auto vertices = static_cast<uint64_t>(field.shape.num_vertices());
    if (vertices > kMaxLiftedBytes / sizeof(float) / levels.size())
        throw std::invalid_argument(std::to_string(levels.size()) + " levels over " + std::to_string(vertices) + " grid vertices: the lifted field would exceed 64 GiB");
    PiecePool pool(options.threads);
    Mesh mesh;
    {
        const LiftedSigns signs = lifted_signs(field, levels, options.hull_below, pool);
        extractor.extract(signs.field(lifted), {.isovalue = 0, .pure_hull = options.pure_hull}, mesh, stats);
    }
    const int d = field.shape.dim;
    SolidMesh out;
    out.dim = d;
    const size_t nv = mesh.num_vertices(), ns = mesh.num_simplices();
    // Projected in place: vertex v's d coordinates go where its d + 1 lifted ones began, which
    // no other vertex's placement reads (placement reads f and the edges alone).
    const Placement placement(field);
    pool.run(static_cast<int64_t>(nv), [&](int64_t begin, int64_t end, bool) {
        visit_scalar_type(field.type, [&]<class T>() {
            placement.place<T>(mesh.edge_of_vertex.data() + begin, static_cast<size_t>(end - begin), levels, mesh.positions.data() + begin * d);
        });
    });
    mesh.positions.resize(nv * static_cast<size_t>(d));
    out.positions = std::move(mesh.positions);
    out.band = bands(mesh, field.shape, levels.size());
    // The hull below: F increases along the last axis, the lifted normals point down.
    if (options.hull_below)
        pool.run(static_cast<int64_t>(ns), [&](int64_t begin, int64_t end, bool) {
            for (auto s = static_cast<size_t>(begin); s < static_cast<size_t>(end); ++s) std::swap(mesh.simplices[s * (d + 1)], mesh.simplices[s * (d + 1) + 1]);
        });
    out.simplices = std::move(mesh.simplices);
    out.edge_of_vertex = std::move(mesh.edge_of_vertex);
    return out;
}

}  // namespace isohull
