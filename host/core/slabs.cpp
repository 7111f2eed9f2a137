#include <isohull/core/slabs.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace isohull {

std::vector<int64_t> split_layers(const GridShape& grid, int parts) {
    if (parts < 1) throw std::invalid_argument("slabs: " + std::to_string(parts) + " parts; give 1 or more");
    if (grid.num_cells() == 0) throw std::invalid_argument("slabs: the grid has no cells");
    const int64_t layers = grid.size[grid.dim - 1] - 1;
    std::vector<int64_t> b(static_cast<size_t>(parts) + 1);
    for (int k = 0; k <= parts; ++k) b[static_cast<size_t>(k)] = layers * k / parts;
    return b;
}

SlabReach slab_reach(const GridShape& grid, int64_t first_cell, int64_t end_cell) {
    const int64_t top = grid.size[grid.dim - 1] - 1;
    if (!(0 <= first_cell && first_cell <= end_cell && end_cell <= top))
        throw std::invalid_argument("slabs: cell layers [" + std::to_string(first_cell) + ", " + std::to_string(end_cell) + ") of " + std::to_string(top));
    return {std::max<int64_t>(first_cell - 1, 0), std::min(end_cell + 1, top)};
}

ScalarField layer_field(const GridShape& whole, const HeldLayers& held, int64_t first, int64_t last) {
    const int d = whole.dim;
    if (held.samples.shape.dim != d || first < held.first || last >= held.first + held.count() || first > last)
        throw std::invalid_argument("slabs: layers " + std::to_string(first) + " to " + std::to_string(last) + " are not among the " +
                                    std::to_string(held.count()) + " held from " + std::to_string(held.first));
    ScalarField f = held.samples;
    f.shape = whole;
    f.shape.size[d - 1] = last - first + 1;
    f.data = static_cast<const char*>(held.samples.data) + (first - held.first) * held.samples.stride[d - 1] * static_cast<int64_t>(scalar_type_size(f.type));
    return f;
}

std::vector<int64_t> balanced_layers(const std::vector<int64_t>& active, int64_t cells_per_layer, int parts) {
    if (parts < 1) throw std::invalid_argument("slabs: " + std::to_string(parts) + " parts; give 1 or more");
    const auto layers = static_cast<int64_t>(active.size());
    if (layers == 0) throw std::invalid_argument("slabs: the grid has no cells");
    std::vector<unsigned __int128> prefix(active.size() + 1, 0);
    for (size_t k = 0; k < active.size(); ++k)
        prefix[k + 1] = prefix[k] + static_cast<unsigned __int128>(cells_per_layer) + static_cast<unsigned __int128>(active[k]) * kActiveCellCost;
    std::vector<int64_t> b(static_cast<size_t>(parts) + 1, 0);
    b.back() = layers;
    for (int k = 1; k < parts; ++k) {
        // The boundary whose cost before it is nearest k / parts of the whole, not before the
        // previous boundary.
        const unsigned __int128 target = prefix.back() * static_cast<unsigned>(k) / static_cast<unsigned>(parts);
        auto at = static_cast<int64_t>(std::lower_bound(prefix.begin(), prefix.end(), target) - prefix.begin());
        if (at > 0 && target - prefix[static_cast<size_t>(at) - 1] < prefix[static_cast<size_t>(at)] - target) --at;
        b[static_cast<size_t>(k)] = std::clamp<int64_t>(at, b[static_cast<size_t>(k) - 1], layers);
    }
    return b;
}

void append_slab(Mesh& whole, const SlabMesh& slab) {
    if (whole.dim == 0) whole.dim = slab.mesh.dim;
    const uint64_t base = whole.num_vertices();
    whole.positions.insert(whole.positions.end(), slab.mesh.positions.begin(), slab.mesh.positions.end());
    whole.edge_of_vertex.insert(whole.edge_of_vertex.end(), slab.mesh.edge_of_vertex.begin(), slab.mesh.edge_of_vertex.end());
    for (const uint64_t v : slab.mesh.simplices) whole.simplices.push_back(base + v);
}

}  // namespace isohull
