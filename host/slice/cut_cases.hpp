// How a mesh simplex meets the plane, by the labeling of its vertices sorted by id: its crossed
// edges and the staircase pieces over them, with their signs. One table for both backends: the
// CPU slicer (slicer.cpp) reads it, and the Vulkan one uploads it (host/vulkan/slice_vulkan.cpp).
// Internal to isohull::slice.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <isohull/core/grid.hpp>
#include <isohull/slice/slice.hpp>

namespace isohull::slice_detail {

// Bit k of the mask is set when vertex k of the sorted order is above the plane.
struct CutCase {
    int p = 0, q = 0;        // vertices below and above
    int grouping_sign = 1;  // of the sorted order -> (below vertices, above vertices)
    std::array<std::array<uint8_t, 2>, 9> cell{};  // cell i * q + j: sorted positions of below i, above j
    int num_pieces = 0;                             // at most C(4, 2) = 6 (d = 6)
    std::array<std::array<uint8_t, kMaxGridDim - 1>, 6> pieces{};  // their cells, in path order
    std::array<int8_t, 6> piece_sign{};                            // the path's (-1)^(inversions + q - 1)
};

// The cases of a d-simplex (d vertices), indexed by mask; masks 0 and 2^d - 1 cross nothing.
std::vector<CutCase> cut_cases(int d);

// The sign a piece's (path, above vertex) simplex must have inside its mesh simplex for the
// piece to be oriented like the extraction: -det[F, m] (see slicer.cpp).
int wanted_sign(const Hyperplane& h);

}  // namespace isohull::slice_detail
