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
layout(std430, set = 0, binding = 3) readonly buffer Local { uint vertex_local[]; };  // the words' counts, scanned
layout(std430, set = 0, binding = 4) readonly buffer Sums { uint64_t vertex_sums[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Positions { float positions[]; };
layout(std430, set = 0, binding = 6) writeonly buffer EdgeOf { uint64_t edge_of_vertex[]; };

#define SIGN_WORDS_WRITER  // reads none
#include "sign_words.glsl"

#ifdef BUSY_ROWS
layout(std430, set = 0, binding = 7) readonly buffer Rows { uint busy_rows[]; };
#endif

// One invocation per sign word (of the busy rows listed, with BUSY_ROWS: the others have no
// mesh vertex): the mesh vertices on its vertices' marked edges, numbered from the word's first
// id in the order of (grid vertex, axis). Ids from dispatch.first on are not placed (a slab's
// top layer, counted for the ids its cells name, is the next slab's to place).
void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint d = grid.dim, n0 = axis_size(0), per_row = words_per_row();
#ifdef BUSY_ROWS
    const uint listed = uint(i) / per_row, row = busy_rows[listed], k = uint(i) - listed * per_row;
#else
    const uint row = uint(i) / per_row, k = uint(i) - row * per_row;
#endif
    const uint word = row * per_row + k;
    uint id = uint(vertex_sums[word / 1024] + vertex_local[word]);
    uint coord[6];
    const uint first = row_start_of(row, coord) + 32u * k;
    coord[d - 1] += grid.z_offset;  // coordinates in the whole grid (in 1D, axis 0 below)
    for (uint b = 0; b < min(32u, n0 - 32u * k) && id < uint(dispatch.first); ++b) {
        uint mask = uint(edge_mask[first + b]);
        if (mask == 0u) continue;
        const uint v = first + b;
        coord[0] = 32u * k + b + (d == 1 ? grid.z_offset : 0u);
        precise const float a_val = value_as_float(v);
        for (; mask != 0u && id < uint(dispatch.first); mask &= mask - 1u, ++id) {
            const uint a = findLSB(mask);
            precise const float b_val = value_as_float(v + vstride(a));
            precise const float num = grid.iso - a_val;
            precise const float den = b_val - a_val;
            precise const float t = float(double(num) / double(den));
            for (uint q = 0; q < d; ++q) {
                precise float index = float(coord[q]);
                if (q == a) index = index + t;
                precise const float p = axis_origin(q) + axis_spacing(q) * index;
                positions[id * d + q] = p;
            }
            edge_of_vertex[id] = (grid.linear_base + v) * d + a;
        }
    }
}
