#version 450
#extension GL_GOOGLE_include_directive : require
// busy_rows, the list: the busy rows' indices, in order (from the scan of the busy flags).
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Busy { uint busy[]; };         // before the scan
layout(std430, set = 0, binding = 2) readonly buffer Local { uint busy_local[]; };  // scanned within blocks
layout(std430, set = 0, binding = 3) readonly buffer Sums { uint64_t busy_sums[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Rows { uint busy_rows[]; };

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint r = uint(i);
    if (busy[r] == 0u) return;
    busy_rows[uint(busy_sums[r / 1024] + busy_local[r])] = r;
}
