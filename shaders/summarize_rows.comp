#version 450
#extension GL_GOOGLE_include_directive : require
// busy_rows, 1 of 2: per row of vertices (axis 0) whether all its vertices are negative, all
// positive, or neither (kMixedRow: mixed or missing), from its sign words. Rows are at most
// 65,535 vertices long here (the host trims only then: lavapipe stops long loops).
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer SignWords { uvec2 sign_word[]; };
layout(std430, set = 0, binding = 2) writeonly buffer States { uint row_state[]; };

#include "sign_words.glsl"

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const uint r = uint(i), n0 = axis_size(0), per_row = words_per_row();
    uint positive = 0u, negative = 0u, missing = 0u;
    for (uint k = 0u; k < per_row; ++k) {
        const uvec2 w = sign_word[r * per_row + k];
        const uint tail = n0 - 32u * k;  // vertices in this word and after it
        const uint valid = tail >= 32u ? ~0u : (1u << tail) - 1u;
        positive |= w.x;
        missing |= w.y;
        negative |= valid & ~(w.x | w.y);
    }
    row_state[r] = missing != 0u ? kMixedRow : positive == 0u ? kNegative : negative == 0u ? kPositive : kMixedRow;
}
