// Extraction across the ranks of an MPI job (optional: built where MPI is, Debian's
// libopenmpi-dev): each rank extracts one slab of the last axis (cpu/slabs.hpp) and rank 0
// gathers the whole mesh, extract_cpu's bytes for any number of ranks, since the slabs'
// vertices and simplices are runs of the whole mesh's and their seams are right by
// construction.
#pragma once

#include <exception>
#include <vector>

#include <mpi.h>

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/cpu/extract.hpp>
#include <isohull/cpu/slabs.hpp>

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
    MPI_Comm comm() const { return MPI_COMM_WORLD; }
    static Job* current();  // the process's job, or null

private:
    int rank_ = 0, size_ = 1;
};

// Collective: after a step that may have failed on some ranks (`failure` null where it did
// not), every rank throws std::runtime_error with the lowest failing rank's message; a failure
// on one rank never leaves the others waiting.
void agree(MPI_Comm comm, std::exception_ptr failure);

// Each rank's seconds in the job's steps, on rank 0.
struct RankTimes {
    std::vector<double> extract, gather;
};

// Rank `rank`'s slab of `ranks` (split_layers) and the vertex layers it reads (slab_reach):
// what each rank reads of its input (ReadOptions::layers).
SlabReach reach_of_rank(const GridShape& whole, int rank, int ranks);

// Collective: each rank extracts its slab of the grid `whole` from the layers it holds (at
// least reach_of_rank's); rank 0 receives the whole mesh in `out` (the others an empty one)
// and, where given (on every rank or on none: they add collectives), the whole grid's stats and
// the ranks' times. The options as extract_slab's. Errors as agree's.
void extract(MPI_Comm comm, const GridShape& whole, const HeldLayers& held, const ExtractOptions& options, const CpuOptions& cpu, Mesh& out,
             ExtractStats* stats = nullptr, RankTimes* times = nullptr);

}  // namespace isohull::mpi
