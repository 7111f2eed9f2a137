#version 450
#extension GL_GOOGLE_include_directive : require
// write_simplices: per active cell, its table entry's simplices, each table edge mapped to the mesh
// vertex on it: the id of the first vertex of the edge's lower grid vertex plus its marked
// edges on lower axes.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Cells { uint active_cells[]; };
layout(std430, set = 0, binding = 2) readonly buffer Codes { uint cell_code[]; };
layout(std430, set = 0, binding = 3) readonly buffer CellLocal { uint cell_local[]; };  // packed scan, see pack_cell
layout(std430, set = 0, binding = 4) readonly buffer CellSums { uint64_t cell_sums[]; };
layout(std430, set = 0, binding = 5) readonly buffer Offsets { uint table_offsets[]; };
layout(std430, set = 0, binding = 6) readonly buffer Indices { uint8_t table_edges[]; };
// Per cube edge: its lower corner's offset from the cell's lowest vertex, and the mask of the
// axes below its own.
struct CubeEdge {
    int64_t offset;
    uint below;
    uint pad;
};
layout(std430, set = 0, binding = 7) readonly buffer Edges { CubeEdge cube_edges[]; };
layout(std430, set = 0, binding = 8) readonly buffer Masks { uint8_t edge_mask[]; };
layout(std430, set = 0, binding = 9) readonly buffer VertexLocal { uint vertex_local[]; };
layout(std430, set = 0, binding = 10) readonly buffer VertexSums { uint64_t vertex_sums[]; };
layout(std430, set = 0, binding = 11) writeonly buffer Simplices { uint simplices[]; };

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint c = active_cells[uint(dispatch.first + i)];
    const uint d = grid.dim;
    const uint base = cell_base(c);
    const uint code = cell_code[c];
    const uint begin = table_offsets[code] * d, end = table_offsets[code + 1] * d;
    uint out_at = uint(cell_first_simplex(cell_local[c], cell_sums[c / 1024])) * d;
    for (uint e = begin; e < end; ++e) {
        const CubeEdge ce = cube_edges[uint(table_edges[e])];
        const uint w = base + uint(ce.offset);
        const uint64_t id = grid.vertex_base + vertex_sums[w / 1024] + vertex_local[w] + bitCount(uint(edge_mask[w]) & ce.below);
        simplices[out_at++] = uint(id);
    }
}
