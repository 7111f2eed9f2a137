// The experiment of the paper's §2.2 conjecture: do the table-driven isosurfaces, built on edge
// midpoints and then moved to the interpolated positions, intersect themselves in 4D and up?
// Many small grids of values uniform in [0, 1) at several isovalues, with the default and the
// pure-hull tables, each mesh checked exactly (find_self_intersections). Prints one JSON object
// per table and, for each mesh that fails, the grid's size, seed and isovalue and the first
// pair (the cells its simplices lie in), so that it can be reproduced and shrunk.
//
//   isohull-intersection-experiment DIM N GRIDS [SEED] [ISO,ISO,..]
// N vertices per axis; GRIDS grids per table (seeds SEED, SEED + 1, ...); `midpoints` checks
// the meshes with their vertices at the edge midpoints instead (the control).
//   isohull-intersection-experiment labelings DIM [RANDOM] [ISO,ISO,..]
// every labeling of one DIM-cube (up to 4D), binary values at each isovalue and RANDOM random
// grids per labeling (failures name the labeling as their seed).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/validate/intersections.hpp>

namespace {

using namespace isohull;

struct Totals {
    int64_t meshes = 0, cells = 0, active_cells = 0, simplices = 0, candidate_pairs = 0, linear_programs = 0;
    int64_t intersecting_pairs = 0, degenerate_simplices = 0, failing_meshes = 0;
    double extract_seconds = 0, check_seconds = 0;
};

double since(std::chrono::steady_clock::time_point t) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count(); }

// The grid cell (lower corner) of a simplex: its vertices' edges' lower corners, least per axis.
std::string cell_of(const Mesh& m, const GridShape& g, uint64_t s) {
    std::vector<int64_t> lo(g.dim, INT64_MAX);
    for (int i = 0; i < m.dim; ++i) {
        int64_t v = static_cast<int64_t>(m.edge_of_vertex[m.simplices[s * m.dim + i]] / g.dim);
        for (int a = 0; a < g.dim; ++a) lo[a] = std::min(lo[a], v % g.size[a]), v /= g.size[a];
    }
    std::string out;
    for (int a = 0; a < g.dim; ++a) {
        if (a) out += ',';
        out += std::to_string(lo[a]);
    }
    return out;
}

void report_failure(const Mesh& m, const GridShape& g, const IntersectionReport& r, uint64_t seed, double iso, bool pure) {
    std::printf("{\"failure\":true,\"seed\":%llu,\"iso\":%.9g,\"pure_hull\":%s,\"intersecting_pairs\":%lld,\"degenerate_simplices\":%lld",
                static_cast<unsigned long long>(seed), iso, pure ? "true" : "false", static_cast<long long>(r.intersecting_pairs),
                static_cast<long long>(r.degenerate_simplices));
    if (!r.pairs.empty())
        std::printf(",\"pair\":[%llu,%llu],\"cells\":[\"%s\",\"%s\"]", static_cast<unsigned long long>(r.pairs[0].first),
                    static_cast<unsigned long long>(r.pairs[0].second), cell_of(m, g, r.pairs[0].first).c_str(), cell_of(m, g, r.pairs[0].second).c_str());
    std::printf("}\n");
    std::fflush(stdout);
}

// The same mesh with every vertex at its edge's midpoint, as the table was built: there the
// patches are the convex hull construction's, which the paper proves embedded, so any pair
// found there would be the check's error, not the surface's.
void move_to_midpoints(Mesh& m, const GridShape& g) {
    for (size_t v = 0; v < m.num_vertices(); ++v) {
        int64_t lower = static_cast<int64_t>(m.edge_of_vertex[v] / g.dim);
        const int axis = static_cast<int>(m.edge_of_vertex[v] % g.dim);
        for (int a = 0; a < g.dim; ++a, lower /= g.size[a - 1]) m.positions[v * g.dim + a] = static_cast<float>(lower % g.size[a]) + (a == axis ? 0.5f : 0.0f);
    }
}

// One extraction of `values` on g (its vertices moved to their edges' midpoints with
// `midpoints`) and its exact check, counted and timed into t; the report.
IntersectionReport extract_and_check(const GridShape& g, const std::vector<float>& values, double iso, bool pure, bool midpoints, Mesh& mesh,
                                     ExtractWorkspace& workspace, Totals& t) {
    ExtractStats stats;
    auto t0 = std::chrono::steady_clock::now();
    extract_cpu(ScalarField::dense(g, ScalarType::f32, values.data()), {.isovalue = iso, .pure_hull = pure}, {}, mesh, workspace, &stats);
    t.extract_seconds += since(t0);
    if (midpoints) move_to_midpoints(mesh, g);
    t0 = std::chrono::steady_clock::now();
    const IntersectionReport r = find_self_intersections(mesh, 1);
    t.check_seconds += since(t0);
    t.meshes++, t.cells += stats.cells, t.active_cells += stats.active_cells, t.simplices += static_cast<int64_t>(mesh.num_simplices());
    t.candidate_pairs += r.candidate_pairs, t.linear_programs += r.linear_programs;
    t.intersecting_pairs += r.intersecting_pairs, t.degenerate_simplices += r.degenerate_simplices;
    t.failing_meshes += !r.ok();
    return r;
}

void run_table(int dim, int n, int grids, uint64_t seed0, const std::vector<double>& isos, bool pure, bool midpoints) {
    GridShape g;
    g.dim = dim;
    for (int a = 0; a < dim; ++a) g.size[a] = n;
    Totals t;
    Mesh mesh;
    ExtractWorkspace workspace;
    std::vector<float> values(static_cast<size_t>(g.num_vertices()));
    for (int k = 0; k < grids; ++k) {
        const uint64_t seed = seed0 + k;
        std::mt19937_64 rng(seed);
        for (float& v : values) v = std::uniform_real_distribution<float>(0, 1)(rng);
        for (double iso : isos) {
            const IntersectionReport r = extract_and_check(g, values, iso, pure, midpoints, mesh, workspace, t);
            if (!r.ok()) report_failure(mesh, g, r, seed, iso, pure);
        }
    }
    std::printf("{\"dim\":%d,\"n\":%d,\"grids\":%d,\"seed\":%llu,\"pure_hull\":%s,\"midpoints\":%s,\"meshes\":%lld,\"cells\":%lld,\"active_cells\":%lld,\"simplices\":%lld,"
                "\"candidate_pairs\":%lld,\"linear_programs\":%lld,\"intersecting_pairs\":%lld,\"degenerate_simplices\":%lld,\"failing_meshes\":%lld,"
                "\"extract_seconds\":%.3f,\"check_seconds\":%.3f}\n",
                dim, n, grids, static_cast<unsigned long long>(seed0), pure ? "true" : "false", midpoints ? "true" : "false", static_cast<long long>(t.meshes),
                static_cast<long long>(t.cells), static_cast<long long>(t.active_cells), static_cast<long long>(t.simplices),
                static_cast<long long>(t.candidate_pairs), static_cast<long long>(t.linear_programs), static_cast<long long>(t.intersecting_pairs),
                static_cast<long long>(t.degenerate_simplices), static_cast<long long>(t.failing_meshes), t.extract_seconds, t.check_seconds);
    std::fflush(stdout);
}

// Every labeling of one d-cube (d <= 4): binary values (0, and 1 at the positive corners) at
// each isovalue, every crossing at that fraction of its edge from the negative end; then
// `random` more grids per labeling at isovalue 0.5, values uniform in [0, 0.5) or [0.5, 1).
void run_labelings(int dim, int random, const std::vector<double>& isos, bool pure) {
    GridShape g;
    g.dim = dim;
    for (int a = 0; a < dim; ++a) g.size[a] = 2;
    const int corners = 1 << dim;
    Totals t;
    Mesh mesh;
    ExtractWorkspace workspace;
    std::vector<float> values(corners);
    std::mt19937_64 rng(static_cast<uint64_t>(dim));
    auto check = [&](uint64_t labeling, double iso) {
        const IntersectionReport r = extract_and_check(g, values, iso, pure, false, mesh, workspace, t);
        if (!r.ok()) report_failure(mesh, g, r, labeling, iso, pure);
    };
    for (uint64_t labeling = 0; labeling < (uint64_t(1) << corners); ++labeling) {
        for (int k = 0; k < corners; ++k) values[k] = static_cast<float>(labeling >> k & 1);
        for (double iso : isos) check(labeling, iso);
        for (int k = 0; k < random; ++k) {
            for (int c = 0; c < corners; ++c)
                values[c] = labeling >> c & 1 ? std::uniform_real_distribution<float>(0.5f, 1)(rng) : std::uniform_real_distribution<float>(0, 0.5f)(rng);
            check(labeling, 0.5);
        }
    }
    std::printf("{\"labelings\":true,\"dim\":%d,\"random\":%d,\"pure_hull\":%s,\"meshes\":%lld,\"active_cells\":%lld,\"simplices\":%lld,\"candidate_pairs\":%lld,"
                "\"linear_programs\":%lld,\"intersecting_pairs\":%lld,\"degenerate_simplices\":%lld,\"failing_meshes\":%lld,\"extract_seconds\":%.3f,"
                "\"check_seconds\":%.3f}\n",
                dim, random, pure ? "true" : "false", static_cast<long long>(t.meshes), static_cast<long long>(t.active_cells),
                static_cast<long long>(t.simplices), static_cast<long long>(t.candidate_pairs), static_cast<long long>(t.linear_programs),
                static_cast<long long>(t.intersecting_pairs), static_cast<long long>(t.degenerate_simplices), static_cast<long long>(t.failing_meshes),
                t.extract_seconds, t.check_seconds);
    std::fflush(stdout);
}

std::vector<double> parse_isos(const char* text) {
    std::vector<double> out;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) out.push_back(std::stod(item));
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc >= 3 && std::string(argv[1]) == "labelings") {
        const int dim = std::atoi(argv[2]), random = argc > 3 ? std::atoi(argv[3]) : 0;
        const std::vector<double> isos = parse_isos(argc > 4 ? argv[4] : "0.1,0.3,0.5,0.7,0.9");
        const std::string tables = argc > 5 ? argv[5] : "both";
        if (dim < 1 || dim > 4) return std::fprintf(stderr, "labelings: DIM 1 to 4\n"), 2;
        if (tables != "pure") run_labelings(dim, random, isos, false);
        if (tables != "default") run_labelings(dim, random, isos, true);
        return 0;
    }
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s DIM N GRIDS [SEED] [ISO,ISO,..] [default|pure|both] [midpoints]\n"
                             "       %s labelings DIM [RANDOM] [ISO,ISO,..] [default|pure|both]\n", argv[0], argv[0]);
        return 2;
    }
    const int dim = std::atoi(argv[1]), n = std::atoi(argv[2]), grids = std::atoi(argv[3]);
    const uint64_t seed = argc > 4 ? std::strtoull(argv[4], nullptr, 10) : 1;
    const std::vector<double> isos = parse_isos(argc > 5 ? argv[5] : "0.25,0.5,0.75");
    const std::string tables = argc > 6 ? argv[6] : "both";
    const bool midpoints = argc > 7 && std::string(argv[7]) == "midpoints";
    if (tables != "pure") run_table(dim, n, grids, seed, isos, false, midpoints);
    if (tables != "default") run_table(dim, n, grids, seed, isos, true, midpoints);
    return 0;
}
