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

}  // namespace

EdgeMap::EdgeMap() : slots_(size_t(1) << 12) {}

void EdgeMap::clear() {
    std::fill(slots_.begin(), slots_.end(), Slot{});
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

uint64_t EdgeMap::find_or_add(EdgeKey key, uint64_t next, bool* inserted) {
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

Slicer::Slicer(const Mesh& mesh, const Hyperplane& h, const std::optional<GridShape>& grid)
    : mesh_(mesh), plane_(h), d_(mesh.dim), axis_(h.aligned_axis()), frame_(slice_frame(h)), grid_(grid) {
    if (mesh.dim < 2) throw std::invalid_argument("slicing needs a mesh of dimension 2 or more; this one is " + std::to_string(mesh.dim) + "D");
    if (h.dim != mesh.dim) throw std::invalid_argument("a " + std::to_string(h.dim) + "D hyperplane cannot slice a " + std::to_string(mesh.dim) + "D mesh");
    if (grid && grid->dim != mesh.dim) throw std::invalid_argument("the grid is " + std::to_string(grid->dim) + "D; the mesh is " + std::to_string(mesh.dim) + "D");
    if (axis_ < 0) grid_.reset();
    // delta = det[F, m]: Gram-Schmidt keeps the sign of det[m, e_j (j != k)] = (-1)^k m_k, and
    // moving m last costs (-1)^(d-1).
    int k = 0;
    for (int j = 1; j < d_; ++j)
        if (std::abs(h.normal[j]) > std::abs(h.normal[k])) k = j;
    const int delta = ((d_ - 1 - k) % 2 ? -1 : 1) * (h.normal[k] > 0 ? 1 : -1);
    want_sign_ = -delta;
    for (int p = 1; p < d_; ++p) paths_[p] = staircases(d_, p);
    out_.dim = d_ - 1;
}

double Slicer::side(uint64_t v) const {
    const float* x = mesh_.positions.data() + v * d_;
    if (axis_ >= 0) return plane_.normal[axis_] * static_cast<double>(x[axis_]) - plane_.offset;
    double s = 0;
    for (int j = 0; j < d_; ++j) s += plane_.normal[j] * static_cast<double>(x[j]);
    return s - plane_.offset;
}

void Slicer::reset() {
    weld_.clear();
    out_ = Mesh{};
    out_.dim = d_ - 1;
    on_pieces_.clear();
    saw_above_ = saw_on_ = false;
}

void Slicer::run(uint64_t begin, uint64_t end, bool on_above) {
    for (uint64_t s = begin; s < end; ++s) cut(mesh_.simplices.data() + s * d_, on_above);
}

void Slicer::cut(const uint64_t* v, bool on_above) {
    const int d = d_, n = d - 1;
    int below[kMaxGridDim], above[kMaxGridDim], p = 0, q = 0;
    bool on[kMaxGridDim];
    for (int j = 0; j < d; ++j) {
        const double s = side(v[j]);
        saw_above_ |= s > 0;
        saw_on_ |= s == 0;
        on[j] = s == 0;
        if (s > 0 || (s == 0 && on_above)) above[q++] = j;
        else below[p++] = j;
    }
    if (p == 0 || q == 0) return;
    auto by_id = [&](int* slots, int count) {
        for (int a = 1; a < count; ++a)
            for (int b = a; b > 0 && v[slots[b - 1]] > v[slots[b]]; --b) std::swap(slots[b - 1], slots[b]);
    };
    by_id(below, p);
    by_id(above, q);
    int order[kMaxGridDim], inversions = 0;
    std::copy(below, below + p, order);
    std::copy(above, above + q, order + p);
    for (int a = 0; a < d; ++a)
        for (int b = a + 1; b < d; ++b) inversions += order[a] > order[b];
    const int column_sign = inversions % 2 ? -1 : 1;

    for (const Staircase& path : paths_[p]) {
        EdgeKey keys[kMaxGridDim - 1];
        bool repeated = false, all_on = true;
        for (int m = 0; m < n; ++m) {
            const int bi = below[path.cells[m][0]], aj = above[path.cells[m][1]];
            const uint64_t b = v[bi], a = v[aj];
            // A vertex on the plane is the crossing of all its edges to the other side.
            keys[m] = on[bi] ? EdgeKey{b, b} : on[aj] ? EdgeKey{a, a} : EdgeKey{std::min(a, b), std::max(a, b)};
            all_on &= keys[m].lo == keys[m].hi;
            repeated |= m > 0 && keys[m] == keys[m - 1];  // collapses stay within one row or column
        }
        if (repeated) continue;
        if (n >= 2 && column_sign * path.sign != want_sign_) std::swap(keys[0], keys[1]);
        if (all_on) {
            std::array<uint64_t, kMaxGridDim> ids;
            ids.fill(UINT64_MAX);
            for (int m = 0; m < n; ++m)
                for (int k = m; k >= 0; --k) {  // insertion, keeping the padding last
                    if (k == 0 || ids[k - 1] <= keys[m].lo) {
                        ids[k] = keys[m].lo;
                        break;
                    }
                    ids[k] = ids[k - 1];
                }
            on_pieces_.emplace_back(ids, out_.simplices.size() / n);
        }
        for (int m = 0; m < n; ++m) out_.simplices.push_back(vertex(keys[m]));
    }
}

uint64_t Slicer::vertex(EdgeKey key) {
    bool inserted = false;
    const uint64_t id = weld_.find_or_add(key, out_.num_vertices(), &inserted);
    if (!inserted) return id;
    const int d = d_;
    const float* u = mesh_.positions.data() + key.lo * d;
    const float* w = mesh_.positions.data() + key.hi * d;
    double x[kMaxGridDim];
    if (key.lo == key.hi) {
        for (int j = 0; j < d; ++j) x[j] = u[j];
    } else {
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
    out_.edge_of_vertex.push_back(face_code(key));
    return id;
}

// The face of the sliced grid that holds both grid edges of the key's mesh vertices.
uint64_t Slicer::face_code(EdgeKey key) const {
    if (!grid_) return kNoGridEdge;
    const GridShape& g = *grid_;
    const int d = d_;
    const uint64_t limit = static_cast<uint64_t>(g.num_vertices()) * d;
    const uint64_t eu = mesh_.edge_of_vertex[key.lo], ew = mesh_.edge_of_vertex[key.hi];
    if (eu >= limit || ew >= limit) return kNoGridEdge;
    std::array<int64_t, kMaxGridDim> lo{}, hi{};
    for (int e = 0; e < 2; ++e) {
        const uint64_t code = e ? ew : eu;
        const int axis = static_cast<int>(code % d);
        uint64_t lin = code / d;
        for (int j = 0; j < d; ++j) {
            const auto c = static_cast<int64_t>(lin % static_cast<uint64_t>(g.size[j]));
            lin /= static_cast<uint64_t>(g.size[j]);
            const int64_t top = c + (j == axis);
            lo[j] = e ? std::min(lo[j], c) : c;
            hi[j] = e ? std::max(hi[j], top) : top;
        }
    }
    int free_axis = -1, inside_axis = -1, along_axis = -1;
    uint64_t lin = 0, stride = 1;
    for (int j = 0, k = 0; j < d; ++j) {
        if (j == axis_) continue;
        if (free_axis < 0 && hi[j] > lo[j]) free_axis = k;
        if (inside_axis < 0 && lo[j] > 0 && lo[j] + 1 < g.size[j]) inside_axis = k;
        if (along_axis < 0 && lo[j] + 1 < g.size[j]) along_axis = k;
        lin += static_cast<uint64_t>(lo[j]) * stride;
        stride *= static_cast<uint64_t>(g.size[j]);
        ++k;
    }
    // A vertex on a grid vertex names an edge from it, along an axis where that facet is not
    // the vertex's (validate_mesh reads a vertex on an edge as off the facets the edge crosses).
    const int axis = free_axis >= 0 ? free_axis : inside_axis >= 0 ? inside_axis : std::max(along_axis, 0);
    return lin * static_cast<uint64_t>(d - 1) + static_cast<uint64_t>(axis);
}

Mesh Slicer::finish() {
    std::sort(on_pieces_.begin(), on_pieces_.end());
    const int n = d_ - 1;
    std::vector<bool> dropped;
    for (size_t i = 0; i < on_pieces_.size();) {
        size_t j = i + 1;
        while (j < on_pieces_.size() && on_pieces_[j].first == on_pieces_[i].first) ++j;
        if (j - i > 1) {
            if (dropped.empty()) dropped.assign(out_.num_simplices(), false);
            // Pairs cancel (the two sides of a fold); an odd one out stays.
            for (size_t k = (j - i) % 2; k < j - i; ++k) dropped[on_pieces_[i + k].second] = true;
        }
        i = j;
    }
    if (dropped.empty()) return std::move(out_);
    Mesh kept;
    kept.dim = n;
    std::vector<uint64_t> renumber(out_.num_vertices(), UINT64_MAX);
    for (size_t s = 0; s < out_.num_simplices(); ++s) {
        if (dropped[s]) continue;
        for (int m = 0; m < n; ++m) {
            uint64_t& to = renumber[out_.simplices[s * n + m]];
            if (to == UINT64_MAX) {
                to = kept.num_vertices();
                const uint64_t from = out_.simplices[s * n + m];
                kept.positions.insert(kept.positions.end(), out_.positions.begin() + from * n, out_.positions.begin() + (from + 1) * n);
                kept.edge_of_vertex.push_back(out_.edge_of_vertex[from]);
            }
            kept.simplices.push_back(to);
        }
    }
    return kept;
}

}  // namespace isohull::slice_detail
