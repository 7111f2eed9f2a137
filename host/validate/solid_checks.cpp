// validate_solid_mesh: a full-dimensional mesh checked as the lifted isosurface it projects
// from (validate_mesh), and by the signs of its simplices' volumes.
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <isohull/validate/mesh_checks.hpp>

namespace isohull {

namespace {

// The same simplices as a (d+1)-dimensional isosurface of the lifted grid; validate_mesh reads
// only the simplices and edges (positions give the vertex count).
Mesh lifted_mesh(const SolidMesh& m) {
    Mesh lifted;
    lifted.dim = m.dim + 1;
    lifted.positions.assign(m.num_vertices() * static_cast<size_t>(lifted.dim), 0.0f);
    lifted.simplices.assign(m.simplices.begin(), m.simplices.end());
    lifted.edge_of_vertex.assign(m.edge_of_vertex.begin(), m.edge_of_vertex.end());
    return lifted;
}

using Ridge = std::array<uint64_t, kMaxGridDim - 1>;

// The ridges in one simplex, counted by where they lie: all vertices on spatial edges of the
// first layer, of the last, or elsewhere.
void count_boundary(const SolidMesh& m, const GridShape& lifted, SolidMeshReport& r) {
    const int d = m.dim;
    const size_t ns = m.num_simplices(), c = static_cast<size_t>(d + 1);
    std::vector<Ridge> ridges;
    ridges.reserve(ns * c);
    for (size_t s = 0; s < ns; ++s)
        for (size_t j = 0; j < c; ++j) {
            Ridge ridge{};
            ridge.fill(UINT64_MAX);
            for (size_t i = 0, n = 0; i < c; ++i)
                if (i != j) ridge[n++] = m.simplices[s * c + i];
            for (int a = 1; a < d; ++a)  // insertion sort of d <= 5 ids
                for (int b = a; b > 0 && ridge[b - 1] > ridge[b]; --b) std::swap(ridge[b - 1], ridge[b]);
            ridges.push_back(ridge);
        }
    std::sort(ridges.begin(), ridges.end());
    const auto frame = static_cast<uint64_t>(lifted.num_vertices() / lifted.size[d]);
    const auto last = static_cast<uint64_t>(lifted.size[d] - 1);
    auto layer_of = [&](uint64_t v) -> int64_t {  // the layer of a vertex on a spatial edge, else -1
        const uint64_t e = m.edge_of_vertex[v];
        if (e % c == static_cast<uint64_t>(d)) return -1;
        return static_cast<int64_t>(e / c / frame);
    };
    for (size_t i = 0; i < ridges.size();) {
        size_t j = i;
        while (j < ridges.size() && ridges[j] == ridges[i]) ++j;
        if (j - i == 1) {
            bool first = true, final_layer = true;
            for (int k = 0; k < d; ++k) {
                const int64_t layer = layer_of(ridges[i][k]);
                first &= layer == 0;
                final_layer &= layer == static_cast<int64_t>(last);
            }
            ++(first ? r.first_layer_ridges : final_layer ? r.last_layer_ridges : r.other_boundary_ridges);
        }
        i = j;
    }
}

}  // namespace

double simplex_volume(const SolidMesh& m, size_t s) {
    const int d = m.dim;
    const size_t c = static_cast<size_t>(d + 1);
    std::array<const float*, kMaxGridDim + 1> corners{};
    for (size_t i = 0; i < c; ++i) corners[i] = m.positions.data() + m.simplices[s * c + i] * d;
    return simplex_volume(d, corners.data());
}

namespace {

// det[c_1 - c_0, ..., c_D - c_0] / D! by Gaussian elimination with partial pivoting; a zero
// column (two vertices at one point) stays zero, so such a simplex gets exactly 0. D is a
// template argument so that the matrix lives in registers and the loops unroll: an interval
// volume's summary line sums one a simplex, and with a run-time d (a 6 x 6 array cleared, and
// loops over d) that took longer than the extraction (tests/bench/README.md).
template <int D>
double simplex_volume_of(const float* const* corners) {
    double a[D][D];
    const float* p0 = corners[0];
    for (int i = 0; i < D; ++i) {
        const float* p = corners[i + 1];
        for (int k = 0; k < D; ++k) a[k][i] = double(p[k]) - double(p0[k]);
    }
    double det = 1, factorial = 1;
    for (int i = 0; i < D; ++i) {
        factorial *= i + 1;
        int pivot = i;
        for (int k = i + 1; k < D; ++k)
            if (std::abs(a[k][i]) > std::abs(a[pivot][i])) pivot = k;
        if (a[pivot][i] == 0) return 0;
        if (pivot != i) {
            for (int j = 0; j < D; ++j) std::swap(a[pivot][j], a[i][j]);
            det = -det;
        }
        det *= a[i][i];
        for (int k = i + 1; k < D; ++k) {
            const double f = a[k][i] / a[i][i];
            for (int j = i; j < D; ++j) a[k][j] -= f * a[i][j];
        }
    }
    return det / factorial;
}

}  // namespace

double simplex_volume(int d, const float* const* corners) {
    switch (d) {
        case 1: return simplex_volume_of<1>(corners);
        case 2: return simplex_volume_of<2>(corners);
        case 3: return simplex_volume_of<3>(corners);
        case 4: return simplex_volume_of<4>(corners);
        case 5: return simplex_volume_of<5>(corners);
        case 6: return simplex_volume_of<6>(corners);
        default: throw std::invalid_argument("simplex_volume: dimension " + std::to_string(d) + " is not 1 to " + std::to_string(kMaxGridDim));
    }
}

// How far simplex s's determinant may be from its exact value with float positions: each
// coordinate along axis k off by up to delta_k, 8 units in the last place of the largest
// magnitude along that axis among the simplex's vertices (interpolation rounds a few times).
// Scaling row k by 1 / delta_k makes every error at most 1 unit, which moves det[e_1, ..., e_d]
// by at most 2 sqrt(d) sum_i prod_(j != i) |e'_j| (Hadamard, e'_j the scaled edges), times
// prod_k delta_k back. Per axis, so that axes of other magnitudes (hours of time beside
// degrees, metres) do not widen each other's bound. Below it a volume cannot be told from zero.
double volume_tolerance(const SolidMesh& m, size_t s) {
    const int d = m.dim;
    const size_t c = static_cast<size_t>(d + 1);
    std::array<double, kMaxGridDim> delta{};
    for (size_t i = 0; i < c; ++i) {
        const float* p = m.positions.data() + m.simplices[s * c + i] * d;
        for (int k = 0; k < d; ++k) delta[k] = std::max(delta[k], std::abs(double(p[k])));
    }
    double scale = 1;
    for (int k = 0; k < d; ++k) {
        if (delta[k] == 0) return 0;  // a row of zeros: the determinant is exactly 0
        delta[k] = 8 * std::ldexp(delta[k], -24);
        scale *= delta[k];
    }
    const float* p0 = m.positions.data() + m.simplices[s * c] * d;
    std::array<double, kMaxGridDim> norm{};
    for (size_t i = 1; i < c; ++i) {
        const float* p = m.positions.data() + m.simplices[s * c + i] * d;
        double n2 = 0;
        for (int k = 0; k < d; ++k) {
            const double e = (double(p[k]) - p0[k]) / delta[k];
            n2 += e * e;
        }
        norm[i - 1] = std::sqrt(n2);
    }
    double sum = 0, factorial = 1;
    for (int i = 0; i < d; ++i) {
        factorial *= i + 1;
        double product = 1;
        for (int j = 0; j < d; ++j)
            if (j != i) product *= norm[j];
        sum += product;
    }
    return 2 * std::sqrt(double(d)) * sum * scale / factorial;
}

SolidMeshReport validate_solid_mesh(const SolidMesh& m, const GridShape& lifted, std::span<const uint8_t> missing, int threads) {
    SolidMeshReport r;
    if (lifted.dim != m.dim + 1) {
        r.problem = "the lifted grid is " + std::to_string(lifted.dim) + "D, not one more than the mesh's " + std::to_string(m.dim) + "D";
        return r;
    }
    if (m.edge_of_vertex.size() != m.num_vertices()) {
        r.problem = "the mesh names no lifted edge for some vertices";
        return r;
    }
    std::vector<uint8_t> lifted_missing;  // f's missing vertices at every layer
    const auto frame = static_cast<size_t>(lifted.num_vertices() / lifted.size[m.dim]);
    if (!missing.empty()) {
        if (missing.size() != frame) throw std::invalid_argument("missing: " + std::to_string(missing.size()) + " flags for " + std::to_string(frame) + " grid vertices");
        for (int64_t k = 0; k < lifted.size[m.dim]; ++k) lifted_missing.insert(lifted_missing.end(), missing.begin(), missing.end());
    }
    r.lifted = validate_mesh(lifted_mesh(m), lifted, lifted_missing, threads);
    if (!r.lifted.simplicial_complex) {
        r.problem = r.lifted.problem;
        return r;
    }
    for (size_t s = 0; s < m.num_simplices(); ++s) {
        const double v = simplex_volume(m, s), tolerance = volume_tolerance(m, s);
        r.volume += v;
        r.negative_volume += v < -tolerance;
        r.zero_volume += std::abs(v) <= tolerance;
    }
    count_boundary(m, lifted, r);
    if (!r.lifted.ok()) r.problem = r.lifted.problem;
    else if (r.negative_volume) r.problem = std::to_string(r.negative_volume) + " simplices of negative volume";
    return r;
}

}  // namespace isohull
