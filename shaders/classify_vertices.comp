#version 450
#extension GL_GOOGLE_include_directive : require
#ifdef BALLOT
#extension GL_KHR_shader_subgroup_ballot : require
#endif
// classify_vertices: the sign words of every row (sign_words.glsl), and whether any vertex is
// missing (flags[0] bit 0), in one of two ways (the host picks by the device's subgroup size):
// - BALLOT (subgroups of 32 lanes or more: GPUs): a workgroup makes 256 consecutive words. Each
//   of 32 steps reads the next 8 of them, a vertex an invocation, so that a subgroup reads
//   consecutive values of a row (coalesced), and subgroup ballots turn the signs into bits,
//   ORed into shared memory a run of the subgroup's lanes within one word at a time.
// - else (lavapipe, whose subgroups are 8 lanes): one invocation a word, looping over its 32
//   vertices. On lavapipe this is twice as fast as the ballots (no barrier, no shared atomics).
#include "common.glsl"
#include "read_scalar.glsl"

layout(std430, set = 0, binding = 2) writeonly buffer SignWords { uvec2 sign_word[]; };
layout(std430, set = 0, binding = 3) buffer Flags { uint flags[]; };

#define SIGN_WORDS_WRITER
#include "sign_words.glsl"

#ifdef BALLOT
shared uint positive_bits[256], missing_bits[256];

void main() {
    const uint local = gl_LocalInvocationID.x;
    positive_bits[local] = 0u;
    missing_bits[local] = 0u;
    barrier();
    // This invocation's place among the workgroup's 256 as its subgroup numbers its lanes (the
    // ballot's bit order), whatever the device's mapping of local ids to subgroups.
    const uint lane = gl_SubgroupID * gl_SubgroupSize + gl_SubgroupInvocationID;
    const uint words = uint(dispatch.count), per_row = words_per_row(), n0 = axis_size(0);
    const uint group_first = uint(workgroup_index()) * 256u;
    // The word this invocation reads in step 0, as (row, k); each step moves 8 words on.
    uint word = group_first + lane / 32u, row = word / per_row, k = word - row * per_row;
    const uint bit = lane & 31u;
    for (uint step = 0; step < 32u; ++step) {
        const uint x = 32u * k + bit;
        const uint s = word < words && x < n0 ? sign_of(row * n0 + x) : kNegative;
        const uvec4 positive = subgroupBallot(s == kPositive), missing = subgroupBallot(s == kMissing);
        const uint slot = 8u * step + lane / 32u;  // the word's place in the workgroup's 256
        // The first lane of each run of the subgroup within one word ORs the run's bits in: the
        // whole word where subgroups are 32 lanes or more, else gl_SubgroupSize of its bits.
        const uint width = min(gl_SubgroupSize, 32u);
        if (gl_SubgroupInvocationID % width == 0u) {
            const uint from = gl_SubgroupInvocationID >> 5, shift = gl_SubgroupInvocationID & 31u;
            atomicOr(positive_bits[slot], ((positive[from] >> shift) & low_bits(width)) << bit);
            atomicOr(missing_bits[slot], ((missing[from] >> shift) & low_bits(width)) << bit);
        }
        word += 8u;
        for (k += 8u; k >= per_row; k -= per_row) ++row;
    }
    barrier();
    if (group_first + local < words) {
        sign_word[group_first + local] = uvec2(positive_bits[local], missing_bits[local]);
        if (missing_bits[local] != 0u) atomicOr(flags[0], 1u);
    }
}
#else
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
#endif
