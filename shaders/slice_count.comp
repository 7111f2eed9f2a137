#version 450
#extension GL_GOOGLE_include_directive : require
// classify_simplices: each simplex of the run sorted and labeled against the plane, its
// crossed edges and its kept pieces counted (both scanned next), and what the run met:
// flags bit 0 a vertex above, bit 1 a vertex on the plane, bit 2 one on the plane off the
// grid layer the plane is (the host then leaves the slice to the CPU, whose welding of such
// vertices this pass does not do).
#include "slice.glsl"

layout(std430, set = 0, binding = 4) readonly buffer EdgeOf { uint64_t edge_of_vertex[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Crossings { uint crossing_counts[]; };
layout(std430, set = 0, binding = 6) writeonly buffer Pieces { uint piece_counts[]; };
layout(std430, set = 0, binding = 7) buffer Flags { uint flags[]; };

// On a grid edge inside the plane x_axis = c (slicer.cpp's on_grid_facet).
bool in_facet(uint v) {
    if (slice.has_grid == 0) return false;
    const uint64_t e = edge_of_vertex[v];
    return e < slice.edge_limit && int(e % uint64_t(slice.dim)) != slice.axis;
}

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    const Sorted r = sort_simplex(slice.begin + i);
    uint met = r.seen;
    for (uint k = 0; k < slice.dim; ++k)
        if (r.on[k] && !in_facet(r.id[k])) met |= 4u;
    if (met != 0) atomicOr(flags[0], met);
    uint cells = 0, kept = 0;
    if (crossed(r)) {
        cells = num_cells(r.mask);
        for (uint p = 0; p < num_pieces(r.mask); ++p) kept += repeated_piece(r, p) ? 0u : 1u;
    }
    crossing_counts[uint(i)] = cells;
    piece_counts[uint(i)] = kept;
}
