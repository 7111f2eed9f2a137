#version 450
#extension GL_GOOGLE_include_directive : require
// place_slice_vertices: each slice vertex (an edge's first crossing) at the plane's cut of its
// edge, interpolated in double from the edge's float ends (from the lower id's) and rounded to
// float once, in the plane's frame; or at its vertex on the plane. `precise`: no fused
// multiply-add, as on the CPU. Its edge_of_vertex names the grid face holding both ends' grid
// edges (slicer.cpp's face_code).
#include "slice.glsl"

layout(std430, set = 0, binding = 4) readonly buffer EdgeOf { uint64_t edge_of_vertex[]; };
layout(std430, set = 0, binding = 5) readonly buffer Keys { uint64_t keys[]; };
layout(std430, set = 0, binding = 6) readonly buffer First { uint first[]; };
layout(std430, set = 0, binding = 7) readonly buffer SlotOf { uint slot_of[]; };
layout(std430, set = 0, binding = 8) readonly buffer VertexLocal { uint vertex_local[]; };
layout(std430, set = 0, binding = 9) readonly buffer VertexSums { uint64_t vertex_sums[]; };
layout(std430, set = 0, binding = 10) writeonly buffer PositionsOut { float positions_out[]; };
layout(std430, set = 0, binding = 11) writeonly buffer EdgeOfOut { uint64_t edge_of_vertex_out[]; };

uint64_t axis_size(uint j) { return slice.size[j / 4][j % 4]; }

// Mesh vertex v's grid edge: its lower grid vertex and axis (-1: no edge of the grid).
int grid_edge(uint v, out int64_t corner[6]) {
    const uint64_t code = edge_of_vertex[v];
    for (uint j = 0; j < 6; ++j) corner[j] = 0;
    if (code >= slice.edge_limit) return -1;
    uint64_t lin = code / uint64_t(slice.dim);
    const int axis = int(code - lin * uint64_t(slice.dim));
    for (uint j = 0; j < slice.dim; ++j) {
        const uint64_t rest = lin / axis_size(j);
        corner[j] = int64_t(lin - rest * axis_size(j));
        lin = rest;
    }
    return axis;
}

uint64_t face_code(uint lo_vertex, uint hi_vertex) {
    if (slice.has_grid == 0) return kNone;
    int64_t cu[6], cw[6];
    const int au = grid_edge(lo_vertex, cu), aw = grid_edge(hi_vertex, cw);
    if (au < 0 || aw < 0) return kNone;
    int free_axis = -1, inside_axis = -1, along_axis = -1;
    uint64_t lin = 0, stride = 1;
    int k = 0;
    for (uint j = 0; j < slice.dim; ++j) {
        if (int(j) == slice.axis) continue;
        const int64_t lo = min(cu[j], cw[j]);
        const int64_t hi = max(cu[j] + (int(j) == au ? 1l : 0l), cw[j] + (int(j) == aw ? 1l : 0l));
        const int64_t size = int64_t(axis_size(j));
        if (free_axis < 0 && hi > lo) free_axis = k;
        if (inside_axis < 0 && lo > 0 && lo + 1 < size) inside_axis = k;
        if (along_axis < 0 && lo + 1 < size) along_axis = k;
        lin += uint64_t(lo) * stride;
        stride *= uint64_t(size);
        ++k;
    }
    const int axis = free_axis >= 0 ? free_axis : inside_axis >= 0 ? inside_axis : max(along_axis, 0);
    return lin * uint64_t(slice.dim - 1) + uint64_t(axis);
}

void main() {
    const uint64_t e = invocation_index();
    if (e >= dispatch.count) return;
    const uint slot = slot_of[uint(e)];
    if (first[slot] != uint(e)) return;
    const uint id = uint(vertex_sums[uint(e) / 1024] + vertex_local[uint(e)]);
    const uint d = slice.dim;
    const uint lo = uint(keys[slot] >> 32), hi = uint(keys[slot] & 0xfffffffful);
    double x[6];
    if (lo == hi) {
        for (uint j = 0; j < d; ++j) x[j] = double(positions[lo * d + j]);
    } else {
        precise const double su = plane_side(lo), sw = plane_side(hi);
        precise const double l = su / (su - sw);
        for (uint j = 0; j < d; ++j) {
            precise const double u = double(positions[lo * d + j]);
            precise const double w = double(positions[hi * d + j]);
            precise const double xj = u + l * (w - u);
            x[j] = xj;
        }
    }
    for (uint i = 0; i + 1 < d; ++i) {
        precise double y = 0.0lf;
        if (slice.axis >= 0) {
            y = x[int(i) < slice.axis ? i : i + 1];
        } else {
            for (uint j = 0; j < d; ++j) y += slice.frame[2 * i + j / 4][j % 4] * x[j];
        }
        positions_out[id * (d - 1) + i] = float(y);
    }
    edge_of_vertex_out[id] = face_code(lo, hi);
}
