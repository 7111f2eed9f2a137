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

// Each row's sign words (shaders/sign_words.glsl); flags[0] bit 0 when any value is missing.
struct ClassifyVertices {
    // The words of a slab: ceil(row length / 32) a row, two 32-bit halves each (positive, missing).
    static uint64_t words_per_row(int64_t row_length) { return static_cast<uint64_t>((row_length + 31) / 32); }
    static uint64_t words_of(const GridShape& shape) { return static_cast<uint64_t>(shape.num_vertices() / shape.size[0]) * words_per_row(shape.size[0]); }
    static constexpr uint64_t kWordBytes = 8;
    ScalarType type;
    BufferRef field;
    BufferRef signs;
    const Buffer& flags;
    uint64_t words;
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

// One read of each cell's corners for count_edges and count_simplices, a sign word at a time:
// each vertex's mask of +axis edges carrying a mesh vertex and the word's number of them; each
// cell's case and, with a full table, the word's simplices and active cells.
struct CountEdgesAndSimplices {
    const GridShape& shape;  // the slab's
    BufferRef signs, flags;
    const Buffer& edge_masks;
    const Buffer& edge_before;
    const Buffer& word_vertices;
    const Buffer& cell_codes;
    const Buffer& word_simplices;
    const Buffer& word_active;
    const Buffer* table_offsets;  // a full table (up to 4D): cases into cell_codes, the words' counts
    const Buffer* cell_codes64;   // else (5D, 6D): only the 64-bit cases, here, for LookupCells
    const Buffer* busy_rows;      // trimming: only these rows (the others' counts zero-filled); null: every row
    const Buffer* busy_count;     // with busy_rows, their number (BusyRows::count): it sizes the dispatch on the device
    uint64_t rows;                // the slab's rows
    void record(const PassTarget& t) const;
};

// 5D and 6D, part of count_simplices: each cell's entry in the compact table (cell_codes), and
// each sign word's simplices and active cells.
struct LookupCells {
    BufferRef cell_codes64, table_cases, table_offsets, cell_codes, word_simplices, word_active;
    uint64_t words, cases;
    void record(const PassTarget& t) const;
};

// An exclusive scan of 32-bit values, in place within blocks of 1024; record() returns the
// first level of block sums: a value's prefix sum is its local one plus sums[index / 1024],
// and sums[ceil(count / 1024)] is the total. `levels` names the pool's buffers for the levels.
struct Scan {
    const Buffer& values;
    uint64_t count;
    BufferName levels;
    // `uniforms`: any uniform buffer as large as GridParams (the scans read none of it).
    const Buffer& record(Recorder& recorder, const ScanKernels& kernels, const Buffer& uniforms, BufferPool& buffers) const;
    const Buffer& record(const PassTarget& t) const { return record(t.recorder, t.kernels.scan, t.grid, t.buffers); }
};
// Over the sign words: scan_vertices (each word's first mesh vertex), scan_simplices (its first
// simplex) and the scan of its active cells (its first place among them).
inline Scan scan_vertices(const Buffer& word_vertices, uint64_t words) { return {word_vertices, words, BufferName::vertex_scan}; }
inline Scan scan_simplices(const Buffer& word_simplices, uint64_t words) { return {word_simplices, words, BufferName::simplex_scan}; }
inline Scan scan_active(const Buffer& word_active, uint64_t words) { return {word_active, words, BufferName::active_scan}; }

// The active cells in cell order, each with its first simplex, a sign word at a time.
struct CompactCells {
    BufferRef cell_codes, table_offsets, word_active, active_sums, word_simplices, simplex_sums, active_cells;
    uint64_t words;              // the slab's
    const Buffer* busy_rows;     // trimming: only these rows' words (the others have no active cell); null: every word
    uint64_t rows;               // listed
    uint64_t words_per_row;
    void record(const PassTarget& t) const;
};

// Each mesh vertex's position and edge, a sign word's at a time.
struct PlaceVertices {
    ScalarType type;
    BufferRef field, edge_masks, word_vertices, vertex_sums, positions, edge_of_vertex;
    uint64_t vertices;        // those placed: ids from 0 (a slab's top layer's are the next slab's)
    uint64_t words;           // the slab's
    const Buffer* busy_rows;  // trimming: only these rows' words (the others have no mesh vertex); null: every word
    uint64_t rows;            // listed
    uint64_t words_per_row;
    void record(const PassTarget& t) const;
};

// Each active cell's simplices, each table edge mapped to its mesh vertex.
struct WriteSimplices {
    BufferRef active_cells, cell_codes, table_offsets, table_edges, cube_edges, edge_masks, edge_before, word_vertices, vertex_sums,
        simplices;
    uint64_t active;
    void record(const PassTarget& t) const;
};

}  // namespace isohull::gpu
