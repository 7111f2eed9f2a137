#version 450
#extension GL_GOOGLE_include_directive : require
// Scan, first level: each workgroup turns a block of 1024 32-bit counts into their exclusive
// prefix sums within the block (in place) and writes the block's total to sums[block]. A
// value's global prefix sum is then its local one plus the scanned sums of its block.
#define WORKGROUP_SIZE 64
#include "common.glsl"
#include "scan.glsl"

layout(std430, set = 0, binding = 1) buffer Values { uint values[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Sums { uint64_t sums[]; };

void main() {
    const uint64_t block = workgroup_index();
    const uint first = uint(block) * 1024 + gl_LocalInvocationID.x * kPerInvocation;
    uint v[kPerInvocation];
    uint own = 0;
    for (uint k = 0; k < kPerInvocation; ++k) {
        v[k] = first + k < dispatch.count ? values[first + k] : 0u;
        own += v[k];
    }
    uint64_t total;
    uint running = uint(workgroup_exclusive_scan(uint64_t(own), total));
    for (uint k = 0; k < kPerInvocation; ++k) {
        if (first + k < dispatch.count) values[first + k] = running;
        running += v[k];
    }
    if (gl_LocalInvocationID.x == 0) sums[uint(block)] = total;
}
