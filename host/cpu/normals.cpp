#include <isohull/cpu/normals.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <isohull/support/piece_pool.hpp>

namespace isohull {

namespace {

// World distances along an axis between two grid vertices (grid steps in index space): on a
// uniform axis the number of steps times the spacing, on one with coordinates their difference.
struct AxisSpans {
    const GridShape& shape;
    bool index_space;

    double between(int x, int64_t lo, int64_t hi) const {
        const auto& c = shape.coordinates[x];
        if (index_space) return static_cast<double>(hi - lo);
        if (c.empty()) return static_cast<double>(hi - lo) * shape.spacing[x];
        return c[static_cast<size_t>(hi)] - c[static_cast<size_t>(lo)];
    }
};

// The values around one vertex's grid edge (from grid vertex i along axis a): w[p][q][r] at
// i + (p - 1) e_b + (q - 1) e_c + r e_a for the two other axes b, c, where they exist.
template <class T>
struct Neighbourhood {
    int a, b, c;
    bool in_b[3], in_c[3];
    double w[3][3][2] = {};
    double below, above;  // at i - e_a and i + 2 e_a, or the edge's own ends where those are outside

    Neighbourhood(const T* base, const int64_t* i, const int64_t* n, const int64_t* st, int axis)
        : a(axis), b(axis == 0 ? 1 : 0), c(axis == 2 ? 1 : 2), in_b{i[b] > 0, true, i[b] + 1 < n[b]}, in_c{i[c] > 0, true, i[c] + 1 < n[c]} {
        for (int p = 0; p < 3; ++p)
            for (int q = 0; q < 3; ++q)
                if (in_b[p] && in_c[q]) {
                    const T* s = base + (p - 1) * st[b] + (q - 1) * st[c];
                    w[p][q][0] = static_cast<double>(s[0]), w[p][q][1] = static_cast<double>(s[st[a]]);
                }
        below = i[a] > 0 ? static_cast<double>(base[-st[a]]) : w[1][1][0];
        above = i[a] + 2 < n[a] ? static_cast<double>(base[2 * st[a]]) : w[1][1][1];
    }

    // The largest corner range (the isovalue included) over the up to four cells holding the edge.
    double value_range(double iso) const {
        double best = 0;
        for (int p0 = 0; p0 < 2; ++p0)
            for (int q0 = 0; q0 < 2; ++q0) {
                if (!in_b[2 * p0] || !in_c[2 * q0]) continue;
                double hi = 0, lo = 0;  // of value - iso
                for (int k = 0; k < 8; ++k) {
                    const double x = w[p0 + (k & 1)][q0 + ((k >> 1) & 1)][k >> 2] - iso;
                    hi = std::max(hi, x), lo = std::min(lo, x);
                }
                best = std::max(best, hi - lo);
            }
        return best;
    }

    // The normal at the crossing: the gradients at the edge's two ends, interpolated, negated,
    // normalized; differences are central inside the grid, one-sided on its boundary.
    void normal(double iso, const AxisSpans& spans, const int64_t* i, const int64_t* n, float* out) const {
        const double fa = w[1][1][0], fb = w[1][1][1], t = (iso - fa) / (fb - fa);
        auto slope = [&](double hi, double lo, int x, int64_t i_hi, int64_t i_lo) {
            const double span = spans.between(x, i_lo, i_hi);
            return span != 0 ? (hi - lo) / span : 0.0;
        };
        double g[3][2];  // gradient at the edge's two ends
        for (int r = 0; r < 2; ++r) {
            g[b][r] = slope(w[in_b[2] ? 2 : 1][1][r], w[in_b[0] ? 0 : 1][1][r], b, i[b] + in_b[2], i[b] - in_b[0]);
            g[c][r] = slope(w[1][in_c[2] ? 2 : 1][r], w[1][in_c[0] ? 0 : 1][r], c, i[c] + in_c[2], i[c] - in_c[0]);
        }
        g[a][0] = slope(fb, below, a, i[a] + 1, i[a] > 0 ? i[a] - 1 : i[a]);
        g[a][1] = slope(above, fa, a, i[a] + 2 < n[a] ? i[a] + 2 : i[a] + 1, i[a]);
        double v[3], length = 0;
        for (int x = 0; x < 3; ++x) v[x] = -((1 - t) * g[x][0] + t * g[x][1]), length += v[x] * v[x];
        length = std::sqrt(length);
        for (int x = 0; x < 3; ++x) out[x] = length > 0 ? static_cast<float>(v[x] / length) : 0.0f;
    }
};

template <class T>
void attributes_of(const ScalarField& f, const Mesh& mesh, double iso, const VertexAttributeOptions& o, size_t begin, size_t end) {
    const T* data = static_cast<const T*>(f.data);
    const int64_t* n = f.shape.size.data();
    const int64_t* st = f.stride.data();
    const AxisSpans spans{f.shape, o.index_space};
    // The neighbourhoods of later vertices reach slices the extraction read long ago (out of
    // cache): the two slices above, where their new cache lines are, are asked for ahead.
    constexpr size_t kAhead = 32;
    int64_t row = -1, i[3] = {};  // the grid row (along axis 0) of the last vertex, and its coordinates
    for (size_t v = begin; v < end; ++v) {
        const int64_t lin = static_cast<int64_t>(mesh.edge_of_vertex[v] / 3);
        // Vertices come in grid order, several to a row: a division per row, not per vertex.
        if (lin < row * n[0] || lin >= (row + 1) * n[0]) row = lin / n[0], i[1] = row % n[1], i[2] = row / n[1];
        i[0] = lin - row * n[0];
        if (v + kAhead < end) {
            const int64_t ahead = static_cast<int64_t>(mesh.edge_of_vertex[v + kAhead] / 3), r = ahead / n[0];
            const T* p = data + (ahead - r * n[0]) * st[0] + (r % n[1]) * st[1] + (r / n[1]) * st[2];
            for (int dz = 1; dz <= 2; ++dz)
                for (int dy = -1; dy <= 1; ++dy) __builtin_prefetch(p + dz * st[2] + dy * st[1]);
        }
        const Neighbourhood<T> around(data + i[0] * st[0] + i[1] * st[1] + i[2] * st[2], i, n, st, static_cast<int>(mesh.edge_of_vertex[v] % 3));
        if (o.value_ranges) o.value_ranges[v] = static_cast<float>(around.value_range(iso));
        if (o.normals) around.normal(iso, spans, i, n, o.normals + 3 * v);
    }
}

}  // namespace

void vertex_attributes(const ScalarField& field, const Mesh& mesh, double isovalue, const VertexAttributeOptions& options) {
    if (field.shape.dim != 3 || mesh.dim != 3) throw std::invalid_argument("normals need a 3D grid");
    const size_t nv = mesh.num_vertices();
    PiecePool pool(PiecePool::threads_for(options.threads, static_cast<int64_t>(nv), 16384));
    pool.run(static_cast<int64_t>(nv), [&](int64_t begin, int64_t end, bool) {
        const auto b = static_cast<size_t>(begin), e = static_cast<size_t>(end);
        visit_scalar_type(field.type, [&]<class T>() { attributes_of<T>(field, mesh, isovalue, options, b, e); });
    });
}

std::vector<float> vertex_normals(const ScalarField& field, const Mesh& mesh, double isovalue, int threads) {
    std::vector<float> normals(mesh.num_vertices() * 3);
    vertex_attributes(field, mesh, isovalue, {.normals = normals.data(), .threads = threads});
    return normals;
}

}  // namespace isohull
