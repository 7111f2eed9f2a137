// Shared by the slicing passes (slice_*.comp): the uniform block, the cut cases, and a mesh
// simplex's vertices sorted by id and labeled against the plane, as host/slice/slicer.cpp
// does it, operation for operation.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_8bit_storage : require

#define NO_GRID
#include "common.glsl"

// The slice, as the host fills it (host/vulkan/slice_passes.hpp, struct SliceParams).
layout(std140, set = 0, binding = 0) uniform Slice {
    uint dim;          // the mesh's: d vertices a simplex, d coordinates a vertex
    int axis;          // the plane's normal axis, or -1
    int want_sign;     // cut_cases.hpp's wanted_sign
    uint on_above;     // vertices on the plane count as above
    uint has_grid;     // face codes: the mesh's grid is known and the plane is an axis plane
    uint pad0, pad1, pad2;
    uint64_t begin;          // the run's first simplex
    uint64_t simplex_base;   // the simplex binding's offset in ids: its first word is id simplex_base of the mesh's
    uint64_t edge_limit;     // edge codes below it name grid edges
    uint64_t table_mask;     // the crossing table's slots - 1 (a power of two)
    dvec4 normal[2];         // the plane: normal . x = offset
    dvec4 offset_;           // x: offset
    dvec4 frame[10];         // slice_frame's row i, component j at frame[2 i + j / 4][j % 4]
    u64vec4 size[2];         // the grid's vertices per axis
} slice;

layout(std430, set = 0, binding = 1) readonly buffer Positions { float positions[]; };
layout(std430, set = 0, binding = 2) readonly buffer Simplices { uint simplices[]; };
layout(std430, set = 0, binding = 3) readonly buffer Cases { uint8_t cases[]; };

// A case (cut_cases.hpp's CutCase), 64 bytes: p, q, grouping sign (1: -1), pieces; then the
// cells' (below, above) sorted positions; then each piece's cells; then the pieces' signs.
const uint kCaseBytes = 64, kCellsAt = 4, kPiecesAt = 22, kPieceSignsAt = 52;
uint case_byte(uint mask, uint at) { return uint(cases[mask * kCaseBytes + at]); }

const uint kAbove = 1u, kOn = 2u;
const uint64_t kNone = ~0ul;  // no vertex on the plane; no grid face

double normal_of(uint j) { return slice.normal[j / 4][j % 4]; }

// normal . x - offset, in double from the float position, summed in axis order.
double plane_side(uint v) {
    const uint d = slice.dim;
    if (slice.axis >= 0) {
        precise const double s = normal_of(uint(slice.axis)) * double(positions[v * d + uint(slice.axis)]);
        return s - slice.offset_.x;
    }
    precise double s = 0.0lf;
    for (uint j = 0; j < d; ++j) s += normal_of(j) * double(positions[v * d + j]);
    return s - slice.offset_.x;
}

uint vertex_class(double side) { return (side > 0.0lf ? kAbove : 0u) | (side == 0.0lf ? kOn : 0u); }

// A simplex's vertices sorted by id (packed with their slots, as the CPU sorts them), their
// labels and the sorting permutation's parity.
struct Sorted {
    uint id[6];
    bool on[6];
    uint mask;     // bit k: sorted vertex k counts as above
    uint seen;     // the classes met, or-ed
    int swaps;
};

Sorted sort_simplex(uint64_t s) {
    const uint d = slice.dim;
    const uint at = uint(s * d - slice.simplex_base);
    uint64_t packed[6];
    for (uint j = 0; j < d; ++j) packed[j] = uint64_t(simplices[at + j]) << 3 | uint64_t(j);
    Sorted r;
    r.swaps = 0;
    for (uint a = 1; a < d; ++a)
        for (uint b = a; b > 0; --b) {
            const uint64_t x = packed[b - 1], y = packed[b];
            r.swaps += x > y ? 1 : 0;
            packed[b - 1] = min(x, y);
            packed[b] = max(x, y);
        }
    r.mask = 0;
    r.seen = 0;
    for (uint k = 0; k < d; ++k) {
        r.id[k] = uint(packed[k] >> 3);
        const uint c = vertex_class(plane_side(r.id[k]));
        r.on[k] = (c & kOn) != 0;
        r.seen |= c;
        const bool above = (c & kAbove) != 0 || (r.on[k] && slice.on_above != 0);
        r.mask |= above ? 1u << k : 0u;
    }
    return r;
}

bool crossed(Sorted r) { return r.mask != 0 && r.mask != (1u << slice.dim) - 1; }

// Cell k's crossed edge as its table key (lower id << 32 | higher id); on a grid facet the
// crossing at a vertex on the plane is that vertex, the key (v, v).
uint64_t cell_key(Sorted r, uint k) {
    const uint b = case_byte(r.mask, kCellsAt + 2 * k), a = case_byte(r.mask, kCellsAt + 2 * k + 1);
    if (r.on[b] || r.on[a]) {
        const uint v = r.on[b] ? r.id[b] : r.id[a];
        return uint64_t(v) << 32 | uint64_t(v);
    }
    const uint lo = min(r.id[a], r.id[b]), hi = max(r.id[a], r.id[b]);
    return uint64_t(lo) << 32 | uint64_t(hi);
}

uint num_cells(uint mask) { return case_byte(mask, 0) * case_byte(mask, 1); }
uint num_pieces(uint mask) { return case_byte(mask, 3); }
uint piece_cell(uint mask, uint piece, uint m) { return case_byte(mask, kPiecesAt + piece * 5 + m); }

// A piece whose crossings repeat (two cells at one vertex on the plane): dropped.
bool repeated_piece(Sorted r, uint piece) {
    if ((r.seen & kOn) == 0) return false;
    for (uint m = 1; m + 1 < slice.dim; ++m)
        if (cell_key(r, piece_cell(r.mask, piece, m)) == cell_key(r, piece_cell(r.mask, piece, m - 1))) return true;
    return false;
}

// The crossing table: open addressing over 64-bit keys, empty slots all ones.
uint table_slot(uint64_t key) { return uint((key * 0x9E3779B97F4A7C15ul) >> 32) & uint(slice.table_mask); }
