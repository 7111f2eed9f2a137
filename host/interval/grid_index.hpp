// Grid vertex indices from linear ones, for the interval volume's passes over grid edges.
// Internal to isohull::interval.
#pragma once

#include <array>
#include <cstdint>

#include <isohull/core/grid.hpp>

namespace isohull::interval_detail {

using Index = std::array<int64_t, kMaxGridDim>;

// The index of linear vertex number `linear` of g, axis 0 fastest.
inline Index grid_index(const GridShape& g, uint64_t linear) {
    Index index{};
    for (int a = 0; a < g.dim; ++a) {
        index[a] = static_cast<int64_t>(linear % static_cast<uint64_t>(g.size[a]));
        linear /= static_cast<uint64_t>(g.size[a]);
    }
    return index;
}

}  // namespace isohull::interval_detail
