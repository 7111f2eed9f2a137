// Hyperplanes, their output frame, and grid coordinates along an axis.
#include <isohull/slice/slice.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace isohull {

Hyperplane Hyperplane::axis(int dim, int a, double value) {
    if (a < 0 || a >= dim) throw std::invalid_argument("axis " + std::to_string(a) + " out of range for a " + std::to_string(dim) + "D mesh (0 to " + std::to_string(dim - 1) + ")");
    Hyperplane h;
    h.dim = dim;
    h.normal[a] = 1;
    h.offset = value;
    check_hyperplane(h);
    return h;
}

Hyperplane Hyperplane::through(int dim, std::span<const double> normal, double offset) {
    if (static_cast<int>(normal.size()) != dim)
        throw std::invalid_argument("the hyperplane's normal has " + std::to_string(normal.size()) + " components; the mesh is " + std::to_string(dim) + "D");
    Hyperplane h;
    h.dim = dim;
    for (int j = 0; j < dim && j < kMaxGridDim; ++j) h.normal[j] = normal[j];
    h.offset = offset;
    check_hyperplane(h);
    return h;
}

int Hyperplane::aligned_axis() const {
    int axis = -1;
    for (int j = 0; j < dim; ++j) {
        if (normal[j] == 0) continue;
        if (axis >= 0) return -1;
        axis = j;
    }
    return axis;
}

void check_hyperplane(const Hyperplane& h) {
    if (h.dim < 1 || h.dim > kMaxGridDim) throw std::invalid_argument("hyperplane dimension " + std::to_string(h.dim) + " out of range (1 to 6)");
    bool nonzero = false;
    for (int j = 0; j < h.dim; ++j) {
        if (!std::isfinite(h.normal[j])) throw std::invalid_argument("the hyperplane's normal is not finite");
        nonzero |= h.normal[j] != 0;
    }
    if (!nonzero) throw std::invalid_argument("the hyperplane's normal is zero");
    if (!std::isfinite(h.offset)) throw std::invalid_argument("the hyperplane's offset is not finite");
}

std::array<std::array<double, kMaxGridDim>, kMaxGridDim - 1> slice_frame(const Hyperplane& h) {
    check_hyperplane(h);
    const int d = h.dim;
    int k = 0;
    for (int j = 1; j < d; ++j)
        if (std::abs(h.normal[j]) > std::abs(h.normal[k])) k = j;
    // Gram-Schmidt of (m, e_j for j != k): m and those span R^d since m_k != 0. For an axis
    // plane every projection subtracts exact zeros, so the rows are unit vectors exactly.
    std::array<std::array<double, kMaxGridDim>, kMaxGridDim> basis{};
    double norm = 0;
    for (int j = 0; j < d; ++j) norm += h.normal[j] * h.normal[j];
    norm = std::sqrt(norm);
    for (int j = 0; j < d; ++j) basis[0][j] = h.normal[j] / norm;
    int rows = 1;
    for (int e = 0; e < d; ++e) {
        if (e == k) continue;
        std::array<double, kMaxGridDim> v{};
        v[e] = 1;
        for (int r = 0; r < rows; ++r) {
            double proj = 0;
            for (int j = 0; j < d; ++j) proj += v[j] * basis[r][j];
            for (int j = 0; j < d; ++j) v[j] -= proj * basis[r][j];
        }
        double len = 0;
        for (int j = 0; j < d; ++j) len += v[j] * v[j];
        len = std::sqrt(len);
        for (int j = 0; j < d; ++j) basis[rows][j] = v[j] / len;
        ++rows;
    }
    std::array<std::array<double, kMaxGridDim>, kMaxGridDim - 1> frame{};
    for (int r = 1; r < d; ++r) frame[r - 1] = basis[r];
    return frame;
}

GridShape sliced_grid(const GridShape& grid, int a) {
    if (a < 0 || a >= grid.dim) throw std::invalid_argument("axis " + std::to_string(a) + " out of range for a " + std::to_string(grid.dim) + "D grid");
    GridShape g;
    g.dim = grid.dim - 1;
    for (int j = 0, k = 0; j < grid.dim; ++j) {
        if (j == a) continue;
        g.size[k] = grid.size[j];
        g.spacing[k] = grid.spacing[j];
        g.origin[k] = grid.origin[j];
        g.coordinates[k] = grid.coordinates[j];
        ++k;
    }
    return g;
}

double grid_coordinate(const GridShape& grid, int a, int64_t k) {
    // The extractors' own expression (cpu/extract.cpp, shaders/place_vertices.comp), in float;
    // on a rectilinear axis the float of its coordinate (core/axis_coordinates.hpp).
    if (!grid.coordinates[a].empty()) return static_cast<float>(grid.coordinates[a][static_cast<size_t>(k)]);
    const float origin = static_cast<float>(grid.origin[a]), spacing = static_cast<float>(grid.spacing[a]);
    return origin + spacing * static_cast<float>(k);
}

int64_t grid_interval(const GridShape& grid, int a, double value) {
    const int64_t n = grid.size[a];
    if (n < 2) return 0;
    const auto& c = grid.coordinates[a];
    if (c.empty()) {
        const double u = std::floor((value - grid.origin[a]) / grid.spacing[a]);
        return std::isfinite(u) ? static_cast<int64_t>(std::clamp(u, 0.0, static_cast<double>(n - 2))) : 0;
    }
    // The last k with c[k] on the near side of value, for either direction of the axis.
    const bool up = c.back() > c.front();
    const auto it = up ? std::upper_bound(c.begin(), c.end(), value) : std::upper_bound(c.begin(), c.end(), value, std::greater<>());
    return std::clamp<int64_t>((it - c.begin()) - 1, 0, n - 2);
}

double grid_tolerance(const GridShape& grid, int a) {
    const double first = grid.coordinate(a, 0), last = grid.coordinate(a, grid.size[a] - 1);
    return std::ldexp(std::abs(first) + std::abs(last - first), -18);
}

double snap_to_grid(const GridShape& grid, int a, double value) {
    if (a < 0 || a >= grid.dim || grid.size[a] < 1 || (grid.coordinates[a].empty() && grid.spacing[a] == 0)) return value;
    const double tol = grid_tolerance(grid, a);
    const int64_t k0 = grid_interval(grid, a, value);
    for (int64_t k = k0; k <= std::min(k0 + 1, grid.size[a] - 1); ++k) {
        const double at = grid_coordinate(grid, a, k);
        if (std::abs(value - at) <= tol || std::abs(value - grid.coordinate(a, k)) <= tol) return at;
    }
    return value;
}

}  // namespace isohull
