// The GPU passes of host/README.md's list, one object each: its buffers named, recorded into
// a Recorder by record(). A pass reads and writes only what it is given, and the scratch
// arrays it alone uses, which it takes from the pool. Internal to host/vulkan.
#pragma once

#include <cstdint>

#include <isohull/core/grid.hpp>

#include "buffers.hpp"
#include "context.hpp"
#include "kernels.hpp"

namespace isohull::gpu {

// Where a pass is recorded, and what every pass binds: the slab's uniform block.
struct PassTarget {
    Recorder& recorder;
    const Kernels& kernels;
    const Buffer& grid;
    BufferPool& buffers;
};

// Each vertex's sign; flags[0] bit 0 when any value is missing.
struct ClassifyVertices {
    ScalarType type;
    BufferRef field;
    BufferRef signs;
    const Buffer& flags;
    uint64_t vertices;
    void record(const PassTarget& t) const;
};

// Trimming: the rows not uniform in sign with the rows their cells reach, listed in order.
// Rows of at most 65,535 vertices (summarize_rows sums a row in one invocation's loop, and
// lavapipe stops longer loops).
struct BusyRows {
    static constexpr int64_t kMaxRowLength = 65535;
    BufferRef signs;
    uint64_t rows;
    BufferRef list;      // the busy rows' indices
    const Buffer& count;  // host memory: their number, as a uint64 at offset 0
    void record(const PassTarget& t) const;
};

// One read of each cell's corners for count_edges and count_simplices: each vertex's mask of
// +axis edges carrying a mesh vertex and their count; each cell's case and, with a full table,
// its packed simplex count and active flag (see pack_cell in shaders/common.glsl).
struct CountEdgesAndSimplices {
    const GridShape& shape;  // the slab's
    BufferRef signs, flags;
    const Buffer& edge_masks;
    const Buffer& vertex_counts;
    const Buffer& cell_codes;
    const Buffer& cell_counts;
    const Buffer* table_offsets;  // a full table (up to 4D): cases into cell_codes, counts into cell_counts
    const Buffer* cell_codes64;   // else (5D, 6D): only the 64-bit cases, here, for LookupCells
    const Buffer* busy_rows;      // trimming: only these rows (the others' outputs zero-filled); null: every row
    uint64_t rows;                // the rows to classify
    void record(const PassTarget& t) const;
};

// 5D and 6D, part of count_simplices: each cell's entry in the compact table (cell_codes) and
// its packed simplex count (cell_counts).
struct LookupCells {
    BufferRef cell_codes64, table_cases, table_offsets, cell_codes, cell_counts;
    uint64_t cells, cases;
    void record(const PassTarget& t) const;
};

// An exclusive scan of 32-bit values, in place within blocks of 1024; record() returns the
// first level of block sums: a value's prefix sum is its local one plus sums[index / 1024],
// and sums[ceil(count / 1024)] is the total. `levels` names the pool's buffers for the levels.
struct Scan {
    const Buffer& values;
    uint64_t count;
    BufferName levels;
    bool packed;  // the cells' packed counts: block sums unpacked into two 32-bit halves
    // `uniforms`: any uniform buffer as large as GridParams (the scans read none of it).
    const Buffer& record(Recorder& recorder, const ScanKernels& kernels, const Buffer& uniforms, BufferPool& buffers) const;
    const Buffer& record(const PassTarget& t) const { return record(t.recorder, t.kernels.scan, t.grid, t.buffers); }
};
// scan_vertices: each vertex's first mesh vertex. scan_simplices: each cell's first simplex
// and its place among the active cells.
inline Scan scan_vertices(const Buffer& vertex_counts, uint64_t vertices) { return {vertex_counts, vertices, BufferName::vertex_scan, false}; }
inline Scan scan_simplices(const Buffer& cell_counts, uint64_t cells) { return {cell_counts, cells, BufferName::cell_scan, true}; }

// The active cells' indices, in cell order.
struct CompactCells {
    BufferRef cell_codes, table_offsets, cell_counts, cell_sums, active_cells;
    uint64_t cells;
    void record(const PassTarget& t) const;
};

// Each mesh vertex's position and edge, one invocation per mesh vertex.
struct PlaceVertices {
    ScalarType type;
    BufferRef field, edge_masks, vertex_counts, vertex_sums, positions, edge_of_vertex;
    uint64_t vertices;
    void record(const PassTarget& t) const;
};

// Each active cell's simplices, each table edge mapped to its mesh vertex.
struct WriteSimplices {
    BufferRef active_cells, cell_codes, cell_counts, cell_sums, table_offsets, table_edges, cube_edges, edge_masks, vertex_counts,
        vertex_sums, simplices;
    uint64_t active;
    void record(const PassTarget& t) const;
};

}  // namespace isohull::gpu
