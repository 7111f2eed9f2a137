#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 4: the mesh vertices of every grid vertex's marked edges, in edge order: linear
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

void main() {
    if (outside_rows()) return;  // a row dispatch: see common.glsl
    uint coord[6];
    const uint v = row_start(row_index(), false, coord) + row_x();
    coord[0] = row_x();
    const uint layer = layer_of(coord);
    const uint mask = layer >= grid.owned_begin && layer < grid.owned_end ? uint(edge_mask[v]) : 0u;  // the slab's own
    if (mask == 0u) return;
    coord[grid.dim - 1] += grid.z_offset;  // coordinates in the whole grid
    const uint d = grid.dim;
    uint64_t id = vertex_sums[v / 1024] + vertex_local[v];
    precise const float a_val = value_as_float(v);
    for (uint a = 0; a < d; ++a) {
        if (((mask >> a) & 1u) == 0u) continue;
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
        ++id;
    }
}
