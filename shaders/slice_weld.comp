#version 450
#extension GL_GOOGLE_include_directive : require
// weld_crossings: each crossing of the run (in emission order: by simplex, then cell) finds
// its edge's slot in the crossing table, and the slot keeps the first emission of its edge
// (an atomic minimum), which is the CPU's first crossing: the vertex's place in the order.
#extension GL_EXT_shader_atomic_int64 : require
#include "slice.glsl"

layout(std430, set = 0, binding = 4) readonly buffer CrossingLocal { uint crossing_local[]; };
layout(std430, set = 0, binding = 5) readonly buffer CrossingSums { uint64_t crossing_sums[]; };
layout(std430, set = 0, binding = 6) buffer Keys { uint64_t keys[]; };
layout(std430, set = 0, binding = 7) buffer First { uint first[]; };
layout(std430, set = 0, binding = 8) writeonly buffer SlotOf { uint slot_of[]; };

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const Sorted r = sort_simplex(slice.begin + i);
    if (!crossed(r)) return;
    const uint emitted = uint(crossing_sums[uint(i) / 1024] + crossing_local[uint(i)]);
    for (uint k = 0; k < num_cells(r.mask); ++k) {
        const uint64_t key = cell_key(r, k);
        uint slot = table_slot(key);
        for (;;) {  // the table is at most half full
            const uint64_t held = atomicCompSwap(keys[slot], kNone, key);
            if (held == kNone || held == key) break;
            slot = (slot + 1) & uint(slice.table_mask);
        }
        atomicMin(first[slot], emitted + k);
        slot_of[emitted + k] = slot;
    }
}
