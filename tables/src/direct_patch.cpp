#include <isohull/tables/direct_patch.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "exact.hpp"
#include "placing_hull.hpp"

namespace isohull::tables {

namespace {

// Per-thread scratch space for one number type.
template <class T>
struct DirectScratch {
    using Hull = std::unique_ptr<HullWorkspace<T>, void (*)(HullWorkspace<T>*)>;
    Hull hull{new_hull_workspace<T>(), delete_hull_workspace<T>};
    std::vector<BoundaryFacet> boundary;
    std::vector<T> matrix;
};

template <class T>
DirectScratch<T>& direct_scratch() {
    thread_local DirectScratch<T> s;
    return s;
}

// A candidate point of W+: its integer coordinates, what it is (vertex v, or edge e as
// n + e) and the cube facets it lies on (bit 2a: coordinate a is 0, bit 2a + 1: it is 2^K).
struct Candidate {
    std::array<int64_t, 6> x{};
    uint32_t id = 0;
    uint64_t facets = 0;
};

}  // namespace

struct DirectCubePatcher::Impl {
    Polytope cube;
    PatchOptions options;
    int dim = 0;
    uint32_t n = 0;
    std::vector<int> edge_axis;

    bool takes_complement(uint64_t labeling) const {
        if (options.pure_hull || std::popcount(labeling) != 2) return false;
        const uint32_t first = static_cast<uint32_t>(std::countr_zero(labeling));
        return ((labeling >> (first ^ (n - 1))) & 1) != 0;
    }

    template <class T>
    void build(const std::vector<Candidate>& cand, bool complement, std::vector<uint32_t>& edges) const {
        DirectScratch<T>& sc = direct_scratch<T>();
        const int d = dim;
        thread_local std::vector<int64_t> pts;
        thread_local std::vector<uint64_t> supports;
        pts.clear();
        supports.clear();
        for (const Candidate& c : cand) {
            pts.insert(pts.end(), c.x.begin(), c.x.begin() + d);
            supports.push_back(c.facets);
        }
        placing_hull_insert<T>(d, pts.data(), 0, static_cast<uint32_t>(cand.size()), *sc.hull, supports.data());
        if (!placing_hull_result(*sc.hull, sc.boundary))
            throw std::logic_error("direct patch: W+ is not full-dimensional");  // excluded by Lemma 1
        struct Out {
            std::array<uint32_t, kMaxDim> e;
            bool swap;
        };
        thread_local std::vector<Out> out;
        out.clear();
        sc.matrix.resize(static_cast<size_t>(d) * d);
        T* m = sc.matrix.data();
        for (const BoundaryFacet& f : sc.boundary) {
            uint64_t common = ~uint64_t(0);
            for (int j = 0; j < d; ++j) common &= cand[f.v[j]].facets;
            if (common) continue;  // in a facet of the cube
            std::array<std::pair<uint32_t, uint32_t>, kMaxDim> by_edge;
            for (int j = 0; j < d; ++j) {
                const uint32_t id = cand[f.v[j]].id;
                if (id < n) throw std::logic_error("direct patch: a cube vertex on the isosurface");  // Theorem 2
                by_edge[j] = {id - n, f.v[j]};
            }
            std::sort(by_edge.begin(), by_edge.begin() + d);
            Out o;
            const int64_t* p0 = pts.data() + static_cast<size_t>(by_edge[0].second) * d;
            for (int j = 0; j < d; ++j) o.e[j] = by_edge[j].first;
            for (int r = 0; r < d; ++r) {
                const int64_t* p = pts.data() + static_cast<size_t>(r + 1 < d ? by_edge[r + 1].second : f.inner) * d;
                for (int j = 0; j < d; ++j) m[r * d + j] = T(p[j] - p0[j]);
            }
            // As PatchGenerator's emit: the inner point lies inside the hull, so the outward
            // normal gives a negative sign; a complemented hull is the negative side's.
            const int s = exact::orientation_sign(m, d);
            o.swap = d >= 2 && (complement ? s < 0 : s > 0);
            out.push_back(o);
        }
        std::sort(out.begin(), out.end(), [&](const Out& a, const Out& b) {
            return std::lexicographical_compare(a.e.begin(), a.e.begin() + d, b.e.begin(), b.e.begin() + d);
        });
        edges.clear();
        for (Out& o : out) {
            if (o.swap) std::swap(o.e[d - 2], o.e[d - 1]);
            edges.insert(edges.end(), o.e.begin(), o.e.begin() + d);
        }
    }
};

DirectCubePatcher::DirectCubePatcher(int dim, PatchOptions options) : impl_(std::make_unique<Impl>()) {
    if (dim < 1 || dim > 6) throw std::invalid_argument("direct patches: cube dimension 1 to 6");
    impl_->cube = make_cube(dim);
    impl_->options = options;
    impl_->dim = dim;
    impl_->n = impl_->cube.num_vertices();
    for (auto [u, v] : impl_->cube.edges) impl_->edge_axis.push_back(std::countr_zero(u ^ v));
}
DirectCubePatcher::~DirectCubePatcher() = default;
DirectCubePatcher::DirectCubePatcher(DirectCubePatcher&&) noexcept = default;
DirectCubePatcher& DirectCubePatcher::operator=(DirectCubePatcher&&) noexcept = default;

const Polytope& DirectCubePatcher::cube() const { return impl_->cube; }

bool DirectCubePatcher::patch(uint64_t labeling, std::span<const float> crossing, std::vector<uint32_t>& edges) const {
    const Impl& im = *impl_;
    const int d = im.dim;
    const uint32_t n = im.n;
    const uint64_t all = n == 64 ? ~uint64_t(0) : (uint64_t(1) << n) - 1;
    edges.clear();
    if (labeling == 0 || labeling == all || (labeling & ~all)) throw std::invalid_argument("direct patch: labeling of a cell without a crossing");
    if (crossing.size() != im.cube.edges.size()) throw std::invalid_argument("direct patch: one crossing per cube edge");
    const bool complement = im.takes_complement(labeling);
    const uint64_t side = complement ? ~labeling & all : labeling;
    // The scale, the least that makes every crossing an integer: t = m 2^(e - 24) with m an
    // integer below 2^24 (frexp's e), so t 2^(24 - e - z) is one, z the trailing zeros of m.
    // At the midpoints this is the tables' own doubling (K = 1).
    int bits = 1;
    for (size_t e = 0; e < im.cube.edges.size(); ++e) {
        auto [u, v] = im.cube.edges[e];
        if (((labeling >> u) & 1) == ((labeling >> v) & 1)) continue;
        const float t = crossing[e];
        if (!(t > 0.0f && t < 1.0f)) return false;
        int ex = 0;
        const auto m = static_cast<uint32_t>(std::ldexp(std::frexp(t, &ex), 24));
        bits = std::max(bits, 24 - ex - std::countr_zero(m));
    }
    if (bits > kMaxScaleBits) return false;
    const int64_t one = int64_t(1) << bits;
    thread_local std::vector<Candidate> cand;
    cand.clear();
    auto corner = [&](uint32_t v, Candidate& c) {
        for (int a = 0; a < d; ++a) {
            const bool hi = (v >> a) & 1;
            c.x[a] = hi ? one : 0;
            c.facets |= uint64_t(1) << (2 * a + (hi ? 1 : 0));
        }
    };
    for (uint32_t v = 0; v < n; ++v) {
        if (!((side >> v) & 1)) continue;
        Candidate c;
        c.id = v;
        corner(v, c);
        cand.push_back(c);
    }
    for (size_t e = 0; e < im.cube.edges.size(); ++e) {
        auto [u, v] = im.cube.edges[e];
        if (((labeling >> u) & 1) == ((labeling >> v) & 1)) continue;
        Candidate c;
        c.id = n + static_cast<uint32_t>(e);
        corner(u, c);
        const int a = im.edge_axis[e];
        c.facets &= ~(uint64_t(1) << (2 * a));
        c.x[a] = static_cast<int64_t>(std::ldexp(static_cast<double>(crossing[e]), bits));  // exact: a dyadic float
        cand.push_back(c);
    }
    // Lexicographic order, the last coordinate first (distinct points: every crossing is
    // strictly inside its edge).
    std::sort(cand.begin(), cand.end(), [&](const Candidate& p, const Candidate& q) {
        for (int j = d - 1; j >= 0; --j)
            if (p.x[j] != q.x[j]) return p.x[j] < q.x[j];
        return false;
    });
    if (exact::int64_is_exact(d, one)) im.build<int64_t>(cand, complement, edges);
    else im.build<mpz_class>(cand, complement, edges);
    return true;
}

}  // namespace isohull::tables
