// The pieces of a slice, simplex by simplex.
//
// Orientation without determinants. Let simplex sigma = (v_0 .. v_(d-1)) have its normal N
// towards lower values: det[v_1 - v_0, .., v_(d-1) - v_0, N] > 0, the extractors' convention in
// every dimension. A piece tau = (w_0 .. w_(d-2)) in the plane, with unit normal m pointing
// above, is oriented like the extraction within the plane's frame F when
// det[F^T (w_k - w_0) .., F^T N] > 0, that is when det[w_k - w_0 .., N, m] has the sign of
// delta = det[F, m]. Writing m = m_P + beta N with m_P in sigma's hyperplane, pointing above,
// det[w_k - w_0 .., N, m] = -det[w_k - w_0 .., m_P, N]: tau is right when the simplex
// (tau, any vertex above) has, inside sigma, the orientation -delta.
//
// That orientation is combinatorial. In barycentric coordinates of sigma, the crossing of below
// vertex b_i and above vertex a_j is (1 - l) b_i + l a_j with l in (0, 1), and no piece
// degenerates for any l, so its sign is the one at l = 1/2. There, with the columns ordered
// (b_1 .. b_p, a_1 .. a_q) and the rows the path's cells then a_q, subtracting each row from
// the next leaves one unit step per path step; sorting the steps (below steps first) costs
// (-1)^(inversions), and the two triangular blocks left have determinants 1 and (-1)^(q-1).
// The column order costs the sign of the permutation that takes sigma's order to it.
#include "slicer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace isohull::slice_detail {

namespace {

uint64_t mix(EdgeKey k) {
    uint64_t h = k.lo * 0x9E3779B97F4A7C15ull ^ (k.hi + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 32;
    h *= 0xD6E8FEB86659FD93ull;
    return h ^ (h >> 32);
}

// The paths with p - 1 below steps among d - 2, in increasing order of their step masks.
std::vector<Staircase> staircases(int d, int p) {
    const int steps = d - 2, q = d - p;
    std::vector<Staircase> out;
    for (uint32_t mask = 0; mask < (1u << steps); ++mask) {
        if (std::popcount(mask) != p - 1) continue;
        Staircase s;
        int i = 0, j = 0, inversions = 0, above_steps = 0;
        s.cells[0] = {0, 0};
        for (int k = 0; k < steps; ++k) {
            if ((mask >> k) & 1) {
                ++i;
                inversions += above_steps;
            } else {
                ++j;
                ++above_steps;
            }
            s.cells[k + 1] = {static_cast<uint8_t>(i), static_cast<uint8_t>(j)};
        }
        s.sign = (inversions + q - 1) % 2 ? -1 : 1;
        out.push_back(s);
    }
    return out;
}

// The first n ids in increasing order (insertion: n is at most 5, and std::sort on a prefix
// of a small array draws a false -Warray-bounds from GCC 12).
template <class Ids>
void sort_prefix(Ids& ids, int n) {
    for (int a = 1; a < n; ++a)
        for (int b = a; b > 0 && ids[b - 1] > ids[b]; --b) std::swap(ids[b - 1], ids[b]);
}

// Whether faces [begin, end) of `links` (k vertices each) are one piece through their shared
// (k-1)-faces.
template <class Links>
bool connected(const Links& links, size_t begin, size_t end, int k) {
    const size_t count = end - begin;
    std::vector<size_t> root(count);
    for (size_t i = 0; i < count; ++i) root[i] = i;
    auto find = [&](size_t x) {
        while (root[x] != x) x = root[x] = root[root[x]];
        return x;
    };
    std::vector<std::pair<std::array<uint64_t, kMaxGridDim - 1>, size_t>> sub;
    for (size_t i = 0; i < count; ++i)
        for (int omit = 0; omit < k; ++omit) {
            std::array<uint64_t, kMaxGridDim - 1> f;
            f.fill(UINT64_MAX);
            for (int m = 0, c = 0; m < k; ++m)
                if (m != omit) f[c++] = links[begin + i].second[m];
            sub.emplace_back(f, i);
        }
    std::sort(sub.begin(), sub.end());
    size_t parts = count;
    for (size_t i = 1; i < sub.size(); ++i) {
        if (sub[i].first != sub[i - 1].first) continue;
        const size_t a = find(sub[i].second), b = find(sub[i - 1].second);
        if (a != b) root[std::max(a, b)] = std::min(a, b), --parts;
    }
    return parts <= 1;
}

}  // namespace

bool EdgeMap::prepare(uint64_t first, uint64_t last, uint64_t simplices) {
    clear();
    slots_.assign(size_t(1) << 12, Slot{});
    // Buckets hold 32-bit ids and offsets: at most 9 crossings a simplex (d = 6).
    const bool dense = first <= last && last - first < 8 * simplices + (uint64_t(1) << 16) && last - first < (uint64_t(1) << 31) &&
                       simplices < (uint64_t(1) << 28);
    if (dense) {
        first_ = first;
        buckets_.resize(last - first + 1);
        for (Bucket& b : buckets_) b.count = 0;
    }
    return dense;
}

void EdgeMap::clear() {
    recent_.fill(Recent{});
    buckets_.clear();
    slots_.clear();
    used_ = 0;
}

void EdgeMap::grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    const size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
        if (s.key.lo == UINT64_MAX) continue;
        size_t i = mix(s.key) & mask;
        while (slots_[i].key.lo != UINT64_MAX) i = (i + 1) & mask;
        slots_[i] = s;
    }
}

inline uint64_t EdgeMap::find_or_add(uint64_t lo, uint64_t hi, uint64_t next, bool* inserted) {
    Recent& r = recent_[(lo * 0x9E3779B1u + hi) & (kRecent - 1)];
    if (r.lo == lo && r.hi == hi) {
        *inserted = false;
        return r.id;
    }
    const uint64_t id = find_or_add_bucket(lo, hi, next, inserted);
    r = {lo, hi, id};
    return id;
}

inline uint64_t EdgeMap::find_or_add_bucket(uint64_t lo, uint64_t hi, uint64_t next, bool* inserted) {
    if (!buckets_.empty()) {
        Bucket& b = buckets_[lo - first_];
        const auto h = static_cast<uint32_t>(hi - first_);
        for (uint32_t k = 0; k < b.count; ++k)
            if (b.hi[k] == h) {
                *inserted = false;
                return b.id[k];
            }
        if (b.count < 7) {
            b.hi[b.count] = h;
            b.id[b.count++] = static_cast<uint32_t>(next);
            *inserted = true;
            return next;
        }
    }
    return find_or_add_slot({lo, hi}, next, inserted);
}

uint64_t EdgeMap::find_or_add_slot(EdgeKey key, uint64_t next, bool* inserted) {
    if ((used_ + 1) * 2 > slots_.size()) grow();
    const size_t mask = slots_.size() - 1;
    for (size_t i = mix(key) & mask;; i = (i + 1) & mask) {
        Slot& s = slots_[i];
        if (s.key == key) {
            *inserted = false;
            return s.id;
        }
        if (s.key.lo == UINT64_MAX) {
            s = {key, next};
            ++used_;
            *inserted = true;
            return next;
        }
    }
}

Slicer::Slicer(const Mesh& mesh, const Hyperplane& h, const std::optional<GridShape>& grid, Scratch& scratch, Mesh& out)
    : mesh_(mesh), plane_(h), d_(mesh.dim), axis_(h.aligned_axis()), frame_(slice_frame(h)), grid_(grid), s_(scratch), out_(out) {
    if (mesh.dim < 2) throw std::invalid_argument("slicing needs a mesh of dimension 2 or more; this one is " + std::to_string(mesh.dim) + "D");
    if (h.dim != mesh.dim) throw std::invalid_argument("a " + std::to_string(h.dim) + "D hyperplane cannot slice a " + std::to_string(mesh.dim) + "D mesh");
    if (grid && grid->dim != mesh.dim) throw std::invalid_argument("the grid is " + std::to_string(grid->dim) + "D; the mesh is " + std::to_string(mesh.dim) + "D");
    if (axis_ < 0) grid_.reset();
    if (grid_) {
        for (int j = 0; j < d_; ++j) size_div_[j] = Divisor(static_cast<uint64_t>(std::max<int64_t>(grid_->size[j], 1)));
        dim_div_ = Divisor(static_cast<uint64_t>(d_));
        edge_limit_ = static_cast<uint64_t>(grid_->num_vertices()) * static_cast<uint64_t>(d_);
        // Corners in 32 bits: larger grids decode each time.
        for (int j = 0; j < d_; ++j) small_grid_ &= grid_->size[j] < (int64_t(1) << 31);
    }
    // delta = det[F, m]: Gram-Schmidt keeps the sign of det[m, e_j (j != k)] = (-1)^k m_k, and
    // moving m last costs (-1)^(d-1).
    int k = 0;
    for (int j = 1; j < d_; ++j)
        if (std::abs(h.normal[j]) > std::abs(h.normal[k])) k = j;
    const int delta = ((d_ - 1 - k) % 2 ? -1 : 1) * (h.normal[k] > 0 ? 1 : -1);
    want_sign_ = -delta;
    cases_.resize(size_t(1) << d_);
    for (uint32_t mask = 1; mask + 1 < (1u << d_); ++mask) {
        Case& c = cases_[mask];
        int below[kMaxGridDim], above[kMaxGridDim];
        for (int k = 0; k < d_; ++k) ((mask >> k) & 1 ? above[c.q++] : below[c.p++]) = k;
        int inversions = 0;  // below positions then above positions, against 0 .. d-1
        for (int i = 0; i < c.p; ++i)
            for (int j = 0; j < c.q; ++j) inversions += below[i] > above[j];
        c.grouping_sign = inversions % 2 ? -1 : 1;
        for (int i = 0; i < c.p; ++i)
            for (int j = 0; j < c.q; ++j) c.cell[i * c.q + j] = {static_cast<uint8_t>(below[i]), static_cast<uint8_t>(above[j])};
        for (const Staircase& path : staircases(d_, c.p)) {
            std::array<uint8_t, kMaxGridDim - 1> cells{};
            for (int m = 0; m + 1 < d_; ++m) cells[m] = static_cast<uint8_t>(path.cells[m][0] * c.q + path.cells[m][1]);
            c.pieces.push_back(cells);
            c.piece_sign.push_back(static_cast<int8_t>(path.sign));
        }
    }
    reset();
}

double Slicer::side(uint64_t v) const {
    if (!s_.sides.empty()) return s_.sides[v - first_];
    return plane_side(v);
}

double Slicer::plane_side(uint64_t v) const {
    const float* x = mesh_.positions.data() + v * d_;
    if (axis_ >= 0) return plane_.normal[axis_] * static_cast<double>(x[axis_]) - plane_.offset;
    double s = 0;
    for (int j = 0; j < d_; ++j) s += plane_.normal[j] * static_cast<double>(x[j]);
    return s - plane_.offset;
}

void Slicer::reset() {
    s_.crossings.clear();
    out_.dim = d_ - 1;
    out_.positions.clear();
    out_.simplices.clear();
    out_.edge_of_vertex.clear();
    s_.welds.clear();
    s_.at.clear();
    s_.keys.clear();
    s_.on_pieces.clear();
    saw_above_ = saw_on_ = false;
}

// Whether every vertex on the plane lies on a grid edge inside it: the plane is then a grid
// layer x_a = k of the mesh's grid and holds no other mesh vertex. By Lemma 2 the slice there is
// that facet's own isosurface, a manifold with one vertex per bipolar facet edge: the crossings
// at each such vertex weld into one, with no sheets to tell apart and no pinch or fold to look
// for (which finish would otherwise do, at a cost several times the slice's).
bool Slicer::on_grid_facet(uint64_t begin, uint64_t end) const {
    if (!grid_) return false;
    auto in_facet = [&](uint64_t v) {
        const uint64_t e = mesh_.edge_of_vertex[v];
        return e < edge_limit_ && static_cast<int>(e - dim_div_.quotient(e) * static_cast<uint64_t>(d_)) != axis_;
    };
    if (!s_.sides.empty()) {
        for (uint64_t i = 0; i < s_.sides.size(); ++i)
            if (s_.sides[i] == 0 && !in_facet(first_ + i)) return false;
        return true;
    }
    for (uint64_t i = begin * d_; i < end * d_; ++i)
        if (plane_side(mesh_.simplices[i]) == 0 && !in_facet(mesh_.simplices[i])) return false;
    return true;
}

void Slicer::run(uint64_t begin, uint64_t end, bool on_above) {
    uint64_t first = UINT64_MAX, last = 0;
    for (uint64_t i = begin * d_; i < end * d_; ++i) {
        first = std::min(first, mesh_.simplices[i]);
        last = std::max(last, mesh_.simplices[i]);
    }
    // Over a range of vertices not much larger than the simplices', each vertex's side once.
    s_.sides.clear();
    s_.edges.clear();
    if (s_.crossings.prepare(first, last, end - begin)) {
        first_ = first;
        s_.sides.resize(last - first + 1);
        for (uint64_t v = first; v <= last; ++v) s_.sides[v - first] = plane_side(v);
        if (grid_ && small_grid_) s_.edges.assign(last - first + 1, GridEdge{});
    }
    facet_ = on_grid_facet(begin, end);
    switch (d_) {
        case 2: return cut<2>(begin, end, on_above);
        case 3: return cut<3>(begin, end, on_above);
        case 4: return cut<4>(begin, end, on_above);
        case 5: return cut<5>(begin, end, on_above);
        default: return cut<6>(begin, end, on_above);
    }
}

// Simplices [begin, end), D vertices each (a template: the per-simplex loops unroll). Each
// simplex's vertices are sorted by id with their slots packed in the low bits (min and max, no
// branches; swapping in memory stalls on store forwarding), which also counts the sorting
// permutation's parity; the labeling of the sorted vertices picks the case.
template <int D>
void Slicer::cut(uint64_t begin, uint64_t end, bool on_above) {
    constexpr int n = D - 1;
    const double* sides = s_.sides.empty() ? nullptr : s_.sides.data() - first_;
    bool saw_above = false, saw_on = false;
    for (uint64_t s = begin; s < end; ++s) {
        const uint64_t* v = mesh_.simplices.data() + s * D;
        uint64_t sorted[D];
        for (int j = 0; j < D; ++j) sorted[j] = v[j] << 3 | static_cast<uint64_t>(j);
        int swaps = 0;
        for (int a = 1; a < D; ++a)
            for (int b = a; b > 0; --b) {
                swaps += sorted[b - 1] > sorted[b];
                const uint64_t lo = std::min(sorted[b - 1], sorted[b]), hi = std::max(sorted[b - 1], sorted[b]);
                sorted[b - 1] = lo;
                sorted[b] = hi;
            }
        uint64_t id[D];
        uint32_t mask = 0;
        bool on[D], any_on = false;
        for (int k = 0; k < D; ++k) {
            id[k] = sorted[k] >> 3;
            const double side_k = sides ? sides[id[k]] : plane_side(id[k]);
            on[k] = side_k == 0;
            any_on |= on[k];
            saw_above |= side_k > 0;
            mask |= static_cast<uint32_t>(side_k > 0 || (on[k] && on_above)) << k;
        }
        saw_on |= any_on;
        if (mask == 0 || mask == (1u << D) - 1) continue;
        const Case& c = cases_[mask];
        // Every crossed edge of the simplex, once; on a grid facet, a vertex on the plane is the
        // crossing of all its edges (see on_grid_facet).
        uint64_t cross[(D / 2) * (D - D / 2)], at[(D / 2) * (D - D / 2)] = {};
        for (int k = 0; k < c.p * c.q; ++k) {
            const int b = c.cell[k][0], a = c.cell[k][1];
            at[k] = on[b] ? id[b] : on[a] ? id[a] : UINT64_MAX;
            cross[k] = facet_ && at[k] != UINT64_MAX ? vertex(at[k], at[k], at[k]) : vertex(id[b], id[a], at[k]);
        }
        if (any_on && !facet_) weld_at_plane(c, id, on, cross);
        const int column_sign = (swaps % 2 ? -1 : 1) * c.grouping_sign;
        for (size_t k = 0; k < c.pieces.size(); ++k) {
            uint64_t piece[n];
            bool all_on = !facet_, repeated = false;
            for (int m = 0; m < n; ++m) {
                piece[m] = cross[c.pieces[k][m]];
                all_on &= at[c.pieces[k][m]] != UINT64_MAX;
                repeated |= facet_ && m > 0 && piece[m] == piece[m - 1];  // collapses stay in a row or column
            }
            if (repeated) continue;
            if (n >= 2 && column_sign * c.piece_sign[k] != want_sign_) std::swap(piece[0], piece[n > 1 ? 1 : 0]);
            // Pieces whose crossings weld together are dropped in finish, unless their vertex
            // on the plane stays apart there.
            if (all_on) s_.on_pieces.push_back(out_.simplices.size() / n);
            out_.simplices.insert(out_.simplices.end(), piece, piece + n);
        }
    }
    saw_above_ |= saw_above;
    saw_on_ |= saw_on;
}

// A vertex on the plane is where all its crossed edges meet: those of one simplex are one sheet
// through it (welded in finish), whether or not a piece here uses them.
void Slicer::weld_at_plane(const Case& c, const uint64_t* id, const bool* on, const uint64_t* cross) {
    for (int i = 0; i < c.p; ++i)
        for (int j = 1; j < c.q && on[c.cell[i * c.q][0]]; ++j) s_.welds.push_back({id[c.cell[i * c.q][0]], cross[i * c.q], cross[i * c.q + j]});
    for (int j = 0; j < c.q; ++j)
        for (int i = 1; i < c.p && on[c.cell[j][1]]; ++i) s_.welds.push_back({id[c.cell[j][1]], cross[j], cross[i * c.q + j]});
}

inline uint64_t Slicer::vertex(uint64_t b, uint64_t a, uint64_t at) {
    bool inserted = false;
    // The count of crossings so far, from keys: num_vertices() would divide by the dimension.
    const uint64_t id = s_.crossings.find_or_add(std::min(a, b), std::max(a, b), s_.keys.size(), &inserted);
    if (inserted) add_vertex(std::min(a, b), std::max(a, b), at);
    return id;
}

// The crossing of edge (lo, hi) as a new slice vertex: its position and face.
void Slicer::add_vertex(uint64_t lo, uint64_t hi, uint64_t at) {
    const EdgeKey key{lo, hi};
    const int d = d_;
    double x[kMaxGridDim];
    if (at != UINT64_MAX) {
        const float* u = mesh_.positions.data() + at * d;
        for (int j = 0; j < d; ++j) x[j] = u[j];
    } else {
        const float* u = mesh_.positions.data() + key.lo * d;
        const float* w = mesh_.positions.data() + key.hi * d;
        const double su = side(key.lo), sw = side(key.hi);
        const double l = su / (su - sw);
        for (int j = 0; j < d; ++j) x[j] = u[j] + l * (static_cast<double>(w[j]) - u[j]);
    }
    for (int i = 0; i < d - 1; ++i) {
        double y = 0;
        if (axis_ >= 0) {
            y = x[i < axis_ ? i : i + 1];
        } else {
            for (int j = 0; j < d; ++j) y += frame_[i][j] * x[j];
        }
        out_.positions.push_back(static_cast<float>(y));
    }
    out_.edge_of_vertex.push_back(at != UINT64_MAX ? face_code(at, at) : face_code(key.lo, key.hi));
    s_.at.push_back(at);
    s_.keys.push_back(key);
}

// The face of the sliced grid that holds the grid edges of mesh vertices lo and hi.
// Mesh vertex v's grid edge: its lower grid vertex and axis (axis -1: outside the grid). Kept
// per vertex over a dense range, where most vertices are asked for by several crossings.
GridEdge Slicer::grid_edge(uint64_t v) const {
    if (!s_.edges.empty() && s_.edges[v - first_].axis != GridEdge::kUnknown) return s_.edges[v - first_];
    GridEdge g;
    const uint64_t code = mesh_.edge_of_vertex[v];
    if (code >= edge_limit_) {
        g.axis = -1;
    } else {
        uint64_t lin = dim_div_.quotient(code);
        g.axis = static_cast<int32_t>(code - lin * static_cast<uint64_t>(d_));
        for (int j = 0; j < d_; ++j) {
            const uint64_t rest = size_div_[j].quotient(lin);
            g.corner[j] = static_cast<int32_t>(lin - rest * size_div_[j].d);
            lin = rest;
        }
    }
    if (!s_.edges.empty()) s_.edges[v - first_] = g;
    return g;
}

uint64_t Slicer::face_code(uint64_t lo_vertex, uint64_t hi_vertex) const {
    if (!grid_) return kNoGridEdge;
    const GridShape& g = *grid_;
    const int d = d_;
    const GridEdge eu = grid_edge(lo_vertex), ew = grid_edge(hi_vertex);
    if (eu.axis < 0 || ew.axis < 0) return kNoGridEdge;
    int free_axis = -1, inside_axis = -1, along_axis = -1;
    uint64_t lin = 0, stride = 1;
    for (int j = 0, k = 0; j < d; ++j) {
        if (j == axis_) continue;
        const int64_t lo = std::min(eu.corner[j], ew.corner[j]);
        const int64_t hi = std::max(eu.corner[j] + (j == eu.axis), ew.corner[j] + (j == ew.axis));
        if (free_axis < 0 && hi > lo) free_axis = k;
        if (inside_axis < 0 && lo > 0 && lo + 1 < g.size[j]) inside_axis = k;
        if (along_axis < 0 && lo + 1 < g.size[j]) along_axis = k;
        lin += static_cast<uint64_t>(lo) * stride;
        stride *= static_cast<uint64_t>(g.size[j]);
        ++k;
    }
    // A vertex on a grid vertex names an edge from it, along an axis where that facet is not
    // the vertex's (validate_mesh reads a vertex on an edge as off the facets the edge crosses).
    const int axis = free_axis >= 0 ? free_axis : inside_axis >= 0 ? inside_axis : std::max(along_axis, 0);
    return lin * static_cast<uint64_t>(d - 1) + static_cast<uint64_t>(axis);
}

// Welding the crossings at the vertices on the plane (each simplex joins those it holds: one
// slice vertex a sheet through the vertex) can pinch the slice where the surface has a saddle
// there; the vertices at such pinches stay apart, one slice vertex a crossed edge at the same
// position, which is the perturbed plane's topology.
void Slicer::finish() {
    if (s_.welds.empty() && s_.on_pieces.empty()) return;  // nothing to weld or fold
    std::vector<uint64_t> loose;  // vertices on the plane whose crossings stay apart, sorted
    for (;;) {
        const std::vector<uint64_t> root = welded(loose);
        std::vector<bool> dropped = collapsed(root);
        folds(root, dropped);
        const std::vector<uint64_t> pinched = pinches(root, dropped);
        if (pinched.empty()) {
            renumber(root, dropped, loose, s_.kept);
            std::swap(out_, s_.kept);
            return;
        }
        loose.insert(loose.end(), pinched.begin(), pinched.end());
        std::sort(loose.begin(), loose.end());
        loose.erase(std::unique(loose.begin(), loose.end()), loose.end());
    }
}

// Each crossing's representative: the least crossing it is welded to.
std::vector<uint64_t> Slicer::welded(const std::vector<uint64_t>& loose) const {
    std::vector<uint64_t> root(out_.num_vertices());
    for (uint64_t i = 0; i < root.size(); ++i) root[i] = i;
    auto find = [&](uint64_t x) {
        while (root[x] != x) x = root[x] = root[root[x]];
        return x;
    };
    for (const Weld& w : s_.welds) {
        if (std::binary_search(loose.begin(), loose.end(), w.at)) continue;
        const uint64_t ra = find(w.a), rb = find(w.b);
        root[std::max(ra, rb)] = std::min(ra, rb);
    }
    for (uint64_t i = 0; i < root.size(); ++i) root[i] = find(i);
    return root;
}

// The pieces with a vertex twice once their crossings are welded.
std::vector<bool> Slicer::collapsed(const std::vector<uint64_t>& root) const {
    const int n = d_ - 1;
    std::vector<bool> dropped(out_.num_simplices(), false);
    for (uint64_t s = 0; s < out_.num_simplices(); ++s)
        for (int a = 0; a < n && !dropped[s]; ++a)
            for (int b = a + 1; b < n; ++b) dropped[s] = dropped[s] || root[out_.simplices[s * n + a]] == root[out_.simplices[s * n + b]];
    return dropped;
}

// Pieces with every vertex on the plane lie in a mesh face there; from both sides of a fold
// along the plane they come twice, and pairs cancel (an odd one out stays).
void Slicer::folds(const std::vector<uint64_t>& root, std::vector<bool>& dropped) const {
    const int n = d_ - 1;
    std::vector<std::pair<std::array<uint64_t, kMaxGridDim - 1>, uint64_t>> faces;
    for (uint64_t piece : s_.on_pieces) {
        if (dropped[piece]) continue;
        std::array<uint64_t, kMaxGridDim - 1> ids;
        ids.fill(UINT64_MAX);
        for (int m = 0; m < n; ++m) ids[m] = root[out_.simplices[piece * n + m]];
        std::sort(ids.begin(), ids.end());
        faces.emplace_back(ids, piece);
    }
    std::sort(faces.begin(), faces.end());
    for (size_t i = 0; i < faces.size();) {
        size_t j = i + 1;
        while (j < faces.size() && faces[j].first == faces[i].first) ++j;
        for (size_t k = (j - i) % 2; j - i > 1 && k < j - i; ++k) dropped[faces[i + k].second] = true;
        i = j;
    }
}

// The vertices on the plane whose welded crossings pinch the kept pieces: a ridge in more than
// two pieces, or (pieces of three vertices or more) a link in several parts.
std::vector<uint64_t> Slicer::pinches(const std::vector<uint64_t>& root, const std::vector<bool>& dropped) const {
    const int n = d_ - 1;
    std::vector<uint32_t> size(root.size(), 0);
    for (uint64_t r : root) ++size[r];
    using Face = std::array<uint64_t, kMaxGridDim - 1>;
    std::vector<std::pair<Face, uint64_t>> ridges;  // (ridge, welded vertex it leaves out)
    for (uint64_t s = 0; s < out_.num_simplices(); ++s) {
        if (dropped[s]) continue;
        Face ids;
        ids.fill(UINT64_MAX);
        bool welded = false;
        for (int m = 0; m < n; ++m) welded |= size[ids[m] = root[out_.simplices[s * n + m]]] > 1;
        if (!welded) continue;
        sort_prefix(ids, n);
        for (int omit = 0; omit < n; ++omit) {
            Face r = ids;
            std::rotate(r.begin() + omit, r.begin() + omit + 1, r.begin() + n);
            r[n - 1] = UINT64_MAX;
            ridges.emplace_back(r, ids[omit]);
        }
    }
    std::sort(ridges.begin(), ridges.end());
    std::vector<uint64_t> pinched;
    auto pinch = [&](uint64_t v) {
        if (size[v] > 1) pinched.push_back(s_.at[v]);
    };
    for (size_t i = 0; i < ridges.size();) {
        size_t j = i + 1;
        while (j < ridges.size() && ridges[j].first == ridges[i].first) ++j;
        if (j - i > 2)
            for (int m = 0; m + 1 < n; ++m) pinch(ridges[i].first[m]);
        i = j;
    }
    if (n >= 3) {
        // Each welded vertex's link: the ridges leaving it out, joined through shared faces.
        std::vector<std::pair<uint64_t, Face>> links;
        for (const auto& [r, v] : ridges)
            if (size[v] > 1) links.emplace_back(v, r);
        std::sort(links.begin(), links.end());
        for (size_t i = 0; i < links.size();) {
            size_t j = i + 1;
            while (j < links.size() && links[j].first == links[i].first) ++j;
            if (!connected(links, i, j, n - 1)) pinch(links[i].first);
            i = j;
        }
    }
    return pinched;
}

// The kept pieces over the welded vertices, in the order of their first crossings (a class's
// root is its first). A crossing at a vertex that stays apart names its own mesh edge's face.
void Slicer::renumber(const std::vector<uint64_t>& root, const std::vector<bool>& dropped, const std::vector<uint64_t>& loose, Mesh& kept) const {
    const int n = d_ - 1;
    std::vector<uint64_t> to(out_.num_vertices(), UINT64_MAX);
    for (uint64_t s = 0; s < out_.num_simplices(); ++s)
        for (int m = 0; m < n && !dropped[s]; ++m) to[root[out_.simplices[s * n + m]]] = 0;
    kept.dim = n;
    kept.positions.clear();
    kept.simplices.clear();
    kept.edge_of_vertex.clear();
    for (uint64_t from = 0; from < to.size(); ++from) {
        if (to[from] == UINT64_MAX) continue;
        to[from] = kept.num_vertices();
        kept.positions.insert(kept.positions.end(), out_.positions.begin() + from * n, out_.positions.begin() + (from + 1) * n);
        const bool apart = s_.at[from] != UINT64_MAX && std::binary_search(loose.begin(), loose.end(), s_.at[from]);
        kept.edge_of_vertex.push_back(apart ? face_code(s_.keys[from].lo, s_.keys[from].hi) : out_.edge_of_vertex[from]);
    }
    for (uint64_t s = 0; s < out_.num_simplices(); ++s)
        for (int m = 0; m < n && !dropped[s]; ++m) kept.simplices.push_back(to[root[out_.simplices[s * n + m]]]);
}

}  // namespace isohull::slice_detail
