#version 450
#extension GL_GOOGLE_include_directive : require
// place_vertices: the mesh vertices on the grid vertices' marked edges, in edge order: linear
// interpolation in float, t = (iso - a) / (b - a), position = origin + spacing * (index + t),
// the CPU's formula operation for operation (`precise`: no fused multiply-add). The division
// is done in double and rounded to float: a double quotient of two floats rounds to the
// correctly rounded float quotient, which Vulkan's float division does not promise.
#include "common.glsl"
#include "read_scalar.glsl"

layout(std430, set = 0, binding = 2) readonly buffer Masks { uint8_t edge_mask[]; };
layout(std430, set = 0, binding = 3) readonly buffer Local { uint vertex_local[]; };
layout(std430, set = 0, binding = 4) readonly buffer Sums { uint64_t vertex_sums[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Positions { float positions[]; };
layout(std430, set = 0, binding = 6) writeonly buffer EdgeOf { uint64_t edge_of_vertex[]; };

// One invocation per mesh vertex of the slab (its vertices are numbered from 0): its grid
// vertex is the last one whose first id is at most the vertex's id (a binary search over the
// scanned counts, which grow with the vertex index), its axis the right set bit of that grid
// vertex's mask. So the pass costs the mesh's size, not the grid's.
uint64_t first_id(uint v) { return vertex_sums[v / 1024] + vertex_local[v]; }

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint64_t id = i;
    const uint d = grid.dim;
    const uint layer_vertices = vstride(d - 1);
    // The slab's own vertices, and those of layer owned_end where they are asked for (an MPI
    // rank's last slab: the positions of the next rank's first vertices, which its cells name).
    uint lo = grid.owned_begin * layer_vertices, hi = grid.counted_end * layer_vertices;
    while (hi - lo > 1) {  // at most 32 steps; invariant: first_id(lo) <= id < first_id(hi)
        const uint mid = lo + (hi - lo) / 2;
        if (first_id(mid) <= id) lo = mid;
        else hi = mid;
    }
    const uint v = lo;
    uint mask = uint(edge_mask[v]);
    for (uint64_t k = id - first_id(v); k > 0; --k) mask &= mask - 1;  // drop the lower edges
    const uint a = findLSB(mask);
    uint coord[6];
    for (uint b = 0; b < d; ++b) coord[b] = vertex_coord(v, b);
    coord[d - 1] += grid.z_offset;  // coordinates in the whole grid
    precise const float a_val = value_as_float(v);
    precise const float b_val = value_as_float(v + vstride(a));
    precise const float num = grid.iso - a_val;
    precise const float den = b_val - a_val;
    precise const float t = float(double(num) / double(den));
    for (uint k = 0; k < d; ++k) {
        precise float index = float(coord[k]);
        if (k == a) index = index + t;
        precise const float p = axis_origin(k) + axis_spacing(k) * index;
        positions[uint(id) * d + k] = p;
    }
    edge_of_vertex[uint(id)] = (grid.linear_base + v) * d + a;
}
