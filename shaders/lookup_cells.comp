#version 450
#extension GL_GOOGLE_include_directive : require
// count_simplices in 5D and 6D, one invocation per sign word (sign_words.glsl): each of its
// cells' cases looked up in the compact table's sorted case list (binary search); then, as
// count_edges_and_simplices does with a full table, the cell's entry there (its index + 1),
// and the word's simplices and active cells. Case 0 is never listed: it has entry 0, the
// empty one.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Codes { uint64_t cell_code64[]; };
layout(std430, set = 0, binding = 2) readonly buffer Cases { uint64_t cases[]; };  // sorted, distinct
layout(std430, set = 0, binding = 3) readonly buffer Offsets { uint table_offsets[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Index { uint cell_code[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Simplices { uint word_simplices[]; };
layout(std430, set = 0, binding = 6) writeonly buffer Active { uint word_active[]; };

#define SIGN_WORDS_WRITER  // reads none
#include "sign_words.glsl"

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint word = uint(i), per_row = words_per_row();
    const uint row = word / per_row;
    uint coord[6], first, cell_first;
    const uint cells = word_cells(row, word - row * per_row, coord, first, cell_first);
    uint simplices = 0u, active_count = 0u;
    for (uint rest = cells; rest != 0u; rest &= rest - 1u) {
        const uint c = cell_first + uint(findLSB(rest));
        const uint64_t code = cell_code64[c];
        uint k = 0;
        if (code != 0ul) {
            uint lo = 0, hi = uint(dispatch.first);  // dispatch.first: the number of cases
            while (lo < hi) {  // at most 32 steps
                const uint mid = (lo + hi) / 2;
                if (cases[mid] < code) lo = mid + 1;
                else hi = mid;
            }
            k = lo + 1;  // entry 0 of the compact table is the empty one, for case 0
        }
        const uint n = table_offsets[k + 1] - table_offsets[k];
        cell_code[c] = k;
        simplices += n;
        active_count += n > 0u ? 1u : 0u;
    }
    word_simplices[word] = simplices;
    word_active[word] = active_count;
}
