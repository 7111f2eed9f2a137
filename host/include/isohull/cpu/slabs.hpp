// Slabs (core/slabs.hpp) on the CPU: each extracted by extract_cpu over the layers it reads,
// and their active cells counted layer by layer for balancing.
#pragma once

#include <cstdint>
#include <vector>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/core/slabs.hpp>
#include <isohull/cpu/extract.hpp>

namespace isohull {

// The active cells (a negative and a positive corner, no missing one: ExtractStats'
// active_cells) of each cell layer in [first_cell, end_cell), from the held layers (which must
// hold vertex layers first_cell to end_cell), on `threads` threads.
std::vector<int64_t> active_cells_per_layer(const GridShape& whole, const HeldLayers& held, double isovalue, int64_t first_cell, int64_t end_cell,
                                            int threads = 1);
// The same for the band of levels lo <= hi: the cells with a corner at or above lo, a corner
// below hi and no missing one, those an interval volume from lo to hi has simplices in (the
// lifted cells of interval/interval_volume.hpp over every band, counted once a cell). lo == hi
// is the one-isovalue count.
std::vector<int64_t> active_band_cells_per_layer(const GridShape& whole, const HeldLayers& held, double lo, double hi, int64_t first_cell,
                                                 int64_t end_cell, int threads = 1);

// Slab [first_cell, end_cell) of the mesh of the grid `whole`, reading only slab_reach's layers
// of the held ones. The options as extract_cpu's, with CpuOptions::first_layer set here:
// uniform increasing axes, one isovalue, table lookup (std::invalid_argument else). `stats`:
// the slab's cells and active cells (summed over the slabs: the whole grid's).
void extract_slab(const GridShape& whole, const HeldLayers& held, const ExtractOptions& options, const CpuOptions& cpu, int64_t first_cell,
                  int64_t end_cell, SlabMesh& out, ExtractWorkspace& ws, ExtractStats* stats = nullptr);

}  // namespace isohull
