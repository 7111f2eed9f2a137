// Table generation benchmarks, one thread: isohull-bench-tables [--benchmark_filter=REGEX].
// Goals (issue 2): cube 4 table <= 0.5 s; simplex 10 table <= 1 s; lazy cube 5 entry <= 2 ms
// median; simplex 11 and 12 tables complete.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include <isohull/tables/table.hpp>

namespace {

using namespace isohull::tables;

void full_table(benchmark::State& state, Polytope poly, bool pure) {
    const PatchGenerator gen(std::move(poly), PatchOptions{pure});
    uint64_t simplices = 0;
    for (auto _ : state) {
        Table t = build_table(gen, 1);
        simplices = t.num_simplices();
        benchmark::DoNotOptimize(t.bytes().data());
    }
    state.counters["simplices"] = static_cast<double>(simplices);
}

// Fresh entries (nothing memoized): per-entry times, and their median as a counter.
void lazy_entries(benchmark::State& state, int dim) {
    const PatchGenerator gen(make_cube(dim));
    std::mt19937_64 rng(42);
    std::vector<double> ms;
    for (auto _ : state) {
        uint64_t l = rng();
        if (dim == 5) l &= 0xffffffffu;
        const auto t0 = std::chrono::steady_clock::now();
        Patch p = gen.patch(l);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        benchmark::DoNotOptimize(p.edges.data());
    }
    std::sort(ms.begin(), ms.end());
    state.counters["median_ms"] = ms[ms.size() / 2];
    state.counters["p90_ms"] = ms[ms.size() * 9 / 10];
}

}  // namespace

BENCHMARK_CAPTURE(full_table, cube4, make_cube(4), false)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(full_table, cube4_pure, make_cube(4), true)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(full_table, cube3, make_cube(3), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(full_table, simplex10, make_simplex(10), false)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(full_table, simplex11, make_simplex(11), false)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(full_table, simplex12, make_simplex(12), false)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(full_table, prism6, make_prism(6), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(lazy_entries, cube5, 5)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK_CAPTURE(lazy_entries, cube6, 6)->Unit(benchmark::kMicrosecond)->Iterations(200);

BENCHMARK_MAIN();
