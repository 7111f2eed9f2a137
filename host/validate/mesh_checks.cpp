#include <isohull/validate/mesh_checks.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <climits>
#include <cmath>
#include <map>
#include <mutex>
#include <span>
#include <stdexcept>

#include <isohull/support/piece_pool.hpp>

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

// Clears one of the report's flags, keeping the first problem found as the report's words.
void note(MeshReport& r, bool& flag, const std::string& why) {
    flag = false;
    if (r.problem.empty()) r.problem = why;
}

// Each simplex's vertices sorted, noting vertices out of range and repeated ones.
std::vector<Face> sorted_simplices(const Mesh& mesh, MeshReport& r) {
    const int d = mesh.dim;
    const size_t ns = mesh.num_simplices(), nv = mesh.num_vertices();
    std::vector<Face> sorted(ns);
    for (size_t s = 0; s < ns; ++s) {
        Face f{};
        for (int j = 0; j < d; ++j) {
            f[j] = mesh.simplices[s * d + j];
            if (f[j] >= nv) note(r, r.simplicial_complex, "simplex " + std::to_string(s) + " names a missing vertex");
        }
        sort_with_parity(f.data(), d);
        if (std::adjacent_find(f.begin(), f.begin() + d) != f.begin() + d)
            note(r, r.simplicial_complex, "simplex " + std::to_string(s) + " repeats a vertex");
        sorted[s] = f;
    }
    return sorted;
}

// Whether the first n vertices of a ridge all lie on one boundary facet of the grid: each
// vertex sits on a grid edge (lower grid vertex and axis), so the ridge lies in the facet
// coordinate b = side when every edge runs along another axis and starts at that side.
bool on_grid_facet(const Mesh& mesh, const GridShape& grid, const Face& ridge, int n) {
    const int d = mesh.dim;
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
}

using Index = std::array<int64_t, kMaxGridDim>;

// The smallest box of grid vertices holding the grid edges of n mesh vertices: a grid face
// when no side is longer than 1, and then the face whose relative interior the simplex of
// those vertices meets, so that the cells around the box are the cells around the simplex.
struct Box {
    Index lo{}, hi{};
    bool is_face(int d) const {
        for (int a = 0; a < d; ++a)
            if (hi[a] - lo[a] > 1) return false;
        return true;
    }
    bool is_cell(const Index& lower, int d) const {
        for (int a = 0; a < d; ++a)
            if (lo[a] != lower[a] || hi[a] != lower[a] + 1) return false;
        return true;
    }
};

Box box_of(const Mesh& mesh, const GridShape& grid, const uint64_t* vertices, int n) {
    const int d = mesh.dim;
    Box b;
    b.lo.fill(INT64_MAX);
    b.hi.fill(INT64_MIN);
    for (int j = 0; j < n; ++j) {
        const uint64_t e = mesh.edge_of_vertex[vertices[j]];
        int64_t lin = static_cast<int64_t>(e / d);
        for (int a = 0; a < d; ++a) {
            const int64_t c = lin % grid.size[a];
            lin /= grid.size[a];
            b.lo[a] = std::min(b.lo[a], c);
            b.hi[a] = std::max(b.hi[a], c + (a == static_cast<int>(e % d)));
        }
    }
    return b;
}

// The missing grid vertices and the cells they leave incomplete (those with a missing corner).
class MissingData {
public:
    MissingData(const GridShape& grid, std::span<const uint8_t> missing) : grid_(grid), missing_(missing) {
        if (!missing.empty() && static_cast<int64_t>(missing.size()) != grid.num_vertices())
            throw std::invalid_argument("validate_mesh: " + std::to_string(missing.size()) + " missing-vertex flags for " + std::to_string(grid.num_vertices()) + " grid vertices");
        int64_t st = 1;
        for (int a = 0; a < grid.dim; ++a, st *= grid.size[a - 1]) stride_[a] = st;
    }
    bool any() const { return !missing_.empty(); }
    bool is_cell(const Index& lower) const {
        for (int a = 0; a < grid_.dim; ++a)
            if (lower[a] < 0 || lower[a] > grid_.size[a] - 2) return false;
        return true;
    }
    bool complete(const Index& lower) const {
        int64_t base = 0;
        for (int a = 0; a < grid_.dim; ++a) base += lower[a] * stride_[a];
        for (uint32_t k = 0; k < (1u << grid_.dim); ++k) {
            int64_t at = base;
            for (int a = 0; a < grid_.dim; ++a) at += ((k >> a) & 1) * stride_[a];
            if (missing_[at]) return false;
        }
        return true;
    }
    // Whether the face is a face of a cell with a missing corner: on the complete region's
    // boundary wherever a complete cell has it too.
    bool on_incomplete_cell(const Box& face) const { return any_cell_around(face, false); }
    // Whether some cell that has the face is complete.
    bool on_complete_cell(const Box& face) const { return any_cell_around(face, true); }

private:
    bool any_cell_around(const Box& face, bool complete_one) const {
        if (!face.is_face(grid_.dim)) return false;
        std::array<int, kMaxGridDim> fixed{};
        int nf = 0;
        for (int a = 0; a < grid_.dim; ++a)
            if (face.lo[a] == face.hi[a]) fixed[nf++] = a;
        for (uint32_t m = 0; m < (1u << nf); ++m) {
            Index cell = face.lo;
            for (int j = 0; j < nf; ++j) cell[fixed[j]] -= (m >> j) & 1;
            if (is_cell(cell) && complete(cell) == complete_one) return true;
        }
        return false;
    }

    const GridShape& grid_;
    std::span<const uint8_t> missing_;
    Index stride_{};
};

// Every ridge in at most two simplices, those in one on the grid's boundary or the missing
// data's, and the two at an interior ridge inducing opposite orientations.
void check_ridges(const Mesh& mesh, const GridShape& grid, const MissingData& missing, MeshReport& r) {
    const int d = mesh.dim;
    const auto ridges = ridges_of(mesh);
    for (size_t i = 0; i < ridges.size();) {
        size_t j = i + 1;
        while (j < ridges.size() && ridges[j].v == ridges[i].v) ++j;
        if (j - i > 2) {
            note(r, r.pseudo_manifold, "a ridge is shared by " + std::to_string(j - i) + " simplices");
        } else if (j - i == 1) {
            ++r.boundary_ridges;
            const Face& v = ridges[i].v;
            if (!on_grid_facet(mesh, grid, v, d - 1) && !(missing.any() && missing.on_incomplete_cell(box_of(mesh, grid, v.data(), d - 1))))
                note(r, r.boundary_on_grid_boundary,
                     std::string("a boundary ridge lies inside the grid") + (missing.any() ? ", off the missing data," : "") + " (a crack) at simplex " + std::to_string(ridges[i].simplex));
        } else if (ridges[i].sign == ridges[i + 1].sign) {
            note(r, r.oriented, "orientation flips across a ridge at simplex " + std::to_string(ridges[i].simplex));
        }
        i = j;
    }
}

// With missing data, every simplex in one complete cell: a mesh that reaches into a cell with a
// missing corner was not extracted from this data (or the flags are not this data's). An
// extracted simplex's box is its cell; a slice's vertices name grid faces by one edge of each
// (slice.hpp), so their box can be a face of the cell, and a complete cell around it counts.
void check_cells(const Mesh& mesh, const GridShape& grid, const MissingData& missing, MeshReport& r) {
    const int d = mesh.dim;
    for (size_t s = 0; s < mesh.num_simplices(); ++s) {
        const Box b = box_of(mesh, grid, mesh.simplices.data() + s * d, d);
        if (missing.on_complete_cell(b)) continue;
        note(r, r.in_complete_cells, "simplex " + std::to_string(s) + " lies in no cell free of missing values");
        return;
    }
}

// The complete cells around a grid edge, each with its orthant: the side of the edge it lies
// on along each other axis, as the simplex {2b + side_b} of the cross-polytope's boundary, so
// that the orthants form a sphere or ball exactly when the complete region is a manifold
// around the edge.
struct EdgeStar {
    int axis = 0;
    uint32_t present = 0;  // bit `side` for each cell of the star
    std::vector<Index> cells;
    std::vector<uint32_t> sides;  // bit b: the cell lies below the edge along axis b
    Complex orthants;
};

EdgeStar edge_star(const Mesh& mesh, const GridShape& grid, const MissingData& missing, uint64_t vertex) {
    const int d = mesh.dim;
    const uint64_t e = mesh.edge_of_vertex[vertex];
    const int axis = static_cast<int>(e % d);
    Index lower{};
    int64_t lin = static_cast<int64_t>(e / d);
    for (int a = 0; a < d; ++a, lin /= grid.size[a - 1]) lower[a] = lin % grid.size[a];
    EdgeStar star;
    star.axis = axis;
    for (uint32_t side = 0; side < (1u << d); ++side) {
        if ((side >> axis) & 1) continue;
        Index cell = lower;
        std::vector<uint64_t> orthant;
        for (int a = 0; a < d; ++a) {
            if (a == axis) continue;
            cell[a] -= (side >> a) & 1;
            orthant.push_back(2 * a + ((side >> a) & 1));
        }
        if (!missing.is_cell(cell) || !missing.complete(cell)) continue;
        star.present |= 1u << side;
        star.cells.push_back(cell);
        star.sides.push_back(side);
        star.orthants.push_back(std::move(orthant));
    }
    return star;
}

// The part of a link whose simplices lie in the star's cells picked by `in`.
template <class In>
Complex link_part(const Complex& link, const std::vector<int>& cell_of, In in) {
    Complex part;
    for (size_t i = 0; i < link.size(); ++i)
        if (in(cell_of[i])) part.push_back(link[i]);
    return part;
}

// For each link simplex, the star's cell that its simplex lies in, or -1.
std::vector<int> cells_of_link(const Mesh& mesh, const GridShape& grid, const EdgeStar& star, std::span<const size_t> owners) {
    const int d = mesh.dim;
    std::vector<int> cell_of(owners.size(), -1);
    for (size_t i = 0; i < owners.size(); ++i) {
        const Box b = box_of(mesh, grid, mesh.simplices.data() + owners[i] * d, d);
        for (size_t c = 0; c < star.cells.size(); ++c)
            if (b.is_cell(star.cells[c], d)) cell_of[i] = static_cast<int>(c);
    }
    return cell_of;
}

// Each star cell's wedge (its lowest-numbered cell): cells joined through shared facets,
// which differ in one side.
std::vector<int> wedges_of(const EdgeStar& star) {
    const int n = static_cast<int>(star.cells.size());
    std::vector<int> wedge(n);
    for (int c = 0; c < n; ++c) wedge[c] = c;
    for (bool changed = true; changed;) {
        changed = false;
        for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b)
                if (std::popcount(star.sides[a] ^ star.sides[b]) == 1 && wedge[b] < wedge[a]) wedge[a] = wedge[b], changed = true;
    }
    return wedge;
}

// At a vertex where the complete region is pinched: every simplex in one complete cell around
// the vertex's edge, and the link a ball in each wedge that is a ball of orthants itself (a
// manifold piece of the complete region), else in each of the wedge's cells.
bool pinched_link_ok(const Mesh& mesh, const GridShape& grid, const EdgeStar& star, const Complex& link, std::span<const size_t> owners) {
    const std::vector<int> cell_of = cells_of_link(mesh, grid, star, owners);
    if (std::count(cell_of.begin(), cell_of.end(), -1)) return false;
    const std::vector<int> wedge = wedges_of(star);
    const int n = static_cast<int>(star.cells.size());
    for (int w = 0; w < n; ++w) {
        if (wedge[w] != w) continue;
        Complex orthants;
        for (int c = 0; c < n; ++c)
            if (wedge[c] == w) orthants.push_back(star.orthants[c]);
        const bool whole = sphere_or_ball(orthants) == LinkShape::ball;
        for (int c = 0; c < n; ++c) {
            if (wedge[c] != w || (whole && c != w)) continue;
            const auto in = [&](int k) { return whole ? wedge[k] == w : k == c; };
            if (sphere_or_ball(link_part(link, cell_of, in)) != LinkShape::ball) return false;
        }
    }
    return true;
}

// sphere_or_ball of simplices of n vertices each, held as Faces: a vertex's link is checked this
// way for every vertex of a mesh, and its faces as vectors of their own cost an allocation
// each (the 128^3 gyroid band's 292 K lifted vertices: 11 s on one thread).
LinkShape link_shape(const std::vector<Face>& simplices, int n) {
    if (simplices.empty()) return LinkShape::neither;
    if (n == 1) return simplices.size() == 2 ? LinkShape::sphere : simplices.size() == 1 ? LinkShape::ball : LinkShape::neither;
    // (k-1)-faces with the simplices that have them: at most two each, those in one are the
    // boundary, and the simplices sharing one are joined (the complex must be connected).
    std::vector<size_t> parent(simplices.size());
    for (size_t i = 0; i < parent.size(); ++i) parent[i] = i;
    auto find = [&](size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::vector<std::pair<Face, size_t>> owned;
    owned.reserve(simplices.size() * static_cast<size_t>(n));
    for (size_t s = 0; s < simplices.size(); ++s)
        for (int omit = 0; omit < n; ++omit) {
            Face f{};
            for (int j = 0, c = 0; j < n; ++j)
                if (j != omit) f[c++] = simplices[s][j];
            owned.emplace_back(f, s);
        }
    std::sort(owned.begin(), owned.end());
    std::vector<uint64_t> on_boundary;  // the boundary faces' vertices
    bool has_boundary = false;
    for (size_t i = 0; i < owned.size();) {
        size_t j = i + 1;
        while (j < owned.size() && owned[j].first == owned[i].first) ++j;
        if (j - i > 2) return LinkShape::neither;
        if (j - i == 1) {
            has_boundary = true;
            on_boundary.insert(on_boundary.end(), owned[i].first.begin(), owned[i].first.begin() + (n - 1));
        } else {
            parent[find(owned[i].second)] = find(owned[i + 1].second);
        }
        i = j;
    }
    for (size_t s = 1; s < simplices.size(); ++s)
        if (find(s) != find(0)) return LinkShape::neither;
    // Vertex links, recursively, each vertex's in increasing order: balls exactly at boundary
    // vertices.
    std::sort(on_boundary.begin(), on_boundary.end());
    std::vector<std::pair<uint64_t, size_t>> by_vertex;
    by_vertex.reserve(simplices.size() * static_cast<size_t>(n));
    for (size_t s = 0; s < simplices.size(); ++s)
        for (int j = 0; j < n; ++j) by_vertex.emplace_back(simplices[s][j], s);
    std::sort(by_vertex.begin(), by_vertex.end());
    std::vector<Face> link;
    for (size_t i = 0; i < by_vertex.size();) {
        const uint64_t v = by_vertex[i].first;
        link.clear();
        for (; i < by_vertex.size() && by_vertex[i].first == v; ++i) {
            Face f{};
            int c = 0;
            for (int j = 0; j < n; ++j)
                if (const uint64_t w = simplices[by_vertex[i].second][j]; w != v) f[c++] = w;
            sort_with_parity(f.data(), c);
            link.push_back(f);
        }
        const bool boundary_vertex = std::binary_search(on_boundary.begin(), on_boundary.end(), v);
        if (link_shape(link, n - 1) != (boundary_vertex ? LinkShape::ball : LinkShape::sphere)) return LinkShape::neither;
    }
    const int64_t chi = euler_characteristic(simplices, n);
    const int k = n - 1;
    if (!has_boundary) return chi == 1 + (k % 2 ? -1 : 1) ? LinkShape::sphere : LinkShape::neither;
    return chi == 1 ? LinkShape::ball : LinkShape::neither;
}

// The simplices at each vertex in increasing order, by a counting sort (sorted_simplices has
// checked that every id names a vertex): those at vertex v are at[first[v] .. first[v + 1]).
struct Stars {
    std::vector<size_t> first, at;
};

Stars stars_of(const Mesh& mesh) {
    const auto d = static_cast<size_t>(mesh.dim);
    const size_t ns = mesh.num_simplices(), nv = mesh.num_vertices();
    Stars stars;
    stars.first.assign(nv + 1, 0);
    for (size_t i = 0; i < ns * d; ++i) ++stars.first[mesh.simplices[i] + 1];
    for (size_t v = 0; v < nv; ++v) stars.first[v + 1] += stars.first[v];
    stars.at.resize(ns * d);
    std::vector<size_t> next(stars.first.begin(), stars.first.end() - 1);
    for (size_t s = 0; s < ns; ++s)
        for (size_t j = 0; j < d; ++j) stars.at[next[mesh.simplices[s * d + j]]++] = s;
    return stars;
}

// Vertex links (Theorem 2's neighbourhoods): a (d-2)-sphere inside, a ball on the boundary.
// Either shape passes here; where the boundary lies is check_ridges' part. Where the complete
// region is pinched, pinched_link_ok's pieces instead. The vertices are checked on `threads`
// threads, each piece in increasing order up to its first failure; the report names the lowest
// failing vertex, as one thread going through them in order would.
void check_vertex_links(const Mesh& mesh, const GridShape& grid, const MissingData& missing, const Stars& stars, int threads, MeshReport& r) {
    const int d = mesh.dim;
    const auto nv = static_cast<int64_t>(mesh.num_vertices());
    enum Failure { none, pinched_piece, neither };
    std::mutex found;
    std::pair<int64_t, Failure> first_failure{nv, none};
    std::atomic<int64_t> failing_below{nv};  // no need to look past a failure found
    PiecePool pool(PiecePool::threads_for(threads, nv, 4096));
    pool.run(nv, [&](int64_t b, int64_t e, bool) {
        // The stars' shapes by axis and cells present, as they repeat from vertex to vertex.
        std::map<std::pair<int, uint32_t>, bool> pinched;
        std::vector<Face> link;
        std::vector<size_t> owners;
        for (int64_t v = b; v < e && v < failing_below.load(std::memory_order_relaxed); ++v) {
            const auto vertex = static_cast<uint64_t>(v);
            if (stars.first[vertex] == stars.first[vertex + 1]) continue;
            link.clear();
            owners.clear();
            for (size_t i = stars.first[vertex]; i < stars.first[vertex + 1]; ++i) {
                const size_t s = stars.at[i];
                Face f{};
                int c = 0;
                for (int j = 0; j < d; ++j)
                    if (const uint64_t w = mesh.simplices[s * d + j]; w != vertex) f[c++] = w;
                sort_with_parity(f.data(), c);
                link.push_back(f);
                owners.push_back(s);
            }
            Failure failure = none;
            if (missing.any()) {
                const EdgeStar star = edge_star(mesh, grid, missing, vertex);
                auto [known, fresh] = pinched.try_emplace({star.axis, star.present}, false);
                if (fresh) known->second = sphere_or_ball(star.orthants) == LinkShape::neither;
                if (known->second) {
                    Complex pieces;
                    for (const Face& f : link) pieces.emplace_back(f.begin(), f.begin() + (d - 1));
                    if (pinched_link_ok(mesh, grid, star, pieces, owners)) continue;
                    failure = pinched_piece;
                }
            }
            if (failure == none && link_shape(link, d - 1) != LinkShape::neither) continue;
            if (failure == none) failure = neither;
            const std::lock_guard lock(found);
            if (v < first_failure.first) first_failure = {v, failure};
            failing_below.store(first_failure.first, std::memory_order_relaxed);
            return;
        }
    });
    const std::string v = std::to_string(first_failure.first);
    if (first_failure.second == pinched_piece)
        note(r, r.vertex_links, "the link of vertex " + v + " is not a ball in each complete cell around its edge, where the data is pinched");
    else if (first_failure.second == neither)
        note(r, r.vertex_links, "the link of vertex " + v + " is neither a sphere nor a ball");
}

// The Euler characteristic of the mesh, as euler_characteristic of its simplices: each face
// counted at its lowest vertex, among the faces of the simplices there that have it lowest, so
// that the distinct ones are a vertex's own few (a sort of all 2^d faces of all simplices took
// 2.6 s for 1.27 M lifted tetrahedra), on `threads` threads. Each simplex's vertices distinct
// (sorted_simplices).
int64_t euler_characteristic(const Mesh& mesh, const Stars& stars, int threads) {
    const int d = mesh.dim;
    const auto nv = static_cast<int64_t>(mesh.num_vertices());
    std::atomic<int64_t> chi{0};
    PiecePool pool(PiecePool::threads_for(threads, nv, 4096));
    pool.run(nv, [&](int64_t b, int64_t e, bool) {
        int64_t sum = 0;
        std::vector<std::pair<int, Face>> faces;  // (vertices, the face's vertices after the lowest)
        for (int64_t v = b; v < e; ++v) {
            const auto vertex = static_cast<uint64_t>(v);
            faces.clear();
            for (size_t i = stars.first[vertex]; i < stars.first[vertex + 1]; ++i) {
                Face above{};  // the simplex's vertices above this one, increasing
                int m = 0;
                for (int j = 0; j < d; ++j)
                    if (const uint64_t w = mesh.simplices[stars.at[i] * d + j]; w > vertex) above[m++] = w;
                sort_with_parity(above.data(), m);
                for (uint32_t subset = 0; subset < (1u << m); ++subset) {
                    Face f{};
                    int k = 0;
                    for (int j = 0; j < m; ++j)
                        if ((subset >> j) & 1) f[k++] = above[j];
                    faces.emplace_back(k + 1, f);
                }
            }
            std::sort(faces.begin(), faces.end());
            for (size_t i = 0; i < faces.size(); ++i)
                if (i == 0 || faces[i] != faces[i - 1]) sum += faces[i].first % 2 ? 1 : -1;
        }
        chi += sum;
    });
    return chi;
}

}  // namespace

LinkShape sphere_or_ball(const Complex& simplices) {
    if (simplices.empty()) return LinkShape::neither;
    const size_t n = simplices[0].size();  // k + 1
    if (n > static_cast<size_t>(kMaxGridDim)) throw std::invalid_argument("sphere_or_ball: simplices of more than 6 vertices");
    std::vector<Face> flat(simplices.size());
    for (size_t s = 0; s < simplices.size(); ++s) {
        if (simplices[s].size() != n) return LinkShape::neither;
        std::copy(simplices[s].begin(), simplices[s].end(), flat[s].begin());
    }
    return link_shape(flat, static_cast<int>(n));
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

MeshReport validate_mesh(const Mesh& mesh, const GridShape& grid, std::span<const uint8_t> missing_flags, int threads) {
    const MissingData missing(grid, missing_flags);
    MeshReport r;
    if (mesh.dim != grid.dim) {
        r.problem = "mesh and grid dimensions differ";
        r.simplicial_complex = false;
        return r;
    }
    // Points first: a NaN or infinite coordinate (an interpolation between infinities) makes
    // no geometric complex, whatever the combinatorics say.
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        if (!std::isfinite(mesh.positions[i])) {
            note(r, r.simplicial_complex, "vertex " + std::to_string(i / static_cast<size_t>(mesh.dim)) + " has a non-finite coordinate");
            return r;
        }
    std::vector<Face> sorted = sorted_simplices(mesh, r);
    if (!r.simplicial_complex) return r;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) note(r, r.simplicial_complex, "a simplex appears twice");
    if (missing.any()) check_cells(mesh, grid, missing, r);
    if (mesh.dim >= 2) check_ridges(mesh, grid, missing, r);
    const Stars stars = stars_of(mesh);
    if (mesh.dim >= 2 && mesh.dim <= 5 && r.pseudo_manifold) check_vertex_links(mesh, grid, missing, stars, threads, r);
    r.euler_characteristic = euler_characteristic(mesh, stars, threads);
    return r;
}

std::vector<uint8_t> missing_vertices(const ScalarField& field) {
    if (field.type != ScalarType::f32 && field.type != ScalarType::f64) return {};
    const GridShape& g = field.shape;
    std::vector<uint8_t> missing(static_cast<size_t>(g.num_vertices()));
    bool any = false;
    Index at{};
    for (size_t i = 0; i < missing.size(); ++i) {
        missing[i] = !std::isfinite(field.value(at));  // core/threshold.hpp's rule
        any |= missing[i] != 0;
        for (int a = 0; a < g.dim && ++at[a] == g.size[a]; ++a) at[a] = 0;
    }
    if (!any) missing.clear();
    return missing;
}

}  // namespace isohull
