// The pieces of a slice, simplex by simplex, by the cases of cut_cases.hpp.
#include "slicer.hpp"

#include "runs.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace isohull::slice_detail {

Slicer::Slicer(const Mesh& mesh, const Hyperplane& h, const std::optional<GridShape>& grid, Scratch& scratch, Mesh& out, LayerIndex* index)
    : mesh_(mesh), plane_(h), d_(mesh.dim), axis_(h.aligned_axis()), frame_(slice_frame(h)), grid_(grid), s_(scratch), out_(out), index_(index) {
    check_slice(mesh, h, grid);
    if (axis_ < 0) grid_.reset();
    if (grid_) {
        for (int j = 0; j < d_; ++j) size_div_[j] = Divisor(static_cast<uint64_t>(std::max<int64_t>(grid_->size[j], 1)));
        dim_div_ = Divisor(static_cast<uint64_t>(d_));
        edge_limit_ = static_cast<uint64_t>(grid_->num_vertices()) * static_cast<uint64_t>(d_);
        // Corners in 32 bits: larger grids decode each time.
        for (int j = 0; j < d_; ++j) small_grid_ &= grid_->size[j] < (int64_t(1) << 31);
    }
    want_sign_ = wanted_sign(h);
    cases_ = cut_cases(d_);
    reset();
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
    count_ = 0;
    s_.on_pieces.clear();
    saw_above_ = saw_on_ = false;
}

// Whether every vertex of the simplices [begin, end) on the plane lies on a grid edge inside it
// (vertices of no simplex there do not count): the plane is then a grid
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
    // Over a dense range, a first look at every vertex of it; only a vertex on the plane off the
    // layer sends us to the simplices, since it may be in none of them (the rule is about the
    // simplices' vertices, as the Vulkan slicer reads it).
    if (!s_.sides.empty()) {
        bool off_layer = false;
        for (uint64_t i = 0; i < s_.sides.size() && !off_layer; ++i) off_layer = s_.sides[i] == 0 && !in_facet(first_ + i);
        if (!off_layer) return true;
    }
    for (uint64_t i = begin * d_; i < end * d_; ++i)
        if (side(mesh_.simplices[i]) == 0 && !in_facet(mesh_.simplices[i])) return false;
    return true;
}

void Slicer::run(uint64_t begin, uint64_t end, bool on_above) {
    indexed_ = index_ && index_->dim == d_ && index_->begin == begin && index_->end == end && index_->axis == axis_;
    uint64_t first = 0, last = 0;
    bool dense = indexed_;
    if (indexed_) {
        first = index_->first;
        last = index_->last;
        std::fill(index_->crossing_of_edge.begin(), index_->crossing_of_edge.end(), 0);
        std::fill(index_->crossing_of_vertex.begin(), index_->crossing_of_vertex.end(), 0);
    } else {
        const auto range = id_range(mesh_.simplices.data(), begin * d_, end * d_);
        first = range[0];
        last = range[1];
        dense = s_.crossings.prepare(first, last, end - begin);
    }
    // Over a range of vertices not much larger than the simplices', each vertex's side once.
    s_.sides.clear();
    s_.edges.clear();
    edges_ = nullptr;
    if (dense) {
        first_ = first;
        s_.sides.resize(last - first + 1);
        s_.classes.resize(last - first + 1);
        for (uint64_t v = first; v <= last; ++v) {
            const double side = plane_side(v);
            s_.sides[v - first] = side;
            s_.classes[v - first] = side_class(side, on_above);
        }
    }
    facet_ = on_grid_facet(begin, end);
    switch (d_) {
        case 2: run<2>(begin, end, on_above); break;
        case 3: run<3>(begin, end, on_above); break;
        case 4: run<4>(begin, end, on_above); break;
        case 5: run<5>(begin, end, on_above); break;
        default: run<6>(begin, end, on_above); break;
    }
}

template <int D>
void Slicer::run(uint64_t begin, uint64_t end, bool on_above) {
    const uint64_t made = count_;
    if (indexed_) cut<D, true>(begin, end, on_above);
    else cut<D, false>(begin, end, on_above);
    make_vertices<D>(made);
}

// Pair (i, j) of D sorted vertices, either order, as a slot of the index's edges.
template <int D>
constexpr auto kPairSlots = [] {
    std::array<std::array<uint8_t, D>, D> slot{};
    for (int i = 0; i < D; ++i)
        for (int j = i + 1; j < D; ++j) slot[i][j] = slot[j][i] = static_cast<uint8_t>(pair_slot(D, i, j));
    return slot;
}();

// Simplices [begin, end), D vertices each (a template: the per-simplex loops unroll). Each
// simplex's vertices sorted by id (sort_by_id, or the index's) and the parity of that sort;
// the labeling of the sorted vertices picks the case.
template <int D, bool Indexed>
void Slicer::cut(uint64_t begin, uint64_t end, bool on_above) {
    constexpr int n = D - 1;
    const uint8_t* classes = s_.sides.empty() ? nullptr : s_.classes.data() - first_;
    uint32_t seen = 0;  // the classes met, or-ed
    // Room for every simplex's most crossings and pieces (allocated, not filled: the arrays
    // leave elements uninitialized), cut back after the loop.
    constexpr uint64_t most_cells = (D / 2) * (D - D / 2), most_pieces = D == 6 ? 6 : D == 5 ? 3 : D == 4 ? 2 : 1;
    s_.keys.resize(count_ + (end - begin) * most_cells);
    s_.at.resize(count_ + (end - begin) * most_cells);
    if constexpr (Indexed) index_->crossed.resize(count_ + (end - begin) * most_cells);
    uint64_t used = out_.simplices.size();
    out_.simplices.resize(used + (end - begin) * most_pieces * n);
    uint64_t* const pieces = out_.simplices.data();
    // The indexed common case's arrays in locals: stores through them could otherwise alias the
    // vectors' own pointers, which the compiler then reloads at every use.
    IndexedCut fast;
    if constexpr (Indexed)
        fast = {.vertices = index_->vertices.data(), .edges = index_->edges.data(), .crossing_of_edge = index_->crossing_of_edge.data(),
                .crossed = index_->crossed.data(), .spare = static_cast<uint32_t>(index_->num_edges)};
    for (uint64_t s = begin; s < end; ++s) {
        uint64_t id[D];
        int swaps = 0;
        if constexpr (Indexed) {
            const uint32_t* local = fast.vertices + (s - begin) * D;
            swaps = local[0] >> 31;
            id[0] = first_ + (local[0] & ~LayerIndex::kOdd);
            for (int k = 1; k < D; ++k) id[k] = first_ + local[k];
        } else {
            uint64_t sorted[D];
            swaps = sort_by_id<D>(mesh_.simplices.data() + s * D, sorted);
            for (int k = 0; k < D; ++k) id[k] = sorted[k] >> 3;
        }
        uint32_t mask = 0, any = 0;
        uint8_t cls[D];
        for (int k = 0; k < D; ++k) {
            cls[k] = classes ? classes[id[k]] : side_class(plane_side(id[k]), on_above);
            any |= cls[k];
            mask |= static_cast<uint32_t>(cls[k] >> 2) << k;  // kCounted
        }
        const bool any_on = any & kOn;
        seen |= any;
        if (mask == 0 || mask == (1u << D) - 1) continue;
        const CutCase& c = cases_[mask];
        if constexpr (Indexed) {
            if (!any_on) {
                fast.count = count_;
                used = indexed_pieces<D>(c, fast, fast.edges + (s - begin) * (D * (D - 1) / 2), id, swaps, pieces + used) - pieces;
                count_ = fast.count;
                continue;
            }
        }
        const uint32_t* edges = Indexed ? fast.edges + (s - begin) * (D * (D - 1) / 2) : nullptr;
        used = cut_simplex<D, Indexed>(c, edges, id, cls, any_on, swaps, pieces + used) - pieces;
    }
    out_.simplices.resize(used);
    saw_above_ |= (seen & kAbove) != 0;
    saw_on_ |= (seen & kOn) != 0;
}

// One simplex of case c (sorted vertex ids id, classes cls, the index's edges of it on an
// indexed run): its crossed edges' slice vertices, each once; on a grid facet, a vertex on the
// plane is the crossing of all its edges (see on_grid_facet). Then its pieces, oriented, those
// at a vertex on the plane kept for finish. Returns the end of the pieces written.
template <int D, bool Indexed>
uint64_t* Slicer::cut_simplex(const CutCase& c, const uint32_t* edges, const uint64_t* id, const uint8_t* cls, bool any_on, int swaps, uint64_t* out) {
    constexpr int n = D - 1;
    bool on[D];
    for (int k = 0; k < D; ++k) on[k] = cls[k] & kOn;
    uint64_t cross[(D / 2) * (D - D / 2)], at[(D / 2) * (D - D / 2)] = {};
    for (int k = 0; k < c.p * c.q; ++k) {
        const int b = c.cell[k][0], a = c.cell[k][1];
        at[k] = on[b] ? id[b] : on[a] ? id[a] : UINT64_MAX;
        const bool at_vertex = facet_ && at[k] != UINT64_MAX;
        if constexpr (Indexed) {
            const uint32_t edge = edges[kPairSlots<D>[b][a]];
            index_->crossed[count_] = at_vertex ? static_cast<uint32_t>(at[k] - first_) | LayerIndex::kOdd : edge;
            cross[k] = vertex(at_vertex ? index_->crossing_of_vertex[at[k] - first_] : index_->crossing_of_edge[edge]);
        } else {
            cross[k] = at_vertex ? vertex(at[k], at[k], at[k]) : vertex(id[b], id[a], at[k]);
        }
    }
    if (any_on && !facet_) weld_at_plane(c, id, on, cross);
    const int column_sign = (swaps % 2 ? -1 : 1) * c.grouping_sign;
    for (int k = 0; k < c.num_pieces; ++k) {
        uint64_t piece[n];
        bool all_on = any_on && !facet_, repeated = false;
        for (int m = 0; m < n; ++m) {
            piece[m] = cross[c.pieces[k][m]];
            all_on &= at[c.pieces[k][m]] != UINT64_MAX;
            repeated |= any_on && facet_ && m > 0 && piece[m] == piece[m - 1];  // collapses stay in a row or column
        }
        if (repeated) continue;
        if (n >= 2 && column_sign * c.piece_sign[k] != want_sign_) std::swap(piece[0], piece[n > 1 ? 1 : 0]);
        // Pieces whose crossings weld together are dropped in finish, unless their vertex on the
        // plane stays apart there.
        if (all_on) s_.on_pieces.push_back(static_cast<uint64_t>(out - out_.simplices.data()) / n);
        std::copy(piece, piece + n, out);
        out += n;
    }
    return out;
}

// The common case of an indexed run, a simplex with no vertex on the plane, without a branch on
// the case: always the most crossings and pieces a simplex can have, those past the case's
// counted out (their crossings on the index's spare slot), and orientation by selection. The
// case's counts vary from simplex to simplex, and a branch on them would mispredict. Returns
// the end of the pieces written.
template <int D>
inline uint64_t* Slicer::indexed_pieces(const CutCase& c, IndexedCut& x, const uint32_t* edges, const uint64_t* id, int swaps, uint64_t* out) const {
    constexpr int n = D - 1, most_cells = (D / 2) * (D - D / 2), most_pieces = D == 6 ? 6 : D == 5 ? 3 : D == 4 ? 2 : 1;
    const int cells = c.p * c.q;
    uint64_t cross[most_cells];
    uint64_t count = x.count;
    for (int k = 0; k < most_cells; ++k) {
        const int b = c.cell[k][0], a = c.cell[k][1];
        const bool real = k < cells;
        const uint32_t edge = real ? edges[kPairSlots<D>[b][a]] : x.spare;
        x.crossed[count] = edge;
        uint32_t& slot = x.crossing_of_edge[edge];
        const bool inserted = slot == 0;
        const uint64_t made = inserted ? count : slot - 1;
        slot = static_cast<uint32_t>(made + 1);
        count += inserted & real;
        cross[k] = made;
    }
    x.count = count;
    const int column_sign = (swaps % 2 ? -1 : 1) * c.grouping_sign;
    for (int k = 0; k < most_pieces; ++k) {
        for (int m = 0; m < n; ++m) out[m] = cross[c.pieces[k][m]];
        if constexpr (n >= 2) {
            const bool flip = column_sign * c.piece_sign[k] != want_sign_;
            const uint64_t p0 = out[0], p1 = out[1];
            out[0] = flip ? p1 : p0;
            out[1] = flip ? p0 : p1;
        }
        out += k < c.num_pieces ? n : 0;
    }
    return out;
}

// A vertex on the plane is where all its crossed edges meet: those of one simplex are one sheet
// through it (welded in finish), whether or not a piece here uses them.
void Slicer::weld_at_plane(const CutCase& c, const uint64_t* id, const bool* on, const uint64_t* cross) {
    for (int i = 0; i < c.p; ++i)
        for (int j = 1; j < c.q && on[c.cell[i * c.q][0]]; ++j) s_.welds.push_back({id[c.cell[i * c.q][0]], cross[i * c.q], cross[i * c.q + j]});
    for (int j = 0; j < c.q; ++j)
        for (int i = 1; i < c.p && on[c.cell[j][1]]; ++i) s_.welds.push_back({id[c.cell[j][1]], cross[j], cross[i * c.q + j]});
}

// The crossing's id; a new one's key and end on the plane go to keys[count_], at[count_] (the
// arrays kept longer than the count: written whether new or not, no branch), and its position
// and face are made after the simplex loop (make_vertices), in the same order.
inline uint64_t Slicer::vertex(uint64_t b, uint64_t a, uint64_t at) {
    bool inserted = false;
    const uint64_t lo = std::min(a, b), hi = std::max(a, b), next = count_;
    const uint64_t id = s_.crossings.find_or_add(lo, hi, next, &inserted);
    s_.keys[next] = {lo, hi};
    s_.at[next] = at;
    count_ += inserted;
    return id;
}

inline uint64_t Slicer::vertex(uint32_t& slot) {
    const uint64_t next = count_;
    const bool inserted = slot == 0;
    const uint64_t id = inserted ? next : slot - 1;
    slot = static_cast<uint32_t>(id + 1);
    count_ += inserted;
    return id;
}

// An indexed run's crossing k, which records only its edge (or vertex on the plane): its key,
// and its end on the plane (at most one end of a crossed edge is on it), as vertex() records
// them on a run with no index.
inline void Slicer::index_key(uint64_t k) {
    const uint32_t c = index_->crossed[k];
    if (c & LayerIndex::kOdd) {
        const uint64_t v = first_ + (c & ~LayerIndex::kOdd);
        s_.keys[k] = {v, v};
        s_.at[k] = v;
        return;
    }
    const uint64_t lo = first_ + index_->ends[c][0], hi = first_ + index_->ends[c][1];
    s_.keys[k] = {lo, hi};
    s_.at[k] = s_.classes[lo - first_] & kOn ? lo : s_.classes[hi - first_] & kOn ? hi : UINT64_MAX;
}

// The crossings [made, count_) as slice vertices: their positions and faces.
template <int D>
void Slicer::make_vertices(uint64_t made) {
    if (grid_ && small_grid_ && !s_.sides.empty()) {
        std::vector<GridEdge>& edges = indexed_ ? index_->grid_edges : s_.edges;
        if (edges.empty()) decode_edges<D>(first_, first_ + s_.sides.size() - 1, edges);
        edges_ = edges.data();
    }
    s_.keys.resize(count_);
    s_.at.resize(count_);
    constexpr int d = D;
    out_.positions.resize(count_ * static_cast<uint64_t>(d - 1));
    out_.edge_of_vertex.resize(count_);
    float* y_out = out_.positions.data();
    for (uint64_t k = made; k < count_; ++k) {
        if (indexed_) index_key(k);
        const EdgeKey key = s_.keys[k];
        const uint64_t at = s_.at[k];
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
            y_out[k * (d - 1) + i] = static_cast<float>(y);
        }
        if (indexed_) {
            // A crossing at a vertex on the plane has that vertex's face, whatever its edge.
            uint64_t& face = at != UINT64_MAX ? index_->face_of_vertex[at - first_] : index_->face_of_edge[index_->crossed[k]];
            if (face == LayerIndex::kFaceUnknown) face = at != UINT64_MAX ? face_code<D>(at, at) : face_code<D>(key.lo, key.hi);
            out_.edge_of_vertex[k] = face;
        } else {
            out_.edge_of_vertex[k] = at != UINT64_MAX ? face_code<D>(at, at) : face_code<D>(key.lo, key.hi);
        }
    }
}

// Mesh vertex v's grid edge into g: its lower grid vertex and axis (axis -1: outside the grid).
// In place, D axes unrolled: a GridEdge returned by value is copied out of stores just made,
// which stalls on store forwarding.
template <int D>
inline void Slicer::decode_edge(uint64_t v, GridEdge& g) const {
    const uint64_t code = mesh_.edge_of_vertex[v];
    if (code >= edge_limit_) {
        g.axis = -1;
        return;
    }
    uint64_t lin = dim_div_.quotient(code);
    g.axis = static_cast<int32_t>(code - lin * static_cast<uint64_t>(D));
    for (int j = 0; j < D; ++j) {
        const uint64_t rest = size_div_[j].quotient(lin);
        g.corner[j] = static_cast<int32_t>(lin - rest * size_div_[j].d);
        lin = rest;
    }
}

// The grid edges of vertices [first, last], decoded once over the dense range (see run), where
// most vertices are asked for by several crossings.
template <int D>
void Slicer::decode_edges(uint64_t first, uint64_t last, std::vector<GridEdge>& edges) const {
    edges.resize(last - first + 1);
    for (uint64_t v = first; v <= last; ++v) decode_edge<D>(v, edges[v - first]);
}

// The face of the sliced grid that holds the grid edges of mesh vertices lo and hi.
uint64_t Slicer::face_code(uint64_t lo_vertex, uint64_t hi_vertex) const {
    switch (d_) {
        case 2: return face_code<2>(lo_vertex, hi_vertex);
        case 3: return face_code<3>(lo_vertex, hi_vertex);
        case 4: return face_code<4>(lo_vertex, hi_vertex);
        case 5: return face_code<5>(lo_vertex, hi_vertex);
        default: return face_code<6>(lo_vertex, hi_vertex);
    }
}

template <int D>
inline uint64_t Slicer::face_code(uint64_t lo_vertex, uint64_t hi_vertex) const {
    if (!grid_) return kNoGridEdge;
    if (edges_) return face_code<D>(edges_[lo_vertex - first_], edges_[hi_vertex - first_]);
    GridEdge eu, ew;
    decode_edge<D>(lo_vertex, eu);
    decode_edge<D>(hi_vertex, ew);
    return face_code<D>(eu, ew);
}

// The axes come as bit sets, the face's axis picked from them after the loop: which axis the
// face spans varies from crossing to crossing, and a branch on it would mispredict.
template <int D>
inline uint64_t Slicer::face_code(const GridEdge& eu, const GridEdge& ew) const {
    if (eu.axis < 0 || ew.axis < 0) return kNoGridEdge;
    const GridShape& g = *grid_;
    uint32_t spanned = 0, inside = 0, along = 0;
    uint64_t lin = 0, stride = 1;
    for (int j = 0, k = 0; j < D; ++j) {
        if (j == axis_) continue;
        const int64_t lo = std::min(eu.corner[j], ew.corner[j]);
        const int64_t hi = std::max(eu.corner[j] + (j == eu.axis), ew.corner[j] + (j == ew.axis));
        spanned |= static_cast<uint32_t>(hi > lo) << k;
        inside |= static_cast<uint32_t>((lo > 0) & (lo + 1 < g.size[j])) << k;
        along |= static_cast<uint32_t>(lo + 1 < g.size[j]) << k;
        lin += static_cast<uint64_t>(lo) * stride;
        stride *= static_cast<uint64_t>(g.size[j]);
        ++k;
    }
    // A vertex on a grid vertex names an edge from it, along an axis where that facet is not
    // the vertex's (validate_mesh reads a vertex on an edge as off the facets the edge crosses).
    const uint32_t axes = spanned ? spanned : inside ? inside : along ? along : 1;
    return lin * static_cast<uint64_t>(D - 1) + static_cast<uint64_t>(std::countr_zero(axes));
}

}  // namespace isohull::slice_detail
