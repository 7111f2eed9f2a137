#include <isohull/tables/patch.hpp>

#include <algorithm>
#include <bit>
#include <numeric>
#include <stdexcept>
#include <string>

#include "exact.hpp"
#include "placing_hull.hpp"

namespace isohull::tables {

namespace {

// Per-thread scratch space for one number type: the hull and buffers.
template <class T>
struct Scratch {
    using Hull = std::unique_ptr<HullWorkspace<T>, void (*)(HullWorkspace<T>*)>;
    Hull hull{new_hull_workspace<T>(), delete_hull_workspace<T>};
    std::vector<int64_t> pts;
    std::vector<uint32_t> which;
    std::vector<uint64_t> supports;
    std::vector<BoundaryFacet> boundary;
    std::vector<T> matrix;
    std::vector<uint32_t> edges;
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
    uint64_t prefix_vertices = 0;   // the vertices of lowest last coordinate (polytopes with at most 64 vertices)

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

    // Whether candidate i is in W+.
    bool candidate_in(std::span<const uint64_t> labeling, bool complement, size_t i) const {
        auto positive = [&](uint32_t v) { return bit(labeling, v) != complement; };
        const uint32_t id = ids[i];
        return id < n ? positive(id) : positive(polytope.edges[id - n].first) != positive(polytope.edges[id - n].second);
    }

    // Appends the W+ points among candidates [begin, end) to pts (and their candidate
    // positions to which).
    void collect(std::span<const uint64_t> labeling, bool complement, size_t begin, size_t end, std::vector<int64_t>& pts,
                 std::vector<uint32_t>& which, std::vector<uint64_t>& supports) const {
        for (size_t i = begin; i < end; ++i) {
            if (!candidate_in(labeling, complement, i)) continue;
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
        Patch patch{dim, {}};
        if (sc.which.empty()) return patch;
        placing_hull_insert<T>(dim, sc.pts.data(), 0, static_cast<uint32_t>(sc.which.size()), *sc.hull, supports_of(sc.supports));
        emit<T>(complement, patch.edges);
        return patch;
    }

    // A batch of labelings as a depth-first walk over the trie of their W+ candidate sets:
    // labelings whose sets agree on the first candidates share the hull of those points, and
    // each branching continues from a mark of it (sharing whole levels of the polytope, such
    // as a cube's bottom facet, and runs of the levels after it).
    template <class T>
    void build_sharing_prefixes(std::span<const uint64_t> labelings, const PatchSink& out) const {
        Scratch<T>& sc = scratch<T>();
        const size_t total = ids.size(), pw = (total + 63) / 64;
        std::vector<size_t> order;
        std::vector<uint64_t> presence(labelings.size() * pw, 0);
        for (size_t t = 0; t < labelings.size(); ++t) {
            const std::span<const uint64_t> lab(&labelings[t], 1);
            if (takes_complement(lab)) {
                const Patch patch = build<T>(lab, true);
                out(t, patch.edges);
                continue;
            }
            order.push_back(t);
            for (size_t i = 0; i < total; ++i)
                if (candidate_in(lab, false, i)) presence[t * pw + i / 64] |= uint64_t(1) << (i % 64);
        }
        // Lexicographic order of the candidate sets, candidate 0 first, absent before present.
        std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
            for (size_t w = 0; w < pw; ++w) {
                const uint64_t x = presence[a * pw + w] ^ presence[b * pw + w];
                if (x) return ((presence[a * pw + w] >> std::countr_zero(x)) & 1) == 0;
            }
            return a < b;
        });
        sc.pts.clear();
        sc.which.clear();
        sc.supports.clear();
        if (!order.empty()) walk<T>(order, presence, pw, 0, order.size(), 0, out);
    }

    // The labelings order[lo..hi) agree on candidates [0, pos), whose points the hull holds.
    template <class T>
    void walk(const std::vector<size_t>& order, const std::vector<uint64_t>& presence, size_t pw, size_t lo, size_t hi, size_t pos,
              const PatchSink& out) const {
        Scratch<T>& sc = scratch<T>();
        const size_t total = ids.size();
        auto present = [&](size_t t, size_t i) { return ((presence[order[t] * pw + i / 64] >> (i % 64)) & 1) != 0; };
        const auto first_new = static_cast<uint32_t>(sc.which.size());
        // Sorted, the range agrees on a candidate exactly when its first and last labelings do.
        for (; pos < total && present(lo, pos) == present(hi - 1, pos); ++pos) {
            if (!present(lo, pos)) continue;
            sc.pts.insert(sc.pts.end(), coords.begin() + static_cast<std::ptrdiff_t>(pos * dim),
                          coords.begin() + static_cast<std::ptrdiff_t>((pos + 1) * dim));
            sc.which.push_back(static_cast<uint32_t>(pos));
            if (facet_words == 1) sc.supports.push_back(facet_mask[pos]);
        }
        const auto count = static_cast<uint32_t>(sc.which.size());
        if (count > first_new)
            placing_hull_insert<T>(dim, sc.pts.data(), first_new, count, *sc.hull, supports_of(sc.supports));
        if (pos == total) {
            sc.edges.clear();
            if (count > 0) emit<T>(false, sc.edges);
            for (size_t t = lo; t < hi; ++t) out(order[t], sc.edges);  // more than one: repeated labelings
            return;
        }
        size_t mid = lo;
        while (!present(mid, pos)) ++mid;
        // With no point yet there is nothing to keep: the next insertion starts afresh.
        const bool mark = count > 0;
        if (mark) hull_mark(*sc.hull);
        walk<T>(order, presence, pw, lo, mid, pos + 1, out);
        if (mark) hull_rollback(*sc.hull);
        sc.pts.resize(static_cast<size_t>(count) * dim);
        sc.which.resize(count);
        if (facet_words == 1) sc.supports.resize(count);
        walk<T>(order, presence, pw, mid, hi, pos, out);
    }

    // The patch from the hull of the points in scratch: the boundary facets in no polytope
    // facet, oriented and sorted.
    template <class T>
    void emit(bool complement, std::vector<uint32_t>& edges) const {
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
        out.clear();
        sc.matrix.resize(static_cast<size_t>(dim) * dim);
        T* m = sc.matrix.data();
        const int64_t* all_pts = pts.data();
        for (const auto& f : sc.boundary) {
            bool on_polytope_facet = false;
            for (size_t w = 0; w < facet_words && !on_polytope_facet; ++w) {
                uint64_t mask = ~0ull;
                for (int j = 0; j < dim; ++j) mask &= facet_mask[which[f.v[j]] * facet_words + w];
                on_polytope_facet = mask != 0;
            }
            if (on_polytope_facet) continue;
            // Sort the vertices by edge index, then fix the orientation.
            std::array<uint32_t, kMaxDim> local;  // only the first dim entries are used
            std::array<std::pair<uint32_t, uint32_t>, kMaxDim> by_edge;
            for (int j = 0; j < dim; ++j) {
                uint32_t id = ids[which[f.v[j]]];
                if (id < n) throw std::logic_error("patch: a polytope vertex on the isosurface");  // Theorem 2
                by_edge[j] = {id - n, f.v[j]};
            }
            std::sort(by_edge.begin(), by_edge.begin() + dim);
            Out o;
            for (int j = 0; j < dim; ++j) {
                o.e[j] = by_edge[j].first;
                local[j] = by_edge[j].second;
            }
            const int64_t* p0 = all_pts + static_cast<size_t>(local[0]) * dim;
            for (int r = 0; r < dim; ++r) {
                const int64_t* p = all_pts + static_cast<size_t>(r + 1 < dim ? local[r + 1] : f.inner) * dim;
                for (int j = 0; j < dim; ++j) m[r * dim + j] = T(p[j] - p0[j]);
            }
            // The inner point lies inside conv(W+): the outward normal gives a negative sign.
            // A complemented patch is the hull of the negative side, so there it is positive.
            int s = exact::orientation_sign(m, dim);
            o.swap = dim >= 2 && (complement ? s < 0 : s > 0);
            out.push_back(o);
        }
        std::sort(out.begin(), out.end(), [&](const Out& a, const Out& b) {
            return std::lexicographical_compare(a.e.begin(), a.e.begin() + dim, b.e.begin(), b.e.begin() + dim);
        });
        edges.clear();
        for (auto& o : out) {
            if (o.swap) std::swap(o.e[dim - 2], o.e[dim - 1]);
            edges.insert(edges.end(), o.e.begin(), o.e.begin() + dim);
        }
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

void PatchGenerator::patches(std::span<const uint64_t> labelings, const PatchSink& sink) const {
    if (impl_->words != 1) throw std::invalid_argument("patches(): polytopes with at most 64 vertices");
    for (const uint64_t& l : labelings) check_labeling({&l, 1}, 1, impl_->n);
    if (impl_->exact_int64) impl_->build_sharing_prefixes<int64_t>(labelings, sink);
    else impl_->build_sharing_prefixes<mpz_class>(labelings, sink);
}

std::vector<Patch> PatchGenerator::patches(std::span<const uint64_t> labelings) const {
    std::vector<Patch> out(labelings.size());
    patches(labelings, [&](size_t i, std::span<const uint32_t> edges) { out[i] = Patch{impl_->dim, {edges.begin(), edges.end()}}; });
    return out;
}

uint64_t PatchGenerator::prefix_vertices() const { return impl_->prefix_vertices; }

Patch PatchGenerator::patch(uint64_t labeling) const {
    if (impl_->words != 1) throw std::invalid_argument("a 64-bit labeling needs a polytope with at most 64 vertices");
    return patch(std::span<const uint64_t>(&labeling, 1));
}

}  // namespace isohull::tables
