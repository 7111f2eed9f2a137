#version 450
#extension GL_GOOGLE_include_directive : require
// classify_vertices: the sign words of every row (sign_words.glsl), one invocation a word of 32
// vertices, and whether any vertex is missing (flags[0] bit 0).
#include "common.glsl"
#include "read_scalar.glsl"

layout(std430, set = 0, binding = 2) writeonly buffer SignWords { uvec2 sign_word[]; };
layout(std430, set = 0, binding = 3) buffer Flags { uint flags[]; };

#define SIGN_WORDS_WRITER
#include "sign_words.glsl"

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint w = uint(dispatch.first + i), per_row = words_per_row(), n0 = axis_size(0);
    const uint row = w / per_row, x0 = (w - row * per_row) * 32u;
    const uint first = row * n0 + x0, n = min(32u, n0 - x0);
    uint positive = 0u, missing = 0u;
    for (uint b = 0u; b < n; ++b) {
        const uint s = sign_of(first + b);
        positive |= (s == kPositive ? 1u : 0u) << b;
        missing |= (s == kMissing ? 1u : 0u) << b;
    }
    sign_word[w] = uvec2(positive, missing);
    if (missing != 0u) atomicOr(flags[0], 1u);
}
