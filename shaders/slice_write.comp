#version 450
#extension GL_GOOGLE_include_directive : require
// write_pieces: each crossed simplex's kept pieces (their staircase paths, in order), each cell
// mapped to its edge's slice vertex, oriented like the CPU's: the first two vertices swapped
// where the path's sign, the column order's and the sorting's disagree with the wanted sign.
#include "slice.glsl"

layout(std430, set = 0, binding = 4) readonly buffer CrossingLocal { uint crossing_local[]; };
layout(std430, set = 0, binding = 5) readonly buffer CrossingSums { uint64_t crossing_sums[]; };
layout(std430, set = 0, binding = 6) readonly buffer PieceLocal { uint piece_local[]; };
layout(std430, set = 0, binding = 7) readonly buffer PieceSums { uint64_t piece_sums[]; };
layout(std430, set = 0, binding = 8) readonly buffer First { uint first[]; };
layout(std430, set = 0, binding = 9) readonly buffer SlotOf { uint slot_of[]; };
layout(std430, set = 0, binding = 10) readonly buffer VertexLocal { uint vertex_local[]; };
layout(std430, set = 0, binding = 11) readonly buffer VertexSums { uint64_t vertex_sums[]; };
layout(std430, set = 0, binding = 12) writeonly buffer Out { uint pieces_out[]; };

uint vertex_of(uint emission) {
    const uint x = first[slot_of[emission]];
    return uint(vertex_sums[x / 1024] + vertex_local[x]);
}

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const Sorted r = sort_simplex(slice.begin + i);
    if (!crossed(r)) return;
    const uint n = slice.dim - 1;
    const uint emitted = uint(crossing_sums[uint(i) / 1024] + crossing_local[uint(i)]);
    uint at = uint(piece_sums[uint(i) / 1024] + piece_local[uint(i)]) * n;
    const int column_sign = ((r.swaps & 1) != 0 ? -1 : 1) * (case_byte(r.mask, 2) != 0 ? -1 : 1);
    for (uint p = 0; p < num_pieces(r.mask); ++p) {
        if (repeated_piece(r, p)) continue;
        uint piece[5];
        for (uint m = 0; m < n; ++m) piece[m] = vertex_of(emitted + piece_cell(r.mask, p, m));
        const int sign = column_sign * (case_byte(r.mask, kPieceSignsAt + p) != 0 ? -1 : 1);
        if (n >= 2 && sign != slice.want_sign) {
            const uint t = piece[0];
            piece[0] = piece[1];
            piece[1] = t;
        }
        for (uint m = 0; m < n; ++m) pieces_out[at + m] = piece[m];
        at += n;
    }
}
