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
#pragma once

#include <isohull/core/grid.hpp>

namespace isohull {

// Whether the grid's index-to-world map reverses orientation (an odd number of decreasing axes).
bool mirrors_orientation(const GridShape& shape);

// Whether finish_in_world changes anything for this grid.
inline bool needs_world_finish(const GridShape& shape) { return shape.rectilinear() || mirrors_orientation(shape); }

// Does nothing for a grid with increasing uniform axes.
void finish_in_world(const ScalarField& field, double isovalue, Mesh& mesh, int threads = 1);

}  // namespace isohull
