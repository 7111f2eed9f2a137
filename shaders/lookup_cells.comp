#version 450
#extension GL_GOOGLE_include_directive : require
// count_simplices in 5D and 6D: each cell's case looked up in the compact table's sorted case
// list (binary search); then, as count_edges_and_simplices does with a full table, its entry
// there (its index + 1), its simplex count and whether it is active (packed). Case 0 is never
// listed: it has entry 0, the empty one.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Codes { uint64_t cell_code64[]; };
layout(std430, set = 0, binding = 2) readonly buffer Cases { uint64_t cases[]; };  // sorted, distinct
layout(std430, set = 0, binding = 3) readonly buffer Offsets { uint table_offsets[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Index { uint cell_code[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Packed { uint cell_packed[]; };  // see pack_cell

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint c = uint(i);
    const uint64_t code = cell_code64[c];
    uint n = 0, k = 0;
    if (code != 0ul) {
        uint lo = 0, hi = uint(dispatch.first);  // dispatch.first: the number of cases
        while (lo < hi) {  // at most 32 steps
            const uint mid = (lo + hi) / 2;
            if (cases[mid] < code) lo = mid + 1;
            else hi = mid;
        }
        k = lo + 1;  // entry 0 of the compact table is the empty one, for case 0
        n = table_offsets[k + 1] - table_offsets[k];
    }
    cell_code[c] = k;
    cell_packed[c] = pack_cell(n);
}
