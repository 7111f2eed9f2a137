#version 450
#extension GL_GOOGLE_include_directive : require
// Compaction, one invocation per sign word (sign_words.glsl; with BUSY_ROWS, per word of the
// busy rows listed, the others having no active cell): the word's active cells, in cell order,
// each with its first simplex, at the word's place among the active cells (the scans of the
// words' active cells and simplices).
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Codes { uint cell_code[]; };  // table entry
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint table_offsets[]; };
layout(std430, set = 0, binding = 3) readonly buffer ActiveLocal { uint active_local[]; };  // scanned within blocks
layout(std430, set = 0, binding = 4) readonly buffer ActiveSums { uint64_t active_sums[]; };
layout(std430, set = 0, binding = 5) readonly buffer SimplexLocal { uint simplex_local[]; };
layout(std430, set = 0, binding = 6) readonly buffer SimplexSums { uint64_t simplex_sums[]; };
layout(std430, set = 0, binding = 7) writeonly buffer Cells { uvec2 active_cells[]; };  // (cell, first simplex)
#ifdef BUSY_ROWS
layout(std430, set = 0, binding = 8) readonly buffer Rows { uint busy_rows[]; };
#endif

#define SIGN_WORDS_WRITER  // reads none
#include "sign_words.glsl"

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint per_row = words_per_row(), words = uint(dispatch.first);  // dispatch.first: the slab's words
#ifdef BUSY_ROWS
    const uint listed = uint(i) / per_row, row = busy_rows[listed], k = uint(i) - listed * per_row;
#else
    const uint row = uint(i) / per_row, k = uint(i) - row * per_row;
#endif
    const uint word = row * per_row + k;
    uint64_t slot = active_sums[word / 1024] + active_local[word];
    // The word's count is the next word's first slot less its own (the last word's: the total).
    const uint next = word + 1;
    const uint64_t end = next == words ? active_sums[(next + 1023) / 1024] : active_sums[next / 1024] + active_local[next];
    if (end == slot) return;  // no active cell
    uint coord[6], first, cell_first;
    const uint cells = word_cells(row, k, coord, first, cell_first);
    uint64_t simplex = simplex_sums[word / 1024] + simplex_local[word];
    for (uint rest = cells; rest != 0u; rest &= rest - 1u) {
        const uint c = cell_first + uint(findLSB(rest));
        const uint code = cell_code[c];
        const uint n = table_offsets[code + 1] - table_offsets[code];
        if (n == 0u) continue;  // inactive (a cell touching NaN has case 0)
        active_cells[uint(slot++)] = uvec2(c, uint(simplex));
        simplex += n;
    }
}
