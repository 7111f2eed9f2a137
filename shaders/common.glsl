// Shared by every isohull compute shader: 256 invocations a workgroup, dispatched as a 2D grid
// of workgroups (maxComputeWorkGroupCount is 65,535 per dimension), and the grid description.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_8bit_storage : require

layout(local_size_x = 256) in;

// The number of elements this dispatch covers and the first of them.
layout(push_constant) uniform Dispatch {
    uint64_t count;
    uint64_t first;
} dispatch;

uint64_t workgroup_index() { return uint64_t(gl_WorkGroupID.y) * gl_NumWorkGroups.x + gl_WorkGroupID.x; }
uint64_t invocation_index() { return workgroup_index() * 256 + gl_LocalInvocationID.x; }

// The grid, as the host fills it (host/vulkan/vulkan_extract.cpp, struct GridParams).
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
    i64vec4 vstride_lo;    // linear vertex strides
    i64vec4 vstride_hi;
    i64vec4 cstride_lo;    // linear cell strides (cells per axis = size - 1)
    i64vec4 cstride_hi;
} grid;

uint axis_size(uint a) { return a < 4 ? grid.size_lo[a] : grid.size_hi[a - 4]; }
int64_t vstride(uint a) { return a < 4 ? grid.vstride_lo[a] : grid.vstride_hi[a - 4]; }
int64_t cstride(uint a) { return a < 4 ? grid.cstride_lo[a] : grid.cstride_hi[a - 4]; }
float axis_origin(uint a) { return a < 4 ? grid.origin_lo[a] : grid.origin_hi[a - 4]; }
float axis_spacing(uint a) { return a < 4 ? grid.spacing_lo[a] : grid.spacing_hi[a - 4]; }

// Vertex signs, as on the CPU: negative, positive, missing (NaN).
const uint kNegative = 0u, kPositive = 1u, kMissing = 2u;

// Coordinates of vertex v along axis a.
uint vertex_coord(uint v, uint a) { return uint((int64_t(v) / vstride(a)) % int64_t(axis_size(a))); }

// Buffer indices are 32-bit (GLSL's rule): a grid vertex or cell is a uint within its binding,
// and a binding stays within maxStorageBufferRange (at most 4 GiB). Mesh ids are 64-bit.
