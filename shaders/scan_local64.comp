#version 450
#extension GL_GOOGLE_include_directive : require
// Scan, upper levels: the same as scan_local32 over 64-bit values (the block sums of the
// level below), in place, each block's total to sums[block].
#define WORKGROUP_SIZE 64
#include "common.glsl"
#include "scan.glsl"

layout(std430, set = 0, binding = 1) buffer Values { uint64_t values[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Sums { uint64_t sums[]; };

void main() {
    const uint64_t block = workgroup_index();
    const uint first = uint(block) * 1024 + gl_LocalInvocationID.x * kPerInvocation;
    uint64_t v[kPerInvocation];
    uint64_t own = 0;
    for (uint k = 0; k < kPerInvocation; ++k) {
        v[k] = first + k < dispatch.count ? values[first + k] : 0ul;
        own += v[k];
    }
    uint64_t total;
    uint64_t running = workgroup_exclusive_scan(own, total);
    for (uint k = 0; k < kPerInvocation; ++k) {
        if (first + k < dispatch.count) values[first + k] = running;
        running += v[k];
    }
    if (gl_LocalInvocationID.x == 0) sums[uint(block)] = total;
}
