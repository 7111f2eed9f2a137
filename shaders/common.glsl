// Shared by every isohull compute shader: 256 invocations a workgroup, dispatched as a 2D grid
// of workgroups (maxComputeWorkGroupCount is 65,535 per dimension), and the grid description.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_8bit_storage : require

#ifndef WORKGROUP_SIZE
#define WORKGROUP_SIZE 256  // the scans use fewer (see scan.glsl)
#endif
layout(local_size_x = WORKGROUP_SIZE) in;

// The number of elements this dispatch covers and the first of them.
layout(push_constant) uniform Dispatch {
    uint64_t count;
    uint64_t first;
} dispatch;

uint64_t workgroup_index() { return uint64_t(gl_WorkGroupID.y) * gl_NumWorkGroups.x + gl_WorkGroupID.x; }
uint64_t invocation_index() { return workgroup_index() * WORKGROUP_SIZE + gl_LocalInvocationID.x; }

#ifndef NO_GRID  // the slicing passes bind their own block (slice.glsl)
// The grid, as the host fills it (host/vulkan/slabs.hpp, struct GridParams).
layout(std140, set = 0, binding = 0) uniform Grid {
    uint dim;
    uint pad;
    int64_t int_threshold; // integer fields: positive iff value >= int_threshold
    float float_threshold; // f32 fields: positive iff value >= float_threshold
    float iso;             // the isovalue as a float (vertex interpolation)
    double double_iso;     // f64 fields: positive iff value >= double_iso
    uvec4 size_lo;         // vertices per axis 0..3
    uvec4 size_hi;         // axes 4..5
    vec4 origin_lo, origin_hi;
    vec4 spacing_lo, spacing_hi;
    uvec4 vstride_lo;      // linear vertex strides (32-bit: see below)
    uvec4 vstride_hi;
    uvec4 cstride_lo;      // linear cell strides (cells per axis = size - 1)
    uvec4 cstride_hi;
    uvec4 corner_offset[16];  // corner u of a cell (bit a of u: +1 on axis a): its offset from the lowest vertex
    // A slab of a larger grid (host/vulkan/slabs.hpp): the grid above is the slab.
    uint64_t vertex_base;     // the id of the slab's first own mesh vertex
    uint64_t linear_base;     // the slab's vertex 0 as a linear index of the whole grid
    uint z_offset;            // the slab's layer 0 on the slowest axis, in the whole grid
    uint owned_begin;         // layers [owned_begin, owned_end) on the slowest axis: the slab's own
    uint owned_end;           //   vertices and cells (the cells above those vertices)
    uint counted_end;         // vertices of layers [owned_begin, counted_end) are numbered
} grid;



uint axis_size(uint a) { return a < 4 ? grid.size_lo[a] : grid.size_hi[a - 4]; }
uint vstride(uint a) { return a < 4 ? grid.vstride_lo[a] : grid.vstride_hi[a - 4]; }
uint cstride(uint a) { return a < 4 ? grid.cstride_lo[a] : grid.cstride_hi[a - 4]; }
float axis_origin(uint a) { return a < 4 ? grid.origin_lo[a] : grid.origin_hi[a - 4]; }
float axis_spacing(uint a) { return a < 4 ? grid.spacing_lo[a] : grid.spacing_hi[a - 4]; }

// Vertex signs, as on the CPU (core/threshold.hpp): negative, positive, missing (NaN).
const uint kNegative = 0u, kPositive = 1u, kMissing = 2u;
// Row states (summarize_rows): all negative, all positive (kNegative, kPositive), or neither:
// mixed, or with a missing vertex.
const uint kMixedRow = 2u;

// Buffer indices are 32-bit (GLSL's rule): a grid vertex or cell is a uint within its binding,
// and a binding stays within maxStorageBufferRange (at most 4 GiB); so are the grid's strides
// (64-bit division is emulated, and slow, on many devices). Mesh ids are 64-bit.

// The coordinates on axes first_axis.. of the row whose index over those axes is r (coord[]
// zeroed before), added to base as a linear vertex index.
uint row_coords(uint r, uint first_axis, uint base, inout uint coord[6]) {
    for (uint a = first_axis; a < grid.dim; ++a) {
        coord[a] = r % axis_size(a);
        r /= axis_size(a);
        base += coord[a] * vstride(a);
    }
    return base;
}

// The coordinates of row r of vertices (along axis 0; coord[0] = 0) and its first vertex.
uint row_start_of(uint r, out uint coord[6]) {
    for (uint a = 0; a < 6; ++a) coord[a] = 0;
    return row_coords(r, 1, 0, coord);
}

#endif  // NO_GRID
