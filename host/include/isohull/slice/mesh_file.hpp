// The sliceable mesh file (.ihmesh): an extracted mesh with the grid it came from and its time
// layers, so that `isohull slice` reads one file and slices any time without extracting again.
//
// Version 1, little endian. A 192-byte header:
//
//   offset  type     field
//   0       char[8]  magic "ISOHULLM"
//   8       u32      format version (1)
//   12      u32      dimension d (1 to 6): of the grid, and of the mesh's positions
//   16      i64[6]   grid vertices per axis, axis 0 first (0 past d)
//   64      f64[6]   grid spacing per axis (0 past d)
//   112     f64[6]   grid origin per axis (0 past d)
//   160     u64      vertices V
//   168     u64      simplices S
//   176     u64      layer offsets L = size[d-1] + 1
//   184     u64      rectilinear axes: bit a set when axis a has coordinates of its own
//
// then the body, each section 8-byte aligned:
//
//   1. layer offsets, u64[L]: layer_offsets(mesh, grid), the simplices of time layer k are
//      [offsets[k], offsets[k+1]);
//   2. simplices, u64[S][d] (Mesh::simplices);
//   3. edge of each vertex, u64[V] (Mesh::edge_of_vertex);
//   4. positions, f32[V][d] (Mesh::positions);
//   5. for each rectilinear axis a, in axis order: its coordinates, f64[size[a]]
//      (GridShape::coordinates; spacing and origin are then unused for that axis).
//
// The file is exactly 192 + 8 L + 8 S d + 8 V + 4 V d + 8 (sum of the rectilinear axes' sizes)
// bytes long, rounded up to a multiple of 8.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

struct SliceableMesh {
    Mesh mesh;
    GridShape grid;
    std::vector<uint64_t> layers;  // layer_offsets(mesh, grid)
};

// Writes mesh (extracted from grid) with its layer offsets, to a temporary name then renamed.
// Throws std::invalid_argument for a mesh that does not fit the grid or is out of time order
// (layer_offsets) and std::runtime_error naming the file (one line) when it cannot be written.
void write_sliceable_mesh(const std::string& path, const Mesh& mesh, const GridShape& grid);

// Reads and checks a file: its size against the header before anything is allocated, then the
// magic, version, dimension, grid, every vertex id and edge in range, and the layer offsets
// against the simplices. Errors are std::runtime_error, one line starting with the path.
SliceableMesh read_sliceable_mesh(const std::string& path);

}  // namespace isohull
