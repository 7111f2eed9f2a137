// An exact self-intersection check of a (d-1)-simplicial mesh in R^d (d = 1 to 6): does any
// pair of simplices meet in more than the face spanned by the vertices they share (by index)?
//
// The paper's table lookup (§2.2) builds each cell's patch on edge midpoints and then moves the
// vertices along their edges to the interpolated positions; whether that can make the surface
// intersect itself in 4D and above is the paper's open question. This check answers it for a
// given mesh, exactly: float coordinates are dyadic rationals, and every predicate is decided
// in exact arithmetic (a floating-point filter first, GMP where the filter cannot decide).
//
// The design note is intersections.cpp's: candidate pairs from a uniform grid of bounding
// boxes, then per pair supporting planes (axis planes, each simplex's own hyperplane) and,
// where none decides, an exact linear program.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

struct IntersectionReport {
    int64_t candidate_pairs = 0;       // pairs whose closed bounding boxes meet
    int64_t linear_programs = 0;       // of those, the pairs no supporting plane decided
    int64_t intersecting_pairs = 0;    // pairs meeting beyond their shared face
    int64_t degenerate_simplices = 0;  // simplices whose vertices are affinely dependent (not paired)
    // The first few intersecting pairs (simplex indices, lower first) and degenerate simplices.
    std::vector<std::pair<uint64_t, uint64_t>> pairs;
    std::vector<uint64_t> degenerate;

    bool ok() const { return intersecting_pairs == 0 && degenerate_simplices == 0; }
};

// Positions must be finite (std::invalid_argument otherwise, and for a dimension outside 1-6
// or a vertex index out of range). `examples` bounds the pairs and simplices listed.
IntersectionReport find_self_intersections(const Mesh& mesh, size_t examples = 16);

// Whether simplices s and t of the mesh (both not degenerate) meet beyond their shared face.
bool simplices_intersect(const Mesh& mesh, uint64_t s, uint64_t t);

}  // namespace isohull
