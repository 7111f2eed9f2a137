#version 450
#extension GL_GOOGLE_include_directive : require
// write_simplices: per active cell, its table entry's simplices, each table edge mapped to the mesh
// vertex on it: the id of the first vertex of the edge's lower grid vertex (its word's first id
// plus the mesh vertices of the word's vertices before it) plus its marked edges on lower axes.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Cells { uvec2 active_cells[]; };  // (cell, first simplex)
layout(std430, set = 0, binding = 2) readonly buffer Codes { uint cell_code[]; };
layout(std430, set = 0, binding = 3) readonly buffer Offsets { uint table_offsets[]; };
layout(std430, set = 0, binding = 4) readonly buffer Indices { uint8_t table_edges[]; };
// Per cube edge: its lower corner's offset from the cell's lowest vertex (unused here), the
// mask of the axes below its own, and the lower corner (bit a: +1 on axis a).
struct CubeEdge {
    int64_t offset;
    uint below;
    uint corner;
};
layout(std430, set = 0, binding = 5) readonly buffer Edges { CubeEdge cube_edges[]; };
layout(std430, set = 0, binding = 6) readonly buffer Masks { uint8_t edge_mask[]; };
layout(std430, set = 0, binding = 7) readonly buffer Before { uint8_t edge_before[]; };  // the word's mesh vertices before each vertex
layout(std430, set = 0, binding = 8) readonly buffer VertexLocal { uint vertex_local[]; };  // the words' counts, scanned
layout(std430, set = 0, binding = 9) readonly buffer VertexSums { uint64_t vertex_sums[]; };
layout(std430, set = 0, binding = 10) writeonly buffer Simplices { uint simplices[]; };

#define SIGN_WORDS_WRITER  // reads none
#include "sign_words.glsl"

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    init_rows();
    const uvec2 entry = active_cells[uint(dispatch.first + i)];
    const uint c = entry.x, d = grid.dim, n0 = axis_size(0), per_row = words_per_row();
    // The cell's lowest vertex as (row, x).
    uint row = 0, rest = c / (n0 - 1);
    const uint x = c - rest * (n0 - 1);
    for (uint a = 1; a < d; ++a) {
        const uint cells_a = axis_size(a) - 1;
        const uint next = rest / cells_a;
        row += (rest - next * cells_a) * row_stride(a);
        rest = next;
    }
    const uint code = cell_code[c];
    const uint begin = table_offsets[code] * d, end = table_offsets[code + 1] * d;
    uint out_at = entry.y * d;
    for (uint e = begin; e < end; ++e) {
        const CubeEdge ce = cube_edges[uint(table_edges[e])];
        const uint vx = x + (ce.corner & 1u), word = corner_row(row, ce.corner) * per_row + (vx >> 5);
        const uint v = corner_row(row, ce.corner) * n0 + vx;
        const uint64_t id = grid.vertex_base + vertex_sums[word / 1024] + vertex_local[word] + uint(edge_before[v]) +
                            bitCount(uint(edge_mask[v]) & ce.below);
        simplices[out_at++] = uint(id);
    }
}
