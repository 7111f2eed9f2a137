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

SolidMesh slice_solid_mesh(const SolidMesh& mesh, const Hyperplane& h, const SolidSliceOptions& options) {
    const int d = mesh.dim;
    if (d < 2 || d > kMaxGridDim) throw std::invalid_argument("slice_solid_mesh: a mesh of dimension " + std::to_string(d) + " (2 to " + std::to_string(kMaxGridDim) + ")");
    if (h.dim != d) throw std::invalid_argument("slice_solid_mesh: a plane in R^" + std::to_string(h.dim) + " for a mesh in R^" + std::to_string(d));
    check_hyperplane(h);
    const int axis = h.aligned_axis();
    const bool name_faces = options.lifted_grid.has_value() && axis >= 0;
    if (options.lifted_grid && options.lifted_grid->dim != d + 1)
        throw std::invalid_argument("slice_solid_mesh: a lifted grid of " + std::to_string(options.lifted_grid->dim) + " dimensions for a mesh of " + std::to_string(d));
    const size_t c = static_cast<size_t>(d + 1), nv = mesh.num_vertices(), ns = mesh.num_simplices();

    // Heights along the normal, and the top-extent rule.
    std::vector<double> height(nv);
    for (size_t v = 0; v < nv; ++v) {
        double s = 0;
        for (int k = 0; k < d; ++k) s += h.normal[k] * double(mesh.positions[v * d + k]);
        height[v] = s;
    }
    // At a grid layer K of the lifted grid along the plane's axis (within snap_to_grid's
    // rounding), a vertex's side is its lifted edge's, not its rounded position's.
    int64_t layer = -1;
    if (name_faces && axis < d) {
        const GridShape& g = *options.lifted_grid;
        const double snapped = snap_to_grid(g, axis, h.offset / h.normal[axis]);
        const int64_t k = grid_interval(g, axis, snapped);
        for (int64_t j = k; j <= std::min(k + 1, g.size[axis] - 1) && layer < 0; ++j)
            if (snapped == grid_coordinate(g, axis, j)) layer = j;
    }
    std::vector<int8_t> side(nv);  // -1 below, 0 on the plane, 1 above
    if (layer >= 0) {
        const GridShape& g = *options.lifted_grid;
        const auto n = static_cast<uint64_t>(g.dim);
        uint64_t stride = 1;
        for (int b = 0; b < axis; ++b) stride *= static_cast<uint64_t>(g.size[b]);
        const int flip = h.normal[axis] > 0 ? 1 : -1;  // the grid's side times the normal's
        const bool up = grid_coordinate(g, axis, g.size[axis] - 1) >= grid_coordinate(g, axis, 0);
        for (size_t v = 0; v < nv; ++v) {
            const uint64_t e = mesh.edge_of_vertex[v];
            const auto at = static_cast<int64_t>(e / n / stride % static_cast<uint64_t>(g.size[axis]));
            const int index_side = static_cast<int>(e % n) == axis ? (at >= layer ? 1 : -1) : (at > layer) - (at < layer);
            side[v] = static_cast<int8_t>(index_side * flip * (up ? 1 : -1));
        }
    } else {
        for (size_t v = 0; v < nv; ++v) side[v] = static_cast<int8_t>((height[v] > h.offset) - (height[v] < h.offset));
    }
    bool any_above = false;
    for (size_t i = 0; i < ns * c && !any_above; ++i) any_above = side[mesh.simplices[i]] > 0;
    const bool on_plane_above = !any_above;
    auto above = [&](uint64_t v) { return side[v] > 0 || (on_plane_above && side[v] == 0); };

    // The frame and the sign of det[frame; unit normal].
    const auto frame = slice_frame(h);
    int frame_sign = 1;
    if (axis >= 0) {
        frame_sign = ((d - 1 - axis) % 2 ? -1 : 1) * (h.normal[axis] > 0 ? 1 : -1);  // the frame is e_i but e_axis either way
    } else {
        std::array<std::array<double, kMaxGridDim>, kMaxGridDim> q{};
        double norm = 0;
        for (int k = 0; k < d; ++k) norm += h.normal[k] * h.normal[k];
        for (int i = 0; i + 1 < d; ++i) q[i] = frame[i];
        for (int k = 0; k < d; ++k) q[d - 1][k] = h.normal[k] / std::sqrt(norm);
        double det = 1;
        for (int i = 0; i < d; ++i) {
            int pivot = i;
            for (int r = i + 1; r < d; ++r)
                if (std::abs(q[r][i]) > std::abs(q[pivot][i])) pivot = r;
            if (pivot != i) std::swap(q[pivot], q[i]), det = -det;
            det *= q[i][i];
            for (int r = i + 1; r < d; ++r) {
                const double f = q[r][i] / q[i][i];
                for (int j = i; j < d; ++j) q[r][j] -= f * q[i][j];
            }
        }
        frame_sign = det > 0 ? 1 : -1;
    }

    SolidMesh out;
    out.dim = d - 1;
    std::unordered_map<std::pair<uint64_t, uint64_t>, uint64_t, PairHash> welded;
    const auto lifted = options.lifted_grid;
    // The slice vertex where edge (b, a) crosses (b below, a above); a vertex on the plane is
    // its own crossing.
    using Key = std::pair<uint64_t, uint64_t>;
    auto crossing_key = [&](uint64_t b, uint64_t a) -> Key {
        if (side[b] == 0 && !on_plane_above) return {b, b};
        if (side[a] == 0 && on_plane_above) return {a, a};
        return {std::min(a, b), std::max(a, b)};
    };
    auto crossing = [&](const Key& key) -> uint64_t {
        const auto [lo, hi] = key;
        const auto [it, fresh] = welded.try_emplace(key, out.num_vertices());
        if (!fresh) return it->second;
        std::array<double, kMaxGridDim> x{};
        if (key.first == key.second) {
            for (int k = 0; k < d; ++k) x[k] = mesh.positions[key.first * d + k];
        } else {
            const double t = (h.offset - height[lo]) / (height[hi] - height[lo]);
            for (int k = 0; k < d; ++k) {
                const double p = mesh.positions[lo * d + k], q = mesh.positions[hi * d + k];
                x[k] = p + t * (q - p);
            }
        }
        for (int i = 0; i + 1 < d; ++i) {
            double y = 0;
            if (axis >= 0) y = x[i < axis ? i : i + 1];
            else
                for (int k = 0; k < d; ++k) y += frame[i][k] * x[k];
            out.positions.push_back(static_cast<float>(y));
        }
        if (name_faces) {
            const uint64_t e[2] = {mesh.edge_of_vertex[key.first], mesh.edge_of_vertex[key.second]};
            out.edge_of_vertex.push_back(sliced_face(*lifted, axis, std::span<const uint64_t>(e, key.first == key.second ? 1 : 2)));
        } else {
            out.edge_of_vertex.push_back(kNoGridEdge);
        }
        return it->second;
    };

    std::set<std::vector<uint64_t>> layer_faces;  // at a grid layer: the faces taken
    std::array<std::pair<uint64_t, int>, kMax> below{}, over{};  // (id, slot), each sorted by id
    for (size_t s = 0; s < ns; ++s) {
        const uint64_t* v = mesh.simplices.data() + s * c;
        if (layer >= 0) {
            // At a grid layer: the simplex's face in the layer, from the simplex on either side
            // (the first in mesh order), its apex off the layer.
            int on = 0, apex = -1, strictly_below = 0, strictly_above = 0;
            for (size_t j = 0; j < c; ++j) {
                on += side[v[j]] == 0;
                if (side[v[j]] != 0) apex = static_cast<int>(j);
                strictly_below += side[v[j]] < 0;
                strictly_above += side[v[j]] > 0;
            }
            if (!(strictly_below && strictly_above)) {
                if (on != d) continue;
                std::array<uint64_t, kMax> face{};
                std::array<std::array<int64_t, kMax>, kMax> bary{};
                for (size_t j = 0, k = 0; j < c; ++j)
                    if (static_cast<int>(j) != apex) bary[k][j] = 2, face[k++] = v[j];
                bary[d][apex] = 2;
                std::vector<uint64_t> key(face.begin(), face.begin() + d);
                std::sort(key.begin(), key.end());
                if (!layer_faces.insert(std::move(key)).second) continue;
                std::array<uint64_t, kMax> piece{};
                for (int k = 0; k < d; ++k) piece[k] = crossing({face[k], face[k]});
                if (determinant_sign(bary, d + 1) * frame_sign * side[v[apex]] < 0) std::swap(piece[0], piece[1]);
                out.simplices.insert(out.simplices.end(), piece.begin(), piece.begin() + d);
                out.band.push_back(s < mesh.band.size() ? mesh.band[s] : 0);
                continue;
            }
        }
        int p = 0, q = 0;
        for (size_t j = 0; j < c; ++j) (above(v[j]) ? over[q++] : below[p++]) = {v[j], static_cast<int>(j)};
        if (p == 0 || q == 0) continue;
        auto sort_ids = [](std::array<std::pair<uint64_t, int>, kMax>& v, int n) {  // insertion sort of <= 7
            for (int a = 1; a < n; ++a)
                for (int b = a; b > 0 && v[b - 1].first > v[b].first; --b) std::swap(v[b - 1], v[b]);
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
            if (determinant_sign(bary, d + 1) * frame_sign < 0) std::swap(piece[0], piece[1]);
            out.simplices.insert(out.simplices.end(), piece.begin(), piece.begin() + d);
            out.band.push_back(s < mesh.band.size() ? mesh.band[s] : 0);
        }
    }
    return out;
}

}  // namespace isohull
