// Sign words: classify_vertices packs each row of vertices (along axis 0; rows are contiguous
// in linear order) into ceil(n0 / 32) words, vertex x of the row at bit x % 32 of word x / 32.
// A word's x holds the positive vertices, its y the missing ones (NaN, ±inf; never positive);
// bits past the row's end are 0. The passes after classification count a word at a time: its
// mesh vertices, simplices and active cells are one value each, scanned; each vertex keeps its
// edge mask and the mesh vertices of its word before it (edge_before), a byte each. A byte a vertex would be 8 to 32 times the memory traffic and,
// on lavapipe, 32 times the invocations of classify_vertices. Include after common.glsl and the
// declaration of `sign_word[]` (uvec2) in the including shader.

uint words_per_row() { return (axis_size(0) + 31u) >> 5; }

// lavapipe ends an invocation's loops once they have run 65,535 iterations in all, nested ones
// included: the row arithmetic below is tabled once (init_rows) rather than looped per corner.
uint row_strides[6];  // rows between a row and the next along axis a (1 <= a < dim)
uint corner_rows[32];  // rows between a cell's lowest vertex and its corner 2 s (s: axes 1.. as bits 0..)

// Fills the tables: call first in a shader that uses corner_row or row_stride.
void init_rows() {
    row_strides[0] = 0u;
    row_strides[1] = 1u;
    for (uint a = 2u; a < grid.dim; ++a) row_strides[a] = row_strides[a - 1u] * axis_size(a - 1u);
    corner_rows[0] = 0u;
    for (uint s = 1u; s < (1u << (grid.dim - 1u)); ++s) corner_rows[s] = corner_rows[s & (s - 1u)] + row_strides[uint(findLSB(s)) + 1u];
}

uint row_stride(uint a) { return row_strides[a]; }

// The row of corner u of a cell whose lowest vertex lies in row `row` (u's bits 1.. are the
// axes above 0); its axis-0 coordinate is the vertex's plus u's bit 0.
uint corner_row(uint row, uint u) { return row + corner_rows[u >> 1]; }

// The low n bits.
uint low_bits(uint n) { return n >= 32u ? ~0u : (1u << n) - 1u; }

// Word k of row `row`: the coordinates of its first vertex (coord[0] = 32 k) and that vertex's
// linear index; returns the cells whose lowest vertices are the word's (bit b: vertex 32 k + b;
// a cell exists where the grid goes on along every axis), the first one's index in cell_first.
uint word_cells(uint row, uint k, out uint coord[6], out uint first, out uint cell_first) {
    const uint x0 = 32u * k;
    first = row_start_of(row, coord) + x0;
    coord[0] = x0;
    bool row_has_cells = true;
    cell_first = x0;
    for (uint a = 1u; a < grid.dim; ++a) {
        row_has_cells = row_has_cells && coord[a] + 1u < axis_size(a);
        cell_first += coord[a] * cstride(a);
    }
    return row_has_cells ? low_bits(axis_size(0) - 1u - min(x0, axis_size(0) - 1u)) : 0u;
}

#ifndef SIGN_WORDS_WRITER  // classify_vertices, which only writes them
// The sign of vertex x of row `row` (kNegative, kPositive, kMissing).
uint sign_at(uint row, uint x) {
    const uvec2 w = sign_word[row * words_per_row() + (x >> 5)];
    const uint b = x & 31u;
    return ((w.y >> b) & 1u) != 0u ? kMissing : (w.x >> b) & 1u;
}
#endif
