#include <isohull/tables/polytope.hpp>

#include <algorithm>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "exact.hpp"
#include "placing_hull.hpp"

namespace isohull::tables {

std::string_view kind_name(PolytopeKind kind) {
    switch (kind) {
        case PolytopeKind::cube: return "cube";
        case PolytopeKind::simplex: return "simplex";
        case PolytopeKind::pyramid: return "pyramid";
        case PolytopeKind::prism: return "prism";
        case PolytopeKind::custom: break;
    }
    return "custom";
}

PolytopeKind parse_kind(std::string_view name) {
    for (auto k : {PolytopeKind::cube, PolytopeKind::simplex, PolytopeKind::pyramid, PolytopeKind::prism, PolytopeKind::custom})
        if (kind_name(k) == name) return k;
    throw std::invalid_argument("unknown polytope '" + std::string(name) + "' (expected cube, simplex, pyramid, prism or custom)");
}

std::string Polytope::description() const {
    std::string s = std::string(kind_name(kind)) + " " + std::to_string(dim);
    if (kind == PolytopeKind::custom) s += " (" + std::to_string(num_vertices()) + " vertices)";
    return s;
}

namespace {

void check_dim(int dim) {
    if (dim < 1 || dim > kMaxDim)
        throw std::invalid_argument("dimension " + std::to_string(dim) + " out of range (1 to " + std::to_string(kMaxDim) + ")");
}

Hyperplane plane(int dim, std::initializer_list<std::pair<int, int64_t>> terms, int64_t offset) {
    Hyperplane h;
    h.normal.assign(dim, 0);
    for (auto [axis, c] : terms) h.normal[axis] = c;
    h.offset = offset;
    return h;
}

void sort_facets(std::vector<Hyperplane>& f) {
    std::sort(f.begin(), f.end(), [](const Hyperplane& a, const Hyperplane& b) {
        return a.normal != b.normal ? a.normal < b.normal : a.offset < b.offset;
    });
}

void sort_edges(std::vector<std::pair<uint32_t, uint32_t>>& e) { std::sort(e.begin(), e.end()); }

// The segment [0, 2]: every built-in kind in dimension 1.
Polytope segment(PolytopeKind kind) {
    Polytope p;
    p.kind = kind;
    p.dim = 1;
    p.coords = {0, 2};
    p.edges = {{0, 1}};
    p.facets = {plane(1, {{0, -1}}, 0), plane(1, {{0, 1}}, 2)};
    sort_facets(p.facets);
    return p;
}

std::vector<int64_t> simplex_coords(int dim) {
    std::vector<int64_t> c(static_cast<size_t>(dim + 1) * dim, 0);
    for (int i = 0; i < dim; ++i) c[static_cast<size_t>(i + 1) * dim + i] = 2;
    return c;
}

}  // namespace

Polytope make_cube(int dim) {
    check_dim(dim);
    if (dim > 20) throw std::invalid_argument("cube dimension too large");
    Polytope p;
    p.kind = PolytopeKind::cube;
    p.dim = dim;
    const uint32_t n = 1u << dim;
    p.coords.resize(static_cast<size_t>(n) * dim);
    for (uint32_t v = 0; v < n; ++v)
        for (int i = 0; i < dim; ++i) p.coords[static_cast<size_t>(v) * dim + i] = 2 * ((v >> i) & 1);
    for (uint32_t v = 0; v < n; ++v)
        for (int i = 0; i < dim; ++i)
            if (!((v >> i) & 1)) p.edges.emplace_back(v, v | (1u << i));
    sort_edges(p.edges);
    for (int i = 0; i < dim; ++i) {
        p.facets.push_back(plane(dim, {{i, -1}}, 0));
        p.facets.push_back(plane(dim, {{i, 1}}, 2));
    }
    sort_facets(p.facets);
    return p;
}

Polytope make_simplex(int dim) {
    check_dim(dim);
    if (dim == 1) return segment(PolytopeKind::simplex);
    Polytope p;
    p.kind = PolytopeKind::simplex;
    p.dim = dim;
    p.coords = simplex_coords(dim);
    for (uint32_t u = 0; u <= static_cast<uint32_t>(dim); ++u)
        for (uint32_t v = u + 1; v <= static_cast<uint32_t>(dim); ++v) p.edges.emplace_back(u, v);
    for (int i = 0; i < dim; ++i) p.facets.push_back(plane(dim, {{i, -1}}, 0));
    Hyperplane sum;
    sum.normal.assign(dim, 1);
    sum.offset = 2;
    p.facets.push_back(sum);
    sort_facets(p.facets);
    return p;
}

Polytope make_pyramid(int dim) {
    check_dim(dim);
    if (dim == 1) return segment(PolytopeKind::pyramid);
    Polytope base = make_cube(dim - 1);
    Polytope p;
    p.kind = PolytopeKind::pyramid;
    p.dim = dim;
    const uint32_t nb = base.num_vertices();
    for (uint32_t v = 0; v < nb; ++v) {
        auto c = base.vertex(v);
        p.coords.insert(p.coords.end(), c.begin(), c.end());
        p.coords.push_back(0);
    }
    for (int i = 0; i < dim - 1; ++i) p.coords.push_back(1);
    p.coords.push_back(2);
    p.edges = base.edges;
    for (uint32_t v = 0; v < nb; ++v) p.edges.emplace_back(v, nb);
    sort_edges(p.edges);
    const int h = dim - 1;
    p.facets.push_back(plane(dim, {{h, -1}}, 0));
    for (int i = 0; i < h; ++i) {
        p.facets.push_back(plane(dim, {{i, -2}, {h, 1}}, 0));
        p.facets.push_back(plane(dim, {{i, 2}, {h, 1}}, 4));
    }
    sort_facets(p.facets);
    return p;
}

Polytope make_prism(int dim) {
    check_dim(dim);
    if (dim == 1) return segment(PolytopeKind::prism);
    const int m = dim - 1;  // the simplex's dimension
    const auto sc = simplex_coords(m);
    const uint32_t ns = m + 1;
    Polytope p;
    p.kind = PolytopeKind::prism;
    p.dim = dim;
    for (int64_t top : {0, 2})
        for (uint32_t v = 0; v < ns; ++v) {
            p.coords.insert(p.coords.end(), sc.begin() + static_cast<size_t>(v) * m, sc.begin() + static_cast<size_t>(v + 1) * m);
            p.coords.push_back(top);
        }
    for (uint32_t u = 0; u < ns; ++u) {
        for (uint32_t v = u + 1; v < ns; ++v) {
            p.edges.emplace_back(u, v);
            p.edges.emplace_back(ns + u, ns + v);
        }
        p.edges.emplace_back(u, ns + u);
    }
    sort_edges(p.edges);
    for (int i = 0; i < m; ++i) p.facets.push_back(plane(dim, {{i, -1}}, 0));
    Hyperplane sum;
    sum.normal.assign(dim, 1);
    sum.normal[m] = 0;
    sum.offset = 2;
    p.facets.push_back(sum);
    p.facets.push_back(plane(dim, {{m, -1}}, 0));
    p.facets.push_back(plane(dim, {{m, 1}}, 2));
    sort_facets(p.facets);
    return p;
}

void check_offered_dim(PolytopeKind kind, int dim) {
    check_dim(dim);
    if (kind == PolytopeKind::cube && dim > kMaxOfferedCubeDim)
        throw std::invalid_argument("cube dimension " + std::to_string(dim) + " out of range (1 to " + std::to_string(kMaxOfferedCubeDim) + ")");
}

Polytope make_polytope(PolytopeKind kind, int dim) {
    switch (kind) {
        case PolytopeKind::cube: return make_cube(dim);
        case PolytopeKind::simplex: return make_simplex(dim);
        case PolytopeKind::pyramid: return make_pyramid(dim);
        case PolytopeKind::prism: return make_prism(dim);
        case PolytopeKind::custom: break;
    }
    throw std::invalid_argument("a custom polytope needs its vertex list");
}

namespace {

template <class T>
std::vector<Hyperplane> facets_with(int dim, std::span<const int64_t> coords) {
    const auto n = static_cast<uint32_t>(coords.size() / dim);
    std::unique_ptr<HullWorkspace<T>, void (*)(HullWorkspace<T>*)> ws(new_hull_workspace<T>(), delete_hull_workspace<T>);
    std::vector<BoundaryFacet> boundary;
    if (!placing_hull_boundary<T>(dim, coords.data(), n, *ws, boundary))
        throw std::invalid_argument("the vertices do not span " + std::to_string(dim) + "-dimensional space");
    std::vector<Hyperplane> out;
    std::vector<mpz_class> m;
    for (const auto& f : boundary) {
        const int64_t* o = coords.data() + static_cast<size_t>(f.v[0]) * dim;
        std::vector<mpz_class> normal(dim);
        m.assign(static_cast<size_t>(dim) * dim, 0);
        for (int r = 0; r + 1 < dim; ++r) {
            const int64_t* p = coords.data() + static_cast<size_t>(f.v[r + 1]) * dim;
            for (int j = 0; j < dim; ++j) m[r * dim + j] = mpz_class(static_cast<long>(p[j] - o[j]));
        }
        exact::last_row_cofactors(m.data(), dim, normal.data());
        mpz_class g = 0;
        for (auto& c : normal) g = gcd(g, c);
        mpz_class offset = 0, inner = 0;
        const int64_t* w = coords.data() + static_cast<size_t>(f.inner) * dim;
        for (int j = 0; j < dim; ++j) {
            normal[j] /= g;
            offset += normal[j] * static_cast<long>(o[j]);
            inner += normal[j] * static_cast<long>(w[j]);
        }
        if (inner > offset) {
            for (auto& c : normal) c = -c;
            offset = -offset;
        }
        Hyperplane h;
        for (auto& c : normal) {
            if (!c.fits_slong_p()) throw std::invalid_argument("vertex coordinates too large");
            h.normal.push_back(c.get_si());
        }
        if (!offset.fits_slong_p()) throw std::invalid_argument("vertex coordinates too large");
        h.offset = offset.get_si();
        out.push_back(std::move(h));
    }
    sort_facets(out);
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

// Saturates at INT64_MAX: -INT64_MIN does not exist (a table file's coordinates can hold it).
int64_t max_abs(std::span<const int64_t> v) {
    int64_t m = 0;
    for (int64_t x : v) m = std::max(m, x == std::numeric_limits<int64_t>::min() ? std::numeric_limits<int64_t>::max() : x < 0 ? -x : x);
    return m;
}

// Bitset of the facets through each vertex.
std::vector<std::vector<uint64_t>> incidence(int dim, std::span<const int64_t> coords, std::span<const Hyperplane> facets) {
    const size_t n = coords.size() / dim;
    const size_t words = (facets.size() + 63) / 64;
    std::vector<std::vector<uint64_t>> inc(n, std::vector<uint64_t>(words, 0));
    for (size_t v = 0; v < n; ++v)
        for (size_t f = 0; f < facets.size(); ++f) {
            __int128 s = 0;
            for (int j = 0; j < dim; ++j) s += static_cast<__int128>(facets[f].normal[j]) * coords[v * dim + j];
            if (s == facets[f].offset) inc[v][f / 64] |= 1ull << (f % 64);
        }
    return inc;
}

}  // namespace

std::vector<Hyperplane> compute_facets(int dim, std::span<const int64_t> coords) {
    check_dim(dim);
    if (exact::int64_is_exact(dim, max_abs(coords))) return facets_with<int64_t>(dim, coords);
    return facets_with<mpz_class>(dim, coords);
}

std::vector<std::pair<uint32_t, uint32_t>> compute_edges(int dim, std::span<const int64_t> coords,
                                                         std::span<const Hyperplane> facets) {
    const auto inc = incidence(dim, coords, facets);
    const auto n = static_cast<uint32_t>(inc.size());
    std::vector<std::pair<uint32_t, uint32_t>> edges;
    std::vector<uint64_t> common;
    for (uint32_t u = 0; u < n; ++u)
        for (uint32_t v = u + 1; v < n; ++v) {
            // u v is an edge iff the smallest face containing both has no other vertex.
            common.resize(inc[u].size());
            for (size_t w = 0; w < common.size(); ++w) common[w] = inc[u][w] & inc[v][w];
            bool edge = true;
            for (uint32_t x = 0; x < n && edge; ++x) {
                if (x == u || x == v) continue;
                bool on_all = true;
                for (size_t w = 0; w < common.size() && on_all; ++w) on_all = (inc[x][w] & common[w]) == common[w];
                if (on_all) edge = false;
            }
            if (edge) edges.emplace_back(u, v);
        }
    return edges;
}

Polytope make_custom_polytope(int dim, std::vector<int64_t> coords) {
    check_dim(dim);
    if (coords.empty() || coords.size() % dim != 0)
        throw std::invalid_argument("vertex list length is not a multiple of the dimension " + std::to_string(dim));
    const size_t n = coords.size() / dim;
    if (n > 64) throw std::invalid_argument("a custom polytope may have at most 64 vertices");
    if (max_abs(coords) > (int64_t(1) << 40)) throw std::invalid_argument("vertex coordinates too large (limit 2^40)");
    for (size_t a = 0; a < n; ++a)
        for (size_t b = a + 1; b < n; ++b)
            if (std::equal(coords.begin() + a * dim, coords.begin() + (a + 1) * dim, coords.begin() + b * dim))
                throw std::invalid_argument("vertex " + std::to_string(b) + " repeats vertex " + std::to_string(a));
    Polytope p;
    p.kind = PolytopeKind::custom;
    p.dim = dim;
    p.facets = compute_facets(dim, coords);
    // A vertex is a vertex of the hull iff the normals of its facets span R^d.
    const auto inc = incidence(dim, coords, p.facets);
    for (size_t v = 0; v < n; ++v) {
        std::vector<mpz_class> m;
        int rows = 0;
        for (size_t f = 0; f < p.facets.size(); ++f)
            if ((inc[v][f / 64] >> (f % 64)) & 1) {
                ++rows;
                for (int64_t c : p.facets[f].normal) m.emplace_back(static_cast<long>(c));
            }
        int pivots[kMaxDim];
        if (rows < dim || exact::pivot_columns(m.data(), rows, dim, pivots) < dim)
            throw std::invalid_argument("point " + std::to_string(v) + " is not a vertex of the convex hull");
    }
    p.coords = std::move(coords);
    p.edges = compute_edges(dim, p.coords, p.facets);
    return p;
}

}  // namespace isohull::tables
