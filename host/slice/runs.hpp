// What slice_mesh and slice_time cut, decided once for both backends: the checks of their
// arguments and, for a time, the run of simplices and the rule for vertices on the plane.
// Internal to isohull::slice; the Vulkan slicer (host/vulkan/slice_vulkan.cpp) reads it too.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include <isohull/core/grid.hpp>
#include <isohull/slice/slice.hpp>

namespace isohull::slice_detail {

// Throws std::invalid_argument for a mesh of dimension below 2, a plane or grid of another
// dimension than the mesh's.
void check_slice(const Mesh& mesh, const Hyperplane& h, const std::optional<GridShape>& grid);

// slice_time's simplices [begin, end): the one or two layers whose time range holds t.
struct TimeRun {
    Hyperplane plane;          // t as the plane x_(d-1) = t
    uint64_t begin = 0, end = 0;
    bool empty = true;         // no layer holds t (a grid of one time step)
    // The layers beyond the run on the later side have every vertex above t: what slice_mesh
    // learns from a pass over the whole mesh, from the offsets alone.
    bool later_above = false;
};
// Throws std::invalid_argument as slice_time documents.
TimeRun time_run(const Mesh& mesh, const GridShape& grid, std::span<const uint64_t> offsets, double t);

// Whether vertices on the plane are sliced from below (the plane at c - epsilon) after a run
// that met none above it: slice.hpp's rule for a plane at the mesh's top extent.
inline bool slice_again_from_below(bool saw_above, bool saw_on, bool later_above) { return !saw_above && saw_on && !later_above; }

}  // namespace isohull::slice_detail
