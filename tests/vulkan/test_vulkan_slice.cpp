// The Vulkan slicer against the CPU's: the same vertices in the same order, bit-identical
// positions, the same faces and pieces, on lavapipe in CI with validation on. Where a vertex
// lies on the plane off a grid layer the slice is the CPU's own (counted in cpu_slices).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

#include <isohull/cpu/extract.hpp>
#include <isohull/slice/slice.hpp>
#include <isohull/vulkan/slice_vulkan.hpp>

#include "slice/slice_support.hpp"
#include "support/fields.hpp"
#include "support/mesh_compare.hpp"

namespace isohull {
namespace {

using test::same_mesh;

VulkanSlicer& slicer() {
    static VulkanSlicer s(VulkanOptions{"", true});
    return s;
}

Mesh extract_random(const GridShape& s, uint64_t seed, double iso) {
    const auto v = test::random_values<float>(s, seed);
    return extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = iso});
}

// slice_time at every stored step (snapped: the facet case, by Lemma 2), between steps and
// beyond them within float rounding, on the GPU and the CPU.
void expect_times_match(VulkanSlicer& gpu, const Mesh& m, const GridShape& s, const std::string& what) {
    const auto layers = layer_offsets(m, s);
    gpu.set_mesh(m, s);
    const int d = s.dim;
    for (int64_t k = 0; k < s.size[d - 1]; ++k)
        for (double f : {0.0, 0.25, 0.5, 0.731}) {
            if (k + 1 == s.size[d - 1] && f > 0) continue;
            const double g = s.coordinate(d - 1, k), next = k + 1 < s.size[d - 1] ? s.coordinate(d - 1, k + 1) : g;
            const double t = f == 0 ? snap_to_grid(s, d - 1, g) : g + f * (next - g);
            Mesh got;
            ASSERT_NO_THROW(gpu.slice_time(layers, t, got)) << what << " t " << t;
            const Mesh want = slice_time(m, s, layers, t);
            ASSERT_TRUE(same_mesh(got, want)) << what << " t " << t;
        }
    EXPECT_EQ(gpu.cpu_slices(), 0u) << what;
}

TEST(VulkanSlice, TimesOfRandom4DFieldsEqualTheCpuSlices) {
    std::cout << "device: " << slicer().device_name() << "\n";
    for (uint64_t seed = 1; seed <= 4; ++seed) {
        const GridShape s = test::shape_of({9, 7, 8, 5}, seed % 2 ? test::Placement::skewed : test::Placement::unit);
        expect_times_match(slicer(), extract_random(s, seed, 0.05 * static_cast<double>(seed)), s, "seed " + std::to_string(seed));
    }
}

// Past one workgroup and one scan block of simplices, crossings and vertices.
TEST(VulkanSlice, AMovingSphereSlicedInTimeEqualsTheCpu) {
    GridShape s = test::centered_cube(4, 24);
    s.size[3] = 9;
    s.spacing[3] = 0.25;
    const auto v = test::squared_distance<float>(s, {0.1, 0, -0.05, 0});
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.4});
    expect_times_match(slicer(), m, s, "sphere");
}

TEST(VulkanSlice, ObliquePlanesInEveryDimensionEqualTheCpu) {
    for (int d = 2; d <= 6; ++d) {
        const GridShape s = test::centered_cube(d, d <= 3 ? 17 : d == 4 ? 9 : 5);
        const auto v = test::squared_distance<float>(s);
        const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.503});
        slicer().set_mesh(m, s);
        std::vector<double> n(static_cast<size_t>(d));
        for (int j = 0; j < d; ++j) n[j] = 0.3 + 0.7 * j * (j % 2 ? -1 : 1);
        const double len = std::sqrt(std::inner_product(n.begin(), n.end(), n.begin(), 0.0));
        for (double c : {0.0, 0.21, -0.37}) {  // distances from the centre, within the sphere
            const Hyperplane h = Hyperplane::through(d, n, c * len);
            Mesh got;
            ASSERT_NO_THROW(slicer().slice(h, got)) << d << "D c " << c;
            const Mesh want = slice_mesh(m, h, {.grid = s});
            EXPECT_GT(want.num_simplices(), 0u) << d << "D c " << c;
            ASSERT_TRUE(same_mesh(got, want)) << d << "D c " << c;
        }
        // Axis planes between layers, with their grid faces.
        for (int a = 0; a < d; ++a) {
            const Hyperplane h = Hyperplane::axis(d, a, 0.123);
            Mesh got;
            slicer().slice(h, got);
            ASSERT_TRUE(same_mesh(got, slice_mesh(m, h, {.grid = s}))) << d << "D axis " << a;
        }
    }
}

// The plane through the surface's highest vertex: nothing above it, so the vertices on it
// count as above (a second classification).
TEST(VulkanSlice, AtTheTopExtentTheGpuSlicesFromBelowAsTheCpu) {
    const test::TopExtent e = test::top_extent_sphere();
    const GridShape& s = e.shape;
    const Mesh& m = e.mesh;
    const float top = e.top;
    const auto layers = layer_offsets(m, s);
    slicer().set_mesh(m, s);
    for (double t : {static_cast<double>(top), top - 0.05}) {
        Mesh got;
        slicer().slice_time(layers, t, got);
        EXPECT_TRUE(same_mesh(got, slice_time(m, s, layers, t))) << t;
    }
}

// Binary data at isovalue 1/2: half steps go through mesh vertices on time edges, which only the
// CPU welds; the slicer hands those slices to it and the bytes stay the same.
TEST(VulkanSlice, VerticesOnThePlaneOffAGridLayerAreSlicedOnTheCpu) {
    const GridShape s = test::shape_of({7, 6, 5, 5});
    std::vector<float> v = test::random_values<float>(s, 301, 0, 1);
    for (float& x : v) x = x < 0.5f ? 0.0f : 1.0f;
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.5});
    const auto layers = layer_offsets(m, s);
    slicer().set_mesh(m, s);
    Mesh got;
    slicer().slice_time(layers, 1.5, got);
    EXPECT_TRUE(same_mesh(got, slice_time(m, s, layers, 1.5)));
    EXPECT_EQ(slicer().cpu_slices(), 1u);
    slicer().slice_time(layers, 2.0, got);  // a stored step: the GPU's
    EXPECT_TRUE(same_mesh(got, slice_time(m, s, layers, 2.0)));
    EXPECT_EQ(slicer().cpu_slices(), 1u);
}

// Staged through device memory, as on a discrete GPU.
TEST(VulkanSlice, StagedBuffersGiveTheSameSlices) {
    VulkanSlicer staged(VulkanOptions{.validation = true, .staging = true});
    const GridShape s = test::shape_of({8, 9, 7, 6}, test::Placement::skewed);
    expect_times_match(staged, extract_random(s, 77, 0.1), s, "staged");
}

TEST(VulkanSlice, BadUseIsRefused) {
    VulkanSlicer fresh(VulkanOptions{.validation = true});
    Mesh out;
    EXPECT_THROW(fresh.slice(Hyperplane::axis(3, 0, 0), out), std::logic_error);
    const GridShape s = test::centered_cube(3, 5);
    const auto v = test::squared_distance<float>(s);
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.3});
    fresh.set_mesh(m);
    EXPECT_THROW(fresh.slice(Hyperplane::axis(4, 0, 0), out), std::invalid_argument);
    const std::vector<uint64_t> offsets = {0, m.num_simplices()};
    EXPECT_THROW(fresh.slice_time(offsets, 0.0, out), std::invalid_argument);  // no grid
    Mesh flat;
    flat.dim = 1;
    EXPECT_THROW(fresh.set_mesh(flat), std::invalid_argument);
    EXPECT_THROW(fresh.slice(Hyperplane::axis(3, 0, 0), out), std::logic_error);  // the refused mesh replaced the last one
}

// Out of device memory (injected, ISOHULL_VULKAN_FAULT, read when a slicer's device is made): a
// slice whose buffers the device cannot make, or every slice of a mesh it cannot hold, is made
// on the CPU, the same bytes, and counted.
struct OutOfMemoryAbove {
    explicit OutOfMemoryAbove(uint64_t bytes) { setenv("ISOHULL_VULKAN_FAULT", ("oom-above=" + std::to_string(bytes)).c_str(), 1); }
    ~OutOfMemoryAbove() { unsetenv("ISOHULL_VULKAN_FAULT"); }
};

TEST(VulkanSlice, OutOfDeviceMemorySlicesOnTheCpu) {
    // One layer of 4D cells: a time plane between its two steps crosses most simplices, so the
    // slice's crossing table (16 bytes or more a crossing) outgrows the mesh's largest array.
    GridShape s = test::centered_cube(4, 24);
    s.size[3] = 2;
    s.origin[3] = -0.25;
    s.spacing[3] = 0.5;
    const auto v = test::squared_distance<float>(s, {0.1, 0, -0.05, 0});
    const Mesh m = extract_cpu(ScalarField::dense(s, ScalarType::f32, v.data()), {.isovalue = 0.4});
    const auto layers = layer_offsets(m, s);
    const double t = s.coordinate(3, 0) + 0.37 * s.spacing[3];
    const Mesh want = slice_time(m, s, layers, t);
    ASSERT_GT(want.num_simplices(), 1000u);
    const uint64_t mesh_bytes = std::max({m.positions.size() * 4, m.edge_of_vertex.size() * 8, m.simplices.size() * 4});
    {
        const OutOfMemoryAbove fault(mesh_bytes + 65536);  // the mesh fits, the slice does not
        VulkanSlicer gpu(VulkanOptions{"", true});
        gpu.set_mesh(m, s);
        Mesh got;
        ASSERT_NO_THROW(gpu.slice_time(layers, t, got));
        EXPECT_TRUE(same_mesh(got, want));
        EXPECT_EQ(gpu.out_of_memory_slices(), 1u);
        // A plane near the sphere's edge crosses few simplices: the GPU's.
        const Hyperplane edge = Hyperplane::axis(4, 0, 0.58);
        ASSERT_NO_THROW(gpu.slice(edge, got));
        EXPECT_GT(got.num_simplices(), 0u);
        EXPECT_TRUE(same_mesh(got, slice_mesh(m, edge, {.grid = s})));
        EXPECT_EQ(gpu.out_of_memory_slices(), 1u);
        EXPECT_EQ(gpu.cpu_slices(), 1u);
    }
    const OutOfMemoryAbove fault(4096);  // nor does the mesh
    VulkanSlicer gpu(VulkanOptions{"", true});
    gpu.set_mesh(m, s);
    for (double at : {t, s.coordinate(3, 1)}) {
        Mesh got;
        ASSERT_NO_THROW(gpu.slice_time(layers, at, got));
        EXPECT_TRUE(same_mesh(got, slice_time(m, s, layers, at))) << at;
    }
    EXPECT_EQ(gpu.out_of_memory_slices(), 2u);
    EXPECT_EQ(gpu.cpu_slices(), 2u);
}

}  // namespace
}  // namespace isohull
