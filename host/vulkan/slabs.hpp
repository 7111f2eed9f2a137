// How a grid is cut into slabs along its slowest axis, and what the shaders are told of one.
// Internal to host/vulkan.
//
// A slab owns layers [owned_begin, owned_end): their vertices and the cells above them. It
// also holds the layer below (the missing-data test of the cells there) and two above: layer
// owned_end's vertex ids, which the top cells use, need that layer's edges to the next.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <isohull/core/grid.hpp>

namespace isohull::gpu {

struct Slab {
    int64_t held_begin = 0, owned_begin = 0, owned_end = 0, held_end = 0;  // layers; held_end exclusive
    int64_t counted_end = 0;  // vertices of layers [owned_begin, counted_end) are numbered
    GridShape shape;          // the held layers
    uint64_t grid_vertices() const { return static_cast<uint64_t>(shape.num_vertices()); }
    uint64_t cells() const { return static_cast<uint64_t>(shape.num_cells()); }
    uint64_t rows() const { return grid_vertices() / static_cast<uint64_t>(shape.size[0]); }  // of vertices, along axis 0
};

struct SlabPlan {
    int top = 0;  // the slowest axis
    int64_t layers = 0, layer_vertices = 1, owned_per_slab = 0;
    int slabs = 0;

    // As many layers a slab as keep every grid-sized buffer within `binding_limit` bytes.
    // Throws std::runtime_error when even four layers do not fit.
    static SlabPlan of(const GridShape& shape, size_t scalar_bytes, uint64_t binding_limit, const std::string& device_name);
    // The slab owning the layers from owned_begin on, up to owned_limit at most (a part of the
    // grid: an MPI rank's layers, VulkanExtractor::extract_slab).
    Slab slab(const GridShape& shape, int64_t owned_begin, int64_t owned_limit = INT64_MAX) const;
    // The slab's vertex where layer owned_end begins (its first vertex owned by the next slab).
    uint64_t owned_vertices_end(const Slab& s) const;
};

// The slab's values into `out`, dense with axis 0 fastest (a gather for strided views).
// field.data holds the layers from `data_first_layer` on (those the slab holds at least).
void copy_slab_values(const ScalarField& field, const SlabPlan& plan, const Slab& slab, void* out, int64_t data_first_layer = 0);

// shaders/common.glsl's uniform block Grid, std140.
struct alignas(16) GridParams {
    uint32_t dim;
    uint32_t pad;
    int64_t int_threshold;
    float float_threshold;
    float iso;
    double double_iso;
    uint32_t size[8];
    float origin[8];
    float spacing[8];
    uint32_t vstride[8];
    uint32_t cstride[8];
    uint32_t corner_offset[64];
    uint64_t vertex_base;   // the slab's first vertex id
    uint64_t linear_base;   // the slab's first grid vertex, as a linear index of the whole grid
    uint32_t z_offset;      // the slab's first layer on the slowest axis
    uint32_t owned_begin, owned_end;  // the layers whose vertices and cells the slab emits
    uint32_t counted_end;   // vertices in layers [owned_begin, counted_end) are counted
};
static_assert(offsetof(GridParams, size) == 32 && offsetof(GridParams, origin) == 64 && offsetof(GridParams, spacing) == 96 &&
              offsetof(GridParams, vstride) == 128 && offsetof(GridParams, cstride) == 160 && offsetof(GridParams, corner_offset) == 192 &&
              offsetof(GridParams, vertex_base) == 448 && sizeof(GridParams) == 480);

// The slab of `whole` as the shaders see it; the thresholds of core/threshold.hpp.
GridParams grid_params(const GridShape& whole, const SlabPlan& plan, const Slab& slab, double isovalue, uint64_t vertex_base);

}  // namespace isohull::gpu
