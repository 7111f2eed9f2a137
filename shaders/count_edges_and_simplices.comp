#version 450
#extension GL_GOOGLE_include_directive : require
// count_edges and count_simplices (with mark_complete_cells), one invocation per sign word (32
// vertices of a row, sign_words.glsl), reading the words of the rows its cells' corners lie in
// once for both:
// - each vertex's mask of +axis edges that carry a mesh vertex (bipolar, and in some cell
//   without a missing vertex; 0 for a vertex the slab does not number), and the word's number
//   of them, to scan;
// - each cell's case (bit u: corner u = the cell's lowest vertex plus the axes of u's bits is
//   positive; 0 for a cell touching a missing vertex) and, with a full table, the word's
//   simplices and active cells, to scan. With LAZY (5D, 6D) only the 64-bit cases: the host
//   collects the distinct ones, fills their lazy entries and uploads a compact table for
//   lookup_cells, which counts the words' simplices then.
// Bipolar edges and missing corners are word operations, as on the CPU (cpu/sign_words.hpp):
// a row's word XOR its neighbour's (the next row along the axis, or the same row shifted by
// one vertex), masked by neither end missing.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer SignWords { uvec2 sign_word[]; };
layout(std430, set = 0, binding = 2) readonly buffer Flags { uint flags[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Masks { uint8_t edge_mask[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Before { uint8_t edge_before[]; };  // at most 31 * 6
layout(std430, set = 0, binding = 5) writeonly buffer Vertices { uint word_vertices[]; };
#ifdef LAZY
layout(std430, set = 0, binding = 6) writeonly buffer Codes { uint64_t cell_code64[]; };
#else
layout(std430, set = 0, binding = 6) readonly buffer Offsets { uint table_offsets[]; };
layout(std430, set = 0, binding = 7) writeonly buffer Codes { uint cell_code[]; };
layout(std430, set = 0, binding = 8) writeonly buffer Simplices { uint word_simplices[]; };
layout(std430, set = 0, binding = 9) writeonly buffer Active { uint word_active[]; };
#endif
#ifdef BUSY_ROWS
// Trimming (busy_rows.comp): only the busy rows, listed, and their number, which sized this
// dispatch on the device (dispatch_args.comp). The others' word counts (and, lazy, cases) are
// zero-filled; their masks and cases are left as they were.
#ifdef LAZY
layout(std430, set = 0, binding = 7) readonly buffer Rows { uint busy_rows[]; };
layout(std430, set = 0, binding = 8) readonly buffer RowCount { uint64_t busy_count; };
#else
layout(std430, set = 0, binding = 10) readonly buffer Rows { uint busy_rows[]; };
layout(std430, set = 0, binding = 11) readonly buffer RowCount { uint64_t busy_count; };
#endif
#endif

#include "sign_words.glsl"

#ifdef LAZY
#define CASE uint64_t
#else
#define CASE uint  // full tables: at most 4D, 16 corners
#endif

// Word k of a row and, at bit 32, the first vertex of its word k + 1 (0 past the row's end):
// the +1 neighbours along axis 0 of the word's vertices are its bits shifted down by one.
uvec2 span_lo, span_hi;  // .x positive, .y missing
void read_span(uint row, uint k, uint per_row) {
    span_lo = sign_word[row * per_row + k];
    span_hi = k + 1u < per_row ? sign_word[row * per_row + k + 1u] & 1u : uvec2(0u);
}
uvec2 span_shifted(uint by) { return by == 0u ? span_lo : (span_lo >> 1) | (span_hi << 31); }

// mark_complete_cells for word k of row `row`: its cells without a missing corner (bit b: the
// cell above vertex 32 k + b), an OR of the corners' missing words.
uint complete_cells(uint row, uint k, uint per_row) {
    uint coord[6], first, cell_first;
    const uint cells = word_cells(row, k, coord, first, cell_first);
    uint missing = 0u;
    for (uint u = 0; cells != 0u && u < (1u << grid.dim); u += 2u) {
        read_span(corner_row(row, u), k, per_row);
        missing |= span_lo.y | span_shifted(1u).y;
    }
    return cells & ~missing;
}

void main() {
    const uint64_t i = invocation_index();
    if (i >= dispatch.count) return;
    init_rows();
    const uint d = grid.dim, n0 = axis_size(0), per_row = words_per_row();
    const uint slot = uint(i), listed = slot / per_row, k = slot - listed * per_row;
#ifdef BUSY_ROWS
    if (listed >= uint(busy_count)) return;  // the last workgroup's rest
    const uint row = busy_rows[listed];
#else
    const uint row = listed;
#endif
    uint coord[6], first, cell_first;
    const uint cells = word_cells(row, k, coord, first, cell_first);
    const uint x0 = coord[0], word = row * per_row + k;
    const uint valid = low_bits(n0 - x0);
    const uint inner = low_bits(n0 - 1u - x0);  // vertices with a +0 neighbour

    // Bipolar edges, axis by axis: bit b of bipolar[a] for vertex x0 + b.
    read_span(row, k, per_row);
    const uvec2 own = span_lo, next = span_shifted(1u);
    uint bipolar[6];
    bipolar[0] = (own.x ^ next.x) & ~(own.y | next.y) & inner;
    for (uint a = 1; a < d; ++a) {
        bipolar[a] = 0u;
        if (coord[a] + 1 >= axis_size(a)) continue;
        const uvec2 other = sign_word[(row + row_stride(a)) * per_row + k];
        bipolar[a] = (own.x ^ other.x) & ~(own.y | other.y) & valid;
    }
    // The corners' words: bit b of corner[u] is corner u of the cell above vertex x0 + b (the row
    // of u's bits 1.., shifted by u's bit 0). A cell with a missing corner is incomplete.
    uint corner[64];
    uint incomplete = 0u;
    for (uint u = 0; cells != 0u && u < (1u << d); u += 2u) {
        read_span(corner_row(row, u), k, per_row);
        const uvec2 next_vertex = span_shifted(1u);
        corner[u] = span_lo.x;
        corner[u + 1u] = next_vertex.x;
        incomplete |= span_lo.y | next_vertex.y;
    }

    // With missing values an edge carries a mesh vertex only if one of the cells around it has
    // no missing corner: those whose lowest vertex is the edge's less a set s of the other axes,
    // that is the complete cells of the row less s's axes above 0, shifted up by one vertex
    // where s holds axis 0 (the previous word's last cell then comes in at bit 0).
    if ((flags[0] & 1u) != 0u) {
        uint complete[32], complete_before[32];  // by s's axes above 0 (bit a - 1: axis a)
        for (uint s = 0; s < (1u << (d - 1)); ++s) {
            complete[s] = complete_before[s] = 0u;
            bool exists = true;
            for (uint a = 1; a < d; ++a) exists = exists && (((s >> (a - 1)) & 1u) == 0u || coord[a] > 0u);
            if (!exists) continue;
            complete[s] = s == 0u ? cells & ~incomplete : complete_cells(row - corner_rows[s], k, per_row);
            if (k > 0u) complete_before[s] = complete_cells(row - corner_rows[s], k - 1u, per_row);
        }
        for (uint a = 0; a < d; ++a) {
            uint used = 0u;
            for (uint s = 0; s < (1u << (d - 1)); ++s) {
                if (a > 0u && ((s >> (a - 1)) & 1u) != 0u) continue;
                used |= complete[s];
                if (a > 0u) used |= (complete[s] << 1) | (complete_before[s] >> 31);
            }
            bipolar[a] &= used;
        }
    }

    // In 1D the vertices are the layers; above that the word lies in one layer.
    const uint row_layer = d == 1 ? 0u : coord[d - 1];
    uint vertices = 0u, simplices = 0u, active_count = 0u;
    for (uint b = 0; b < min(32u, n0 - x0); ++b) {
        const uint layer = d == 1 ? x0 + b : row_layer;
        uint mask = 0u;
        if (layer >= grid.owned_begin && layer < grid.counted_end)
            for (uint a = 0; a < d; ++a) mask |= ((bipolar[a] >> b) & 1u) << a;
        edge_mask[first + b] = uint8_t(mask);
        edge_before[first + b] = uint8_t(vertices);
        vertices += bitCount(mask);
        if (((cells >> b) & 1u) == 0u) continue;
        // Cells outside the slab's own layers get case 0, which has no simplices.
        const bool owned = layer >= grid.owned_begin && layer < grid.owned_end;
        // The cell's case, bit u from corner u's word (a fixed loop: lavapipe runs it on all lanes at once).
        CASE code = CASE(0);
        for (uint u = 0; u < (1u << d); ++u) code |= CASE((corner[u] >> b) & 1u) << u;
        const CASE c = ((incomplete >> b) & 1u) != 0u || !owned ? CASE(0) : code;
#ifdef LAZY
        cell_code64[cell_first + b] = c;
#else
        cell_code[cell_first + b] = c;
        const uint n = table_offsets[c + 1] - table_offsets[c];
        simplices += n;
        active_count += n > 0u ? 1u : 0u;
#endif
    }
    word_vertices[word] = vertices;
#ifndef LAZY
    word_simplices[word] = simplices;
    word_active[word] = active_count;
#endif
}
