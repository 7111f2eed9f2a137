// The boundary of the placing triangulation (Clarkson et al.'s incremental hull with a fixed
// insertion order) of a point set, in exact integer arithmetic.
//
// Points are inserted in the caller's order. While they span a flat of dimension k < d, the
// whole k-dimensional triangulation is kept: a point off the flat is coned over every cell, a
// point in it is joined to the boundary faces it strictly sees. Once the points span R^d only
// the boundary is kept, as facets with outward integer normals and neighbour links: a new point
// removes the facets it strictly sees and is joined to the horizon. Facets coplanar with the
// new point are not seen, which is what makes the triangulation canonical (the paper's §2.1)
// with no perturbation.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <isohull/tables/polytope.hpp>

namespace isohull::tables {

struct BoundaryFacet {
    std::array<uint32_t, kMaxDim> v{};  // dim point indices
    uint32_t inner = 0;                 // a point strictly on the hull's side of the facet
};

template <class T>
struct HullWorkspace;

// Computes the boundary facets of the placing triangulation of points[0..count) (row-major,
// dim coordinates each) into out. Returns false, leaving out empty, when the points do not
// span R^dim. A point that is not strictly outside the current hull is skipped. The workspace
// keeps allocations across calls; one per thread.
template <class T>
bool placing_hull_boundary(int dim, const int64_t* points, uint32_t count, HullWorkspace<T>& ws,
                           std::vector<BoundaryFacet>& out);

// The same in steps, to share the work on a common prefix of several point sets: insert
// points[begin..end) (begin == 0 starts afresh; otherwise `points` may be a new array whose
// first `begin` points are the ones inserted before), then read the boundary; hull_mark and
// hull_rollback (below) return to an earlier prefix.
//
// `supports`, when given, holds per point a bit mask of the supporting hyperplanes it lies on
// (hyperplanes no point lies beyond, such as a polytope's facets). A full-dimensional facet
// whose vertices share one lies in that hyperplane, so no point can ever see it: it is left out
// of the visibility scans and of the result.
template <class T>
void placing_hull_insert(int dim, const int64_t* points, uint32_t begin, uint32_t end, HullWorkspace<T>& ws,
                         const uint64_t* supports = nullptr);
template <class T>
bool placing_hull_result(const HullWorkspace<T>& ws, std::vector<BoundaryFacet>& out);

// Marks for a depth-first walk over point sets that share prefixes: hull_mark remembers the
// hull as it is, hull_rollback returns to the latest mark and forgets it. Marks nest. Between
// them, insertions must continue the same points array (see placing_hull_insert); begin == 0
// drops all marks.
template <class T>
void hull_mark(HullWorkspace<T>& ws);
template <class T>
void hull_rollback(HullWorkspace<T>& ws);

// Workspaces are opaque; these make one per number type.
template <class T>
HullWorkspace<T>* new_hull_workspace();
template <class T>
void delete_hull_workspace(HullWorkspace<T>*);

}  // namespace isohull::tables
