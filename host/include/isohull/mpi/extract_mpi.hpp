// Extraction across the ranks of an MPI job (optional: built where MPI is, Debian's
// libopenmpi-dev): each rank extracts one slab of the last axis (core/slabs.hpp), on the CPU or
// its Vulkan device, and the ranks write the output file together with MPI-IO, each its part's
// bytes at their place (io/mesh_parts.hpp), or rank 0 gathers the whole mesh: extract_cpu's
// bytes for any number of ranks, since the slabs' vertices and simplices are runs of the whole
// mesh's and their seams are right by construction.
#pragma once

#include <exception>
#include <functional>
#include <vector>

#include <mpi.h>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/core/slabs.hpp>
#include <isohull/cpu/extract.hpp>
#include <isohull/interval/interval_volume.hpp>
#include <isohull/io/mesh_parts.hpp>

namespace isohull::mpi {

// Whether this process was started by mpirun or mpiexec (Open MPI's environment, or a PMI
// launcher's), so that a program may call MPI_Init only then.
bool launched();

// MPI_Init at construction and MPI_Finalize at destruction; one per process.
class Job {
public:
    Job(int& argc, char**& argv);
    ~Job();
    Job(const Job&) = delete;
    Job& operator=(const Job&) = delete;
    int rank() const { return rank_; }
    int size() const { return size_; }
    int rank_on_node() const { return rank_on_node_; }  // among the ranks sharing its node's memory
    MPI_Comm comm() const { return MPI_COMM_WORLD; }
    static Job* current();  // the process's job, or null

private:
    int rank_ = 0, size_ = 1, rank_on_node_ = 0;
};

// Collective: after a step that may have failed on some ranks (`failure` null where it did
// not), every rank throws std::runtime_error with the lowest failing rank's message; a failure
// on one rank never leaves the others waiting.
void agree(MPI_Comm comm, std::exception_ptr failure);

// A rank's seconds in the job's steps.
struct RankTimes {
    double read = 0, balance = 0, extract = 0, scan = 0, write = 0;
};
// Collective: every rank's times, in rank order, on rank 0 (empty on the others).
std::vector<RankTimes> gather_times(MPI_Comm comm, const RankTimes& mine);

// A rank's part of the whole mesh: its slab's owned vertices and its simplices, by the whole
// mesh's vertex ids, and where they lie in it.
struct RankMesh {
    Mesh mesh;
    MeshPart part;
    std::vector<float> shared_positions;  // SlabMesh's: the next rank's vertices it names
    std::vector<int64_t> slabs;           // the ranks' slabs it was cut from (the even ones where none were given)
};

// The vertex layers rank `rank` reads (slab_reach) for its slab of `slabs` (the ranks'
// boundaries: balanced_slabs'; empty for split_layers' even ones): what each rank reads of its
// input (ReadOptions::layers).
SlabReach reach_of_rank(const GridShape& whole, const std::vector<int64_t>& slabs, int rank, int ranks);

// Collective: slabs balanced by cost (balanced_layers): each rank counts the active cells of
// each layer of its even slab (split_layers') from the layers it holds, on `threads` threads,
// and the counts are summed over the ranks. The same boundaries on every rank.
std::vector<int64_t> balanced_slabs(MPI_Comm comm, const GridShape& whole, const HeldLayers& held, double isovalue, int threads = 1);
// The same for an interval volume's levels from lo to hi (active_band_cells_per_layer).
std::vector<int64_t> balanced_band_slabs(MPI_Comm comm, const GridShape& whole, const HeldLayers& held, double lo, double hi, int threads = 1);

// How a rank extracts cell layers [first_cell, end_cell) of the grid into `out` with their
// stats, as cpu/slabs.hpp's extract_slab does: on the CPU, or on the rank's device
// (Extractor::extract_slab, VulkanExtractor::extract_slab), the same bytes.
using SlabExtraction = std::function<void(int64_t first_cell, int64_t end_cell, SlabMesh& out, ExtractStats& stats)>;

// Collective: each rank extracts its slab of `slabs` (as reach_of_rank's) of the grid `whole`
// with `slab` (from the layers it holds: at least reach_of_rank's) and learns where its part
// lies in the whole mesh (an exclusive scan of the ranks' counts). `stats`, where given (on
// every rank or on none: it adds a collective): the whole grid's, on every rank. `times`: this
// rank's extract seconds (its slab alone) and scan seconds (with the wait for the slowest
// slab). Errors as agree's.
void extract(MPI_Comm comm, const GridShape& whole, const std::vector<int64_t>& slabs, const SlabExtraction& slab, RankMesh& out,
             ExtractStats* stats = nullptr, RankTimes* times = nullptr);
// The same on the CPU: extract_slab from the held layers with these options.
void extract(MPI_Comm comm, const GridShape& whole, const std::vector<int64_t>& slabs, const HeldLayers& held, const ExtractOptions& options,
             const CpuOptions& cpu, RankMesh& out, ExtractStats* stats = nullptr, RankTimes* times = nullptr);

// Collective: rank 0 receives the whole mesh (the others an empty one), after making room for
// it or saying why not, to every rank.
void gather(MPI_Comm comm, const RankMesh& part, Mesh& out);

// A rank's part of an interval volume: its slab's own vertices and simplices (by the whole
// mesh's vertex ids, with their bands and edges) and where their runs lie (MeshPart's runs: a
// level's vertices, a band's simplices).
struct RankSolidMesh {
    SolidMesh mesh;
    MeshPart part;
    std::vector<int64_t> slabs;  // the ranks' slabs it was cut from (the even ones where none were given)
};
// How a rank makes its slab of an interval volume: interval_slab on its backend.
using IntervalSlabExtraction = std::function<void(int64_t first_cell, int64_t end_cell, IntervalSlab& out, ExtractStats& stats)>;

// Collective: the interval volume of `levels` levels across the ranks, each rank its slab of
// `slabs` (as extract's) made by `slab`, numbered in the whole mesh (interval_volume's, byte for
// byte, written by solid_mesh_files(path, out.mesh, out.part) and write_files). `stats`,
// `times` and errors as extract's.
void interval(MPI_Comm comm, const GridShape& whole, const std::vector<int64_t>& slabs, size_t levels, const IntervalSlabExtraction& slab,
              RankSolidMesh& out, ExtractStats* stats = nullptr, RankTimes* times = nullptr);

// Collective: rank 0 receives the whole interval volume (the others an empty one), after making
// room for it or saying why not, to every rank.
void gather(MPI_Comm comm, const RankSolidMesh& part, SolidMesh& out);

// Collective: the ranks write `files` together (each rank's MeshFile for its part, made by
// mesh_files or solid_mesh_files), by MPI-IO, each its bytes at their offsets and rank 0 the
// bytes common to all: the single process's files. Each file goes to a temporary name that
// rank 0 renames once every rank's bytes are in; a failure on any rank leaves none of them.
void write_files(MPI_Comm comm, const std::vector<MeshFile>& files, int threads = 1);

// Collective: a .pvtu of one piece a rank (pvtu_piece_path's, in rank order), each rank
// writing its own piece (its part as a mesh of its own, with the next rank's vertices its
// simplices name) and rank 0 the index once every piece is written; a failure on any rank
// removes them all.
void write_pieces(MPI_Comm comm, const std::string& pvtu, const RankMesh& part, int threads = 1);

}  // namespace isohull::mpi
