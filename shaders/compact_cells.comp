#version 450
#extension GL_GOOGLE_include_directive : require
// Compaction: the active cells' indices, in cell order, from the packed scan (see pack_cell).
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Codes { uint cell_code[]; };  // table entry
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint table_offsets[]; };
layout(std430, set = 0, binding = 3) readonly buffer Local { uint cell_local[]; };  // scanned within blocks
layout(std430, set = 0, binding = 4) readonly buffer Sums { uint64_t cell_sums[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Cells { uint active_cells[]; };

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint c = uint(i);
    const uint code = cell_code[c];
    if (table_offsets[code + 1] == table_offsets[code]) return;  // inactive (a cell touching NaN has case 0)
    active_cells[uint(cell_active_slot(cell_local[c], cell_sums[c / 1024]))] = c;
}
