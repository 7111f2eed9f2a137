// What slicing a run of simplices needs that does not depend on where the plane is, kept for a
// run that is sliced many times (TimeSlicer: an animation, a time slider). Internal to
// isohull::slice.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <isohull/core/grid.hpp>

#include "edge_map.hpp"

namespace isohull::slice_detail {

// A mesh vertex's grid edge, decoded: its lower grid vertex and axis.
struct GridEdge {
    static constexpr int32_t kUnknown = -2;
    std::array<int32_t, kMaxGridDim> corner{};
    int32_t axis = kUnknown;  // -1: no edge of the grid
};

// Simplices [begin, end) of a mesh, whose vertices lie in [first, last], for planes across one
// axis: each simplex's vertices sorted by id, as offsets from first, with the sort's parity in
// the top bit of the first; its edges (the pairs (i, j), i < j, of the sorted vertices, in
// lexicographic order) numbered in the order first met, but for those whose ends have the same
// coordinate along the axis, which no such plane crosses; and the grid edges of the range,
// decoded by the first slice that needs them. A slice then sorts nothing and looks nothing up
// in a map: a crossed edge's slice vertex is found by the edge's number, in crossing_of_edge.
struct LayerIndex {
    static constexpr uint32_t kOdd = uint32_t(1) << 31, kNoEdge = UINT32_MAX;
    uint64_t begin = 0, end = 0, first = 0, last = 0;
    int dim = 0;  // 0: no index
    int axis = -1;
    std::vector<uint32_t> vertices;  // dim a simplex
    std::vector<uint32_t> edges;     // dim (dim - 1) / 2 a simplex
    uint64_t num_edges = 0;
    std::vector<std::array<uint32_t, 2>> ends;  // per edge: its ends' offsets from first, lower id first
    std::vector<GridEdge> grid_edges;  // over [first, last], or empty
    // During a slice, 1 + the slice vertex made on an edge, or at a vertex on the plane (a
    // crossing of every edge there on a grid facet), by offset from first; 0 for none (cleared
    // by each run). One more edge slot than edges: the spare, written and never read.
    std::vector<uint32_t> crossing_of_edge, crossing_of_vertex;
    // Per crossing of the run: its edge, or its vertex on the plane (offset from first) | kOdd.
    OutputVector<uint32_t> crossed;
    // The slice vertex's grid face (Slicer::face_code) on each edge and at each vertex, which
    // depends on the grid and the plane's axis alone: kFaceUnknown until a slice needs it. An
    // index belongs to one mesh, grid and axis.
    static constexpr uint64_t kFaceUnknown = UINT64_MAX - 1;
    std::vector<uint64_t> face_of_edge, face_of_vertex;

    uint64_t simplices() const { return end - begin; }
};

// The index of simplices [begin, end) of `mesh` for planes across `axis`, built with `map`
// (cleared) as scratch, into the memory `index` has. Returns false, leaving `index` unusable
// (dim 0), when their vertex range or edge count does not fit 31 bits or the range is far
// larger than the run (vertices not in grid order), where the slicer's own map is the better
// tool.
bool build_layer_index(const Mesh& mesh, uint64_t begin, uint64_t end, int axis, EdgeMap& map, LayerIndex& index);

// The least and greatest of ids [begin, end).
std::array<uint64_t, 2> id_range(const uint64_t* ids, uint64_t begin, uint64_t end);

// The simplex's vertices sorted by id, each packed with its slot (id << 3 | slot), by a
// branch-free insertion sort (min and max: swapping in memory stalls on store forwarding);
// returns the number of swaps, whose parity is the permutation's.
template <int D>
inline int sort_by_id(const uint64_t* v, uint64_t* sorted) {
    for (int j = 0; j < D; ++j) sorted[j] = v[j] << 3 | static_cast<uint64_t>(j);
    int swaps = 0;
    for (int a = 1; a < D; ++a)
        for (int b = a; b > 0; --b) {
            swaps += sorted[b - 1] > sorted[b];
            const uint64_t lo = std::min(sorted[b - 1], sorted[b]), hi = std::max(sorted[b - 1], sorted[b]);
            sorted[b - 1] = lo;
            sorted[b] = hi;
        }
    return swaps;
}

// The position of pair (i, j), i < j, among the pairs of d sorted vertices in lexicographic
// order.
constexpr int pair_slot(int d, int i, int j) { return i * (2 * d - i - 1) / 2 + (j - i - 1); }

}  // namespace isohull::slice_detail
