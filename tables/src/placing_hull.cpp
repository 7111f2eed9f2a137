#include "placing_hull.hpp"

#include <algorithm>
#include <bit>
#include <memory>
#include <stdexcept>
#include <string>

#include "exact.hpp"

namespace isohull::tables {

namespace {

using Ids = std::array<uint32_t, kMaxDim>;

// Only the first k entries of the arrays are used; they are left uninitialized on purpose
// (facets are made in the hot loop, and every used entry is written before it is read).
struct Facet {
    Facet() noexcept {}  // user-provided, so that emplace_back() does not zero the arrays
    Ids v;                             // k vertices in increasing order, k the flat's dimension
    std::array<int32_t, kMaxDim> nbr;  // neighbour across the ridge opposite v[i], or kWall
    std::array<uint8_t, kMaxDim> back; // that ridge's slot in the neighbour
    uint32_t inner = 0;
};

// A frozen facet made by an insertion (see placing_hull_insert) is never stored: no point can
// see it and it is not in the result, so its neighbours only need to know that the ridge they
// share with it is on the hidden side. kWall stands for it in their links; kUnlinked marks a
// new facet's ridge not linked yet.
constexpr int32_t kWall = -2;
constexpr int32_t kUnlinked = -1;

// A ridge of a new facet, waiting for the other new facet that shares it: the facet's vertices
// less those at `slot` and `skip`.
struct Link {
    uint64_t hash = 0;
    int32_t facet = 0;
    int8_t slot = 0;
    int8_t skip = 0;
};

// An old facet's link before an insertion changed it, for rolling back to a mark.
struct LinkUndo {
    int32_t facet;
    int32_t nbr;
    uint8_t slot;
    uint8_t back;
};

// A mark (see hull_mark). Below full dimension a lift rebuilds everything, so the mark is a
// full copy; at full dimension insertions only append facets and relink old ones, so the
// mark is the sizes, the live list and a position in the undo log.
struct HullMark {
    bool full = false;
    uint32_t count = 0;
    size_t facets = 0, undo = 0, live = 0;
};

}  // namespace

// The hull lives in the flat spanned by the points so far, of dimension k, in the coordinates
// `axes` on which that flat projects one to one (all of them once k = d). Below full
// dimension the k-cells are kept too: the next point off the flat cones over them.
template <class T>
struct HullWorkspace {
    int d = 0;
    int k = 0;
    const int64_t* pts = nullptr;
    const uint64_t* supports = nullptr;  // see placing_hull_insert
    uint32_t count = 0;
    std::array<int, kMaxDim> axes{};
    std::vector<int64_t> local;  // projected coordinates, k per point
    std::vector<uint32_t> basis;
    std::vector<uint32_t> cells;  // k + 1 vertices each, while k < d
    std::vector<Facet> facets;
    std::vector<uint32_t> seen;  // per facet: the stamp of the last insertion that saw it
    std::vector<T> planes;  // normal[k], offset per facet
    std::vector<int32_t> live, next_live, visible;
    uint32_t stamp = 0;
    std::vector<Link> links;
    std::vector<int32_t> table_link;  // ridge table: index into links where table_stamp == table_gen
    std::vector<uint32_t> table_stamp;
    uint32_t table_gen = 0;
    long open_links = 0;
    std::vector<T> scratch;
    // lift()'s buffers, kept to avoid allocations per hull.
    std::vector<Facet> grown;
    std::vector<T> old_planes, hints, lift_rows, h0, ext, combined;
    std::vector<uint32_t> coned;
    std::vector<int32_t> cone_of;  // lift(): old boundary facet -> its cone's index
    std::vector<std::pair<int32_t, int>> origin;  // place(): each new facet's visible facet and slot
    // Marks, innermost last; full copies for the marks below full dimension.
    std::vector<HullMark> marks;
    std::vector<LinkUndo> undo;
    std::vector<int32_t> saved_live;
    std::vector<std::unique_ptr<HullWorkspace>> saved_full;
    size_t log_below = 0;  // links of facets below this index are logged (0: none)

    const int64_t* point(uint32_t p) const { return local.data() + static_cast<size_t>(p) * k; }
};

template <class T>
HullWorkspace<T>* new_hull_workspace() { return new HullWorkspace<T>(); }

// Whether a full-dimensional facet lies in a supporting hyperplane (see placing_hull_insert).
template <class T>
bool frozen(const HullWorkspace<T>& ws, const Facet& f) {
    if (!ws.supports || ws.k < ws.d) return false;
    uint64_t common = ~uint64_t(0);
    for (int j = 0; j < ws.k; ++j) common &= ws.supports[f.v[j]];
    return common != 0;
}

// Relinks old facet f's slot, logging the old link when a mark may roll it back.
template <class T>
void relink(HullWorkspace<T>& ws, int32_t f, int slot, int32_t nbr, int back) {
    Facet& facet = ws.facets[f];
    if (static_cast<size_t>(f) < ws.log_below) ws.undo.push_back({f, facet.nbr[slot], static_cast<uint8_t>(slot), facet.back[slot]});
    facet.nbr[slot] = nbr;
    facet.back[slot] = static_cast<uint8_t>(back);
}

namespace {

// Facets made in one hull, dead ones included (about 5 GiB at the peak of the vector's
// growth): a cube 9 entry takes fewer; hulls past it (cube 10 entries, say) fail with a clear
// error instead of exhausting memory.
constexpr size_t kMaxFacets = size_t(1) << 23;

void check_size(size_t facets) {
    if (facets > kMaxFacets)
        throw std::length_error("placing hull: more than " + std::to_string(kMaxFacets) +
                                " facets; the polytope is too large for an exact hull here");
}

}  // namespace
template <class T>
void delete_hull_workspace(HullWorkspace<T>* ws) { delete ws; }

namespace {

// The hyperplane (within the flat) through facet f, oriented so that its inner point is below.
// K is the flat's dimension when fixed at compile time, 0 when it is only known at run time.
template <class T, int K>
void set_plane(HullWorkspace<T>& ws, int32_t f) {
    const int k = K ? K : ws.k;
    const Facet& facet = ws.facets[f];
    const int64_t* o = ws.point(facet.v[0]);
    T* plane = ws.planes.data() + static_cast<size_t>(f) * (k + 1);
    if constexpr (K >= 1 && K <= 4 && std::is_same_v<T, int64_t>) {
        int64_t rows[K * K];
        for (int r = 0; r + 1 < K; ++r) {
            const int64_t* p = ws.point(facet.v[r + 1]);
            for (int j = 0; j < K; ++j) rows[r * K + j] = p[j] - o[j];
        }
        exact::last_row_cofactors_fixed<K>(rows, plane);
    } else {
        ws.scratch.resize(2 * static_cast<size_t>(k) * k);
        for (int r = 0; r + 1 < k; ++r) {
            const int64_t* p = ws.point(facet.v[r + 1]);
            for (int j = 0; j < k; ++j) ws.scratch[r * k + j] = T(p[j] - o[j]);
        }
        // Any exact normal will do: the inner point orients it below.
        if (k <= 6) exact::last_row_cofactors(ws.scratch.data(), k, plane);
        else if (!exact::kernel_vector(ws.scratch.data(), k, plane, ws.scratch.data() + static_cast<size_t>(k) * k))
            throw std::logic_error("placing hull: degenerate facet");
    }
    T offset(0), inner(0);
    const int64_t* w = ws.point(facet.inner);
    for (int j = 0; j < k; ++j) {
        offset += plane[j] * T(o[j]);
        inner += plane[j] * T(w[j]);
    }
    if (inner == offset) throw std::logic_error("placing hull: degenerate facet");
    if (inner > offset) {
        for (int j = 0; j < k; ++j) plane[j] = -plane[j];
        offset = -offset;
    }
    plane[k] = offset;
}

template <class T, int K = 0>
int32_t add_facet(HullWorkspace<T>& ws, const Facet& facet) {
    auto id = static_cast<int32_t>(ws.facets.size());
    ws.facets.push_back(facet);
    ws.seen.push_back(0);
    ws.planes.resize(ws.planes.size() + ws.k + 1);
    set_plane<T, K>(ws, id);
    return id;
}

template <class T>
T plane_value(const T* plane, int k, const int64_t* x) {
    T s(0);
    for (int j = 0; j < k; ++j) s += plane[j] * T(x[j]);
    return s - plane[k];
}

// out = A(x) B - B(x) A: the hyperplane of the pencil through A ∩ B that contains x, divided
// by the gcd of its normal, which makes it the hyperplane's primitive equation and so bounded
// like an explicitly computed one. False (out unspecified) when it does not fit in T.
template <class T>
bool combine_planes(const T* a, const T* b, int k, const int64_t* x, T* out) {
    const T ax = plane_value(a, k, x), bx = plane_value(b, k, x);
    if constexpr (std::is_same_v<T, int64_t>) {
        __int128 wide[kMaxDim + 1];
        unsigned __int128 g = 0;
        for (int j = 0; j <= k; ++j) {
            wide[j] = static_cast<__int128>(ax) * b[j] - static_cast<__int128>(bx) * a[j];
            if (j < k) {
                unsigned __int128 r = wide[j] < 0 ? -wide[j] : wide[j];
                while (r) {  // Euclid on 128 bits; the values are small in practice
                    unsigned __int128 t = g % r;
                    g = r;
                    r = t;
                }
            }
        }
        if (g == 0) return false;
        for (int j = 0; j <= k; ++j) {
            const __int128 v = wide[j] / static_cast<__int128>(g);
            if (v > (static_cast<__int128>(1) << 62) || v < -(static_cast<__int128>(1) << 62)) return false;
            out[j] = static_cast<int64_t>(v);
        }
    } else {
        T g(0);
        for (int j = 0; j <= k; ++j) {
            out[j] = ax * b[j] - bx * a[j];
            if (j < k) g = gcd(g, out[j]);
        }
        if (g == 0) return false;
        for (int j = 0; j <= k; ++j) out[j] /= g;
    }
    return true;
}

// The new facet on the horizon ridge between visible facet f and hidden facet g, coned to p,
// lies in the pencil of hyperplanes through the ridge: H = H_f(p) H_g - H_g(p) H_f vanishes
// on the ridge and at p, and is negative at f's vertex off the ridge (H_f(p) > 0 and, since
// f and g are not coplanar, H_g of that vertex is < 0), so it is already oriented.
template <class T>
bool pencil_plane(HullWorkspace<T>& ws, int32_t id, int32_t f, int32_t g, const int64_t* p) {
    const int k = ws.k;
    return combine_planes(ws.planes.data() + static_cast<size_t>(f) * (k + 1), ws.planes.data() + static_cast<size_t>(g) * (k + 1), k, p,
                          ws.planes.data() + static_cast<size_t>(id) * (k + 1));
}

// Completes the facet just appended (the last one): its plane from the pencil through its
// ridge when possible.
template <class T, int K>
int32_t add_horizon_facet(HullWorkspace<T>& ws, int32_t f, int32_t g, const int64_t* p) {
    const auto id = static_cast<int32_t>(ws.facets.size() - 1);
    ws.seen.push_back(0);
    ws.planes.resize(ws.planes.size() + ws.k + 1);
    if constexpr (K >= 1 && K <= 4 && std::is_same_v<T, int64_t>) {
        set_plane<T, K>(ws, id);  // written-out cofactors are cheaper here
    } else {
        if (g < 0 || !pencil_plane(ws, id, f, g, p)) set_plane<T, K>(ws, id);  // no plane for a wall
    }
    return id;
}

// Whether p lies off the current flat; if so, the pivot columns of the grown flat.
template <class T>
bool leaves_flat(HullWorkspace<T>& ws, uint32_t p, std::array<int, kMaxDim>& pivots) {
    const int d = ws.d;
    const int rows = ws.k + 1;
    ws.scratch.resize(static_cast<size_t>(rows) * d);
    const int64_t* b = ws.pts + static_cast<size_t>(ws.basis[0]) * d;
    for (int r = 0; r < rows; ++r) {
        const int64_t* q = ws.pts + static_cast<size_t>(r + 1 < rows ? ws.basis[r + 1] : p) * d;
        for (int j = 0; j < d; ++j) ws.scratch[r * d + j] = T(q[j] - b[j]);
    }
    return exact::pivot_columns(ws.scratch.data(), rows, d, pivots.data()) == rows;
}

// The boundary of the cone from p over the hull, into ws.grown, before planes and links: the
// old hull's cells (each now a facet, p on its inner side), then the cone over each live
// boundary facet. Returns the index of the first cone facet.
template <class T>
int32_t cone_boundary(HullWorkspace<T>& ws, uint32_t p) {
    const int k = ws.k;
    auto& grown = ws.grown;
    grown.clear();
    for (size_t c = 0; c < ws.cells.size(); c += k + 1) {
        Facet f;
        std::copy(ws.cells.begin() + c, ws.cells.begin() + c + k + 1, f.v.begin());
        f.inner = p;
        grown.push_back(f);
    }
    if (k == 0) {
        Facet f;  // the point's boundary is the empty face; its cone is p itself
        f.v[0] = p;
        f.inner = ws.basis[0];
        grown.push_back(f);
    }
    // Cone facets b + p and b2 + p are neighbours across r + p exactly when b and b2 are
    // across r: those links come from the old boundary (slot j < k); only the ridge b itself
    // (slot k), shared with the cell that has face b, is left to link_ridge.
    check_size(grown.size() + ws.live.size());
    const auto first_cone = static_cast<int32_t>(grown.size());
    auto& cone_of = ws.cone_of;
    cone_of.assign(ws.facets.size(), -1);
    for (size_t q = 0; q < ws.live.size(); ++q) cone_of[ws.live[q]] = first_cone + static_cast<int32_t>(q);
    for (int32_t id : ws.live) {
        const Facet& old = ws.facets[id];
        Facet f;
        f.v = old.v;
        f.v[k] = p;
        f.inner = old.inner;
        for (int j = 0; j < k; ++j) {
            f.nbr[j] = cone_of[old.nbr[j]];
            f.back[j] = old.back[j];
        }
        grown.push_back(f);
    }
    return first_cone;
}

// Raises the flat by one dimension to take in p: its basis and axes, the cells (coned to p, or
// none once the flat is the whole space) and every point's projected coordinates.
template <class T>
void grow_flat(HullWorkspace<T>& ws, uint32_t p, const std::array<int, kMaxDim>& pivots) {
    const int k = ws.k;
    ws.k = k + 1;
    ws.basis.push_back(p);
    std::copy(pivots.begin(), pivots.begin() + ws.k, ws.axes.begin());
    if (ws.k < ws.d) {
        auto& coned = ws.coned;
        coned.clear();
        for (size_t c = 0; c < ws.cells.size(); c += k + 1) {
            coned.insert(coned.end(), ws.cells.begin() + c, ws.cells.begin() + c + k + 1);
            coned.push_back(p);
        }
        ws.cells.swap(coned);
    } else {
        ws.cells.clear();
    }
    ws.local.resize(static_cast<size_t>(ws.count) * ws.k);
    for (uint32_t q = 0; q < ws.count; ++q)
        for (int j = 0; j < ws.k; ++j) ws.local[static_cast<size_t>(q) * ws.k + j] = ws.pts[static_cast<size_t>(q) * ws.d + ws.axes[j]];
}

// Planes for the boundary just grown (ws.grown, its first `cells` facets the old cells), in the
// grown flat, from the old boundary planes in ws.old_planes: every cell lies in the old flat,
// one hyperplane H0 of the new one (oriented with p below); a cone facet b + p lies in the
// pencil through b spanned by H0 and b's old plane, extended by zero along the new axis (the
// old axes are among the new pivots). Left empty when one does not fit in T (or the old flat
// was a point): add_lifted then computes each plane from the facet's vertices.
template <class T>
void lift_hints(HullWorkspace<T>& ws, uint32_t p, const std::array<int, kMaxDim>& old_axes, size_t cells) {
    const int kn = ws.k, k = kn - 1;
    auto& hints = ws.hints;
    hints.clear();
    if (k < 1) return;
    auto& rows = ws.lift_rows;
    rows.assign(2 * static_cast<size_t>(kn) * kn, T(0));
    const int64_t* b0 = ws.point(ws.basis[0]);
    for (int r = 0; r < k; ++r)
        for (int j = 0; j < kn; ++j) rows[r * kn + j] = T(ws.point(ws.basis[r + 1])[j] - b0[j]);
    auto& h0 = ws.h0;
    h0.assign(kn + 1, T(0));
    if (kn <= 6) exact::last_row_cofactors(rows.data(), kn, h0.data());
    else if (!exact::kernel_vector(rows.data(), kn, h0.data(), rows.data() + static_cast<size_t>(kn) * kn)) return;
    h0[kn] = T(0);
    h0[kn] = plane_value(h0.data(), kn, b0);  // n . b0, with the offset still 0
    if (plane_value(h0.data(), kn, ws.point(p)) > 0)
        for (auto& c : h0) c = -c;
    std::array<int, kMaxDim> pos{};
    for (int j = 0, t = 0; j < k; ++j) {
        while (ws.axes[t] != old_axes[j]) ++t;
        pos[j] = t;
    }
    for (size_t c = 0; c < cells; ++c) hints.insert(hints.end(), h0.begin(), h0.end());
    auto& ext = ws.ext;
    auto& out = ws.combined;
    ext.resize(kn + 1);
    out.resize(kn + 1);
    const auto& old_planes = ws.old_planes;
    for (size_t b = 0; b < old_planes.size() / (k + 1); ++b) {
        std::fill(ext.begin(), ext.end(), T(0));
        for (int j = 0; j < k; ++j) ext[pos[j]] = old_planes[b * (k + 1) + j];
        ext[kn] = old_planes[b * (k + 1) + k];
        if (!combine_planes(ext.data(), h0.data(), kn, ws.point(p), out.data())) {
            hints.clear();
            return;
        }
        hints.insert(hints.end(), out.begin(), out.end());
    }
}

// p leaves the flat: the hull becomes the cone from p over it. Its boundary is the old hull's
// cells plus the cone over the old boundary; the cells are the cone over the old cells.
template <class T>
void lift(HullWorkspace<T>& ws, uint32_t p, const std::array<int, kMaxDim>& pivots) {
    const int k = ws.k;
    const int32_t first_cone = cone_boundary(ws, p);
    // Old boundary planes, for the pencil construction of the cone facets' planes.
    auto& old_planes = ws.old_planes;
    old_planes.clear();
    for (int32_t id : ws.live)
        old_planes.insert(old_planes.end(), ws.planes.begin() + static_cast<size_t>(id) * (k + 1),
                          ws.planes.begin() + static_cast<size_t>(id + 1) * (k + 1));
    const std::array<int, kMaxDim> old_axes = ws.axes;
    grow_flat(ws, p, pivots);
    lift_hints(ws, p, old_axes, static_cast<size_t>(first_cone));
    ws.facets.clear();
    ws.seen.clear();
    ws.planes.clear();
    ws.live.clear();
    ws.links.clear();
    const auto& grown = ws.grown;
    const auto& hints = ws.hints;
    switch (ws.k) {
        case 1: return add_lifted<T, 1>(ws, grown, hints, first_cone);
        case 2: return add_lifted<T, 2>(ws, grown, hints, first_cone);
        case 3: return add_lifted<T, 3>(ws, grown, hints, first_cone);
        case 4: return add_lifted<T, 4>(ws, grown, hints, first_cone);
        default: return add_lifted<T, 0>(ws, grown, hints, first_cone);
    }
}

template <class T, int K>
bool strictly_sees(const HullWorkspace<T>& ws, int32_t f, const int64_t* p) {
    const int k = K ? K : ws.k;
    const T* plane = ws.planes.data() + static_cast<size_t>(f) * (k + 1);
    if constexpr (std::is_same_v<T, int64_t>) {
        int64_t s = 0;
        for (int j = 0; j < k; ++j) s += plane[j] * p[j];
        return s > plane[k];
    } else {
        T s(0);
        for (int j = 0; j < k; ++j) s += plane[j] * T(p[j]);
        return s > plane[k];
    }
}

// Readies the ridge table for up to `links` entries (at most a quarter full).
template <class T>
void reserve_ridge_table(HullWorkspace<T>& ws, size_t links) {
    if (++ws.table_gen == 0) {
        std::fill(ws.table_stamp.begin(), ws.table_stamp.end(), 0u);
        ws.table_gen = 1;
    }
    if (ws.table_link.size() < 4 * links) {
        size_t size = 1024;
        while (size < 4 * links) size *= 2;
        ws.table_link.assign(size, 0);
        ws.table_stamp.assign(size, 0);
    }
    ws.links.clear();
    ws.open_links = 0;
}

// Pairs the ridge of a new facet opposite v[slot] (less the vertex at `skip`, if any) with
// the other new facet that has it, through an open-addressing table on its vertices (sorted,
// as the facet's are).
template <class T>
void link_ridge(HullWorkspace<T>& ws, const Facet& facet, int32_t id, int slot, int skip) {
    Link link;
    link.facet = id;
    link.slot = static_cast<int8_t>(slot);
    link.skip = static_cast<int8_t>(skip);
    uint32_t key[kMaxDim];
    int n = 0;
    for (int t = 0; t < ws.k; ++t)
        if (t != slot && t != skip) key[n++] = facet.v[t];
    // Up to three vertex ids below 2^16 pack exactly into the key (then equal keys mean equal
    // ridges); longer ridges are hashed and compared vertex by vertex.
    const bool exact = n <= 3 && ws.count <= 65536;
    uint64_t hash = exact ? 1 : 0x9E3779B97F4A7C15ull;
    for (int t = 0; t < n; ++t) hash = exact ? (hash << 16) | key[t] : (hash + key[t]) * 0xff51afd7ed558ccdull;
    link.hash = hash;
    hash ^= hash >> 33;  // murmur3's finalizer: the table uses the low bits
    hash *= 0xc4ceb9fe1a85ec53ull;
    hash ^= hash >> 33;
    const size_t mask = ws.table_link.size() - 1;
    for (size_t h = hash;; ++h) {
        h &= mask;
        if (ws.table_stamp[h] != ws.table_gen) {
            ws.table_stamp[h] = ws.table_gen;
            ws.table_link[h] = static_cast<int32_t>(ws.links.size());
            ws.links.push_back(link);
            ++ws.open_links;
            return;
        }
        Link& other = ws.links[ws.table_link[h]];
        if (other.hash != link.hash) continue;
        if (other.facet < 0) throw std::logic_error("placing hull: ridge shared by three facets");
        const Facet& of = ws.facets[other.facet];
        bool same = true;
        for (int t = 0, u = 0; !exact && t < n && same; ++t, ++u) {
            while (u == other.slot || u == other.skip) ++u;
            same = of.v[u] == key[t];
        }
        if (!same) continue;
        ws.facets[id].nbr[slot] = other.facet;
        ws.facets[id].back[slot] = static_cast<uint8_t>(other.slot);
        ws.facets[other.facet].nbr[other.slot] = id;
        ws.facets[other.facet].back[other.slot] = static_cast<uint8_t>(slot);
        other.facet = -1;
        --ws.open_links;
        return;
    }
}

// Planes and neighbour links for the boundary of a freshly lifted hull.
template <class T, int K>
void add_lifted(HullWorkspace<T>& ws, const std::vector<Facet>& grown, const std::vector<T>& hints, int32_t first_cone) {
    const int k = K ? K : ws.k;
    if (k == 1) {  // a segment: its two end points see each other across the empty ridge
        for (const Facet& f : grown) ws.live.push_back(add_facet<T, K>(ws, f));
        ws.facets[0].nbr[0] = 1;
        ws.facets[1].nbr[0] = 0;
        ws.facets[0].back[0] = ws.facets[1].back[0] = 0;
        return;
    }
    reserve_ridge_table(ws, grown.size() * k);
    for (size_t i = 0; i < grown.size(); ++i) {
        const Facet& f = grown[i];
        int32_t id;
        if (hints.empty()) {
            id = add_facet<T, K>(ws, f);
        } else {
            // The hinted plane contains the facet; orient it by the inner point.
            id = static_cast<int32_t>(ws.facets.size());
            ws.facets.push_back(f);
            ws.seen.push_back(0);
            ws.planes.insert(ws.planes.end(), hints.begin() + i * (k + 1), hints.begin() + (i + 1) * (k + 1));
            T* plane = ws.planes.data() + static_cast<size_t>(id) * (k + 1);
            const T at_inner = plane_value(plane, k, ws.point(f.inner));
            if (at_inner == 0) throw std::logic_error("placing hull: degenerate lifted facet");
            if (at_inner > 0)
                for (int j = 0; j <= k; ++j) plane[j] = -plane[j];
        }
        if (!frozen(ws, f)) ws.live.push_back(id);
        if (id < first_cone)
            for (int slot = 0; slot < k; ++slot) link_ridge(ws, f, id, slot, -1);
        else
            link_ridge(ws, f, id, k - 1, -1);
    }
    if (ws.open_links != 0) throw std::logic_error("placing hull: unpaired ridge");
}

template <int K>
int position_of(const Facet& f, int k, uint32_t vertex) {
    for (int t = 0; t < (K ? K : k); ++t)
        if (f.v[t] == vertex) return t;
    throw std::logic_error("placing hull: vertex missing from facet");
}

// Links the new facets of one insertion to each other. The ridge of new facet N (on horizon
// ridge r of visible facet F, which has vertex w off r) opposite u in r is s + p, s = r - u;
// its partner is the new facet on the next horizon ridge around s. Walk there: from F cross
// the ridge opposite u, and on through visible facets, each time across the ridge that
// contains s but not the vertex just crossed to, until a horizon ridge; place() has replaced
// each visible facet's link across a horizon ridge by the new facet there (or kWall).
template <class T, int K>
void link_cone(HullWorkspace<T>& ws, int32_t first_new) {
    const int k = K ? K : ws.k;
    for (size_t n = 0; n < ws.origin.size(); ++n) {
        const int32_t id = first_new + static_cast<int32_t>(n);
        const auto [f, i] = ws.origin[n];
        for (int j = 0; j + 1 < k; ++j) {
            if (ws.facets[id].nbr[j] != kUnlinked) continue;  // set from the partner's side
            // Positions are tracked rather than searched for where the construction gives
            // them: N's vertices are F's less v[i], then p; so are those of every new facet.
            int32_t cur = f;
            int pa = j < i ? j : j + 1, pb = i;  // where a = N.v[j] and b = F.v[i] sit in cur
            for (size_t steps = 0;; ++steps) {
                if (steps > ws.facets.size()) throw std::logic_error("placing hull: open ridge cycle");
                const Facet& c = ws.facets[cur];
                const int32_t next = c.nbr[pa];
                if (next == kWall) {
                    ws.facets[id].nbr[j] = kWall;
                    break;
                }
                if (next >= first_new) {  // the new facet on ridge (cur less a): b sits at pb or pb - 1
                    const int slot = pb - (pb > pa ? 1 : 0);
                    if (ws.facets[next].nbr[slot] != kUnlinked) throw std::logic_error("placing hull: ridge linked twice");
                    ws.facets[id].nbr[j] = next;
                    ws.facets[id].back[j] = static_cast<uint8_t>(slot);
                    ws.facets[next].nbr[slot] = id;
                    ws.facets[next].back[slot] = static_cast<uint8_t>(j);
                    break;
                }
                // Into visible facet next, across its ridge opposite c_next: now a = b, b = c_next.
                const int back = c.back[pa];
                pa = position_of<K>(ws.facets[next], k, c.v[pb]);
                pb = back;
                cur = next;
            }
        }
    }
}

// Stamps the live facets that strictly see p and lists them in ws.visible. Branch-free:
// whether a facet sees p is a coin flip for the branch predictor.
template <class T, int K>
void find_visible(HullWorkspace<T>& ws, const int64_t* pp) {
    if (++ws.stamp == 0) {
        std::fill(ws.seen.begin(), ws.seen.end(), 0u);
        ws.stamp = 1;
    }
    ws.visible.resize(ws.live.size());
    size_t nvisible = 0;
    uint32_t* seen = ws.seen.data();
    for (int32_t f : ws.live) {
        const bool sees = strictly_sees<T, K>(ws, f, pp);
        seen[f] = sees ? ws.stamp : seen[f];
        ws.visible[nvisible] = f;
        nvisible += sees;
    }
    ws.visible.resize(nvisible);
}

// The horizon ridges of visible facet f (opposite v[i], next to a hidden facet or a wall) as a
// bit mask, and in `walls` those whose cone to p is frozen: branch-free, as visibility is a
// coin flip.
template <class T, int K>
uint32_t horizon_of(const HullWorkspace<T>& ws, int32_t f, uint32_t p, uint32_t& walls) {
    const int k = K ? K : ws.k;
    const Facet& facet = ws.facets[f];
    uint32_t horizon = 0;
    for (int i = 0; i < k; ++i) {
        const int32_t g = facet.nbr[i];
        horizon |= uint32_t(g < 0 || ws.seen[g] != ws.stamp) << i;
    }
    walls = 0;
    if (ws.supports && k == ws.d) {  // the cone on the ridge opposite v[i] shares a supporting hyperplane
        std::array<uint64_t, kMaxDim + 1> below;  // below[i]: AND of supports of v[0..i)
        below[0] = ws.supports[p];
        for (int j = 0; j < k; ++j) below[j + 1] = below[j] & ws.supports[facet.v[j]];
        uint64_t above = ~uint64_t(0);  // AND of supports of v(i..k)
        for (int i = k - 1; i >= 0; --i) {
            walls |= uint32_t((below[i] & above) != 0) << i;
            above &= ws.supports[facet.v[i]];
        }
        walls &= horizon;
    }
    return horizon;
}

// Cones the horizon ridge of visible facet f opposite v[i] to p: a new facet, linked across
// that ridge to f's hidden neighbour g (if not a wall); its other ridges are left to link_cone.
template <class T, int K>
void cone_ridge(HullWorkspace<T>& ws, int32_t f, int i, uint32_t p, const int64_t* pp) {
    const int k = K ? K : ws.k;
    // Vertices stay sorted (p is the newest point), so ridge keys need no sorting.
    const Facet& from = ws.facets[f];
    const int32_t g = from.nbr[i];
    const int back = from.back[i];
    Facet& facet = ws.facets.emplace_back();
    for (int j = 0, t = 0; j < k; ++j)
        if (j != i) facet.v[t++] = from.v[j];
    facet.v[k - 1] = p;
    std::fill(facet.nbr.begin(), facet.nbr.begin() + k - 1, kUnlinked);
    facet.inner = from.v[i];
    facet.nbr[k - 1] = g;
    facet.back[k - 1] = static_cast<uint8_t>(back);
    const int32_t id = add_horizon_facet<T, K>(ws, f, g, pp);
    if (g >= 0) relink(ws, g, back, id, k - 1);
    relink(ws, f, i, id, 0);  // f is dead: its link now leads link_cone to the new facet
    ws.origin.emplace_back(f, i);
}

// The live facets after an insertion: the old ones that did not see it, then the new ones.
template <class T>
void update_live(HullWorkspace<T>& ws, int32_t first_new) {
    ws.next_live.resize(ws.live.size() + ws.facets.size() - first_new);
    size_t n = 0;
    for (int32_t f : ws.live) {  // branch-free, as in find_visible
        ws.next_live[n] = f;
        n += ws.seen[f] != ws.stamp;
    }
    for (auto f = first_new; f < static_cast<int32_t>(ws.facets.size()); ++f) ws.next_live[n++] = f;
    ws.next_live.resize(n);
    std::swap(ws.live, ws.next_live);
}

// p lies in the flat: join it to every facet it strictly sees.
template <class T, int K>
void place(HullWorkspace<T>& ws, uint32_t p) {
    const int k = K ? K : ws.k;
    const int64_t* pp = ws.point(p);
    find_visible<T, K>(ws, pp);
    if (ws.visible.empty()) return;

    const auto first_new = static_cast<int32_t>(ws.facets.size());
    ws.origin.clear();
    // At most k new facets per visible one: with the room reserved, references into facets
    // stay valid while new ones are appended.
    const size_t room = ws.facets.size() + ws.visible.size() * k;
    check_size(room);
    if (ws.facets.capacity() < room) ws.facets.reserve(std::max(room, 2 * ws.facets.capacity()));
    for (int32_t f : ws.visible) {
        if (k < ws.d) {
            ws.cells.insert(ws.cells.end(), ws.facets[f].v.begin(), ws.facets[f].v.begin() + k);
            ws.cells.push_back(p);
        }
        uint32_t walls;
        const uint32_t horizon = horizon_of<T, K>(ws, f, p, walls);
        for (uint32_t w = walls; w; w &= w - 1) {
            const int i = std::countr_zero(w);
            const int32_t g = ws.facets[f].nbr[i];
            if (g >= 0) relink(ws, g, ws.facets[f].back[i], kWall, 0);
            relink(ws, f, i, kWall, 0);
        }
        for (uint32_t h = horizon & ~walls; h; h &= h - 1) cone_ridge<T, K>(ws, f, std::countr_zero(h), p, pp);
    }
    link_cone<T, K>(ws, first_new);
    update_live(ws, first_new);
}

template <class T>
void place_any(HullWorkspace<T>& ws, uint32_t p) {
    switch (ws.k) {
        case 2: return place<T, 2>(ws, p);
        case 3: return place<T, 3>(ws, p);
        case 4: return place<T, 4>(ws, p);
        case 5: return place<T, 5>(ws, p);
        case 6: return place<T, 6>(ws, p);
        default: return place<T, 0>(ws, p);
    }
}

}  // namespace

template <class T>
void placing_hull_insert(int dim, const int64_t* points, uint32_t begin, uint32_t end, HullWorkspace<T>& ws, const uint64_t* supports) {
    if (dim < 1 || dim > kMaxDim) throw std::invalid_argument("placing hull: dimension out of range");
    if (begin == 0) {
        ws.d = dim;
        ws.k = 0;
        ws.cells.assign(1, 0);
        ws.basis.assign(1, 0);
        ws.facets.clear();
        ws.seen.clear();
        ws.planes.clear();
        ws.live.clear();
        ws.marks.clear();
        ws.undo.clear();
        ws.log_below = 0;
        begin = end > 0 ? 1 : 0;
    } else if (dim != ws.d) {
        throw std::invalid_argument("placing hull: dimension changed while extending");
    }
    ws.pts = points;
    ws.supports = supports;
    ws.count = end;
    // Projected coordinates for every point, the new ones included.
    ws.local.resize(static_cast<size_t>(end) * ws.k);
    for (uint32_t q = 0; q < end; ++q)
        for (int j = 0; j < ws.k; ++j) ws.local[static_cast<size_t>(q) * ws.k + j] = points[static_cast<size_t>(q) * dim + ws.axes[j]];
    std::array<int, kMaxDim> pivots{};
    for (uint32_t p = begin; p < end; ++p) {
        if (ws.k < dim && leaves_flat(ws, p, pivots)) lift(ws, p, pivots);
        else if (ws.k > 0) place_any(ws, p);
        // k == 0 and p in the flat: p repeats the first point.
    }
}

template <class T>
bool placing_hull_result(const HullWorkspace<T>& ws, std::vector<BoundaryFacet>& out) {
    out.clear();
    if (ws.count == 0 || ws.k < ws.d) return false;
    out.reserve(ws.live.size());
    for (int32_t f : ws.live) {
        BoundaryFacet b;
        b.v = ws.facets[f].v;
        b.inner = ws.facets[f].inner;
        out.push_back(b);
    }
    return true;
}

template <class T>
bool placing_hull_boundary(int dim, const int64_t* points, uint32_t count, HullWorkspace<T>& ws,
                           std::vector<BoundaryFacet>& out) {
    placing_hull_insert(dim, points, 0, count, ws);
    return placing_hull_result(ws, out);
}

// The hull's state, not its scratch space.
template <class T>
void copy_hull_state(const HullWorkspace<T>& from, HullWorkspace<T>& to) {
    to.d = from.d;
    to.k = from.k;
    to.count = from.count;
    to.axes = from.axes;
    to.basis = from.basis;
    to.cells = from.cells;
    to.facets = from.facets;
    to.seen = from.seen;
    to.planes = from.planes;
    to.live = from.live;
    to.stamp = std::max(to.stamp, from.stamp);  // stamps only grow: old marks stay stale
}


template <class T>
void hull_mark(HullWorkspace<T>& ws) {
    HullMark m;
    m.count = ws.count;
    m.full = ws.k < ws.d;
    if (m.full) {
        const size_t depth = static_cast<size_t>(std::count_if(ws.marks.begin(), ws.marks.end(), [](const HullMark& x) { return x.full; }));
        if (ws.saved_full.size() <= depth) ws.saved_full.push_back(std::make_unique<HullWorkspace<T>>());
        copy_hull_state(ws, *ws.saved_full[depth]);
        ws.log_below = 0;
    } else {
        m.facets = ws.facets.size();
        m.undo = ws.undo.size();
        m.live = ws.saved_live.size();
        ws.saved_live.insert(ws.saved_live.end(), ws.live.begin(), ws.live.end());
        ws.log_below = m.facets;
    }
    ws.marks.push_back(m);
}

template <class T>
void hull_rollback(HullWorkspace<T>& ws) {
    if (ws.marks.empty()) throw std::logic_error("placing hull: rollback without a mark");
    const HullMark m = ws.marks.back();
    ws.marks.pop_back();
    if (m.full) {
        const size_t depth = static_cast<size_t>(std::count_if(ws.marks.begin(), ws.marks.end(), [](const HullMark& x) { return x.full; }));
        copy_hull_state(*ws.saved_full[depth], ws);
        ws.undo.clear();
        ws.saved_live.clear();
    } else {
        for (size_t u = ws.undo.size(); u-- > m.undo;) {
            const LinkUndo& e = ws.undo[u];
            ws.facets[e.facet].nbr[e.slot] = e.nbr;
            ws.facets[e.facet].back[e.slot] = e.back;
        }
        ws.undo.resize(m.undo);
        ws.facets.resize(m.facets);
        ws.seen.resize(m.facets);
        ws.planes.resize(m.facets * (ws.k + 1));
        ws.live.assign(ws.saved_live.begin() + static_cast<std::ptrdiff_t>(m.live), ws.saved_live.end());
        ws.saved_live.resize(m.live);
    }
    ws.count = m.count;
    ws.log_below = !ws.marks.empty() && !ws.marks.back().full ? ws.marks.back().facets : 0;
}

#define ISOHULL_INSTANTIATE(T)                                                                                   \
    template void placing_hull_insert<T>(int, const int64_t*, uint32_t, uint32_t, HullWorkspace<T>&, const uint64_t*); \
    template bool placing_hull_result<T>(const HullWorkspace<T>&, std::vector<BoundaryFacet>&);                 \
    template void hull_mark<T>(HullWorkspace<T>&);                                                              \
    template void hull_rollback<T>(HullWorkspace<T>&);
ISOHULL_INSTANTIATE(int64_t)
ISOHULL_INSTANTIATE(mpz_class)
#undef ISOHULL_INSTANTIATE

template bool placing_hull_boundary<int64_t>(int, const int64_t*, uint32_t, HullWorkspace<int64_t>&, std::vector<BoundaryFacet>&);
template bool placing_hull_boundary<mpz_class>(int, const int64_t*, uint32_t, HullWorkspace<mpz_class>&, std::vector<BoundaryFacet>&);
template HullWorkspace<int64_t>* new_hull_workspace<int64_t>();
template HullWorkspace<mpz_class>* new_hull_workspace<mpz_class>();
template void delete_hull_workspace<int64_t>(HullWorkspace<int64_t>*);
template void delete_hull_workspace<mpz_class>(HullWorkspace<mpz_class>*);

}  // namespace isohull::tables
