#version 450
#extension GL_GOOGLE_include_directive : require
// Scan, down the levels: adds each block's scanned sum to the block's 64-bit values.
#include "common.glsl"

layout(std430, set = 0, binding = 1) buffer Values { uint64_t values[]; };
layout(std430, set = 0, binding = 2) readonly buffer Sums { uint64_t sums[]; };

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    values[uint(i)] += sums[uint(i / 1024)];
}
