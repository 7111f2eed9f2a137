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
    crossings_.clear();
    out_ = Mesh{};
    out_.dim = d_ - 1;
    welds_.clear();
    at_.clear();
    keys_.clear();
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
    // A vertex on the plane is where all its crossed edges meet: those of one simplex are one
    // sheet through it (welded in finish), whether or not a piece here uses them.
    for (int i = 0; i < p + q; ++i) {
        const int on_slot = i < p ? below[i] : above[i - p];
        if (!on[on_slot]) continue;
        const int* other = i < p ? above : below;
        const int count = i < p ? q : p;
        const uint64_t first = vertex(v[on_slot], v[other[0]], v[on_slot]);
        for (int k = 1; k < count; ++k) welds_.push_back({v[on_slot], first, vertex(v[on_slot], v[other[k]], v[on_slot])});
    }
    int order[kMaxGridDim], inversions = 0;
    std::copy(below, below + p, order);
    std::copy(above, above + q, order + p);
    for (int a = 0; a < d; ++a)
        for (int b = a + 1; b < d; ++b) inversions += order[a] > order[b];
    const int column_sign = inversions % 2 ? -1 : 1;

    for (const Staircase& path : paths_[p]) {
        std::array<int, kMaxGridDim - 1> bs, as;
        std::array<uint64_t, kMaxGridDim - 1> at;
        bool all_on = true;
        for (int m = 0; m < n; ++m) {
            bs[m] = below[path.cells[m][0]];
            as[m] = above[path.cells[m][1]];
            at[m] = on[bs[m]] ? v[bs[m]] : on[as[m]] ? v[as[m]] : UINT64_MAX;
            all_on &= at[m] != UINT64_MAX;
        }
        if (n >= 2 && column_sign * path.sign != want_sign_) {
            std::swap(bs[0], bs[1]);
            std::swap(as[0], as[1]);
            std::swap(at[0], at[1]);
        }
        // Pieces whose crossings weld together are dropped in finish, unless their vertex on
        // the plane stays apart there.
        if (all_on) on_pieces_.push_back(out_.simplices.size() / n);
        for (int m = 0; m < n; ++m) out_.simplices.push_back(vertex(v[bs[m]], v[as[m]], at[m]));
    }
}

uint64_t Slicer::vertex(uint64_t b, uint64_t a, uint64_t at) {
    const EdgeKey key{std::min(a, b), std::max(a, b)};
    bool inserted = false;
    const uint64_t id = crossings_.find_or_add(key, out_.num_vertices(), &inserted);
    if (!inserted) return id;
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
    at_.push_back(at);
    keys_.push_back(key);
    return id;
}

// The face of the sliced grid that holds the grid edges of mesh vertices lo and hi.
uint64_t Slicer::face_code(uint64_t lo_vertex, uint64_t hi_vertex) const {
    if (!grid_) return kNoGridEdge;
    const GridShape& g = *grid_;
    const int d = d_;
    const uint64_t limit = static_cast<uint64_t>(g.num_vertices()) * d;
    const uint64_t eu = mesh_.edge_of_vertex[lo_vertex], ew = mesh_.edge_of_vertex[hi_vertex];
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

// Welding the crossings at the vertices on the plane (each simplex joins those it holds: one
// slice vertex a sheet through the vertex) can pinch the slice where the surface has a saddle
// there; the vertices at such pinches stay apart, one slice vertex a crossed edge at the same
// position, which is the perturbed plane's topology.
Mesh Slicer::finish() {
    if (welds_.empty() && on_pieces_.empty()) return std::move(out_);  // nothing to weld or fold
    std::vector<uint64_t> loose;  // vertices on the plane whose crossings stay apart, sorted
    for (;;) {
        const std::vector<uint64_t> root = welded(loose);
        std::vector<bool> dropped = collapsed(root);
        folds(root, dropped);
        const std::vector<uint64_t> pinched = pinches(root, dropped);
        if (pinched.empty()) return renumbered(root, dropped, loose);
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
    for (const Weld& w : welds_) {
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
    for (uint64_t piece : on_pieces_) {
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
        std::sort(ids.begin(), ids.begin() + n);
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
        if (size[v] > 1) pinched.push_back(at_[v]);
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

// The kept pieces over the welded vertices, numbered by first use. A crossing at a vertex that
// stays apart names the face of its own mesh edge.
Mesh Slicer::renumbered(const std::vector<uint64_t>& root, const std::vector<bool>& dropped, const std::vector<uint64_t>& loose) const {
    const int n = d_ - 1;
    Mesh kept;
    kept.dim = n;
    std::vector<uint64_t> to(out_.num_vertices(), UINT64_MAX);
    for (uint64_t s = 0; s < out_.num_simplices(); ++s) {
        if (dropped[s]) continue;
        for (int m = 0; m < n; ++m) {
            const uint64_t from = root[out_.simplices[s * n + m]];
            if (to[from] == UINT64_MAX) {
                to[from] = kept.num_vertices();
                kept.positions.insert(kept.positions.end(), out_.positions.begin() + from * n, out_.positions.begin() + (from + 1) * n);
                const bool apart = at_[from] != UINT64_MAX && std::binary_search(loose.begin(), loose.end(), at_[from]);
                kept.edge_of_vertex.push_back(apart ? face_code(keys_[from].lo, keys_[from].hi) : out_.edge_of_vertex[from]);
            }
            kept.simplices.push_back(to[from]);
        }
    }
    return kept;
}

}  // namespace isohull::slice_detail
