// The CPU reference extractor: classify, scan and generate passes over a d-dimensional grid
// (d = 1 to 6) with the canonical cube tables (built in up to 4D, lazy for 5D and 6D).
#pragma once

#include <cstdint>
#include <functional>

#include "../core/grid.hpp"
#include "../core/large_buffer.hpp"

namespace isohull {

struct ExtractOptions {
    double isovalue = 0;
    int threads = 1;         // the output does not depend on it
    bool pure_hull = false;  // see tables/ and README: the opposite-corner exception
    // Called now and then on the calling thread with the rows done so far over all passes.
    std::function<void(int64_t done, int64_t total)> progress;
};

struct ExtractStats {
    int64_t cells = 0;
    int64_t active_cells = 0;  // cells that produced at least one simplex
};

// Scratch arrays kept between calls: with a workspace and a reused output mesh, repeated
// extractions touch no fresh memory (first touches of new pages dominate one-shot runs).
struct ExtractWorkspace {
    LargeBuffer<uint64_t> positive, missing;  // sign words of the vertex rows (bit x: vertex x)
    LargeBuffer<uint64_t> complete;           // per cell row: cells with no NaN corner
    LargeBuffer<uint64_t> vertex_words;       // per word of the rows with mesh vertices: first one, bipolar edges per axis
    LargeBuffer<uint64_t> row_slot;           // per row: where its vertex words are
    LargeBuffer<uint8_t> row_state;           // per vertex row: uniform negative, positive, or neither
    LargeBuffer<uint64_t> row_first, cell_row_first;  // first mesh vertex / simplex of each row
};

// A grid vertex is positive when its value is >= isovalue (this realises the paper's
// perturbation: no vertex lies on the isosurface). A cell with a NaN vertex produces
// nothing, and an edge is a mesh vertex only if some NaN-free cell contains it. Vertex
// positions: t = (iso - a) / (b - a) in float, position = origin + spacing * (index + t) on
// the edge's axis. Throws std::invalid_argument for a bad shape.
Mesh extract_cpu(const ScalarField& field, const ExtractOptions& options, ExtractStats* stats = nullptr);

// The same into `out`, reusing its capacity and the workspace's buffers.
void extract_cpu(const ScalarField& field, const ExtractOptions& options, Mesh& out, ExtractWorkspace& workspace,
                 ExtractStats* stats = nullptr);

}  // namespace isohull
