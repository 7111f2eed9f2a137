#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 3: per cell, its case (bit u set when corner u is positive; corner u is the cell's
// lowest vertex plus the axes of u's bits), its simplex count from the table, and whether it
// is active. A cell with a missing vertex has no simplices.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Signs { uint8_t sign[]; };
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint table_offsets[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Codes { uint cell_code[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Counts { uint simplex_count[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Active { uint active_flag[]; };

void main() {
    if (outside_rows()) return;  // a row dispatch over the cells: see common.glsl
    uint coord[6];
    const uint base = row_start(row_index(), true, coord) + row_x();
    const uint c = row_index() * uint(dispatch.count) + row_x();
    const uint d = grid.dim;
    uint code = 0;
    bool complete = true;
    for (uint u = 0; u < (1u << d); ++u) {
        uint w = base;
        for (uint a = 0; a < d; ++a) w += ((u >> a) & 1u) * vstride(a);
        const uint s = uint(sign[w]);
        complete = complete && s != kMissing;
        code |= (s & 1u) << u;
    }
    const uint n = complete ? table_offsets[code + 1] - table_offsets[code] : 0u;
    cell_code[c] = code;
    simplex_count[c] = n;
    active_flag[c] = n > 0 ? 1u : 0u;
}
