// Every entry of the small tables, and random entries of cube 5 and 6, checked as patches.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include <isohull/tables/patch.hpp>
#include "patch_checks.hpp"

namespace isohull::tables {
namespace {

using testing::check_patch;
using testing::CheckOptions;

void check_all_entries(const Polytope& poly, bool pure, bool parity = true) {
    PatchGenerator gen(poly, PatchOptions{pure});
    const uint64_t entries = uint64_t(1) << poly.num_vertices();
    for (uint64_t l = 0; l < entries; ++l) {
        CheckOptions opt;
        opt.parity = parity;
        opt.complemented = gen.takes_complement({&l, 1});
        opt.seed = l;
        const std::string failure = check_patch(poly, {&l, 1}, gen.patch(l), opt);
        ASSERT_EQ(failure, "") << poly.description() << (pure ? " pure" : "") << " labeling " << l;
    }
}

// Random labelings split over two threads; the parity test on every `parity_every`-th one.
void check_random_entries(const Polytope& poly, uint64_t count, uint64_t parity_every) {
    PatchGenerator gen(poly);
    std::vector<std::string> failures(2);
    auto work = [&](int part) {
        std::mt19937_64 rng(1234 + part);
        const uint32_t n = poly.num_vertices();
        for (uint64_t i = part; i < count; i += 2) {
            // Vary the density of positive vertices so both sparse and dense cases occur.
            const double p = 0.1 + 0.8 * static_cast<double>(rng() % 1000) / 1000.0;
            std::bernoulli_distribution coin(p);
            uint64_t l = 0;
            for (uint32_t v = 0; v < n; ++v) l |= static_cast<uint64_t>(coin(rng)) << v;
            CheckOptions opt;
            opt.parity = i % parity_every == 0;
            opt.complemented = gen.takes_complement({&l, 1});
            opt.seed = i;
            std::string f = check_patch(poly, {&l, 1}, gen.patch(l), opt);
            if (!f.empty()) {
                failures[part] = "labeling " + std::to_string(l) + ": " + f;
                return;
            }
        }
    };
    std::thread other(work, 1);
    work(0);
    other.join();
    EXPECT_EQ(failures[0], "");
    EXPECT_EQ(failures[1], "");
}

TEST(Patches, EveryCubeEntryUpTo4D) {
    for (int d = 1; d <= 4; ++d)
        for (bool pure : {false, true}) check_all_entries(make_cube(d), pure);
}

TEST(Patches, EverySimplexEntryUpTo8D) {
    for (int d = 1; d <= 8; ++d) check_all_entries(make_simplex(d), false);
}

TEST(Patches, EveryPyramidAndPrismEntryUpTo4D) {
    for (int d = 1; d <= 4; ++d) {
        check_all_entries(make_pyramid(d), false);
        check_all_entries(make_prism(d), false);
    }
}

TEST(Patches, CustomPolytopes) {
    // An irregular pentagon, an octahedron (not simple) and a 3D bipyramid over a triangle.
    check_all_entries(make_custom_polytope(2, {0, 0, 6, 0, 8, 4, 3, 7, -1, 3}), false);
    check_all_entries(make_custom_polytope(3, {2, 0, 0, -2, 0, 0, 0, 2, 0, 0, -2, 0, 0, 0, 2, 0, 0, -2}), false);
    check_all_entries(make_custom_polytope(3, {0, 0, 0, 4, 0, 0, 0, 4, 0, 1, 1, 3, 1, 1, -3}), false);
    // Found by tests/fuzz/fuzz_polytope: vertex 6's edge to vertex 3 is eight times longer than
    // its others, so the checker's point a quarter of the way to its edges' midpoints was in
    // W+ for labeling 7 (the patch is right; the checker now moves its points nearer).
    check_all_entries(make_custom_polytope(3, {0, 4, 0, 0, 0, 4, 0, 0, 0, -7, -8, -8, -8, -8, -4, -8, -7, 1, 1, 3, 1}), true);
}

// Coordinates too large for int64 orientation tests take the GMP path; scaling a polytope
// changes no patch.
TEST(Patches, MultiprecisionPathMatchesScaledPolytope) {
    const std::vector<int64_t> bipyramid = {0, 0, 0, 4, 0, 0, 0, 4, 0, 1, 1, 3, 1, 1, -3};
    std::vector<int64_t> scaled = bipyramid;
    for (auto& c : scaled) c *= int64_t(1) << 37;
    const Polytope small = make_custom_polytope(3, bipyramid), big = make_custom_polytope(3, scaled);
    EXPECT_EQ(small.edges, big.edges);
    PatchGenerator a(small), b(big);
    for (uint64_t l = 0; l < 32; ++l) {
        ASSERT_EQ(a.patch(l), b.patch(l)) << l;
        ASSERT_EQ(check_patch(big, {&l, 1}, b.patch(l)), "") << l;
    }
    std::vector<uint64_t> all(32);
    for (uint64_t l = 0; l < 32; ++l) all[l] = l;
    const auto batch = b.patches(all);
    for (uint64_t l = 0; l < 32; ++l) EXPECT_EQ(batch[l], a.patch(l));
}

TEST(Patches, RandomCube5Entries) { check_random_entries(make_cube(5), 10000, 5); }

TEST(Patches, RandomCube6Entries) { check_random_entries(make_cube(6), 10000, 20); }

// The checker itself must reject broken patches.
TEST(PatchChecks, RejectBrokenPatches) {
    const Polytope cube = make_cube(3);
    PatchGenerator gen(cube);
    const uint64_t l = 0b00010111;  // four positive vertices around vertex 0
    Patch good = gen.patch(l);
    ASSERT_EQ(check_patch(cube, {&l, 1}, good), "");
    ASSERT_GE(good.size(), 2u);

    Patch missing = good;
    missing.edges.resize(missing.edges.size() - 3);
    EXPECT_NE(check_patch(cube, {&l, 1}, missing), "");

    Patch flipped = good;
    std::swap(flipped.edges[0], flipped.edges[1]);
    EXPECT_NE(check_patch(cube, {&l, 1}, flipped), "");

    Patch all_flipped = good;
    for (size_t s = 0; s < all_flipped.size(); ++s) std::swap(all_flipped.edges[3 * s], all_flipped.edges[3 * s + 1]);
    EXPECT_NE(check_patch(cube, {&l, 1}, all_flipped), "");

    Patch duplicate = good;
    duplicate.edges.insert(duplicate.edges.end(), good.edges.begin(), good.edges.begin() + 3);
    EXPECT_NE(check_patch(cube, {&l, 1}, duplicate), "");

    const uint64_t other = 0b00000001;
    EXPECT_NE(check_patch(cube, {&other, 1}, good), "");  // the wrong labeling's patch
}

}  // namespace
}  // namespace isohull::tables
