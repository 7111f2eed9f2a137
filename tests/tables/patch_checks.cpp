#include "patch_checks.hpp"

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "../../tables/src/exact.hpp"

namespace isohull::tables::testing {

namespace {

bool bit(std::span<const uint64_t> l, uint32_t v) { return (l[v / 64] >> (v % 64)) & 1; }

// Exact sign of a d x d determinant of int64 entries (m is destroyed), in int64 when the
// Hadamard bound allows and in GMP integers otherwise.
int det_sign(int64_t* m, int d) {
    int64_t max_abs = 0;
    for (int i = 0; i < d * d; ++i) max_abs = std::max(max_abs, m[i] < 0 ? -m[i] : m[i]);
    // The largest entry magnitude for which int64 is exact, per dimension.
    static const auto limits = [] {
        std::array<int64_t, kMaxDim + 1> l{};
        for (int k = 1; k <= kMaxDim; ++k) {
            int64_t lo = 0, hi = int64_t(1) << 40;
            while (lo < hi) {
                const int64_t mid = (lo + hi + 1) / 2;
                if (exact::int64_is_exact(k, (mid + 1) / 2)) lo = mid;
                else hi = mid - 1;
            }
            l[k] = lo;
        }
        return l;
    }();
    if (max_abs <= limits[d]) return exact::orientation_sign(m, d);
    std::vector<mpz_class> z(m, m + d * d);
    return sgn(exact::determinant(z.data(), d));
}

// Sign of the permutation that sorts t.
int sort_parity(std::vector<uint32_t> t) {
    int s = 1;
    for (size_t i = 0; i < t.size(); ++i)
        for (size_t j = i + 1; j < t.size(); ++j)
            if (t[j] < t[i]) s = -s;
    return s;
}

struct Context {
    const Polytope& poly;
    int d;
    // Doubled coordinates: vertices 2v, edge midpoints u + v.
    std::vector<int64_t> vertex2, mid2;
    std::vector<std::vector<size_t>> facets_of_edge;

    explicit Context(const Polytope& p) : poly(p), d(p.dim) {
        for (uint32_t v = 0; v < p.num_vertices(); ++v)
            for (int j = 0; j < d; ++j) vertex2.push_back(2 * p.vertex(v)[j]);
        facets_of_edge.resize(p.edges.size());
        for (size_t e = 0; e < p.edges.size(); ++e) {
            for (int j = 0; j < d; ++j) mid2.push_back(p.vertex(p.edges[e].first)[j] + p.vertex(p.edges[e].second)[j]);
            for (size_t f = 0; f < p.facets.size(); ++f) {
                __int128 s = 0;
                for (int j = 0; j < d; ++j) s += static_cast<__int128>(p.facets[f].normal[j]) * mid2[e * d + j];
                if (s == 2 * static_cast<__int128>(p.facets[f].offset)) facets_of_edge[e].push_back(f);
            }
        }
    }
    const int64_t* mid(uint32_t e) const { return mid2.data() + static_cast<size_t>(e) * d; }
    const int64_t* vert(uint32_t v) const { return vertex2.data() + static_cast<size_t>(v) * d; }

    bool in_common_facet(const std::vector<uint32_t>& edges) const {
        std::vector<size_t> common = facets_of_edge[edges[0]];
        for (size_t i = 1; i < edges.size() && !common.empty(); ++i) {
            std::vector<size_t> next;
            std::set_intersection(common.begin(), common.end(), facets_of_edge[edges[i]].begin(), facets_of_edge[edges[i]].end(),
                                  std::back_inserter(next));
            common.swap(next);
        }
        return !common.empty();
    }
};

// The hyperplane of each simplex as the cofactor vector n of (p_1 - p_0, ..., p_{d-1} - p_0),
// so that n . (q - p_0) = det(p_1 - p_0, ..., p_{d-1} - p_0, q - p_0).
struct Planes {
    int d;
    std::vector<mpz_class> normal;  // d per simplex
    Planes(const Context& c, const Patch& patch) : d(c.d), normal(patch.size() * c.d) {
        std::vector<mpz_class> rows(static_cast<size_t>(d) * d);
        for (size_t s = 0; s < patch.size(); ++s) {
            auto t = patch.simplex(s);
            for (int r = 0; r + 1 < d; ++r)
                for (int j = 0; j < d; ++j) rows[r * d + j] = static_cast<long>(c.mid(t[r + 1])[j] - c.mid(t[0])[j]);
            exact::last_row_cofactors(rows.data(), d, normal.data() + s * d);
        }
        for (auto& x : normal) small.push_back(x.fits_slong_p() ? x.get_si() : 0), fits &= x.fits_slong_p() && abs(x) < (1l << 40);
    }
    std::vector<int64_t> small;
    bool fits = true;
};

// Sign of det(p_1 - p_0, ..., p_{d-1} - p_0, q - p_0) for the simplex's points scaled by
// `scale` and q given exactly.
int side_of(const Context& c, const Planes& planes, size_t s, std::span<const uint32_t> simplex, int64_t scale, const int64_t* q) {
    const int d = c.d;
    const int64_t* p0 = c.mid(simplex[0]);
    if (planes.fits) {
        __int128 sum = 0;
        for (int j = 0; j < d; ++j) sum += static_cast<__int128>(planes.small[s * d + j]) * (q[j] - p0[j] * scale);
        return (sum > 0) - (sum < 0);
    }
    mpz_class sum = 0;
    for (int j = 0; j < d; ++j) sum += planes.normal[s * d + j] * static_cast<long>(q[j] - p0[j] * scale);
    return sgn(sum);
}

}  // namespace

std::string check_patch(const Polytope& poly, std::span<const uint64_t> labeling, const Patch& patch, const CheckOptions& opt) {
    const Context c(poly);
    const int d = c.d;
    const uint32_t n = poly.num_vertices();
    if (patch.dim != d) return "patch dimension " + std::to_string(patch.dim) + " != " + std::to_string(d);
    if (patch.edges.size() % d != 0) return "edge list not a multiple of the dimension";
    auto positive = [&](uint32_t v) { return bit(labeling, v); };
    auto bipolar = [&](uint32_t e) { return positive(poly.edges[e].first) != positive(poly.edges[e].second); };

    // Simplices: distinct, bipolar edges only, distinct vertices, non-degenerate.
    std::set<std::vector<uint32_t>> seen;
    std::set<uint32_t> used;
    for (size_t s = 0; s < patch.size(); ++s) {
        auto t = patch.simplex(s);
        std::vector<uint32_t> sorted(t.begin(), t.end());
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return "simplex " + std::to_string(s) + " repeats an edge";
        for (uint32_t e : sorted) {
            if (e >= poly.edges.size()) return "simplex " + std::to_string(s) + " names edge " + std::to_string(e) + " out of range";
            if (!bipolar(e)) return "simplex " + std::to_string(s) + " uses edge " + std::to_string(e) + " which is not bipolar";
            used.insert(e);
        }
        if (!seen.insert(sorted).second) return "simplex " + std::to_string(s) + " is a duplicate";
        if (d >= 2 && c.in_common_facet(sorted)) return "simplex " + std::to_string(s) + " lies in a facet of the polytope";
    }
    for (uint32_t e = 0; e < poly.edges.size(); ++e)
        if (bipolar(e) && !used.count(e)) return "bipolar edge " + std::to_string(e) + " is not a patch vertex";
    if (d == 1) {
        // The patch is the crossing point of the one edge, when it is bipolar.
        return patch.size() == used.size() ? "" : "1D patch has the wrong number of points";
    }

    // Pseudo-manifold with boundary on the polytope's boundary, and consistent orientation:
    // an interior ridge gets opposite induced orientations from its two simplices.
    struct Ridge {
        std::array<uint32_t, kMaxDim> e{};
        int sign = 0;
    };
    std::vector<Ridge> ridges;
    for (size_t s = 0; s < patch.size(); ++s) {
        auto t = patch.simplex(s);
        for (int omit = 0; omit < d; ++omit) {
            std::vector<uint32_t> r;
            for (int j = 0; j < d; ++j)
                if (j != omit) r.push_back(t[j]);
            Ridge ridge;
            ridge.sign = ((omit % 2) ? -1 : 1) * sort_parity(r);
            std::sort(r.begin(), r.end());
            std::copy(r.begin(), r.end(), ridge.e.begin());
            ridges.push_back(ridge);
        }
    }
    std::sort(ridges.begin(), ridges.end(), [](const Ridge& a, const Ridge& b) { return a.e < b.e; });
    for (size_t i = 0; i < ridges.size();) {
        size_t j = i + 1;
        while (j < ridges.size() && ridges[j].e == ridges[i].e) ++j;
        if (j - i > 2) return "a ridge is shared by " + std::to_string(j - i) + " simplices";
        if (j - i == 1 && !c.in_common_facet(std::vector<uint32_t>(ridges[i].e.begin(), ridges[i].e.begin() + (d - 1))))
            return "a boundary ridge of the patch is inside the polytope (a crack)";
        if (j - i == 2 && ridges[i].sign == ridges[i + 1].sign) return "orientation is inconsistent across a ridge";
        i = j;
    }

    // Convexity and outward orientation: every point of the hull side (W+, or W- for a
    // complemented entry) lies on the inner side of each simplex, and some hull-side vertex
    // strictly. The halfspace test of separation: every vertex of the other side lies strictly
    // outside some simplex.
    const Planes planes(c, patch);
    const bool hull_side = !opt.complemented;
    const int inner_sign = opt.complemented ? 1 : -1;
    for (size_t s = 0; s < patch.size(); ++s) {
        bool strict = false;
        for (uint32_t v = 0; v < n; ++v) {
            if (positive(v) != hull_side) continue;
            int side = side_of(c, planes, s, patch.simplex(s), 1, c.vert(v));
            if (side == -inner_sign) return "simplex " + std::to_string(s) + " has hull-side vertex " + std::to_string(v) + " on its outer side";
            strict |= side == inner_sign;
        }
        for (uint32_t e = 0; e < poly.edges.size(); ++e)
            if (bipolar(e) && side_of(c, planes, s, patch.simplex(s), 1, c.mid(e)) == -inner_sign)
                return "simplex " + std::to_string(s) + " has a patch vertex on its outer side (not convex)";
        if (!strict) return "simplex " + std::to_string(s) + " sees no hull-side vertex strictly";
    }
    if (patch.size() > 0)
        for (uint32_t v = 0; v < n; ++v) {
            if (positive(v) == hull_side) continue;
            bool outside = false;
            for (size_t s = 0; s < patch.size() && !outside; ++s) outside = side_of(c, planes, s, patch.simplex(s), 1, c.vert(v)) == -inner_sign;
            if (!outside) return "vertex " + std::to_string(v) + " of the other side is not cut off by the patch";
        }
    if (!opt.parity || n < 2) return "";

    // Separation by parity: a segment between points near two vertices crosses the patch an
    // odd number of times exactly when their labels differ. The point near v is
    // ((S-1)/S) v + (1/S) sum w_i m_i / K over the midpoints m_i of v's edges, with random
    // positive weights summing to K, all scaled by S K; S starts at 4 and grows until both
    // points are on their vertex's side of every patch hyperplane that the vertex is not on
    // (so on its side of the patch: a vertex outside the hull side is outside one of the
    // patch's hyperplanes). A fixed S is not enough: at a vertex with one long edge the point
    // a quarter of the way to the midpoints can lie beyond the patch (found by
    // tests/fuzz/fuzz_polytope). Degenerate crossings are retried with new weights.
    constexpr int64_t K = 16;
    std::mt19937_64 rng(opt.seed);
    std::vector<std::vector<uint32_t>> incident(n);
    for (uint32_t e = 0; e < poly.edges.size(); ++e) {
        incident[poly.edges[e].first].push_back(e);
        incident[poly.edges[e].second].push_back(e);
    }
    int64_t largest = 1;
    for (int64_t x : c.vertex2) largest = std::max(largest, x < 0 ? -x : x);
    const int64_t max_scale = (int64_t(1) << 60) / (4 * largest);  // keeps q - p0 * scale in int64
    auto weights = [&](uint32_t v) {
        const size_t k = incident[v].size();
        std::vector<int64_t> w(k, 1);
        for (int64_t extra = K - static_cast<int64_t>(k); extra > 0; --extra) ++w[rng() % k];
        return w;
    };
    auto corner = [&](uint32_t v, const std::vector<int64_t>& w, int64_t S) {
        std::vector<int64_t> p(d);
        for (int j = 0; j < d; ++j) {
            p[j] = (S - 1) * K * c.vert(v)[j];
            for (size_t i = 0; i < w.size(); ++i) p[j] += w[i] * c.mid(incident[v][i])[j];
        }
        return p;
    };
    // Each vertex's side of each patch hyperplane, and a point's (false when it is not on its
    // vertex's side of one the vertex is not on).
    std::vector<int> vertex_side(static_cast<size_t>(n) * patch.size());
    for (uint32_t v = 0; v < n; ++v)
        for (size_t s = 0; s < patch.size(); ++s) vertex_side[v * patch.size() + s] = side_of(c, planes, s, patch.simplex(s), 1, c.vert(v));
    auto beside = [&](uint32_t v, const std::vector<int64_t>& p, int64_t scale, std::vector<int>& sides) {
        sides.resize(patch.size());
        for (size_t s = 0; s < patch.size(); ++s) {
            const int at = vertex_side[v * patch.size() + s];
            sides[s] = side_of(c, planes, s, patch.simplex(s), scale, p.data());
            if (at != 0 && sides[s] != at) return false;
        }
        return true;
    };
    for (const auto& inc : incident)
        if (static_cast<int64_t>(inc.size()) > K) return "";  // too many edges for these weights
    for (uint32_t v = 1; v < n; ++v) {
        int crossings = -1;
        for (int attempt = 0; attempt < 50 && crossings < 0; ++attempt) {
            const std::vector<int64_t> wa = weights(0), wb = weights(v);
            std::vector<int64_t> a, b;
            std::vector<int> side_a, side_b;
            int64_t scale = 0;
            for (int64_t S = 4; S * K <= max_scale; S *= 4) {
                a = corner(0, wa, S), b = corner(v, wb, S);
                if (beside(0, a, S * K, side_a) && beside(v, b, S * K, side_b)) {
                    scale = S * K;
                    break;
                }
            }
            if (scale == 0) continue;  // not near enough within int64: new weights
            crossings = 0;
            for (size_t s = 0; s < patch.size() && crossings >= 0; ++s) {
                auto t = patch.simplex(s);
                const int sa = side_a[s], sb = side_b[s];
                if (sa == 0 || sb == 0) {
                    crossings = -1;
                    break;
                }
                if (sa == sb) continue;
                // The line meets the hyperplane inside the simplex iff the signed volumes
                // (-1)^i det(b - a, s_0 - a, .., s_i skipped, .., s_{d-1} - a) share a sign.
                int common = 0;
                for (int i = 0; i < d; ++i) {
                    int64_t m[kMaxDim * kMaxDim];
                    for (int j = 0; j < d; ++j) m[j] = b[j] - a[j];
                    int r = 1;
                    for (int q = 0; q < d; ++q) {
                        if (q == i) continue;
                        for (int j = 0; j < d; ++j) m[r * d + j] = c.mid(t[q])[j] * scale - a[j];
                        ++r;
                    }
                    int sign = det_sign(m, d) * ((i % 2) ? -1 : 1);
                    if (sign == 0) {
                        common = 2;  // through the simplex's boundary: degenerate
                        break;
                    }
                    if (common == 0) common = sign;
                    else if (common != sign) {
                        common = 3;  // misses
                    }
                }
                if (common == 2) crossings = -1;
                else if (common != 3) ++crossings;
            }
        }
        if (crossings < 0) return "separation test stayed degenerate for vertex " + std::to_string(v);
        if ((crossings % 2 == 1) != (positive(v) != positive(0)))
            return "vertex " + std::to_string(v) + ": segment from vertex 0 crosses the patch " + std::to_string(crossings) + " times";
    }
    return "";
}

std::vector<std::vector<uint32_t>> restrict_to_cube_facet(const Polytope& cube, const Patch& patch, int axis, int side) {
    const int d = cube.dim;
    const Polytope facet = make_cube(d - 1);
    auto squeeze = [&](uint32_t v) { return (v & ((1u << axis) - 1)) | ((v >> (axis + 1)) << axis); };
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> facet_edge;
    for (uint32_t e = 0; e < facet.edges.size(); ++e) facet_edge[facet.edges[e]] = e;
    std::vector<std::vector<uint32_t>> out;
    for (size_t s = 0; s < patch.size(); ++s) {
        std::vector<uint32_t> on;
        for (uint32_t e : patch.simplex(s)) {
            auto [u, v] = cube.edges[e];
            if (((u >> axis) & 1u) == static_cast<uint32_t>(side) && ((v >> axis) & 1u) == static_cast<uint32_t>(side))
                on.push_back(facet_edge.at({squeeze(u), squeeze(v)}));
        }
        if (static_cast<int>(on.size()) == d - 1) {
            std::sort(on.begin(), on.end());
            out.push_back(on);
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

uint64_t cube_facet_labeling(int dim, uint64_t labeling, int axis, int side) {
    uint64_t out = 0;
    uint32_t k = 0;
    for (uint32_t v = 0; v < (1u << dim); ++v)
        if (((v >> axis) & 1u) == static_cast<uint32_t>(side)) out |= ((labeling >> v) & 1u) << k++;
    return out;
}

double patch_volume(const Polytope& poly, const Patch& patch) {
    const Context c(poly);
    const int d = c.d, m = d - 1;
    double total = 0;
    for (size_t s = 0; s < patch.size(); ++s) {
        auto t = patch.simplex(s);
        // Gram determinant of the edge vectors, exact in integers (doubled coordinates).
        std::vector<mpz_class> g(static_cast<size_t>(m) * m);
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j) {
                long dot = 0;
                for (int k = 0; k < d; ++k) dot += (c.mid(t[i + 1])[k] - c.mid(t[0])[k]) * (c.mid(t[j + 1])[k] - c.mid(t[0])[k]);
                g[i * m + j] = dot;
            }
        const double gram = exact::determinant(g.data(), m).get_d();
        double fact = 1;
        for (int i = 2; i <= m; ++i) fact *= i;
        total += std::sqrt(gram) / fact / std::pow(2.0, m);  // undo the doubling
    }
    return total;
}

}  // namespace isohull::tables::testing
