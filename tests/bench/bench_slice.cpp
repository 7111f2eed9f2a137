// Slicing benchmarks: isohull-bench-slice [--benchmark_filter=REGEX]. A time slice of the 64^4
// sphere's 4D isosurface (x^2+y^2+z^2+t^2 on [-1,1]^4 at 0.58: 2,791,272 tetrahedra) between stored steps and at
// one, by its layers (slice_time) and, for comparison, over the whole mesh (slice_mesh); and a
// sphere drifting slowly through 64^3 x T grids, T = 16, 64, 256 steps of the same spacing, so
// that each layer holds the same work whatever T: the layers' slice should take the same time.
// One thread; the meshes are extracted once, on two threads, before the first run. The last
// argument: 1 reuses the output mesh and a SliceWorkspace between calls (an animation), 0 starts
// each call fresh. slice_time_sphere4_vulkan: the same slices by VulkanSlicer, the mesh uploaded
// once (wall time per slice; gpu_ms the device timestamps' share).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/slice/slice.hpp>
#ifdef ISOHULL_HAVE_VULKAN
#include <isohull/vulkan/slice_vulkan.hpp>
#endif

namespace {

using namespace isohull;

struct Sliceable {
    GridShape shape;
    Mesh mesh;
    std::vector<uint64_t> layers;
};

// f over a 64^3 x steps grid, spacing 2/63 on every axis from -1.
Sliceable extracted(int64_t steps, double (*f)(const double*), double iso) {
    Sliceable s;
    s.shape.dim = 4;
    for (int a = 0; a < 4; ++a) {
        s.shape.size[a] = a < 3 ? 64 : steps;
        s.shape.spacing[a] = 2.0 / 63;
        s.shape.origin[a] = -1;
    }
    std::vector<float> v(static_cast<size_t>(s.shape.num_vertices()));
    std::array<int64_t, 4> i{};
    double x[4];
    for (float& out : v) {
        for (int a = 0; a < 4; ++a) x[a] = -1 + s.shape.spacing[a] * static_cast<double>(i[a]);
        out = static_cast<float>(f(x));
        for (int a = 0; a < 4 && ++i[a] == s.shape.size[a]; ++a) i[a] = 0;
    }
    s.mesh = extract_cpu(ScalarField::dense(s.shape, ScalarType::f32, v.data()), {.isovalue = iso}, {.threads = 2});
    s.layers = layer_offsets(s.mesh, s.shape);
    return s;
}

double sphere4(const double* x) { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]; }
double drifting(const double* x) {
    const double c = 0.05 * (x[3] + 1);  // 0.05 a time unit: across 256 steps, 0.4
    return (x[0] - c) * (x[0] - c) + x[1] * x[1] + x[2] * x[2];
}

const Sliceable& cached(int64_t steps) {
    static std::map<int64_t, Sliceable> cache;
    auto it = cache.find(steps);
    if (it == cache.end()) it = cache.emplace(steps, steps == 0 ? extracted(64, sphere4, 0.58) : extracted(steps, drifting, 0.5)).first;
    return it->second;
}

// The simplices of the layers slice_time reads at t, and its output.
void count(benchmark::State& state, const Sliceable& s, double t, const Mesh& slice) {
    const double u = index_time(s.shape, t);  // snapped: a step exactly
    const auto k = static_cast<size_t>(std::floor(u));
    const bool at_step = u == std::floor(u) && k > 0;
    state.counters["layer_simplices"] = static_cast<double>(s.layers[k + 1] - s.layers[at_step ? k - 1 : k]);
    state.counters["slice_simplices"] = static_cast<double>(slice.num_simplices());
    state.counters["mesh_simplices"] = static_cast<double>(s.mesh.num_simplices());
}

// slice_time at t, fresh or into a kept mesh and workspace.
void run_slice_time(benchmark::State& state, const Sliceable& s, double t, bool reuse) {
    Mesh slice;
    SliceWorkspace workspace;
    for (auto _ : state) {
        if (reuse) {
            slice_time(s.mesh, s.shape, s.layers, t, slice, workspace);
        } else {
            slice = slice_time(s.mesh, s.shape, s.layers, t);
        }
        benchmark::DoNotOptimize(slice.simplices.data());
    }
    count(state, s, t, slice);
}

// range(0): 0 halfway between steps 32 and 33 (t = 1/63), 1 at stored step 32 (snapped).
void slice_time_sphere4(benchmark::State& state) {
    const Sliceable& s = cached(0);
    const double t = state.range(0) ? snap_to_grid(s.shape, 3, -1 + 32 * s.shape.spacing[3]) : -1 + 32.5 * s.shape.spacing[3];
    run_slice_time(state, s, t, state.range(1) != 0);
}

// TimeSlicer at the times of slice_time_sphere4 (range(0) as its): range(1) 1 the same time
// again and again (the layer's index built before timing); 0 the slices that build an index
// (each time's second, its first a plain slice not timed), at that time and 1 and 2 steps on
// in turn, so that the two indexes kept never hold the next one (an animation's steady state).
void slice_time_sphere4_prepared(benchmark::State& state) {
    const Sliceable& s = cached(0);
    Mesh slice;
    TimeSlicer kept(s.mesh, s.shape, s.layers);
    double t[3];
    for (int k = 0; k < 3; ++k) {
        t[k] = state.range(0) ? snap_to_grid(s.shape, 3, -1 + (32 + k) * s.shape.spacing[3]) : -1 + (32.5 + k) * s.shape.spacing[3];
        if (state.range(1)) break;
    }
    kept.slice(t[0], slice);
    kept.slice(t[0], slice);
    int next = 0;
    for (auto _ : state) {
        if (!state.range(1)) {
            next = (next + 1) % 3;
            state.PauseTiming();
            kept.slice(t[next], slice);
            state.ResumeTiming();
        }
        kept.slice(t[next], slice);
        benchmark::DoNotOptimize(slice.simplices.data());
    }
    count(state, s, t[next], slice);
}

// An animation: TimeSlicer through range(0) times in each layer from step 16 to 48 of the 64^4
// sphere; ms_per_slice is the CPU time a slice.
void slice_time_sphere4_sweep(benchmark::State& state) {
    const Sliceable& s = cached(0);
    Mesh slice;
    const auto per_layer = static_cast<double>(state.range(0));
    const int64_t kSlices = 32 * state.range(0);
    for (auto _ : state) {
        TimeSlicer slicer(s.mesh, s.shape, s.layers);
        for (int64_t k = 0; k < kSlices; ++k) {
            slicer.slice(-1 + (16 + (static_cast<double>(k) + 0.5) / per_layer) * s.shape.spacing[3], slice);
            benchmark::DoNotOptimize(slice.simplices.data());
        }
    }
    state.SetItemsProcessed(state.iterations() * kSlices);
    state.counters["ms_per_slice"] = benchmark::Counter(static_cast<double>(state.iterations() * kSlices) / 1000.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void slice_mesh_sphere4(benchmark::State& state) {
    const Sliceable& s = cached(0);
    const double t = -1 + 32.5 * s.shape.spacing[3];
    Mesh slice;
    for (auto _ : state) {
        slice = slice_mesh(s.mesh, Hyperplane::axis(4, 3, t), {.grid = s.shape});
        benchmark::DoNotOptimize(slice.simplices.data());
    }
    count(state, s, t, slice);
}

// range(0): time steps; the slice halfway between the middle two.
void slice_time_drifting(benchmark::State& state) {
    const Sliceable& s = cached(state.range(0));
    run_slice_time(state, s, -1 + (static_cast<double>(state.range(0) / 2) - 0.5) * s.shape.spacing[3], state.range(1) != 0);
}

#ifdef ISOHULL_HAVE_VULKAN
// range(0) as slice_time_sphere4's.
void slice_time_sphere4_vulkan(benchmark::State& state) {
    const Sliceable& s = cached(0);
    const double t = state.range(0) ? snap_to_grid(s.shape, 3, -1 + 32 * s.shape.spacing[3]) : -1 + 32.5 * s.shape.spacing[3];
    static VulkanSlicer gpu;
    gpu.set_mesh(s.mesh, s.shape);
    Mesh slice;
    double gpu_ms = 0;
    for (auto _ : state) {
        gpu.slice_time(s.layers, t, slice);
        gpu_ms += gpu.last_gpu_ms();
        benchmark::DoNotOptimize(slice.simplices.data());
    }
    count(state, s, t, slice);
    state.counters["gpu_ms"] = gpu_ms / static_cast<double>(state.iterations());
    state.SetLabel(gpu.device_name());
}
#endif

}  // namespace

#ifdef ISOHULL_HAVE_VULKAN
BENCHMARK(slice_time_sphere4_vulkan)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif
BENCHMARK(slice_time_sphere4)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(slice_time_sphere4_prepared)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(slice_time_sphere4_sweep)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);
BENCHMARK(slice_mesh_sphere4)->Unit(benchmark::kMillisecond);
BENCHMARK(slice_time_drifting)->ArgsProduct({{16, 64, 256}, {0, 1}})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
