#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 3, 5D and 6D: per cell only its 64-bit case (0 for a cell touching a missing vertex).
// The host collects the distinct cases, fills their lazy table entries and uploads a compact
// table of them for lookup_cells.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Signs { uint8_t sign[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Codes { uint64_t cell_code64[]; };

void main() {
    if (outside_rows()) return;  // a row dispatch over the cells: see common.glsl
    uint coord[6];
    const uint base = row_start(row_index(), true, coord) + row_x();
    const uint c = row_index() * uint(dispatch.count) + row_x();
    const uint d = grid.dim;
    uint64_t code = 0;
    bool complete = true;
    for (uint u = 0; u < (1u << d); ++u) {
        uint w = base;
        for (uint a = 0; a < d; ++a) w += ((u >> a) & 1u) * vstride(a);
        const uint s = uint(sign[w]);
        complete = complete && s != kMissing;
        code |= uint64_t(s & 1u) << u;
    }
    cell_code64[c] = complete ? code : 0ul;
}
