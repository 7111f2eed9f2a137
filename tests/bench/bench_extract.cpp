// Extraction benchmarks, CPU and Vulkan: isohull-bench-extract [--benchmark_filter=REGEX].
// 3D: 256^3 sphere, gyroid (8 periods) and Marschner-Lobb fields (float), and the CT head from
// tests/data/fetch.sh when present (ISOHULL_DATA or ~/.cache/isohull-data). 4D: a 64^4
// sphere and a 40x40x40x36 moving sphere. Arguments: threads, and whether calls reuse the output
// mesh and scratch buffers (1) or start fresh as a one-shot process does (0). The vulkan_*
// cases run the Vulkan backend on its default device (lavapipe without a GPU; the extractor
// keeps its buffers between calls) with the GPU time of each pass as counters (ms).
// interval_*: the interval volume's extraction (a 4D one over two layers of a 3D field, with a
// level each: ExtractOptions::layer_levels) of a 128^3 sphere and gyroid, beside the one 3D
// extraction of the same field at the band's lower level (extract/sphere128, gyroid128): the
// issue-12 ratio without the projection and the bands (host/interval), same arguments.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/extractor.hpp>
#include <isohull/io/volume.hpp>
#ifdef ISOHULL_HAVE_VULKAN
#include <isohull/vulkan/extract_vulkan.hpp>
#endif

namespace {

using namespace isohull;

Volume sampled(std::vector<int64_t> dims, const std::function<double(const double*)>& f) {
    Volume v;
    v.type = ScalarType::f32;
    v.shape.dim = static_cast<int>(dims.size());
    int64_t st = 1;
    for (size_t a = 0; a < dims.size(); ++a) {
        v.shape.size[a] = dims[a];
        v.shape.origin[a] = -1;
        v.shape.spacing[a] = 2.0 / static_cast<double>(dims[a] - 1);
        v.stride[a] = st;
        st *= dims[a];
    }
    v.data = VolumeData::allocate(static_cast<size_t>(st) * 4);
    auto* out = reinterpret_cast<float*>(v.data.writable());
    std::array<int64_t, kMaxGridDim> i{};
    double x[kMaxGridDim];
    for (int64_t n = 0; n < st; ++n) {
        for (size_t a = 0; a < dims.size(); ++a) x[a] = -1 + v.shape.spacing[a] * static_cast<double>(i[a]);
        out[n] = static_cast<float>(f(x));
        for (size_t a = 0; a < dims.size() && ++i[a] == dims[a]; ++a) i[a] = 0;
    }
    return v;
}

const Volume& volume(const std::string& name) {
    static std::map<std::string, Volume> cache;
    auto it = cache.find(name);
    if (it != cache.end()) return it->second;
    constexpr double pi = std::numbers::pi;
    Volume v;
    if (name == "sphere") {
        v = sampled({256, 256, 256}, [](const double* x) { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2]; });
    } else if (name == "gyroid") {
        const double k = 8 * pi;  // 8 periods over [-1, 1]
        v = sampled({256, 256, 256}, [k](const double* x) {
            return std::sin(k * x[0]) * std::cos(k * x[1]) + std::sin(k * x[1]) * std::cos(k * x[2]) + std::sin(k * x[2]) * std::cos(k * x[0]);
        });
    } else if (name == "marschner_lobb") {
        v = sampled({256, 256, 256}, [pi](const double* x) {
            const double r = std::sqrt(x[0] * x[0] + x[1] * x[1]), alpha = 0.25, fm = 6;
            return (1 - std::sin(pi * x[2] / 2) + alpha * (1 + std::cos(2 * pi * fm * std::cos(pi * r / 2)))) / (2 * (1 + alpha));
        });
    } else if (name == "sphere512") {  // the GPU benchmark's (tests/bench/gpu_bench.sh): 512 MB of floats
        v = sampled({512, 512, 512}, [](const double* x) { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2]; });
    } else if (name == "gyroid512") {
        const double k = 8 * pi;
        v = sampled({512, 512, 512}, [k](const double* x) {
            return std::sin(k * x[0]) * std::cos(k * x[1]) + std::sin(k * x[1]) * std::cos(k * x[2]) + std::sin(k * x[2]) * std::cos(k * x[0]);
        });
    } else if (name == "ct_head") {
        const char* env = std::getenv("ISOHULL_DATA");
        const std::string dir = env ? env : std::string(std::getenv("HOME") ? std::getenv("HOME") : "") + "/.cache/isohull-data";
        const std::string path = dir + "/ct-head/ct_head.nhdr";
        if (std::filesystem::exists(path)) v = read_volume(path);
    } else if (name == "sphere32") {
        v = sampled({32, 32, 32}, [](const double* x) { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2]; });
    } else if (name == "sphere128") {
        v = sampled({128, 128, 128}, [](const double* x) { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2]; });
    } else if (name == "gyroid128") {
        const double k = 3 * pi;
        v = sampled({128, 128, 128}, [k](const double* x) {
            return std::sin(k * x[0]) * std::cos(k * x[1]) + std::sin(k * x[1]) * std::cos(k * x[2]) + std::sin(k * x[2]) * std::cos(k * x[0]);
        });
    } else if (name == "sphere4") {
        v = sampled({64, 64, 64, 64}, [](const double* x) { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]; });
    } else if (name == "moving4") {
        v = sampled({40, 40, 40, 36}, [](const double* x) {
            const double c = 0.5 * x[3];
            return (x[0] - c) * (x[0] - c) + x[1] * x[1] + x[2] * x[2];
        });
    }
    return cache.emplace(name, std::move(v)).first->second;
}

void extract(benchmark::State& state, const std::string& name, double iso) {
    const Volume& v = volume(name);
    if (v.data.empty()) {
        state.SkipWithError("volume not available (run tests/data/fetch.sh)");
        return;
    }
    const int threads = static_cast<int>(state.range(0));
    const bool reuse = state.range(1) != 0;  // reuse the output mesh and scratch buffers
    size_t simplices = 0;
    Mesh kept;
    ExtractWorkspace ws;
    for (auto _ : state) {
        if (reuse) {
            extract_cpu(v.field(), {.isovalue = iso}, {.threads = threads}, kept, ws);
            simplices = kept.num_simplices();
        } else {
            Mesh m = extract_cpu(v.field(), {.isovalue = iso}, {.threads = threads});
            simplices = m.num_simplices();
            benchmark::DoNotOptimize(m.simplices.data());
        }
    }
    state.counters["simplices"] = static_cast<double>(simplices);
    state.counters["Mcells/s"] = benchmark::Counter(static_cast<double>(v.shape.num_cells()) * state.iterations() / 1e6, benchmark::Counter::kIsRate);
}

// The lifted field of the interval volume lo <= f <= hi: f viewed with a last axis of two
// layers and stride 0, a level each.
void interval(benchmark::State& state, const std::string& name, double lo, double hi) {
    const Volume& v = volume(name);
    ScalarField lifted = v.field();
    const int d = lifted.shape.dim;
    lifted.shape.dim = d + 1;
    lifted.shape.size[d] = 2;
    lifted.shape.origin[d] = 0;
    lifted.shape.spacing[d] = 1;
    lifted.stride[d] = 0;
    const double levels[] = {lo, hi};
    const int threads = static_cast<int>(state.range(0));
    const bool reuse = state.range(1) != 0;
    size_t simplices = 0;
    Mesh kept;
    ExtractWorkspace ws;
    for (auto _ : state) {
        if (reuse) {
            extract_cpu(lifted, {.layer_levels = levels}, {.threads = threads}, kept, ws);
            simplices = kept.num_simplices();
        } else {
            Mesh m = extract_cpu(lifted, {.layer_levels = levels}, {.threads = threads});
            simplices = m.num_simplices();
            benchmark::DoNotOptimize(m.simplices.data());
        }
    }
    state.counters["simplices"] = static_cast<double>(simplices);
}

#ifdef ISOHULL_HAVE_VULKAN
void extract_vulkan(benchmark::State& state, const std::string& name, double iso) {
    const Volume& v = volume(name);
    if (v.data.empty()) {
        state.SkipWithError("volume not available (run tests/data/fetch.sh)");
        return;
    }
    static VulkanExtractor gpu;
    Mesh kept;
    VulkanPassTimes sum;
    for (auto _ : state) {
        VulkanPassTimes t;
        gpu.extract(v.field(), {.isovalue = iso}, kept, nullptr, &t);
        sum.upload += t.upload;
        sum.classify += t.classify;
        sum.scan += t.scan;
        sum.compact += t.compact;
        sum.generate += t.generate;
    }
    const double n = static_cast<double>(state.iterations());
    state.counters["simplices"] = static_cast<double>(kept.num_simplices());
    state.counters["upload_ms"] = sum.upload / n;  // the wall time less this: the field resident
    state.counters["classify_ms"] = sum.classify / n;
    state.counters["scan_ms"] = sum.scan / n;
    state.counters["compact_ms"] = sum.compact / n;
    state.counters["generate_ms"] = sum.generate / n;
    // Grid vertices classified and scanned a second (device time): the Gvox/s.
    state.counters["gvox_s"] = static_cast<double>(v.field().shape.num_vertices()) / ((sum.classify + sum.scan) / n * 1e-3) * 1e-9;
    state.SetLabel(gpu.device_name());
}

// 16 isovalues of one volume (the CT head: 40 to 240 in steps of 13.3), as one batch
// (Extractor::extract_batch: on Vulkan one upload, and each generation in the submission of the
// next classification) or one extraction after the other, on the CPU (1 thread) or Vulkan. On a
// 32^3 sphere the passes are short, and the host's waits for the device are what a batch saves.
void extract_batch(benchmark::State& state, const std::string& name, Backend backend, double lo, double hi) {
    const Volume& v = volume(name);
    if (v.data.empty()) {
        state.SkipWithError("volume not available (run tests/data/fetch.sh)");
        return;
    }
    const bool batch = state.range(0) != 0;
    std::vector<double> isovalues;
    for (int k = 0; k < 16; ++k) isovalues.push_back(lo + (hi - lo) * k / 15);
    Extractor x(ExtractorOptions{.backend = backend, .cpu = {.threads = 1}});
    std::vector<Mesh> meshes(isovalues.size());
    int submissions = 0;  // of the last iteration
    auto submitted = [&] { return x.last_pass_times() ? x.last_pass_times()->submissions : 0; };
    for (auto _ : state) {
        if (batch) {
            x.extract_batch(v.field(), isovalues, {}, meshes);
            submissions = submitted();
        } else {
            submissions = 0;
            for (size_t k = 0; k < isovalues.size(); ++k) x.extract(v.field(), {.isovalue = isovalues[k]}, meshes[k]), submissions += submitted();
        }
    }
    if (backend == Backend::vulkan) state.counters["submissions"] = submissions;
    size_t simplices = 0;
    for (const Mesh& m : meshes) simplices += m.num_simplices();
    state.counters["simplices"] = static_cast<double>(simplices);
    state.SetLabel(std::string(backend_name(x.backend())) + (x.device_name().empty() ? "" : ", " + x.device_name()));
}

// A list of 6 fields (copies of one volume, each at its own address) extracted one after the
// other on Vulkan, plainly (range 0) or pipelined (range 1: prefetch(f[k+1]) before extract(f[k]),
// the upload of each next field beside the passes over the one before); range 1 of the second
// argument stages the fields (VulkanOptions::staging: a device copy, as on a discrete GPU).
void extract_sequence(benchmark::State& state, const std::string& name, double iso) {
    const Volume& v = volume(name);
    if (v.data.empty()) {
        state.SkipWithError("volume not available (run tests/data/fetch.sh)");
        return;
    }
    const bool pipelined = state.range(0) != 0, staged = state.range(1) != 0;
    const ScalarField one = v.field();
    const size_t bytes = static_cast<size_t>(one.shape.num_vertices()) * scalar_type_size(one.type);
    std::vector<std::vector<uint8_t>> copies(6, std::vector<uint8_t>(static_cast<const uint8_t*>(one.data), static_cast<const uint8_t*>(one.data) + bytes));
    std::vector<ScalarField> fields;
    for (const auto& c : copies) fields.push_back(ScalarField::dense(one.shape, one.type, c.data()));
    VulkanExtractor gpu(VulkanOptions{.staging = staged});
    Mesh kept;
    int ahead = 0;
    for (auto _ : state) {
        if (pipelined) gpu.prefetch(fields[0]);
        for (size_t k = 0; k < fields.size(); ++k) {
            if (pipelined && k + 1 < fields.size()) gpu.prefetch(fields[k + 1]);
            VulkanPassTimes t;
            gpu.extract(fields[k], {.isovalue = iso}, kept, nullptr, &t);
            ahead += t.uploads_ahead;
        }
    }
    state.counters["simplices"] = static_cast<double>(kept.num_simplices());
    state.counters["uploads_ahead"] = static_cast<double>(ahead) / static_cast<double>(state.iterations());
    state.SetLabel(gpu.device_name());
}
#endif

}  // namespace

#ifdef ISOHULL_HAVE_VULKAN
BENCHMARK_CAPTURE(extract_batch, ct_head_16_cpu, std::string("ct_head"), Backend::cpu, 40.0, 240.0)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_batch, ct_head_16_vulkan, std::string("ct_head"), Backend::vulkan, 40.0, 240.0)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_batch, sphere32_16_vulkan, std::string("sphere32"), Backend::vulkan, 0.05, 0.95)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_sequence, sphere_6, std::string("sphere"), 0.5)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_sequence, ct_head_6, std::string("ct_head"), 226.0)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();
// Wall time (UseRealTime): the device works while the host thread waits.
BENCHMARK_CAPTURE(extract_vulkan, sphere, std::string("sphere"), 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_vulkan, gyroid, std::string("gyroid"), 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_vulkan, marschner_lobb, std::string("marschner_lobb"), 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_vulkan, ct_head_bone, std::string("ct_head"), 226.0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_vulkan, sphere4_64, std::string("sphere4"), 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_vulkan, moving_sphere4, std::string("moving4"), 0.25)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_vulkan, sphere512, std::string("sphere512"), 0.5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract_vulkan, gyroid512, std::string("gyroid512"), 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif
BENCHMARK_CAPTURE(extract, sphere512, std::string("sphere512"), 0.5)->ArgsProduct({{1, 16}, {1}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract, gyroid512, std::string("gyroid512"), 0.0)->ArgsProduct({{1, 16}, {1}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(extract, sphere, std::string("sphere"), 0.5)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(extract, gyroid, std::string("gyroid"), 0.0)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(extract, marschner_lobb, std::string("marschner_lobb"), 0.5)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(extract, ct_head_bone, std::string("ct_head"), 226.0)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(extract, sphere4_64, std::string("sphere4"), 0.5)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(extract, moving_sphere4, std::string("moving4"), 0.25)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);

// The squared distance over [-1, 1]^3: the band .2:.28 is the 128^3 [0, 1]^3 band .05:.07 scaled.
BENCHMARK_CAPTURE(extract, sphere128, std::string("sphere128"), 0.2)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interval, sphere128, std::string("sphere128"), 0.2, 0.28)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(extract, gyroid128, std::string("gyroid128"), 0.0)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interval, gyroid128, std::string("gyroid128"), 0.0, 0.2)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
