#version 450
#extension GL_GOOGLE_include_directive : require
// busy_rows, 2 of 2: a row is busy unless it and the rows its cells reach (the next row along
// each combination of the other axes, where the grid goes on) share one uniform sign: then it
// has no mesh vertex and no active cell, and classification skips it (its outputs are zero).
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer States { uint row_state[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Busy { uint busy[]; };
layout(std430, set = 0, binding = 3) writeonly buffer BusyCopy { uint busy_local[]; };  // scanned next

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint r = uint(i), d = grid.dim, n0 = axis_size(0);
    const uint s = row_state[r];
    bool quiet = s != kMixedRow;
    uint coord[6];
    uint rest = r;
    for (uint a = 1; a < d; ++a) {
        coord[a] = rest % axis_size(a);
        rest /= axis_size(a);
    }
    for (uint u = 1; quiet && u < (1u << (d - 1)); ++u) {  // subsets of axes 1..d-1
        uint other = r;
        bool exists = true;
        for (uint a = 1; a < d; ++a)
            if (((u >> (a - 1)) & 1u) != 0) {
                exists = exists && coord[a] + 1 < axis_size(a);
                other += vstride(a) / n0;
            }
        if (exists) quiet = row_state[other] == s;
    }
    busy[r] = quiet ? 0u : 1u;
    busy_local[r] = quiet ? 0u : 1u;
}
