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
layout(std430, set = 0, binding = 3) readonly buffer Before { uint8_t edge_before[]; };  // the word's mesh vertices before each vertex
layout(std430, set = 0, binding = 4) readonly buffer Local { uint vertex_local[]; };  // the words' counts, scanned
layout(std430, set = 0, binding = 5) readonly buffer Sums { uint64_t vertex_sums[]; };
layout(std430, set = 0, binding = 6) writeonly buffer Positions { float positions[]; };
layout(std430, set = 0, binding = 7) writeonly buffer EdgeOf { uint64_t edge_of_vertex[]; };

#define SIGN_WORDS_WRITER  // reads none
#include "sign_words.glsl"

// One invocation per mesh vertex of the slab (its vertices are numbered from 0): its sign word
// is the last one whose first id is at most the vertex's id (a binary search over the scanned
// counts, which grow with the word), its grid vertex the last of that word's vertices with at
// most that many mesh vertices before it in the word, its axis the right set bit of that
// vertex's mask. So the pass costs the mesh's size, not the grid's.
uint64_t first_id(uint w) { return vertex_sums[w / 1024] + vertex_local[w]; }

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint64_t id = i;
    const uint d = grid.dim, per_row = words_per_row();
    // Words of vertices the slab does not number count none (their masks are 0).
    uint lo = 0, hi = (grid.counted_end * vstride(d - 1) / axis_size(0)) * per_row;
    if (d == 1) hi = per_row;
    while (hi - lo > 1) {  // at most 32 steps; invariant: first_id(lo) <= id < first_id(hi)
        const uint mid = lo + (hi - lo) / 2;
        if (first_id(mid) <= id) lo = mid;
        else hi = mid;
    }
    const uint word = lo, row = word / per_row;
    const uint left = uint(id - first_id(word));  // mesh vertices of the word before this one
    const uint first = row * axis_size(0) + 32u * (word - row * per_row);
    uint b = 0, last = min(32u, axis_size(0) - 32u * (word - row * per_row));
    while (last - b > 1u) {  // the last b with edge_before <= left (they grow with b)
        const uint mid = (b + last) / 2u;
        if (uint(edge_before[first + mid]) <= left) b = mid;
        else last = mid;
    }
    const uint v = first + b;
    uint mask = uint(edge_mask[v]);
    for (uint k = left - uint(edge_before[v]); k > 0u; --k) mask &= mask - 1;  // drop the lower edges
    const uint a = findLSB(mask);
    uint coord[6];
    for (uint ax = 0; ax < d; ++ax) coord[ax] = vertex_coord(v, ax);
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
