#version 450
#extension GL_GOOGLE_include_directive : require
// mark_vertices: a crossing that is its edge's first emission makes a slice vertex (1, else
// 0: scanned next into the vertices' ids).
#define NO_GRID
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer First { uint first[]; };
layout(std430, set = 0, binding = 2) readonly buffer SlotOf { uint slot_of[]; };
layout(std430, set = 0, binding = 3) writeonly buffer NewVertex { uint new_vertex[]; };

void main() {
    const uint64_t e = invocation_index();
    if (e >= dispatch.count) return;
    new_vertex[uint(e)] = first[slot_of[uint(e)]] == uint(e) ? 1u : 0u;
}
