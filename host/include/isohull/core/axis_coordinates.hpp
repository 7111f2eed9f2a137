// The last step of every extraction, on the host, so that the backends agree byte for byte:
// what makes index-space output world-space output beyond origin + spacing * index.
//
// Rectilinear axes. The extractors place every vertex at origin + spacing * (index + t); on an
// axis with coordinates of its own (GridShape::coordinates) it moves instead to c[i] (as a
// float) off its edge's axis, and on its edge's axis to lo + (hi - lo) * t, lo and hi being
// float(c[i]) and float(c[i + 1]) and t the edge's interpolation parameter (iso - a) / (b - a)
// in float, as the extractors compute it.
//
// Orientation. Simplices are oriented in index space with their normals towards lower values.
// An axis whose world coordinates decrease (negative spacing, decreasing coordinates) mirrors
// the grid; an odd number of them would turn every normal around, so then the first two
// vertices of each simplex are swapped.
//
// Layers (ExtractOptions::layer_levels). Each layer's crossings are at that layer's level, the
// last axis's where value - level is 0 (layered_edge_t), as above on rectilinear axes. A GPU
// backend's vertices are placed here from their edges alone; the CPU extractor places them
// where it reads the edge's values, with the same float arithmetic, on uniform axes, and leaves
// rectilinear ones to this pass.
#pragma once

#include <array>
#include <cstdint>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>

namespace isohull {

// A layered vertex's parameter along its edge: a and b are the edge's end values, `level` the
// lower end's layer's level and `next_level` the next layer's (used on the last axis only,
// where F = value - level runs from a - level to b - next_level).
inline float layered_edge_t(float a, float b, bool on_last_axis, float level, float next_level) {
    if (!on_last_axis) return (level - a) / (b - a);
    const float A = a - level, B = b - next_level;
    return A != B ? A / (A - B) : 0.0f;
}

// A vertex's coordinate on a uniform axis: origin + spacing * (index + t), t being its edge
// parameter on its edge's axis and 0 elsewhere. One expression for every pass that places
// vertices, so that a compiler contracting a * b + c into one rounding does so alike in each.
inline float uniform_coordinate(float origin, float spacing, int64_t index, float t) {
    return origin + spacing * (static_cast<float>(index) + t);
}

// Whether the grid's index-to-world map reverses orientation (an odd number of decreasing axes).
bool mirrors_orientation(const GridShape& shape);

// Whether finish_in_world changes anything for this grid and these options.
inline bool needs_world_finish(const GridShape& shape, const ExtractOptions& options = {}) {
    return !options.layer_levels.empty() || shape.rectilinear() || mirrors_orientation(shape);
}

// Does nothing for a grid with increasing uniform axes and one isovalue.
void finish_in_world(const ScalarField& field, const ExtractOptions& options, Mesh& mesh, int threads = 1);

// finish_in_world's placement with layer levels alone (no change of orientation): for a
// backend that extracted a layered field's signs with one isovalue.
void place_layered_vertices(const ScalarField& field, std::span<const double> layer_levels, Mesh& mesh, int threads = 1);
// The same for a field that is a box of a larger grid whose index is index_offset more on each
// axis (uniform axes there): the positions the larger grid's placement gives, bit for bit.
void place_layered_vertices(const ScalarField& field, std::span<const double> layer_levels, const std::array<int64_t, kMaxGridDim>& index_offset,
                            Mesh& mesh, int threads = 1);

// With ExtractOptions::layer_levels: std::invalid_argument unless there is one finite level per
// layer of the last axis of a grid of two axes or more.
void check_layer_levels(const GridShape& shape, const ExtractOptions& options);

}  // namespace isohull
