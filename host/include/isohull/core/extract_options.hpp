// What every backend's extraction takes and reports: the settings that change the output
// (isovalue, table variant) and the counts it gives. Backend-specific settings live beside
// each backend (CpuOptions, VulkanOptions); none of them changes the output.
#pragma once

#include <cstdint>
#include <span>

namespace isohull {

struct ExtractOptions {
    double isovalue = 0;
    bool pure_hull = false;  // tables without the opposite-corner exception (tables/README.md)
    // A level per layer of the last axis instead of one isovalue: the isosurface F = 0 of
    // F(x, k) = value(x, k) - layer_levels[k] (layers_below: layer_levels[k] - value, the
    // hull on the other side), which with a last axis of stride 0 is the paper's lifted field
    // of an interval volume (interval/interval_volume.hpp) read straight from the d-dimensional
    // data, none of it stored. A vertex of layer k is positive where double(value) >= level k
    // (below: where it is not, NaN missing either way); a crossing on an edge of layer k is
    // placed at level k in float, as a one-level extraction places it, and one on an edge
    // along the last axis where F, linear along it, is 0: t = A / (A - B) with A = a - level k
    // and B = b - level k+1 in float, a and b the values at its ends (t = 0 where A = B).
    // Empty: one isovalue, as usual.
    std::span<const double> layer_levels;
    bool layers_below = false;
};

struct ExtractStats {
    int64_t cells = 0;
    int64_t active_cells = 0;  // cells that produced at least one simplex
};

}  // namespace isohull
