// slice_solid_mesh: the staircase pieces of each cut d-simplex, welded by crossed edge, oriented
// combinatorially (the design note is solid_slice.hpp's).
#include <isohull/interval/solid_slice.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

#include "grid_index.hpp"

namespace isohull {

namespace {

constexpr int kMax = kMaxGridDim + 1;  // vertices of a d-simplex, d <= kMaxGridDim
using interval_detail::grid_index;
using interval_detail::Index;

// The sign of the determinant of an n x n integer matrix (Bareiss, exact: entries 0 to 2, n <= 7).
int determinant_sign(std::array<std::array<int64_t, kMax>, kMax> m, int n) {
    int sign = 1;
    int64_t previous = 1;
    for (int k = 0; k < n; ++k) {
        if (m[k][k] == 0) {
            int r = k + 1;
            while (r < n && m[r][k] == 0) ++r;
            if (r == n) return 0;
            std::swap(m[k], m[r]);
            sign = -sign;
        }
        for (int i = k + 1; i < n; ++i)
            for (int j = k + 1; j < n; ++j) m[i][j] = (m[i][j] * m[k][k] - m[i][k] * m[k][j]) / previous;
        previous = m[k][k];
    }
    return (m[n - 1][n - 1] > 0 ? 1 : -1) * sign;
}

struct PairHash {
    size_t operator()(const std::pair<uint64_t, uint64_t>& p) const { return std::hash<uint64_t>()(p.first * 0x9e3779b97f4a7c15ull ^ p.second); }
};

// The face of sliced_grid(lifted, a) named by the smallest lifted face holding the given lifted
// edges, by its lowest vertex and lowest free axis (a vertex: its first axis into the grid).
uint64_t sliced_face(const GridShape& lifted, int a, std::span<const uint64_t> edges) {
    const int n = lifted.dim;
    Index lo, hi;
    lo.fill(INT64_MAX);
    hi.fill(INT64_MIN);
    for (uint64_t e : edges) {
        const int axis = static_cast<int>(e % static_cast<uint64_t>(n));
        const Index at = grid_index(lifted, e / static_cast<uint64_t>(n));
        for (int b = 0; b < n; ++b) {
            lo[b] = std::min(lo[b], at[b]);
            hi[b] = std::max(hi[b], at[b] + (b == axis));
        }
    }
    int free_axis = -1;  // in the sliced grid's numbering
    for (int b = 0, k = 0; b < n; ++b) {
        if (b == a) continue;
        if (hi[b] > lo[b]) {
            free_axis = k;
            break;
        }
        ++k;
    }
    Index low{};  // lo without axis a
    GridShape sliced;
    sliced.dim = n - 1;
    for (int b = 0, k = 0; b < n; ++b)
        if (b != a) low[k] = lo[b], sliced.size[k++] = lifted.size[b];
    if (free_axis < 0)
        for (int k = 0; k < sliced.dim && free_axis < 0; ++k)
            if (sliced.size[k] > 1) {
                free_axis = k;
                if (low[k] + 1 >= sliced.size[k]) --low[k];
            }
    if (free_axis < 0) free_axis = 0;
    uint64_t linear = 0;
    for (int k = sliced.dim - 1; k >= 0; --k) linear = linear * static_cast<uint64_t>(sliced.size[k]) + static_cast<uint64_t>(low[k]);
    return linear * static_cast<uint64_t>(sliced.dim) + static_cast<uint64_t>(free_axis);
}

}  // namespace

namespace {

using Key = std::pair<uint64_t, uint64_t>;  // a crossed edge (lo, hi), or a vertex on the plane (v, v)

// One slice_solid_mesh: the vertices' sides, the frame's orientation, then simplex by simplex.
class SolidSlicer {
public:
    SolidSlicer(const SolidMesh& mesh, const Hyperplane& h, const SolidSliceOptions& options)
        : mesh_(mesh), h_(h), lifted_(options.lifted_grid), d_(mesh.dim), axis_(h.aligned_axis()),
          name_faces_(options.lifted_grid.has_value() && axis_ >= 0), frame_(slice_frame(h)) {
        out_.dim = d_ - 1;
        sides();
        frame_sign_ = frame_sign();
    }

    SolidMesh run() {
        const size_t c = static_cast<size_t>(d_ + 1);
        for (size_t s = 0; s < mesh_.num_simplices(); ++s) {
            const uint64_t* v = mesh_.simplices.data() + s * c;
            if (layer_ >= 0 && layer_face(s, v)) continue;
            staircase(s, v);
        }
        return std::move(out_);
    }

private:
    const SolidMesh& mesh_;
    const Hyperplane& h_;
    const std::optional<GridShape>& lifted_;
    const int d_, axis_;
    const bool name_faces_;
    const std::array<std::array<double, kMaxGridDim>, kMaxGridDim - 1> frame_;
    std::vector<double> height_;
    std::vector<int8_t> side_;  // -1 below, 0 on the plane, 1 above
    int64_t layer_ = -1;        // the lifted grid's layer the plane is on, or -1
    bool on_plane_above_ = false;
    int frame_sign_ = 1;
    SolidMesh out_;
    std::unordered_map<Key, uint64_t, PairHash> welded_;
    std::set<std::vector<uint64_t>> layer_faces_;  // at a grid layer: the faces taken

    bool above(uint64_t v) const { return side_[v] > 0 || (on_plane_above_ && side_[v] == 0); }

    // Heights along the normal, each vertex's side, and the top-extent rule.
    void sides() {
        const size_t nv = mesh_.num_vertices(), c = static_cast<size_t>(d_ + 1);
        height_.resize(nv);
        for (size_t v = 0; v < nv; ++v) {
            double s = 0;
            for (int k = 0; k < d_; ++k) s += h_.normal[k] * double(mesh_.positions[v * d_ + k]);
            height_[v] = s;
        }
        // At a grid layer K of the lifted grid along the plane's axis (within snap_to_grid's
        // rounding), a vertex's side is its lifted edge's, not its rounded position's.
        if (name_faces_ && axis_ < d_) {
            const GridShape& g = *lifted_;
            const double snapped = snap_to_grid(g, axis_, h_.offset / h_.normal[axis_]);
            const int64_t k = grid_interval(g, axis_, snapped);
            for (int64_t j = k; j <= std::min(k + 1, g.size[axis_] - 1) && layer_ < 0; ++j)
                if (snapped == grid_coordinate(g, axis_, j)) layer_ = j;
        }
        side_.resize(nv);
        if (layer_ >= 0) {
            const GridShape& g = *lifted_;
            const auto n = static_cast<uint64_t>(g.dim);
            uint64_t stride = 1;
            for (int b = 0; b < axis_; ++b) stride *= static_cast<uint64_t>(g.size[b]);
            const int flip = h_.normal[axis_] > 0 ? 1 : -1;  // the grid's side times the normal's
            const bool up = grid_coordinate(g, axis_, g.size[axis_] - 1) >= grid_coordinate(g, axis_, 0);
            for (size_t v = 0; v < nv; ++v) {
                const uint64_t e = mesh_.edge_of_vertex[v];
                const auto at = static_cast<int64_t>(e / n / stride % static_cast<uint64_t>(g.size[axis_]));
                const int index_side = static_cast<int>(e % n) == axis_ ? (at >= layer_ ? 1 : -1) : (at > layer_) - (at < layer_);
                side_[v] = static_cast<int8_t>(index_side * flip * (up ? 1 : -1));
            }
        } else {
            for (size_t v = 0; v < nv; ++v) side_[v] = static_cast<int8_t>((height_[v] > h_.offset) - (height_[v] < h_.offset));
        }
        bool any_above = false;
        for (size_t i = 0; i < mesh_.num_simplices() * c && !any_above; ++i) any_above = side_[mesh_.simplices[i]] > 0;
        on_plane_above_ = !any_above;
    }

    // The sign of det[frame; unit normal].
    int frame_sign() const {
        if (axis_ >= 0) return ((d_ - 1 - axis_) % 2 ? -1 : 1) * (h_.normal[axis_] > 0 ? 1 : -1);  // the frame is e_i but e_axis either way
        std::array<std::array<double, kMaxGridDim>, kMaxGridDim> q{};
        double norm = 0;
        for (int k = 0; k < d_; ++k) norm += h_.normal[k] * h_.normal[k];
        for (int i = 0; i + 1 < d_; ++i) q[i] = frame_[i];
        for (int k = 0; k < d_; ++k) q[d_ - 1][k] = h_.normal[k] / std::sqrt(norm);
        double det = 1;
        for (int i = 0; i < d_; ++i) {
            int pivot = i;
            for (int r = i + 1; r < d_; ++r)
                if (std::abs(q[r][i]) > std::abs(q[pivot][i])) pivot = r;
            if (pivot != i) std::swap(q[pivot], q[i]), det = -det;
            det *= q[i][i];
            for (int r = i + 1; r < d_; ++r) {
                const double f = q[r][i] / q[i][i];
                for (int j = i; j < d_; ++j) q[r][j] -= f * q[i][j];
            }
        }
        return det > 0 ? 1 : -1;
    }

    // The slice vertex where edge (b, a) crosses (b below, a above); a vertex on the plane is
    // its own crossing.
    Key crossing_key(uint64_t b, uint64_t a) const {
        if (side_[b] == 0 && !on_plane_above_) return {b, b};
        if (side_[a] == 0 && on_plane_above_) return {a, a};
        return {std::min(a, b), std::max(a, b)};
    }

    uint64_t crossing(const Key& key) {
        const int d = d_;
        const auto [lo, hi] = key;
        const auto [it, fresh] = welded_.try_emplace(key, out_.num_vertices());
        if (!fresh) return it->second;
        std::array<double, kMaxGridDim> x{};
        if (key.first == key.second) {
            for (int k = 0; k < d; ++k) x[k] = mesh_.positions[key.first * d + k];
        } else {
            const double t = (h_.offset - height_[lo]) / (height_[hi] - height_[lo]);
            for (int k = 0; k < d; ++k) {
                const double p = mesh_.positions[lo * d + k], q = mesh_.positions[hi * d + k];
                x[k] = p + t * (q - p);
            }
        }
        for (int i = 0; i + 1 < d; ++i) {
            double y = 0;
            if (axis_ >= 0) y = x[i < axis_ ? i : i + 1];
            else
                for (int k = 0; k < d; ++k) y += frame_[i][k] * x[k];
            out_.positions.push_back(static_cast<float>(y));
        }
        if (name_faces_) {
            const uint64_t e[2] = {mesh_.edge_of_vertex[key.first], mesh_.edge_of_vertex[key.second]};
            out_.edge_of_vertex.push_back(sliced_face(*lifted_, axis_, std::span<const uint64_t>(e, key.first == key.second ? 1 : 2)));
        } else {
            out_.edge_of_vertex.push_back(kNoGridEdge);
        }
        return it->second;
    }

    void emit(size_t s, const std::array<uint64_t, kMax>& piece) {
        out_.simplices.insert(out_.simplices.end(), piece.begin(), piece.begin() + d_);
        out_.band.push_back(s < mesh_.band.size() ? mesh_.band[s] : 0);
    }

    // At a grid layer: the simplex's face in the layer, from the simplex on either side (the
    // first in mesh order), its apex off the layer. False for a simplex across the layer, which
    // is cut as anywhere else.
    bool layer_face(size_t s, const uint64_t* v) {
        const size_t c = static_cast<size_t>(d_ + 1);
        int on = 0, apex = -1, strictly_below = 0, strictly_above = 0;
        for (size_t j = 0; j < c; ++j) {
            on += side_[v[j]] == 0;
            if (side_[v[j]] != 0) apex = static_cast<int>(j);
            strictly_below += side_[v[j]] < 0;
            strictly_above += side_[v[j]] > 0;
        }
        if (strictly_below && strictly_above) return false;
        if (on != d_) return true;
        std::array<uint64_t, kMax> face{};
        std::array<std::array<int64_t, kMax>, kMax> bary{};
        for (size_t j = 0, k = 0; j < c; ++j)
            if (static_cast<int>(j) != apex) bary[k][j] = 2, face[k++] = v[j];
        bary[d_][apex] = 2;
        std::vector<uint64_t> key(face.begin(), face.begin() + d_);
        std::sort(key.begin(), key.end());
        if (!layer_faces_.insert(std::move(key)).second) return true;
        std::array<uint64_t, kMax> piece{};
        for (int k = 0; k < d_; ++k) piece[k] = crossing({face[k], face[k]});
        if (determinant_sign(bary, d_ + 1) * frame_sign_ * side_[v[apex]] < 0) std::swap(piece[0], piece[1]);
        emit(s, piece);
        return true;
    }

    // A simplex across the plane: the staircase pieces over its crossed edges, below and above
    // vertices each by id.
    void staircase(size_t s, const uint64_t* v) {
        const int d = d_;
        std::array<std::pair<uint64_t, int>, kMax> below{}, over{};  // (id, slot), each sorted by id
        int p = 0, q = 0;
        for (int j = 0; j <= d; ++j) (above(v[j]) ? over[q++] : below[p++]) = {v[j], j};
        if (p == 0 || q == 0) return;
        auto sort_ids = [](std::array<std::pair<uint64_t, int>, kMax>& w, int n) {  // insertion sort of <= 7
            for (int a = 1; a < n; ++a)
                for (int b = a; b > 0 && w[b - 1].first > w[b].first; --b) std::swap(w[b - 1], w[b]);
        };
        sort_ids(below, p);
        sort_ids(over, q);
        const int steps = p + q - 2;
        for (uint32_t mask = 0; mask < (1u << steps); ++mask) {
            if (std::popcount(mask) != p - 1) continue;
            std::array<Key, kMax> keys{};
            std::array<uint64_t, kMax> piece{};
            std::array<std::array<int64_t, kMax>, kMax> bary{};
            int i = 0, j = 0;
            for (int k = 0; k < d; ++k) {
                keys[k] = crossing_key(below[i].first, over[j].first);
                bary[k][below[i].second] += 1;
                bary[k][over[j].second] += 1;
                if (k < steps) ((mask >> k) & 1) ? ++i : ++j;
            }
            bool repeats = false;
            for (int a = 0; a < d && !repeats; ++a)
                for (int b = a + 1; b < d; ++b) repeats |= keys[a] == keys[b];
            if (repeats) continue;
            for (int k = 0; k < d; ++k) piece[k] = crossing(keys[k]);
            bary[d][over[0].second] = 2;  // the apex: an above vertex
            if (determinant_sign(bary, d + 1) * frame_sign_ < 0) std::swap(piece[0], piece[1]);
            emit(s, piece);
        }
    }
};

}  // namespace

SolidMesh slice_solid_mesh(const SolidMesh& mesh, const Hyperplane& h, const SolidSliceOptions& options) {
    const int d = mesh.dim;
    if (d < 2 || d > kMaxGridDim) throw std::invalid_argument("slice_solid_mesh: a mesh of dimension " + std::to_string(d) + " (2 to " + std::to_string(kMaxGridDim) + ")");
    if (h.dim != d) throw std::invalid_argument("slice_solid_mesh: a plane in R^" + std::to_string(h.dim) + " for a mesh in R^" + std::to_string(d));
    check_hyperplane(h);
    if (options.lifted_grid && options.lifted_grid->dim != d + 1)
        throw std::invalid_argument("slice_solid_mesh: a lifted grid of " + std::to_string(options.lifted_grid->dim) + " dimensions for a mesh of " + std::to_string(d));
    return SolidSlicer(mesh, h, options).run();
}

}  // namespace isohull
