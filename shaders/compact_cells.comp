#version 450
#extension GL_GOOGLE_include_directive : require
// Compaction: the active cells' indices, in cell order. Runs after the active flags' scan and
// before the simplex counts' scan, so a cell's count still says whether it is active.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Counts { uint simplex_count[]; };
layout(std430, set = 0, binding = 2) readonly buffer ActiveLocal { uint active_local[]; };  // scanned within blocks
layout(std430, set = 0, binding = 3) readonly buffer ActiveSums { uint64_t active_sums[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Cells { uint active_cells[]; };

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint c = uint(dispatch.first + i);
    if (simplex_count[c] == 0u) return;
    active_cells[uint(active_sums[c / 1024] + active_local[c])] = c;
}
