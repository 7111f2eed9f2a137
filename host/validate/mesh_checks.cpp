#include <isohull/validate/mesh_checks.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <stdexcept>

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

using Complex = std::vector<std::vector<uint64_t>>;

// Euler characteristic of the complex spanned by simplices of n vertices each (sorted
// tuples): every face of every dimension counted once.
int64_t euler_characteristic(const std::vector<Face>& simplices, int n) {
    int64_t chi = 0;
    std::vector<Face> faces;
    for (int k = 1; k <= n; ++k) {  // faces with k vertices
        faces.clear();
        for (const Face& s : simplices)
            for (uint32_t m = 0; m < (1u << n); ++m) {
                if (std::popcount(m) != k) continue;
                Face f{};
                int c = 0;
                for (int j = 0; j < n; ++j)
                    if ((m >> j) & 1) f[c++] = s[j];
                faces.push_back(f);
            }
        std::sort(faces.begin(), faces.end());
        const auto distinct = std::unique(faces.begin(), faces.end()) - faces.begin();
        chi += (k % 2 ? 1 : -1) * distinct;
    }
    return chi;
}

}  // namespace

LinkShape sphere_or_ball(const Complex& simplices) {
    if (simplices.empty()) return LinkShape::neither;
    const size_t n = simplices[0].size();  // k + 1
    if (n > static_cast<size_t>(kMaxGridDim)) throw std::invalid_argument("sphere_or_ball: simplices of more than 6 vertices");
    if (n == 1) return simplices.size() == 2 ? LinkShape::sphere : simplices.size() == 1 ? LinkShape::ball : LinkShape::neither;
    // (k-1)-faces with the simplices that have them: at most two each, those in one are the
    // boundary, and the simplices sharing one are joined (the complex must be connected).
    std::vector<size_t> parent(simplices.size());
    for (size_t i = 0; i < parent.size(); ++i) parent[i] = i;
    auto find = [&](size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::vector<std::pair<std::vector<uint64_t>, size_t>> owned;
    for (size_t s = 0; s < simplices.size(); ++s)
        for (size_t omit = 0; omit < n; ++omit) {
            std::vector<uint64_t> f;
            for (size_t j = 0; j < n; ++j)
                if (j != omit) f.push_back(simplices[s][j]);
            owned.emplace_back(std::move(f), s);
        }
    std::sort(owned.begin(), owned.end());
    Complex boundary;
    for (size_t i = 0; i < owned.size();) {
        size_t j = i + 1;
        while (j < owned.size() && owned[j].first == owned[i].first) ++j;
        if (j - i > 2) return LinkShape::neither;
        if (j - i == 1) boundary.push_back(owned[i].first);
        else parent[find(owned[i].second)] = find(owned[i + 1].second);
        i = j;
    }
    for (size_t s = 1; s < simplices.size(); ++s)
        if (find(s) != find(0)) return LinkShape::neither;
    // Vertex links, recursively: balls exactly at boundary vertices.
    std::vector<uint64_t> on_boundary;
    for (const auto& f : boundary) on_boundary.insert(on_boundary.end(), f.begin(), f.end());
    std::sort(on_boundary.begin(), on_boundary.end());
    std::vector<std::pair<uint64_t, size_t>> by_vertex;
    for (size_t s = 0; s < simplices.size(); ++s)
        for (uint64_t v : simplices[s]) by_vertex.emplace_back(v, s);
    std::sort(by_vertex.begin(), by_vertex.end());
    for (size_t i = 0; i < by_vertex.size();) {
        size_t j = i;
        Complex link;
        for (; j < by_vertex.size() && by_vertex[j].first == by_vertex[i].first; ++j) {
            std::vector<uint64_t> f;
            for (uint64_t w : simplices[by_vertex[j].second])
                if (w != by_vertex[i].first) f.push_back(w);
            link.push_back(std::move(f));
        }
        const bool boundary_vertex = std::binary_search(on_boundary.begin(), on_boundary.end(), by_vertex[i].first);
        if (sphere_or_ball(link) != (boundary_vertex ? LinkShape::ball : LinkShape::sphere)) return LinkShape::neither;
        i = j;
    }
    std::vector<Face> as_faces(simplices.size());
    for (size_t s = 0; s < simplices.size(); ++s) std::copy(simplices[s].begin(), simplices[s].end(), as_faces[s].begin());
    const int64_t chi = euler_characteristic(as_faces, static_cast<int>(n));
    const int k = static_cast<int>(n) - 1;
    if (boundary.empty()) return chi == 1 + (k % 2 ? -1 : 1) ? LinkShape::sphere : LinkShape::neither;
    return chi == 1 ? LinkShape::ball : LinkShape::neither;
}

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

    // Vertex links (Theorem 2's neighbourhoods): a (d-2)-sphere inside, a ball on the boundary.
    if (d >= 2 && d <= 4 && r.pseudo_manifold) {
        std::vector<std::pair<uint64_t, size_t>> by_vertex;
        for (size_t s = 0; s < ns; ++s)
            for (int j = 0; j < d; ++j) by_vertex.emplace_back(mesh.simplices[s * d + j], s);
        std::sort(by_vertex.begin(), by_vertex.end());
        Complex link;
        for (size_t i = 0; i < by_vertex.size();) {
            size_t j = i;
            link.clear();
            for (; j < by_vertex.size() && by_vertex[j].first == by_vertex[i].first; ++j) {
                std::vector<uint64_t> f;
                for (int t = 0; t < d; ++t) {
                    const uint64_t w = mesh.simplices[by_vertex[j].second * d + t];
                    if (w != by_vertex[i].first) f.push_back(w);
                }
                std::sort(f.begin(), f.end());
                link.push_back(std::move(f));
            }
            if (sphere_or_ball(link) == LinkShape::neither) {
                fail(r.vertex_links, "the link of vertex " + std::to_string(by_vertex[i].first) + " is neither a sphere nor a ball");
                break;
            }
            i = j;
        }
    }

    r.euler_characteristic = euler_characteristic(sorted, d);
    return r;
}

}  // namespace isohull
