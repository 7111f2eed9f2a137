#include "slabs.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include <isohull/core/cell_table.hpp>
#include <isohull/core/threshold.hpp>

namespace isohull::gpu {

SlabPlan SlabPlan::of(const GridShape& shape, size_t scalar_bytes, uint64_t binding_limit, const std::string& device_name) {
    const int d = shape.dim;
    SlabPlan plan;
    plan.top = d - 1;
    plan.layers = shape.size[plan.top];
    int64_t layer_cells = 1;
    for (int a = 0; a < plan.top; ++a) {
        plan.layer_vertices *= shape.size[a];
        layer_cells *= std::max<int64_t>(shape.size[a] - 1, 0);
    }
    const uint64_t per_layer = static_cast<uint64_t>(plan.layer_vertices) * std::max<uint64_t>(scalar_bytes, 4);
    // The sign words, the largest array kept a word (8 bytes per 32 vertices of a row, rounded
    // up: more than 4 a vertex only for rows of one vertex). In 1D the row is the slab itself, a
    // word per 32 of its layers.
    const uint64_t per_word_layer =
        d == 1 ? 1 : static_cast<uint64_t>(plan.layer_vertices / shape.size[0]) * static_cast<uint64_t>((shape.size[0] + 31) / 32) * 8;
    // Cells of full tables carry 32-bit entries; lazy ones (5D, 6D) their 64-bit cases.
    const uint64_t per_cell_layer = static_cast<uint64_t>(layer_cells) * (d <= CellTable::kMaxFullDim ? 4 : 8);
    const int64_t fit = static_cast<int64_t>(binding_limit / std::max<uint64_t>({per_layer, per_word_layer, per_cell_layer, 1}));
    if (fit < 4 && plan.layers > fit)
        throw std::runtime_error("grid too large for " + device_name + ": one layer along axis " + std::to_string(plan.top) +
                                 " does not fit in a binding (" + std::to_string(binding_limit) + " bytes)");
    plan.owned_per_slab = std::max<int64_t>(1, fit - 3);  // room for the three layers held around
    plan.slabs = static_cast<int>((plan.layers + plan.owned_per_slab - 1) / plan.owned_per_slab);
    return plan;
}

Slab SlabPlan::slab(const GridShape& shape, int64_t owned_begin, int64_t owned_limit) const {
    Slab s;
    s.owned_begin = owned_begin;
    s.owned_end = std::min({layers, owned_begin + owned_per_slab, owned_limit});
    s.held_begin = std::max<int64_t>(owned_begin - 1, 0);
    s.held_end = std::min(layers, s.owned_end + 2);
    s.counted_end = std::min(s.owned_end + 1, layers);
    s.shape = shape;
    s.shape.size[top] = s.held_end - s.held_begin;
    return s;
}

uint64_t SlabPlan::owned_vertices_end(const Slab& s) const {
    return static_cast<uint64_t>(s.owned_end - s.held_begin) * static_cast<uint64_t>(layer_vertices);
}

void copy_slab_values(const ScalarField& f, const SlabPlan& plan, const Slab& slab, void* out, int64_t data_first_layer) {
    const GridShape& shape = f.shape;
    const int d = shape.dim, top = plan.top;
    const size_t scalar = scalar_type_size(f.type);
    const uint64_t n = slab.grid_vertices();
    auto* to = static_cast<std::byte*>(out);
    const auto* from = static_cast<const std::byte*>(f.data);
    bool dense = true;
    for (int a = 0, st = 1; a < d; st *= static_cast<int>(shape.size[a]), ++a) dense = dense && f.stride[a] == st;
    if (dense) {
        std::memcpy(to, from + static_cast<uint64_t>((slab.held_begin - data_first_layer) * plan.layer_vertices) * scalar, n * scalar);
        return;
    }
    std::array<int64_t, kMaxGridDim> c{};
    c[top] = slab.held_begin;
    for (uint64_t v = 0; v < n; ++v) {
        int64_t off = 0;
        for (int a = 0; a < d; ++a) off += (a == top ? c[a] - data_first_layer : c[a]) * f.stride[a];
        std::memcpy(to + v * scalar, from + off * static_cast<int64_t>(scalar), scalar);
        for (int a = 0; a < d && ++c[a] == (a == top ? slab.held_end : shape.size[a]); ++a) c[a] = a == top ? slab.held_begin : 0;
    }
}

GridParams grid_params(const GridShape& whole, const SlabPlan& plan, const Slab& slab, double isovalue, uint64_t vertex_base) {
    const int d = whole.dim;
    const GridShape& held = slab.shape;
    GridParams p{};
    p.dim = static_cast<uint32_t>(d);
    p.int_threshold = widened_integer_threshold(isovalue);
    p.float_threshold = Threshold<float>(isovalue).value;
    p.iso = static_cast<float>(isovalue);
    p.double_iso = isovalue;
    int64_t vs = 1, cs = 1;
    for (int a = 0; a < d; ++a) {
        p.size[a] = static_cast<uint32_t>(held.size[a]);
        p.origin[a] = static_cast<float>(whole.origin[a]);
        p.spacing[a] = static_cast<float>(whole.spacing[a]);
        p.vstride[a] = static_cast<uint32_t>(vs);
        p.cstride[a] = static_cast<uint32_t>(cs);
        vs *= held.size[a];
        cs *= std::max<int64_t>(held.size[a] - 1, 1);
    }
    for (uint32_t u = 0; u < (1u << d); ++u)
        for (int a = 0; a < d; ++a) p.corner_offset[u] += ((u >> a) & 1) * p.vstride[a];
    p.vertex_base = vertex_base;
    p.linear_base = static_cast<uint64_t>(slab.held_begin * plan.layer_vertices);
    p.z_offset = static_cast<uint32_t>(slab.held_begin);
    p.owned_begin = static_cast<uint32_t>(slab.owned_begin - slab.held_begin);
    p.owned_end = static_cast<uint32_t>(slab.owned_end - slab.held_begin);
    p.counted_end = static_cast<uint32_t>(slab.counted_end - slab.held_begin);
    return p;
}

}  // namespace isohull::gpu
