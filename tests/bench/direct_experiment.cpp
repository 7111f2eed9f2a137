// The direct construction (the paper's §2.1, CpuOptions::direct) against table lookup (§2.2)
// over many random grids: values uniform in [0, 1), several isovalues. For each mesh both
// constructions are validated (validate_mesh) and compared: Euler characteristic, components,
// the boundary's Euler characteristic and components (its ridge count, no invariant from 5D on,
// is only counted), positions; the direct pass counts the cells whose triangulation differs, by
// their number of positive corners. With `check`, each direct mesh also goes
// through the exact self-intersection check. Prints one JSON object of totals; a mesh where
// anything differs is printed on its own line first and makes the exit status 1.
//
//   isohull-direct-experiment DIM N GRIDS [ISO,ISO,..] [check]
// N vertices per axis, GRIDS grids (seeds 1 .. GRIDS) at each isovalue (default 0.25,0.5,0.75).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <span>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/validate/intersections.hpp>
#include <isohull/validate/mesh_checks.hpp>

#include "support/ridges.hpp"

namespace {

using namespace isohull;

// Components of the complex of `simplices` (k vertices each) over the vertices they use.
int64_t components(std::span<const uint64_t> simplices, int k, size_t vertices) {
    std::vector<uint64_t> parent(vertices);
    std::iota(parent.begin(), parent.end(), 0);
    std::vector<bool> used(vertices, false);
    auto find = [&](uint64_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (size_t s = 0; s + k <= simplices.size(); s += k)
        for (int j = 0; j < k; ++j) {
            used[simplices[s + j]] = true;
            parent[find(simplices[s + j])] = find(simplices[s]);
        }
    int64_t n = 0;
    for (size_t v = 0; v < parent.size(); ++v) n += used[v] && find(v) == v;
    return n;
}

// The boundary (ridges in one simplex), its Euler characteristic and its components.
struct Boundary {
    int64_t ridges = 0, euler = 0, components = 0;
    friend bool operator==(const Boundary&, const Boundary&) = default;
};

Boundary boundary_of(const Mesh& m) {
    const int d = m.dim;
    Boundary b;
    std::set<std::vector<uint64_t>> faces;
    std::vector<uint64_t> flat;
    for (const auto& r : test::boundary_ridges(m)) {
        ++b.ridges;
        flat.insert(flat.end(), r.begin(), r.end());
        for (uint32_t mask = 1; mask < (1u << r.size()); ++mask) {
            std::vector<uint64_t> f;
            for (size_t j = 0; j < r.size(); ++j)
                if ((mask >> j) & 1) f.push_back(r[j]);
            faces.insert(f);
        }
    }
    for (const auto& f : faces) b.euler += (f.size() % 2) ? 1 : -1;
    b.components = d >= 2 ? components(flat, d - 1, m.num_vertices()) : 0;
    return b;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s DIM N GRIDS [ISO,ISO,..] [check]\n", argv[0]);
        return 2;
    }
    const int dim = std::atoi(argv[1]);
    const int64_t n = std::atoll(argv[2]);
    const int grids = std::atoi(argv[3]);
    std::vector<double> isos{0.25, 0.5, 0.75};
    if (argc > 4) {
        isos.clear();
        std::stringstream ss(argv[4]);
        for (std::string item; std::getline(ss, item, ',');) isos.push_back(std::stod(item));
    }
    const bool check = argc > 5 && std::string(argv[5]) == "check";
    GridShape shape;
    shape.dim = dim;
    for (int a = 0; a < dim; ++a) shape.size[a] = n;
    DirectStats total;
    int64_t ridges_differ = 0, meshes = 0, simplices_table = 0, simplices_direct = 0, mismatches = 0, pairs = 0, degenerate = 0, candidate_pairs = 0;
    const auto start = std::chrono::steady_clock::now();
    double direct_seconds = 0;
    for (int g = 1; g <= grids; ++g) {
        std::mt19937_64 rng(static_cast<uint64_t>(g));
        std::vector<float> values(static_cast<size_t>(shape.num_vertices()));
        for (float& v : values) v = std::uniform_real_distribution<float>(0, 1)(rng);
        const ScalarField field = ScalarField::dense(shape, ScalarType::f32, values.data());
        for (double iso : isos) {
            const Mesh table = extract_cpu(field, {.isovalue = iso}, {.threads = 2});
            DirectStats s;
            const auto t0 = std::chrono::steady_clock::now();
            const Mesh direct = extract_cpu(field, {.isovalue = iso}, {.threads = 2, .direct = true, .direct_stats = &s});
            direct_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const MeshReport rt = validate_mesh(table, shape), rd = validate_mesh(direct, shape);
            const Boundary bt = boundary_of(table), bd = boundary_of(direct);
            // The boundary's ridge count is no invariant from 5D on (its 4D patches on the grid's
            // facets may have other numbers of simplices); its Euler characteristic is.
            if (bt.ridges != bd.ridges) ++ridges_differ;
            const bool same = rt.ok() && rd.ok() && rt.euler_characteristic == rd.euler_characteristic && bt.euler == bd.euler &&
                              bt.components == bd.components &&
                              components(table.simplices, dim, table.num_vertices()) == components(direct.simplices, dim, direct.num_vertices()) &&
                              table.positions == direct.positions && table.edge_of_vertex == direct.edge_of_vertex && s.table_cells == 0;
            int64_t x_pairs = 0, x_degenerate = 0;
            if (check) {
                const IntersectionReport x = find_self_intersections(direct, 1);
                x_pairs = x.intersecting_pairs;
                x_degenerate = x.degenerate_simplices;
                candidate_pairs += x.candidate_pairs;
            }
            if (!same || x_pairs || x_degenerate) {
                ++mismatches;
                std::printf("{\"mismatch\":true,\"seed\":%d,\"iso\":%.9g,\"table\":\"%s\",\"direct\":\"%s\",\"euler\":[%lld,%lld],\"boundary_euler\":[%lld,%lld],"
                            "\"intersecting_pairs\":%lld}\n", g, iso, rt.problem.c_str(), rd.problem.c_str(), static_cast<long long>(rt.euler_characteristic),
                            static_cast<long long>(rd.euler_characteristic), static_cast<long long>(bt.euler), static_cast<long long>(bd.euler),
                            static_cast<long long>(x_pairs));
            }
            pairs += x_pairs;
            degenerate += x_degenerate;
            ++meshes;
            simplices_table += static_cast<int64_t>(table.num_simplices());
            simplices_direct += static_cast<int64_t>(direct.num_simplices());
            total.cells += s.cells;
            total.differing_cells += s.differing_cells;
            total.count_differs += s.count_differs;
            total.table_cells += s.table_cells;
            for (size_t k = 0; k < total.cells_by_positive.size(); ++k) {
                total.cells_by_positive[k] += s.cells_by_positive[k];
                total.differing_by_positive[k] += s.differing_by_positive[k];
            }
        }
    }
    std::printf("{\"dim\":%d,\"n\":%lld,\"meshes\":%lld,\"active_cells\":%lld,\"differing_cells\":%lld,\"count_differs\":%lld,\"table_cells\":%lld,"
                "\"simplices_table\":%lld,\"simplices_direct\":%lld,\"boundary_ridges_differ\":%lld,\"mismatches\":%lld",
                dim, static_cast<long long>(n), static_cast<long long>(meshes), static_cast<long long>(total.cells),
                static_cast<long long>(total.differing_cells), static_cast<long long>(total.count_differs), static_cast<long long>(total.table_cells),
                static_cast<long long>(simplices_table), static_cast<long long>(simplices_direct), static_cast<long long>(ridges_differ),
                static_cast<long long>(mismatches));
    if (check)
        std::printf(",\"candidate_pairs\":%lld,\"intersecting_pairs\":%lld,\"degenerate_simplices\":%lld", static_cast<long long>(candidate_pairs),
                    static_cast<long long>(pairs), static_cast<long long>(degenerate));
    std::printf(",\"by_positive\":{");
    bool first = true;
    for (size_t k = 0; k < total.cells_by_positive.size(); ++k) {
        if (!total.cells_by_positive[k]) continue;
        std::printf("%s\"%zu\":[%lld,%lld]", first ? "" : ",", k, static_cast<long long>(total.cells_by_positive[k]),
                    static_cast<long long>(total.differing_by_positive[k]));
        first = false;
    }
    std::printf("},\"direct_seconds\":%.3f,\"seconds\":%.3f}\n", direct_seconds,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return mismatches ? 1 : 0;
}
