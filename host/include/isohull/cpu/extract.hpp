// The CPU extractor: the passes of host/README.md over rows of sign words, on a pool of
// threads, for d-dimensional grids (d = 1 to 6). It is the reference: every other backend
// writes its bytes.
#pragma once

#include <cstdint>
#include <functional>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/core/large_buffer.hpp>

namespace isohull {

// Settings of the CPU backend alone; none of them changes the output.
struct CpuOptions {
    int threads = 1;
    // Called now and then on the calling thread with the rows done so far over all passes.
    std::function<void(int64_t done, int64_t total)> progress;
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
// NaN vertex produces nothing, and an edge is a mesh vertex only if some NaN-free cell contains
// it. Vertex positions: t = (iso - a) / (b - a) in float, position = origin + spacing *
// (index + t) on the edge's axis. Throws std::invalid_argument for a bad shape.
Mesh extract_cpu(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu = {}, ExtractStats* stats = nullptr);

// The same into `out`, reusing its capacity and the workspace's buffers.
void extract_cpu(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu, Mesh& out, ExtractWorkspace& workspace,
                 ExtractStats* stats = nullptr);

}  // namespace isohull
