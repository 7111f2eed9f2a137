// The paper's basic algorithm (§2.1) for one grid cell, without a table: the canonical
// placing hull of the cell's positive vertices and its crossing points at their interpolated
// positions, in exact arithmetic. Table lookup (§2.2) builds the hull on the edge midpoints
// and moves the vertices afterwards; this builds it where the vertices are.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <isohull/tables/patch.hpp>
#include <isohull/tables/polytope.hpp>

namespace isohull::tables {

// One cube dimension (1 to 6). Cell-local coordinates: cube vertex v has bit a of v on axis a
// (the cube of make_cube, halved); the crossing on cube edge e = (u, v), u < v, along axis a,
// is u with its axis-a coordinate replaced by crossing[e], the float t measured from u. Every
// float in (0, 1) is a dyadic rational, so the points are scaled by one power of two 2^K (K the
// finest bit any crossing needs) to integers, exactly, and the hull is the one of
// placing_hull.hpp (GMP integers where int64 cannot be proved exact): the points inserted in
// lexicographic order of their coordinates, the last coordinate first; the patch is the hull's
// facets in no facet of the cube, as Patch holds them (edge indices of make_cube's edges,
// sorted, oriented towards the negative vertices). Under the default options a cube whose
// only positive vertices are two opposite corners takes the hull around its negative side,
// orientation flipped, as the tables do (tables/README.md).
class DirectCubePatcher {
public:
    explicit DirectCubePatcher(int dim, PatchOptions options = {});
    ~DirectCubePatcher();
    DirectCubePatcher(DirectCubePatcher&&) noexcept;
    DirectCubePatcher& operator=(DirectCubePatcher&&) noexcept;

    const Polytope& cube() const;

    // The patch of `labeling` (bit v: cube vertex v positive; neither 0 nor all ones) with
    // crossing[e] the position on each bipolar edge e (other entries are not read) into
    // `edges` (dim per simplex). Returns false, leaving `edges` empty, when a crossing is not
    // strictly inside its edge (t <= 0, t >= 1 or not a number: the point would coincide with a
    // cube vertex, the case the paper perturbs away) or needs a bit finer than 2^-61 (K > 61,
    // a crossing closer than about 2^-37 to the start of its edge). Thread-safe.
    bool patch(uint64_t labeling, std::span<const float> crossing, std::vector<uint32_t>& edges) const;

    static constexpr int kMaxScaleBits = 61;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace isohull::tables
