// Checks of an extracted mesh against the paper's theorems: a simplicial complex (Theorem 1)
// that is a (d-1)-manifold with boundary (Theorem 2) whose boundary lies on the grid's
// boundary, consistently oriented.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "../core/grid.hpp"

namespace isohull {

struct MeshReport {
    bool simplicial_complex = true;  // no repeated vertex in a simplex, no duplicate simplex
    bool pseudo_manifold = true;     // every ridge in at most two simplices
    bool boundary_on_grid_boundary = true;  // ridges in one simplex lie in a boundary facet of the grid
    bool oriented = true;            // the two simplices at an interior ridge induce opposite orientations
    int64_t boundary_ridges = 0;
    int64_t euler_characteristic = 0;  // over all faces of all dimensions
    std::string problem;             // the first failure, in words; empty when all hold

    bool ok() const { return problem.empty(); }
};

MeshReport validate_mesh(const Mesh& mesh, const GridShape& grid);

// Neighbours across (d-2)-faces: for simplex s and its face opposite vertex j, the adjacent
// simplex at adjacency[s * dim + j], or -1 on the boundary.
std::vector<int64_t> simplex_adjacency(const Mesh& mesh);

}  // namespace isohull
