#version 450
#extension GL_GOOGLE_include_directive : require
// count_edges and count_simplices (with mark_complete_cells), one invocation per grid vertex v
// (a row dispatch), reading the signs of the corners of the cell whose lowest vertex is v once
// for both:
// - v's mask of +axis edges that carry a mesh vertex (bipolar, and in some cell without a
//   missing vertex) and their count, the number to scan;
// - that cell's case (bit u: corner u = v plus the axes of u's bits is positive; 0 for a cell
//   touching a missing vertex) and, with a full table, its simplex count and whether it is
//   active (packed, see common.glsl). With LAZY (5D, 6D) only the 64-bit case: the host
//   collects the distinct ones, fills their lazy entries and uploads a compact table for
//   lookup_cells.
#define ROW_KERNEL
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Signs { uint8_t sign[]; };
layout(std430, set = 0, binding = 2) readonly buffer Flags { uint flags[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Masks { uint8_t edge_mask[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Counts { uint vertex_count[]; };
#ifdef LAZY
layout(std430, set = 0, binding = 5) writeonly buffer Codes { uint64_t cell_code64[]; };
#else
layout(std430, set = 0, binding = 5) readonly buffer Offsets { uint table_offsets[]; };
layout(std430, set = 0, binding = 6) writeonly buffer Codes { uint cell_code[]; };
layout(std430, set = 0, binding = 7) writeonly buffer Packed { uint cell_packed[]; };  // see pack_cell
#endif
#ifdef BUSY_ROWS
// Trimming (busy_rows.comp): only the busy rows, listed; the others' outputs are zero-filled.
#ifdef LAZY
layout(std430, set = 0, binding = 6) readonly buffer Rows { uint busy_rows[]; };
#else
layout(std430, set = 0, binding = 8) readonly buffer Rows { uint busy_rows[]; };
#endif
#endif

// Whether the cell with lowest vertex at coordinates c (possibly off the grid) exists and has
// no missing vertex.
bool cell_is_complete(int c[6]) {
    const uint d = grid.dim;
    uint base = 0;
    for (uint a = 0; a < d; ++a) {
        if (c[a] < 0 || uint(c[a]) + 1 >= axis_size(a)) return false;
        base += uint(c[a]) * vstride(a);
    }
    for (uint u = 0; u < (1u << d); ++u)
        if (uint(sign[base + corner_offset(u)]) == kMissing) return false;
    return true;
}

void main() {
    if (outside_rows()) return;  // a row dispatch: see common.glsl
    uint coord[6];
#ifdef BUSY_ROWS
    const uint v = row_start_of(busy_rows[row_index()], coord) + row_x();
#else
    const uint v = row_start(coord) + row_x();
#endif
    coord[0] = row_x();
    const uint d = grid.dim;
    bool has_cell = true;
    uint cell = 0;
    for (uint a = 0; a < d; ++a) {
        has_cell = has_cell && coord[a] + 1 < axis_size(a);
        cell += coord[a] * cstride(a);
    }
    // The corners' signs as two bit sets: positive, missing.
    uint64_t positive = 0, missing = 0;
    if (has_cell) {
        for (uint u = 0; u < (1u << d); ++u) {
            const uint s = uint(sign[v + corner_offset(u)]);
            positive |= uint64_t(s & 1u) << u;
            missing |= uint64_t(s == kMissing ? 1u : 0u) << u;
        }
    }
    const uint sv = uint(sign[v]);
    const bool has_missing = (flags[0] & 1u) != 0;
    uint mask = 0;
    if (sv != kMissing) {
        for (uint a = 0; a < d; ++a) {
            if (coord[a] + 1 >= axis_size(a)) continue;
            // The neighbour along a is corner 1 << a of v's cell, when v has a cell.
            const uint other = has_cell ? ((missing >> (1u << a)) & 1ul) != 0 ? kMissing : uint((positive >> (1u << a)) & 1ul)
                                        : uint(sign[v + vstride(a)]);
            if (other == kMissing || other == sv) continue;
            bool used = !has_missing;
            for (uint s = 0; !used && s < (1u << d); ++s) {
                if (((s >> a) & 1u) != 0) continue;
                int c[6];
                for (uint k = 0; k < 6; ++k) c[k] = int(coord[k]) - (k < d ? int((s >> k) & 1u) : 0);
                used = cell_is_complete(c);
            }
            if (used) mask |= 1u << a;
        }
    }
    const uint layer = layer_of(coord);
    edge_mask[v] = uint8_t(mask);
    vertex_count[v] = layer >= grid.owned_begin && layer < grid.counted_end ? bitCount(mask) : 0u;
    if (!has_cell) return;
    // Cells outside the slab's own layers get case 0, which has no simplices.
    const bool owned = layer >= grid.owned_begin && layer < grid.owned_end;
    const uint64_t code = missing != 0ul || !owned ? 0ul : positive;
#ifdef LAZY
    cell_code64[cell] = code;
#else
    const uint n = table_offsets[uint(code) + 1] - table_offsets[uint(code)];
    cell_code[cell] = uint(code);
    cell_packed[cell] = pack_cell(n);
#endif
}
