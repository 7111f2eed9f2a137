// The CPU extractor: the passes of host/README.md over rows of sign words, on a pool of
// threads, for d-dimensional grids (d = 1 to 6). It is the reference: every other backend
// writes its bytes.
#pragma once

#include <array>
#include <cstdint>
#include <functional>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/core/large_buffer.hpp>

namespace isohull {

// What the direct construction (CpuOptions::direct) counts, over the cells with a crossing.
struct DirectStats {
    int64_t cells = 0;              // cells with a crossing and no missing corner
    int64_t differing_cells = 0;    // cells whose direct patch is not the table's entry
    int64_t count_differs = 0;      // of those, cells with another number of simplices
    int64_t table_cells = 0;        // cells kept at the table's patch (a crossing on a grid vertex, see direct_patch.hpp)
    // The same by the cell's number of positive corners (index 0 to 64).
    std::array<int64_t, 65> cells_by_positive{}, differing_by_positive{};
};

// Settings of the CPU backend alone; none of them changes the output, but `direct`.
struct CpuOptions {
    int threads = 1;
    // Called now and then on the calling thread with the rows done so far over all passes
    // (with `direct`, the cells done after them, with their own total).
    std::function<void(int64_t done, int64_t total)> progress;
    // The paper's basic algorithm (§2.1) instead of table lookup (§2.2): each cell's patch is
    // the exact canonical hull of its positive corners and its crossings where they are
    // interpolated (tables/direct_patch.hpp), not on the edge midpoints. The vertices are the
    // same, bit for bit, and so is the topology (the paper's theorems hold for any crossing
    // inside its edge); only triangulations within cells differ. Much slower (GMP), CPU only;
    // a cell with a crossing that rounds onto a grid vertex keeps the table's patch (counted).
    bool direct = false;
    DirectStats* direct_stats = nullptr;  // filled when given and `direct`
    // The field is a slab of a larger grid (cpu/slabs.hpp): its last axis's vertex 0 is the
    // larger grid's vertex `first_layer`, and field.shape.origin is the larger grid's. Positions
    // and edge_of_vertex are then the larger grid's, bit for bit; the mesh is the slab's cells'.
    // Uniform increasing axes, one isovalue, table lookup only (std::invalid_argument else).
    int64_t first_layer = 0;
};

// Scratch arrays kept between calls: with a workspace and a reused output mesh, repeated
// extractions touch no fresh memory (first touches of new pages dominate one-shot runs). Its
// contents are not initialized: every pass writes what it later reads, for any grid.
struct ExtractWorkspace {
    LargeBuffer<uint64_t> positive, missing;  // sign words of the vertex rows (bit x: vertex x)
    LargeBuffer<uint64_t> complete;           // per cell row: cells with no NaN corner
    LargeBuffer<uint64_t> vertex_words;       // per word of the rows with mesh vertices: first one, bipolar edges per axis
    LargeBuffer<uint64_t> row_slot;           // per row: where its vertex words are
    LargeBuffer<uint8_t> row_state;           // per vertex row: uniform negative, positive, or mixed
    LargeBuffer<uint64_t> row_first, cell_row_first;  // first mesh vertex / simplex of each row
};

// A grid vertex is positive when double(value) >= isovalue (core/threshold.hpp). A cell with a
// missing vertex (NaN, +inf or -inf) produces nothing, and an edge is a mesh vertex only if some
// cell with no missing vertex contains it. Vertex positions: t = (iso - a) / (b - a) in float, position = origin + spacing *
// (index + t) on the edge's axis. Throws std::invalid_argument for a bad shape.
Mesh extract_cpu(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu = {}, ExtractStats* stats = nullptr);

// The direct pass alone (what extract_cpu runs after the table passes when cpu.direct): replaces
// the simplices of `mesh`, extracted from `field` with `options` by table lookup, by each cell's
// direct patch, in the same order (cells by linear index, each patch in table order) on the
// same vertices. Deterministic for any thread count.
void apply_direct_patches(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu, Mesh& mesh,
                          DirectStats* stats = nullptr);

// The same into `out`, reusing its capacity and the workspace's buffers.
void extract_cpu(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu, Mesh& out, ExtractWorkspace& workspace,
                 ExtractStats* stats = nullptr);

}  // namespace isohull
