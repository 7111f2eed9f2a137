// Patch volumes are invariant under the cube's symmetries (48 in 3D, 384 in 4D), although
// the canonical triangulations themselves are not.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include <isohull/tables/builtin.hpp>
#include "patch_checks.hpp"

namespace isohull::tables {
namespace {

void check_symmetry(int d, bool pure) {
    const Polytope cube = make_cube(d);
    const Table& t = builtin_cube_table(d, pure);
    std::vector<double> volume(t.num_entries());
    for (uint64_t l = 0; l < t.num_entries(); ++l) volume[l] = testing::patch_volume(cube, t.entry(l));
    const uint32_t n = 1u << d;
    std::vector<int> perm(d);
    std::iota(perm.begin(), perm.end(), 0);
    int symmetries = 0;
    do {
        for (uint32_t flip = 0; flip < n; ++flip) {
            ++symmetries;
            std::vector<uint32_t> image(n);
            for (uint32_t v = 0; v < n; ++v) {
                uint32_t w = 0;
                for (int i = 0; i < d; ++i) w |= (((v >> i) & 1u) ^ ((flip >> perm[i]) & 1u)) << perm[i];
                image[v] = w;
            }
            for (uint64_t l = 0; l < t.num_entries(); ++l) {
                uint64_t m = 0;
                for (uint32_t v = 0; v < n; ++v) m |= ((l >> v) & 1u) << image[v];
                ASSERT_NEAR(volume[l], volume[m], 1e-9 * (1 + volume[l])) << "labeling " << l << " and its image " << m;
            }
        }
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_EQ(symmetries, d == 3 ? 48 : 384);
}

TEST(Symmetry, Cube3VolumesInvariant) {
    check_symmetry(3, false);
    check_symmetry(3, true);
}

TEST(Symmetry, Cube4VolumesInvariant) {
    check_symmetry(4, false);
    check_symmetry(4, true);
}

TEST(Symmetry, VolumeDetectsADifferentPatch) {
    const Polytope cube = make_cube(3);
    const Table& t = builtin_cube_table(3);
    EXPECT_GT(std::abs(testing::patch_volume(cube, t.entry(1)) - testing::patch_volume(cube, t.entry(3))), 0.1);
}

}  // namespace
}  // namespace isohull::tables
