#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 2: per grid vertex, the mask of its +axis edges that carry a mesh vertex (bipolar, and
// in some cell without a missing vertex), and their count, the number to scan.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Signs { uint8_t sign[]; };
layout(std430, set = 0, binding = 2) readonly buffer Flags { uint flags[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Masks { uint8_t edge_mask[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Counts { uint vertex_count[]; };

// Whether the cell with lowest vertex `base` (coordinates c, possibly off the grid) exists and
// has no missing vertex.
bool cell_is_complete(int c[6]) {
    const uint d = grid.dim;
    uint base = 0;
    for (uint a = 0; a < d; ++a) {
        if (c[a] < 0 || uint(c[a]) + 1 >= axis_size(a)) return false;
        base += uint(c[a]) * vstride(a);
    }
    for (uint u = 0; u < (1u << d); ++u) {
        uint w = base;
        for (uint a = 0; a < d; ++a) w += ((u >> a) & 1u) * vstride(a);
        if (uint(sign[w]) == kMissing) return false;
    }
    return true;
}

void main() {
    if (outside_rows()) return;  // a row dispatch: see common.glsl
    uint ucoord[6];
    const uint v = row_start(row_index(), false, ucoord) + row_x();
    ucoord[0] = row_x();
    const uint d = grid.dim;
    const uint sv = uint(sign[v]);
    const bool has_missing = (flags[0] & 1u) != 0;
    uint mask = 0;
    if (sv != kMissing) {
        int coord[6];
        for (uint a = 0; a < 6; ++a) coord[a] = int(ucoord[a]);
        for (uint a = 0; a < d; ++a) {
            if (uint(coord[a]) + 1 >= axis_size(a)) continue;
            const uint other = uint(sign[v + vstride(a)]);
            if (other == kMissing || other == sv) continue;
            bool used = !has_missing;
            for (uint s = 0; !used && s < (1u << d); ++s) {
                if (((s >> a) & 1u) != 0) continue;
                int c[6] = coord;
                for (uint k = 0; k < d; ++k) c[k] -= int((s >> k) & 1u);
                used = cell_is_complete(c);
            }
            if (used) mask |= 1u << a;
        }
    }
    edge_mask[v] = uint8_t(mask);
    vertex_count[v] = bitCount(mask);
}
