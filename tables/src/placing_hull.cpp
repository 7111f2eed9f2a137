#include "placing_hull.hpp"

#include <algorithm>
#include <stdexcept>

#include "exact.hpp"

namespace isohull::tables {

namespace {

using Ids = std::array<uint32_t, kMaxDim>;

struct Facet {
    Ids v{};                             // k vertices, k the current flat's dimension
    std::array<int32_t, kMaxDim> nbr{};  // neighbour across the ridge opposite v[i]
    uint32_t inner = 0;
};

// A ridge of a new facet, waiting for the other new facet that shares it.
struct Link {
    uint64_t packed = 0;  // the ridge's sorted vertices, packed exactly when they fit
    Ids key{};
    int32_t facet = 0;
    int32_t slot = 0;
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
    uint32_t count = 0;
    std::array<int, kMaxDim> axes{};
    std::vector<int64_t> local;  // projected coordinates, k per point
    std::vector<uint32_t> basis;
    std::vector<uint32_t> cells;  // k + 1 vertices each, while k < d
    std::vector<Facet> facets;
    std::vector<T> planes;  // normal[k], offset per facet
    std::vector<int32_t> live, next_live, visible;
    std::vector<uint32_t> seen;
    uint32_t stamp = 0;
    std::vector<Link> links;
    std::vector<uint64_t> table_keys;  // ridge table of place(), valid where table_stamp == stamp
    std::vector<int32_t> table_facet;
    std::vector<int32_t> table_slot;
    std::vector<uint32_t> table_stamp;
    uint32_t table_gen = 0;
    long open_links = 0;
    std::vector<T> scratch;

    const int64_t* point(uint32_t p) const { return local.data() + static_cast<size_t>(p) * k; }
};

template <class T>
HullWorkspace<T>* new_hull_workspace() { return new HullWorkspace<T>(); }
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
        ws.scratch.resize(static_cast<size_t>(k) * k);
        for (int r = 0; r + 1 < k; ++r) {
            const int64_t* p = ws.point(facet.v[r + 1]);
            for (int j = 0; j < k; ++j) ws.scratch[r * k + j] = T(p[j] - o[j]);
        }
        exact::last_row_cofactors(ws.scratch.data(), k, plane);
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
    ws.planes.resize(ws.planes.size() + ws.k + 1);
    ws.seen.push_back(0);
    set_plane<T, K>(ws, id);
    return id;
}

// Records that facet's ridge opposite v[slot], minus the vertex at `skip` (or none if -1),
// still needs its partner.
template <class T>
void add_link(HullWorkspace<T>& ws, const Facet& facet, int32_t id, int slot, int skip) {
    Link link;
    link.facet = id;
    link.slot = slot;
    int n = 0;
    for (int t = 0; t < ws.k; ++t)
        if (t != slot && t != skip) link.key[n++] = facet.v[t];
    std::sort(link.key.begin(), link.key.begin() + n);
    uint64_t packed = 0;
    for (int t = 0; t < n; ++t) packed = (packed << 16) | link.key[t];
    link.packed = packed;
    ws.links.push_back(link);
}

// Pairs up the links (each ridge is shared by exactly two facets).
template <class T>
void join_links(HullWorkspace<T>& ws, int key_size) {
    // Keys of up to four vertices below 2^16 pack exactly into 64 bits.
    const bool packed = key_size <= 4 && ws.count <= 65536;
    auto& l = ws.links;
    if (packed) {
        std::sort(l.begin(), l.end(), [](const Link& a, const Link& b) { return a.packed < b.packed; });
    } else {
        std::sort(l.begin(), l.end(), [key_size](const Link& a, const Link& b) {
            return std::lexicographical_compare(a.key.begin(), a.key.begin() + key_size, b.key.begin(), b.key.begin() + key_size);
        });
    }
    if (l.size() % 2 != 0) throw std::logic_error("placing hull: unpaired ridge");
    for (size_t i = 0; i < l.size(); i += 2) {
        const Link& a = l[i];
        const Link& b = l[i + 1];
        if (!std::equal(a.key.begin(), a.key.begin() + key_size, b.key.begin()) ||
            (i + 2 < l.size() && std::equal(a.key.begin(), a.key.begin() + key_size, l[i + 2].key.begin())))
            throw std::logic_error("placing hull: unpaired ridge");
        ws.facets[a.facet].nbr[a.slot] = b.facet;
        ws.facets[b.facet].nbr[b.slot] = a.facet;
    }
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

// p leaves the flat: the hull becomes the cone from p over it. Its boundary is the old hull's
// cells plus the cone over the old boundary; the cells are the cone over the old cells.
template <class T>
void lift(HullWorkspace<T>& ws, uint32_t p, const std::array<int, kMaxDim>& pivots) {
    const int k = ws.k;
    std::vector<Facet> grown;
    grown.reserve(ws.cells.size() / (k + 1) + ws.live.size() + 1);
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
    for (int32_t id : ws.live) {
        Facet f;
        f.v = ws.facets[id].v;
        f.v[k] = p;
        f.inner = ws.facets[id].inner;
        grown.push_back(f);
    }
    ws.k = k + 1;
    ws.basis.push_back(p);
    std::copy(pivots.begin(), pivots.begin() + ws.k, ws.axes.begin());
    if (ws.k < ws.d) {
        std::vector<uint32_t> coned;
        coned.reserve(ws.cells.size() / (k + 1) * (k + 2));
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
    ws.facets.clear();
    ws.planes.clear();
    ws.seen.clear();
    ws.live.clear();
    ws.links.clear();
    switch (ws.k) {
        case 1: return add_lifted<T, 1>(ws, grown);
        case 2: return add_lifted<T, 2>(ws, grown);
        case 3: return add_lifted<T, 3>(ws, grown);
        case 4: return add_lifted<T, 4>(ws, grown);
        default: return add_lifted<T, 0>(ws, grown);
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
    if (ws.table_keys.size() < 4 * links) {
        size_t size = 1024;
        while (size < 4 * links) size *= 2;
        ws.table_keys.assign(size, 0);
        ws.table_facet.assign(size, 0);
        ws.table_slot.assign(size, 0);
        ws.table_stamp.assign(size, 0);
    }
    ws.open_links = 0;
}

// Finds the partner of a new facet's ridge through a small open-addressing table keyed by the
// ridge's packed vertices (exact, see join_links), or queues it for join_links.
template <class T>
void link_ridge(HullWorkspace<T>& ws, const Facet& facet, int32_t id, int slot, int skip, bool hashed) {
    if (!hashed) {
        add_link(ws, facet, id, slot, skip);
        return;
    }
    uint32_t key[kMaxDim];
    int n = 0;
    for (int t = 0; t < ws.k; ++t)
        if (t != slot && t != skip) key[n++] = facet.v[t];
    for (int a = 1; a < n; ++a)
        for (int b = a; b > 0 && key[b - 1] > key[b]; --b) std::swap(key[b - 1], key[b]);
    uint64_t packed = 1;  // a leading 1 keeps the empty ridge distinct from an unused slot
    for (int t = 0; t < n; ++t) packed = (packed << 15) | key[t];
    const size_t mask = ws.table_keys.size() - 1;
    for (size_t h = (packed * 0x9E3779B97F4A7C15ull) >> 40;; ++h) {
        h &= mask;
        if (ws.table_stamp[h] != ws.table_gen) {
            ws.table_stamp[h] = ws.table_gen;
            ws.table_keys[h] = packed;
            ws.table_facet[h] = id;
            ws.table_slot[h] = slot;
            ++ws.open_links;
            return;
        }
        if (ws.table_keys[h] == packed) {
            if (ws.table_facet[h] < 0) throw std::logic_error("placing hull: ridge shared by three facets");
            ws.facets[id].nbr[slot] = ws.table_facet[h];
            ws.facets[ws.table_facet[h]].nbr[ws.table_slot[h]] = id;
            ws.table_facet[h] = -1;
            --ws.open_links;
            return;
        }
    }
}

// Planes and neighbour links for the boundary of a freshly lifted hull.
template <class T, int K>
void add_lifted(HullWorkspace<T>& ws, const std::vector<Facet>& grown) {
    const int k = K ? K : ws.k;
    if (k == 1) {  // a segment: its two end points see each other across the empty ridge
        for (const Facet& f : grown) ws.live.push_back(add_facet<T, K>(ws, f));
        ws.facets[0].nbr[0] = 1;
        ws.facets[1].nbr[0] = 0;
        return;
    }
    const bool hashed = k - 1 <= 4 && ws.count < 32768;
    if (hashed) reserve_ridge_table(ws, grown.size() * k);
    ws.links.clear();
    for (const Facet& f : grown) {
        int32_t id = add_facet<T, K>(ws, f);
        ws.live.push_back(id);
        for (int slot = 0; slot < k; ++slot) link_ridge(ws, f, id, slot, -1, hashed);
    }
    if (hashed && ws.open_links != 0) throw std::logic_error("placing hull: unpaired ridge");
    if (!hashed) join_links(ws, k - 1);
}

// p lies in the flat: join it to every facet it strictly sees.
template <class T, int K>
void place(HullWorkspace<T>& ws, uint32_t p) {
    const int k = K ? K : ws.k;
    const int64_t* pp = ws.point(p);
    if (++ws.stamp == 0) {
        std::fill(ws.seen.begin(), ws.seen.end(), 0u);
        ws.stamp = 1;
    }
    ws.visible.clear();
    for (int32_t f : ws.live)
        if (strictly_sees<T, K>(ws, f, pp)) {
            ws.seen[f] = ws.stamp;
            ws.visible.push_back(f);
        }
    if (ws.visible.empty()) return;

    // Ridges of up to four vertices below 2^15 pack exactly into 64 bits with a marker bit.
    const bool hashed = k - 2 <= 4 && ws.count < 32768;
    if (hashed) reserve_ridge_table(ws, ws.visible.size() * k * k);
    ws.links.clear();
    const auto first_new = static_cast<int32_t>(ws.facets.size());
    for (int32_t f : ws.visible) {
        if (k < ws.d) {
            ws.cells.insert(ws.cells.end(), ws.facets[f].v.begin(), ws.facets[f].v.begin() + k);
            ws.cells.push_back(p);
        }
        for (int i = 0; i < k; ++i) {
            int32_t g = ws.facets[f].nbr[i];
            if (ws.seen[g] == ws.stamp) continue;
            // The ridge opposite v[i] is on the horizon: cone it to p.
            Facet facet;
            facet.v = ws.facets[f].v;
            facet.v[i] = p;
            facet.inner = ws.facets[f].v[i];
            facet.nbr[i] = g;
            int32_t id = add_facet<T, K>(ws, facet);
            for (int s = 0; s < k; ++s)
                if (ws.facets[g].nbr[s] == f) {
                    ws.facets[g].nbr[s] = id;
                    break;
                }
            if (k >= 2)
                for (int j = 0; j < k; ++j)
                    if (j != i) link_ridge(ws, facet, id, j, i, hashed);
        }
    }
    if (hashed && ws.open_links != 0) throw std::logic_error("placing hull: unpaired ridge");
    if (!hashed && k >= 2) join_links(ws, k - 2);

    ws.next_live.clear();
    for (int32_t f : ws.live)
        if (ws.seen[f] != ws.stamp) ws.next_live.push_back(f);
    for (auto f = first_new; f < static_cast<int32_t>(ws.facets.size()); ++f) ws.next_live.push_back(f);
    std::swap(ws.live, ws.next_live);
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
bool placing_hull_boundary(int dim, const int64_t* points, uint32_t count, HullWorkspace<T>& ws,
                           std::vector<BoundaryFacet>& out) {
    out.clear();
    if (dim < 1 || dim > kMaxDim) throw std::invalid_argument("placing hull: dimension out of range");
    if (count == 0) return false;
    ws.d = dim;
    ws.k = 0;
    ws.pts = points;
    ws.count = count;
    ws.cells.assign(1, 0);
    ws.basis.assign(1, 0);
    ws.facets.clear();
    ws.planes.clear();
    ws.seen.clear();
    ws.live.clear();
    std::array<int, kMaxDim> pivots{};
    for (uint32_t p = 1; p < count; ++p) {
        if (ws.k < dim && leaves_flat(ws, p, pivots)) lift(ws, p, pivots);
        else if (ws.k > 0) place_any(ws, p);
        // k == 0 and p in the flat: p repeats the first point.
    }
    if (ws.k < dim) return false;
    out.reserve(ws.live.size());
    for (int32_t f : ws.live) {
        BoundaryFacet b;
        b.v = ws.facets[f].v;
        b.inner = ws.facets[f].inner;
        out.push_back(b);
    }
    return true;
}

template bool placing_hull_boundary<int64_t>(int, const int64_t*, uint32_t, HullWorkspace<int64_t>&, std::vector<BoundaryFacet>&);
template bool placing_hull_boundary<mpz_class>(int, const int64_t*, uint32_t, HullWorkspace<mpz_class>&, std::vector<BoundaryFacet>&);
template HullWorkspace<int64_t>* new_hull_workspace<int64_t>();
template HullWorkspace<mpz_class>* new_hull_workspace<mpz_class>();
template void delete_hull_workspace<int64_t>(HullWorkspace<int64_t>*);
template void delete_hull_workspace<mpz_class>(HullWorkspace<mpz_class>*);

}  // namespace isohull::tables
