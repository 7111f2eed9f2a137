// Extracts a sphere through the installed headers and libraries and checks what came out:
// exact counts, a closed oriented surface, an interval volume (isohull::interval) and (with
// Vulkan) the same mesh from the GPU path.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <isohull/extractor.hpp>
#include <isohull/interval/interval_volume.hpp>
#include <isohull/tables/builtin.hpp>
#include <isohull/validate/mesh_checks.hpp>
#ifdef CONSUMER_VULKAN
#include <isohull/vulkan/extract_vulkan.hpp>
#endif

namespace {

int failures = 0;

void check(bool ok, const char* what) {
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what);
    failures += !ok;
}

}  // namespace

int main() {
    check(isohull::tables::builtin_cube_table(3).num_simplices() == 820, "the built-in 3D table has 820 triangles");

    isohull::GridShape shape;
    shape.dim = 3;
    shape.size = {40, 36, 32};
    std::vector<float> values(static_cast<size_t>(shape.num_vertices()));
    for (int64_t z = 0, i = 0; z < shape.size[2]; ++z)
        for (int64_t y = 0; y < shape.size[1]; ++y)
            for (int64_t x = 0; x < shape.size[0]; ++x, ++i) {
                const double p[3] = {x - 19.5, y - 17.5, z - 15.5};
                values[static_cast<size_t>(i)] = static_cast<float>(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
            }
    const auto field = isohull::ScalarField::dense(shape, isohull::ScalarType::f32, values.data());

    isohull::Extractor cpu({.backend = isohull::Backend::cpu, .cpu = {.threads = 2}});
    isohull::ExtractStats stats;
    const isohull::Mesh mesh = cpu.extract(field, {.isovalue = 12.25}, &stats);
    std::printf("%zu vertices, %zu triangles, %lld active cells\n", mesh.num_vertices(), mesh.num_simplices(),
                static_cast<long long>(stats.active_cells));
    check(mesh.num_vertices() == 2808 && mesh.num_simplices() == 5612, "the sphere's counts: one vertex per bipolar edge (2,808, counted by numpy), V - E + F = 2");
    const isohull::MeshReport report = isohull::validate_mesh(mesh, shape);
    check(report.ok() && report.boundary_ridges == 0 && report.euler_characteristic == 2, "a closed oriented surface of genus 0");

    // The shell 10 <= r <= 12: bounded by the two spheres alone, of about the balls' volume
    // difference.
    const std::vector<double> levels{10, 12};
    const isohull::SolidMesh shell = isohull::interval_volume(cpu, field, levels);
    const isohull::SolidMeshReport solid = isohull::validate_solid_mesh(shell, isohull::interval_grid(shape, 2));
    const double exact = 4 * M_PI / 3 * (12 * 12 * 12 - 10 * 10 * 10);
    std::printf("%zu tetrahedra, volume %.3f (exact %.3f), %lld negative, %lld zero%s%s\n", shell.num_simplices(), solid.volume, exact,
                static_cast<long long>(solid.negative_volume), static_cast<long long>(solid.zero_volume), solid.ok() ? "" : ": ", solid.problem.c_str());
    // (A few slivers may fold over: see interval_volume.hpp.)
    check(solid.lifted.ok() && solid.other_boundary_ridges == 0 && solid.first_layer_ridges > 0 && solid.last_layer_ridges > 0,
          "the interval volume is a manifold shell bounded by its two spheres");
    check(std::abs(solid.volume - exact) < 0.02 * exact, "the shell's volume within 2% of 4 pi / 3 (12^3 - 10^3)");

#ifdef CONSUMER_VULKAN
    isohull::VulkanExtractor gpu;
    isohull::Mesh same;
    gpu.extract(field, {.isovalue = 12.25}, same);
    check(same.simplices == mesh.simplices && same.positions.size() == mesh.positions.size() &&
              std::memcmp(same.positions.data(), mesh.positions.data(), mesh.positions.size() * sizeof(float)) == 0,
          "the Vulkan backend gives the same mesh");
#endif
    return failures == 0 ? 0 : 1;
}
