#include "isohull/tables/patch.hpp"

#include <algorithm>
#include <bit>
#include <numeric>
#include <stdexcept>
#include <string>

#include "exact.hpp"
#include "placing_hull.hpp"

namespace isohull::tables {

namespace {

// Per-thread scratch space for one number type: the hull, a snapshot of it, and buffers.
template <class T>
struct Scratch {
    using Hull = std::unique_ptr<HullWorkspace<T>, void (*)(HullWorkspace<T>*)>;
    Hull hull{new_hull_workspace<T>(), delete_hull_workspace<T>};
    Hull snapshot{new_hull_workspace<T>(), delete_hull_workspace<T>};
    std::vector<int64_t> pts;
    std::vector<uint32_t> which;
    std::vector<uint64_t> supports;
    std::vector<BoundaryFacet> boundary;
    std::vector<T> matrix;
};

template <class T>
Scratch<T>& scratch() {
    thread_local Scratch<T> s;
    return s;
}

bool bit(std::span<const uint64_t> labeling, uint32_t v) { return (labeling[v / 64] >> (v % 64)) & 1; }

}  // namespace

struct PatchGenerator::Impl {
    Polytope polytope;
    PatchOptions options;
    int dim = 0;
    uint32_t n = 0;
    size_t words = 0;
    // Candidate points of W+, coordinates doubled so that edge midpoints are integral, in
    // lexicographic order comparing the last coordinate first. id < n: vertex id; otherwise
    // the midpoint of edge id - n.
    std::vector<int64_t> coords;
    std::vector<uint32_t> ids;
    size_t facet_words = 0;
    std::vector<uint64_t> facet_mask;  // facets through each candidate
    bool exact_int64 = true;
    size_t prefix_end = 0;          // candidates [0, prefix_end) lie on the lowest level
    uint64_t prefix_vertices = 0;   // the vertices there (polytopes with at most 64 vertices)

    void prepare() {
        dim = polytope.dim;
        n = polytope.num_vertices();
        words = (n + 63) / 64;
        const uint32_t total = n + static_cast<uint32_t>(polytope.edges.size());
        std::vector<int64_t> raw(static_cast<size_t>(total) * dim);
        for (uint32_t v = 0; v < n; ++v)
            for (int j = 0; j < dim; ++j) raw[static_cast<size_t>(v) * dim + j] = 2 * polytope.vertex(v)[j];
        for (size_t e = 0; e < polytope.edges.size(); ++e) {
            auto [a, b] = polytope.edges[e];
            for (int j = 0; j < dim; ++j) raw[(n + e) * dim + j] = polytope.vertex(a)[j] + polytope.vertex(b)[j];
        }
        std::vector<uint32_t> order(total);
        std::iota(order.begin(), order.end(), 0u);
        std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
            for (int j = dim - 1; j >= 0; --j) {
                int64_t x = raw[static_cast<size_t>(a) * dim + j], y = raw[static_cast<size_t>(b) * dim + j];
                if (x != y) return x < y;
            }
            return false;
        });
        ids = order;
        coords.resize(raw.size());
        int64_t max_abs = 0;
        for (uint32_t i = 0; i < total; ++i)
            for (int j = 0; j < dim; ++j) {
                int64_t c = raw[static_cast<size_t>(order[i]) * dim + j];
                coords[static_cast<size_t>(i) * dim + j] = c;
                max_abs = std::max(max_abs, c < 0 ? -c : c);
            }
        exact_int64 = exact::int64_is_exact(dim, max_abs);
        // The candidates on the lowest level of the last coordinate come first; they depend
        // only on the vertices there (a midpoint there joins two vertices there).
        prefix_end = 0;
        while (prefix_end < total && coords[prefix_end * dim + dim - 1] == coords[dim - 1]) ++prefix_end;
        prefix_vertices = 0;
        for (uint32_t v = 0; v < n && v < 64; ++v)
            if (2 * polytope.vertex(v)[dim - 1] == coords[dim - 1]) prefix_vertices |= uint64_t(1) << v;
        const auto& facets = polytope.facets;
        facet_words = (facets.size() + 63) / 64;
        facet_mask.assign(static_cast<size_t>(total) * facet_words, 0);
        for (uint32_t i = 0; i < total; ++i)
            for (size_t f = 0; f < facets.size(); ++f) {
                __int128 s = 0;
                for (int j = 0; j < dim; ++j) s += static_cast<__int128>(facets[f].normal[j]) * coords[static_cast<size_t>(i) * dim + j];
                if (s == 2 * static_cast<__int128>(facets[f].offset)) facet_mask[i * facet_words + f / 64] |= 1ull << (f % 64);
            }
    }

    bool takes_complement(std::span<const uint64_t> labeling) const {
        if (options.pure_hull || polytope.kind != PolytopeKind::cube) return false;
        int count = 0;
        uint32_t first = 0;
        for (size_t w = 0; w < words; ++w) {
            count += std::popcount(labeling[w]);
            if (count > 2) return false;
        }
        if (count != 2) return false;
        while (!bit(labeling, first)) ++first;
        return bit(labeling, first ^ (n - 1));
    }

    // Appends the W+ points among candidates [begin, end) to pts (and their candidate
    // positions to which).
    void collect(std::span<const uint64_t> labeling, bool complement, size_t begin, size_t end, std::vector<int64_t>& pts,
                 std::vector<uint32_t>& which, std::vector<uint64_t>& supports) const {
        auto positive = [&](uint32_t v) { return bit(labeling, v) != complement; };
        for (size_t i = begin; i < end; ++i) {
            uint32_t id = ids[i];
            bool in = id < n ? positive(id) : positive(polytope.edges[id - n].first) != positive(polytope.edges[id - n].second);
            if (!in) continue;
            pts.insert(pts.end(), coords.begin() + i * dim, coords.begin() + (i + 1) * dim);
            which.push_back(static_cast<uint32_t>(i));
            if (facet_words == 1) supports.push_back(facet_mask[i]);
        }
    }

    // The polytope's facets through each point, for the hull to skip facets that lie in one
    // (no later point can see them, and they are not part of the patch).
    const uint64_t* supports_of(const std::vector<uint64_t>& s) const { return facet_words == 1 ? s.data() : nullptr; }

    template <class T>
    Patch build(std::span<const uint64_t> labeling, bool complement) const {
        Scratch<T>& sc = scratch<T>();
        sc.pts.clear();
        sc.which.clear();
        sc.supports.clear();
        collect(labeling, complement, 0, ids.size(), sc.pts, sc.which, sc.supports);
        if (sc.which.empty()) return Patch{dim, {}};
        placing_hull_insert<T>(dim, sc.pts.data(), 0, static_cast<uint32_t>(sc.which.size()), *sc.hull, supports_of(sc.supports));
        return emit<T>(complement);
    }

    // Labelings that agree on the first facet's vertices (the vertices of lowest last
    // coordinate, whose points come first in lexicographic order) share the hull of those
    // points: it is built once and each labeling continues from a copy.
    template <class T>
    void build_sharing_prefix(std::span<const uint64_t> labelings, Patch* out) const {
        Scratch<T>& sc = scratch<T>();
        std::vector<size_t> order(labelings.size());
        std::iota(order.begin(), order.end(), size_t(0));
        std::stable_sort(order.begin(), order.end(),
                         [&](size_t a, size_t b) { return (labelings[a] & prefix_vertices) < (labelings[b] & prefix_vertices); });
        std::vector<int64_t> prefix_pts;
        std::vector<uint32_t> prefix_which;
        std::vector<uint64_t> prefix_supports;
        bool have_prefix = false;
        uint64_t current = 0;
        for (size_t o = 0; o < order.size(); ++o) {
            const uint64_t l = labelings[order[o]];
            const std::span<const uint64_t> lab(&l, 1);
            if (takes_complement(lab)) {
                out[order[o]] = build<T>(lab, true);
                continue;
            }
            if (!have_prefix || (l & prefix_vertices) != current) {
                current = l & prefix_vertices;
                have_prefix = true;
                prefix_pts.clear();
                prefix_which.clear();
                prefix_supports.clear();
                collect(lab, false, 0, prefix_end, prefix_pts, prefix_which, prefix_supports);
                placing_hull_insert<T>(dim, prefix_pts.data(), 0, static_cast<uint32_t>(prefix_which.size()), *sc.hull,
                                       supports_of(prefix_supports));
                save_hull_state(*sc.hull, *sc.snapshot);
            } else {
                restore_hull_state(*sc.snapshot, *sc.hull);
            }
            sc.pts = prefix_pts;
            sc.which = prefix_which;
            sc.supports = prefix_supports;
            collect(lab, false, prefix_end, ids.size(), sc.pts, sc.which, sc.supports);
            if (sc.which.empty()) {
                out[order[o]] = Patch{dim, {}};
                continue;
            }
            placing_hull_insert<T>(dim, sc.pts.data(), static_cast<uint32_t>(prefix_which.size()), static_cast<uint32_t>(sc.which.size()),
                                   *sc.hull, supports_of(sc.supports));
            out[order[o]] = emit<T>(false);
        }
    }

    // The patch from the hull of the points in scratch: the boundary facets in no polytope
    // facet, oriented and sorted.
    template <class T>
    Patch emit(bool complement) const {
        Scratch<T>& sc = scratch<T>();
        const auto& pts = sc.pts;
        const auto& which = sc.which;
        if (!placing_hull_result(*sc.hull, sc.boundary))
            throw std::logic_error("patch: W+ is not full-dimensional");  // excluded by Lemma 1
        struct Out {
            std::array<uint32_t, kMaxDim> e;
            bool swap;
        };
        thread_local std::vector<Out> out;
        auto& m = sc.matrix;
        out.clear();
        m.resize(static_cast<size_t>(dim) * dim);
        for (const auto& f : sc.boundary) {
            bool on_polytope_facet = false;
            for (size_t w = 0; w < facet_words && !on_polytope_facet; ++w) {
                uint64_t mask = ~0ull;
                for (int j = 0; j < dim; ++j) mask &= facet_mask[which[f.v[j]] * facet_words + w];
                on_polytope_facet = mask != 0;
            }
            if (on_polytope_facet) continue;
            // Sort the vertices by edge index, then fix the orientation.
            std::array<uint32_t, kMaxDim> local{};
            std::array<std::pair<uint32_t, uint32_t>, kMaxDim> by_edge{};
            for (int j = 0; j < dim; ++j) {
                uint32_t id = ids[which[f.v[j]]];
                if (id < n) throw std::logic_error("patch: a polytope vertex on the isosurface");  // Theorem 2
                by_edge[j] = {id - n, f.v[j]};
            }
            std::sort(by_edge.begin(), by_edge.begin() + dim);
            Out o{};
            for (int j = 0; j < dim; ++j) {
                o.e[j] = by_edge[j].first;
                local[j] = by_edge[j].second;
            }
            const int64_t* p0 = pts.data() + static_cast<size_t>(local[0]) * dim;
            for (int r = 0; r < dim; ++r) {
                const int64_t* p = pts.data() + static_cast<size_t>(r + 1 < dim ? local[r + 1] : f.inner) * dim;
                for (int j = 0; j < dim; ++j) m[r * dim + j] = T(p[j] - p0[j]);
            }
            // The inner point lies inside conv(W+): the outward normal gives a negative sign.
            // A complemented patch is the hull of the negative side, so there it is positive.
            int s = exact::orientation_sign(m.data(), dim);
            o.swap = dim >= 2 && (complement ? s < 0 : s > 0);
            out.push_back(o);
        }
        std::sort(out.begin(), out.end(), [&](const Out& a, const Out& b) {
            return std::lexicographical_compare(a.e.begin(), a.e.begin() + dim, b.e.begin(), b.e.begin() + dim);
        });
        Patch patch;
        patch.dim = dim;
        patch.edges.reserve(out.size() * dim);
        for (auto& o : out) {
            if (o.swap) std::swap(o.e[dim - 2], o.e[dim - 1]);
            patch.edges.insert(patch.edges.end(), o.e.begin(), o.e.begin() + dim);
        }
        return patch;
    }
};

PatchGenerator::PatchGenerator(Polytope polytope, PatchOptions options) : impl_(std::make_unique<Impl>()) {
    impl_->polytope = std::move(polytope);
    impl_->options = options;
    impl_->prepare();
}
PatchGenerator::~PatchGenerator() = default;
PatchGenerator::PatchGenerator(PatchGenerator&&) noexcept = default;
PatchGenerator& PatchGenerator::operator=(PatchGenerator&&) noexcept = default;

const Polytope& PatchGenerator::polytope() const { return impl_->polytope; }
const PatchOptions& PatchGenerator::options() const { return impl_->options; }
size_t PatchGenerator::labeling_words() const { return impl_->words; }

bool PatchGenerator::takes_complement(std::span<const uint64_t> labeling) const { return impl_->takes_complement(labeling); }

namespace {

void check_labeling(std::span<const uint64_t> labeling, size_t words, uint32_t n) {
    if (labeling.size() != words)
        throw std::invalid_argument("labeling has " + std::to_string(labeling.size()) + " words, expected " + std::to_string(words));
    if (n % 64 != 0 && (labeling.back() >> (n % 64)) != 0)
        throw std::invalid_argument("labeling has bits beyond vertex " + std::to_string(n - 1));
}

}  // namespace

Patch PatchGenerator::patch(std::span<const uint64_t> labeling) const {
    check_labeling(labeling, impl_->words, impl_->n);
    const bool complement = impl_->takes_complement(labeling);
    return impl_->exact_int64 ? impl_->build<int64_t>(labeling, complement) : impl_->build<mpz_class>(labeling, complement);
}

std::vector<Patch> PatchGenerator::patches(std::span<const uint64_t> labelings) const {
    if (impl_->words != 1) throw std::invalid_argument("patches(): polytopes with at most 64 vertices");
    for (const uint64_t& l : labelings) check_labeling({&l, 1}, 1, impl_->n);
    std::vector<Patch> out(labelings.size());
    if (impl_->exact_int64) impl_->build_sharing_prefix<int64_t>(labelings, out.data());
    else impl_->build_sharing_prefix<mpz_class>(labelings, out.data());
    return out;
}

uint64_t PatchGenerator::prefix_vertices() const { return impl_->prefix_vertices; }

Patch PatchGenerator::patch(uint64_t labeling) const {
    if (impl_->words != 1) throw std::invalid_argument("a 64-bit labeling needs a polytope with at most 64 vertices");
    return patch(std::span<const uint64_t>(&labeling, 1));
}

}  // namespace isohull::tables
