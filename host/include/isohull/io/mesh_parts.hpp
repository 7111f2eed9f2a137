// A mesh file made by several writers, each holding a part of the mesh: the ranks of an MPI job
// (host/mpi/) write one file together, each its own bytes at their place, and the file is
// write_mesh's for the whole mesh, byte for byte.
//
// Every format here is a header made from the whole mesh's counts alone, then arrays with a
// record per vertex or per simplex (and a footer). A part is a run of the whole mesh's vertices
// and a run of its simplices, its simplices holding the whole mesh's vertex ids, so its bytes of
// each array are a run of the array's: a writer makes the same header as every other, its own
// records, and a sink puts them in place (MeshSink). write_mesh is one part, the whole, written
// in order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull {

// A run of a whole mesh's array: its first index and its length.
struct MeshRun {
    uint64_t first = 0, count = 0;
};
// Where a part lies in the whole mesh: its first vertex and first simplex, and the whole
// mesh's counts. A part may instead be several runs of each array (an interval volume's part
// across ranks: a run a level and a band), its vertices and simplices those runs one after the
// other; every part then has as many runs, and run k of every part comes before run k + 1 of
// any (a sink writes each run as its own array: MeshSink::own).
struct MeshPart {
    uint64_t first_vertex = 0, first_simplex = 0;
    uint64_t vertices = 0, simplices = 0;
    std::vector<MeshRun> vertex_runs, simplex_runs;  // empty: one run from first_vertex / first_simplex
};
// The part that is the whole mesh.
template <class M>
MeshPart whole_mesh_part(const M& mesh) {
    return {.vertices = mesh.num_vertices(), .simplices = mesh.num_simplices()};
}

// The bytes of one file, in the order they lie in it.
class MeshSink {
public:
    virtual ~MeshSink() = default;
    // Bytes every part makes alike (a header, the sizes in an array's header, a footer): the
    // file holds them once.
    virtual void common(std::string_view bytes) = 0;
    // This part's bytes of an array: after the other parts' bytes before it.
    virtual void own(const void* data, size_t size) = 0;
    // The same for records [0, n) formatted at most max_bytes each: format(p, begin, end)
    // writes records [begin, end) at p and returns their end; it may write up to
    // kFormatScratch bytes past it. Called for runs of records in any order, from several
    // threads at once.
    using Format = std::function<char*(char* p, size_t begin, size_t end)>;
    virtual void own_records(size_t n, size_t max_bytes, const Format& format) = 0;
    static constexpr size_t kFormatScratch = 64;
};

// One file of a mesh output and how its bytes are made.
struct MeshFile {
    std::string path;
    std::function<void(MeshSink&)> write;
};

// The files of `path` (two for .npy) for the part `mesh` of a whole mesh, placed at `part`:
// `mesh` holds the part's vertices and simplices, the simplices by the whole mesh's vertex ids.
// Normals (3D, 3 per vertex, for .ply and .obj) only for the whole mesh. The files' writers
// read `mesh` and `normals` when they run: both must outlive them. The checks and formats as
// write_mesh's; std::runtime_error naming the file before anything is written.
std::vector<MeshFile> mesh_files(const std::string& path, const Mesh& mesh, const MeshPart& part, const std::vector<float>& normals = {});
// The same for a full-dimensional mesh, as write_solid_mesh (three for .npy).
std::vector<MeshFile> solid_mesh_files(const std::string& path, const SolidMesh& mesh, const MeshPart& part);

// The files in order, each to a temporary name first, renamed together (as write_mesh does).
void write_mesh_files(const std::vector<MeshFile>& files, int threads = 1);

// A .pvtu (VTK's parallel unstructured grid, which ParaView reads piece by piece): an XML index
// of pieces NAME_0.vtu, NAME_1.vtu, ... beside it, each a .vtu of its own holding a part's
// vertices and the other parts' vertices that its simplices name, numbered from 0 (so the
// vertices on a seam are in both pieces). The piece files' paths and the index's text.
std::string pvtu_piece_path(const std::string& pvtu, int piece);
std::string pvtu_text(const std::string& pvtu, int dim, int pieces);

}  // namespace isohull
