// How a grid is cut into slabs of its last (slowest) axis, each extracted on its own (on the
// CPU, cpu/slabs.hpp; on Vulkan, VulkanExtractor::extract_slab; a rank of an MPI job each:
// host/mpi/), whose meshes joined in slab order are the whole grid's mesh, byte for byte: the
// seams are right by construction, with no merging of vertices after.
//
// Slab k holds the cells of layers [first_cell, end_cell) of the last axis, and owns the mesh
// vertices whose grid edges start in vertex layers [first_cell, end_cell) (the last slab: up
// to the top layer). It reads vertex layers first_cell - 1 to end_cell + 1 where the grid has
// them, one more on each side than its cells: with missing values an edge is a mesh vertex only
// if a complete cell holds it, and the edges on a slab's first and last layers lie in the cells
// of both neighbours. The whole mesh numbers vertices by grid edge and simplices by cell, so a
// slab's owned vertices and its simplices are runs of the whole mesh's, and the vertices its
// top cells share with the next slab are that slab's first ones.
#pragma once

#include <cstdint>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

// `parts` slabs of as even a number of cell layers as can be (parts - 1 boundaries and the two
// ends: cell layers [b[k], b[k + 1])). A slab of no cells where there are fewer layers than
// parts. Throws std::invalid_argument for parts < 1 or a grid of no cells.
std::vector<int64_t> split_layers(const GridShape& grid, int parts);

// The vertex layers a slab reads: [first, last] (inclusive).
struct SlabReach {
    int64_t first = 0, last = 0;
};
SlabReach slab_reach(const GridShape& grid, int64_t first_cell, int64_t end_cell);

// Vertex layers [first, first + n) of a larger grid in memory: `samples`' data, type and
// strides (its shape's last size is n; the rest of its shape is not read). A rank of an MPI
// job holds its slab's reach alone (ReadOptions::layers).
struct HeldLayers {
    ScalarField samples;
    int64_t first = 0;
    int64_t count() const { return samples.shape.size[samples.shape.dim - 1]; }
};
// Layers [first, last] of the grid `whole`, from the held ones (which must contain them): a
// view, no copy. std::invalid_argument where they are not held.
ScalarField layer_field(const GridShape& whole, const HeldLayers& held, int64_t first, int64_t last);

// What an active cell costs to extract in units of a cell's share of the pass over all cells:
// on one thread a 256^3 gyroid's 1.6 M active cells took about 70 ns each, a cell of rows with
// no crossing 0.7 ns.
inline constexpr int64_t kActiveCellCost = 100;

// `parts` slabs as split_layers gives them, but of even cost rather than of even layers: a
// layer costs cells_per_layer plus kActiveCellCost for each of its active cells (`active`, one
// count a cell layer of the whole grid).
std::vector<int64_t> balanced_layers(const std::vector<int64_t>& active, int64_t cells_per_layer, int parts);

struct SlabMesh {
    // The owned vertices (positions, edge_of_vertex: the whole grid's) and the slab's simplices,
    // whose vertex ids count from the slab's first owned vertex: ids from owned_vertices on are
    // the next slab's first vertices.
    Mesh mesh;
    uint64_t owned_vertices = 0;
    // The positions of the next slab's first vertices that the slab's simplices name (ids from
    // owned_vertices on): what a piece of its own (.pvtu) holds besides the owned vertices.
    std::vector<float> shared_positions;
};

// Appends the next slab's mesh to the whole mesh joined so far (its ids offset by the vertices
// before it).
void append_slab(Mesh& whole, const SlabMesh& slab);

}  // namespace isohull
