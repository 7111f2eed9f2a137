#version 450
#extension GL_GOOGLE_include_directive : require
// busy_rows, 1 of 2: per row of vertices (axis 0; rows are contiguous in linear order) whether
// all its vertices are negative, all positive, or neither (kMixedRow: mixed or missing). Rows are at most
// 65,535 vertices long here (the host trims only then: lavapipe stops longer loops).
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Signs { uint8_t sign[]; };
layout(std430, set = 0, binding = 2) writeonly buffer States { uint row_state[]; };

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint r = uint(i), n0 = axis_size(0);
    uint all = 3u, any = 0u;
    for (uint x = 0; x < n0; ++x) {
        const uint s = uint(sign[r * n0 + x]);
        all &= s;
        any |= s;
    }
    row_state[r] = all == any && any != kMissing ? any : kMixedRow;
}
