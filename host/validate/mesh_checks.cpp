#include "mesh_checks.hpp"

#include <algorithm>
#include <array>
#include <bit>

namespace isohull {

namespace {

using Face = std::array<uint64_t, kMaxGridDim>;

struct Ridge {
    Face v{};
    int64_t simplex = 0;
    int slot = 0;
    int sign = 0;
};

int sort_with_parity(uint64_t* v, int n) {
    int parity = 1;
    for (int a = 1; a < n; ++a)
        for (int b = a; b > 0 && v[b - 1] > v[b]; --b) {
            std::swap(v[b - 1], v[b]);
            parity = -parity;
        }
    return parity;
}

// Every ridge with its simplex, slot and induced orientation, sorted by vertices.
std::vector<Ridge> ridges_of(const Mesh& mesh) {
    const int d = mesh.dim;
    std::vector<Ridge> ridges;
    ridges.reserve(mesh.num_simplices() * d);
    for (size_t s = 0; s < mesh.num_simplices(); ++s)
        for (int omit = 0; omit < d; ++omit) {
            Ridge r;
            int n = 0;
            for (int j = 0; j < d; ++j)
                if (j != omit) r.v[n++] = mesh.simplices[s * d + j];
            r.sign = sort_with_parity(r.v.data(), n) * ((omit % 2) ? -1 : 1);
            r.simplex = static_cast<int64_t>(s);
            r.slot = omit;
            ridges.push_back(r);
        }
    std::sort(ridges.begin(), ridges.end(), [](const Ridge& a, const Ridge& b) { return a.v < b.v; });
    return ridges;
}

}  // namespace

std::vector<int64_t> simplex_adjacency(const Mesh& mesh) {
    const int d = mesh.dim;
    std::vector<int64_t> adj(mesh.num_simplices() * d, -1);
    if (d < 2) return adj;
    const auto ridges = ridges_of(mesh);
    for (size_t i = 0; i + 1 < ridges.size(); ++i)
        if (ridges[i].v == ridges[i + 1].v) {
            adj[ridges[i].simplex * d + ridges[i].slot] = ridges[i + 1].simplex;
            adj[ridges[i + 1].simplex * d + ridges[i + 1].slot] = ridges[i].simplex;
        }
    return adj;
}

MeshReport validate_mesh(const Mesh& mesh, const GridShape& grid) {
    MeshReport r;
    const int d = mesh.dim;
    auto fail = [&](bool& flag, const std::string& why) {
        flag = false;
        if (r.problem.empty()) r.problem = why;
    };
    if (d != grid.dim) {
        r.problem = "mesh and grid dimensions differ";
        r.simplicial_complex = false;
        return r;
    }
    const size_t ns = mesh.num_simplices(), nv = mesh.num_vertices();
    // Simplices: in range, no repeated vertex, no duplicate.
    std::vector<Face> sorted(ns);
    for (size_t s = 0; s < ns; ++s) {
        Face f{};
        for (int j = 0; j < d; ++j) {
            f[j] = mesh.simplices[s * d + j];
            if (f[j] >= nv) fail(r.simplicial_complex, "simplex " + std::to_string(s) + " names a missing vertex");
        }
        sort_with_parity(f.data(), d);
        if (std::adjacent_find(f.begin(), f.begin() + d) != f.begin() + d)
            fail(r.simplicial_complex, "simplex " + std::to_string(s) + " repeats a vertex");
        sorted[s] = f;
    }
    if (!r.simplicial_complex) return r;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) fail(r.simplicial_complex, "a simplex appears twice");

    // Grid edge of each vertex: lower grid vertex (as coordinates) and axis.
    auto on_boundary_facet = [&](const Face& ridge, int n) {
        for (int b = 0; b < d; ++b)
            for (int64_t side : {int64_t(0), grid.size[b] - 1}) {
                bool all = true;
                for (int j = 0; j < n && all; ++j) {
                    const uint64_t e = mesh.edge_of_vertex[ridge[j]];
                    const int axis = static_cast<int>(e % d);
                    int64_t lin = static_cast<int64_t>(e / d);
                    int64_t coord = 0;
                    for (int x = 0; x <= b; ++x) {
                        coord = lin % grid.size[x];
                        lin /= grid.size[x];
                    }
                    all = axis != b && coord == side;
                }
                if (all) return true;
            }
        return false;
    };
    if (d >= 2) {
        const auto ridges = ridges_of(mesh);
        for (size_t i = 0; i < ridges.size();) {
            size_t j = i + 1;
            while (j < ridges.size() && ridges[j].v == ridges[i].v) ++j;
            if (j - i > 2) fail(r.pseudo_manifold, "a ridge is shared by " + std::to_string(j - i) + " simplices");
            else if (j - i == 1) {
                ++r.boundary_ridges;
                if (!on_boundary_facet(ridges[i].v, d - 1))
                    fail(r.boundary_on_grid_boundary, "a boundary ridge lies inside the grid (a crack) at simplex " + std::to_string(ridges[i].simplex));
            } else if (ridges[i].sign == ridges[i + 1].sign) {
                fail(r.oriented, "orientation flips across a ridge at simplex " + std::to_string(ridges[i].simplex));
            }
            i = j;
        }
    }

    // Euler characteristic: faces of every dimension, each counted once.
    int64_t chi = 0;
    std::vector<Face> faces;
    for (int k = 1; k <= d; ++k) {  // faces with k vertices
        faces.clear();
        for (const Face& s : sorted)
            for (uint32_t m = 0; m < (1u << d); ++m) {
                if (std::popcount(m) != k) continue;
                Face f{};
                int n = 0;
                for (int j = 0; j < d; ++j)
                    if ((m >> j) & 1) f[n++] = s[j];
                faces.push_back(f);
            }
        std::sort(faces.begin(), faces.end());
        const auto distinct = std::unique(faces.begin(), faces.end()) - faces.begin();
        chi += (k % 2 ? 1 : -1) * distinct;
    }
    r.euler_characteristic = chi;
    return r;
}

}  // namespace isohull
