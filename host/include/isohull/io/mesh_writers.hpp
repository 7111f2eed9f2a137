// Mesh output by file extension: .ply (binary little endian, 3D), .obj (2D lines, 3D
// triangles), .off (Geomview OFF in 3D, 4OFF in 4D, nOFF otherwise), .vtu (VTK XML
// unstructured grid, any dimension, its arrays in raw appended data with UInt64 sizes: Float32
// points of three coordinates, those past the third as Float32 point data coordinate3, ...;
// Int64 connectivity and offsets, UInt8 cell types), .npy (NAME.vertices.npy and
// NAME.simplices.npy), .pvtu (an index and one .vtu piece, NAME_0.vtu: io/mesh_parts.hpp; under
// mpirun a piece a rank). Always written to a temporary name and renamed. Text coordinates are
// printf's "%.9g" of each float, which reads back as the same float. The files are built in
// large chunks, formatted on `threads` threads and written in order: the bytes do not depend on
// the thread count.
#pragma once

#include <string>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

struct MeshWriteOptions {
    int threads = 1;
};

// Per-vertex normals (3 per vertex, 3D only) for .ply and .obj; empty for none.
void write_mesh(const std::string& path, const Mesh& mesh, const std::vector<float>& normals = {}, const MeshWriteOptions& options = {});

// The file names write_mesh produces for path (two for .npy and .pvtu).
std::vector<std::string> mesh_output_files(const std::string& path);

// A full-dimensional mesh (an interval volume) by extension: .vtu (VTK cells: triangles,
// tetrahedra, poly-vertices from 4-simplices on; the band as Int32 cell data "band"), .npy
// (NAME.vertices.npy float32 (V, dim), NAME.simplices.npy uint64 (S, dim + 1) and
// NAME.band.npy int32 (S,)), .off for dim 2 alone (nOFF 2 with triangle faces: OFF faces
// are polygons, so tetrahedra have no meaning there). Throws std::runtime_error naming the
// file for another extension or dimension, before writing anything.
void write_solid_mesh(const std::string& path, const SolidMesh& mesh, const MeshWriteOptions& options = {});
// The same check alone, to refuse a bad --out before any work.
void check_solid_mesh_output(const std::string& path, int dim);
// The file names write_solid_mesh produces for path (three for .npy).
std::vector<std::string> solid_mesh_output_files(const std::string& path);

}  // namespace isohull
