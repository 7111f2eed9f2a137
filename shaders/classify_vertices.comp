#version 450
#extension GL_GOOGLE_include_directive : require
// classify_vertices: the sign of every grid vertex (negative, positive, missing), and whether any is
// missing (flags[0] bit 0).
#include "common.glsl"
#include "read_scalar.glsl"

layout(std430, set = 0, binding = 2) writeonly buffer Signs { uint8_t sign[]; };
layout(std430, set = 0, binding = 3) buffer Flags { uint flags[]; };

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint v = uint(dispatch.first + i);
    const uint s = sign_of(v);
    sign[v] = uint8_t(s);
    if (s == kMissing) atomicOr(flags[0], 1u);
}
