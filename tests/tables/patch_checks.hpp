// Independent checks of one table entry against the paper's claims (Lemma 2, Theorems 1-3),
// written without the generator's hull code so that they can catch its mistakes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <isohull/tables/patch.hpp>
#include <isohull/tables/polytope.hpp>

namespace isohull::tables::testing {

struct CheckOptions {
    // The exact parity test of separation (segments between vertex corners); the cheaper
    // halfspace test always runs.
    bool parity = true;
    // Which side's hull the patch bounds: the negative side for complemented entries.
    bool complemented = false;
    uint64_t seed = 1;
};

// Empty when the patch passes: its simplices are distinct and non-degenerate; its vertices
// are exactly the bipolar edges; it is a (d-1)-pseudo-manifold whose boundary lies in the
// polytope's facets; orientation is consistent across every interior ridge and points out
// of the hull side; and it separates the positive from the negative vertices. Otherwise the
// first failure, in words.
std::string check_patch(const Polytope& poly, std::span<const uint64_t> labeling, const Patch& patch, const CheckOptions& opt = {});

// The patch's (d-2)-simplices that lie in the cube facet x_axis = 2 * side, each as the
// sorted edge indices of the (d-1)-cube on that facet (vertex bit `axis` removed).
std::vector<std::vector<uint32_t>> restrict_to_cube_facet(const Polytope& cube, const Patch& patch, int axis, int side);

// The labeling of a cube facet (x_axis = 2 * side) as a (d-1)-cube labeling.
uint64_t cube_facet_labeling(int dim, uint64_t labeling, int axis, int side);

// Sum of the (d-1)-volumes of the patch's simplices with their vertices at edge midpoints.
double patch_volume(const Polytope& poly, const Patch& patch);

}  // namespace isohull::tables::testing
