// The command line across the ranks of an MPI job (mpirun -n P isohull extract|interval):
// what `extract` and `interval` share. Built where MPI is (ISOHULL_HAVE_MPI).
#pragma once

#ifdef ISOHULL_HAVE_MPI

#include <cstdint>
#include <string>
#include <vector>

#include <isohull/io/volume.hpp>
#include <isohull/mpi/extract_mpi.hpp>

#include "input.hpp"

namespace isohull::cli {

// An MPI job of more than one rank (mpirun -n P), or null.
mpi::Job* job_of_ranks();

// A rank's part of the volume: its slab's reach (of `slabs`, or the even ones where empty:
// Volume::held_field), or the whole where `whole` (rank 0, for a step that reads it all).
Volume load_rank_part(const InputArgs& in, int threads, bool quiet, const mpi::Job& job, const std::vector<int64_t>& slabs, bool whole);

// load_rank_part for the even slabs on every rank, a rank that cannot read stopping them all.
Volume load_even_parts(const InputArgs& in, int threads, bool quiet, const mpi::Job& job, bool whole_on_rank0);

// --slabs balanced: the ranks' slabs balanced by the active cells of the band of levels lo to hi
// (lo == hi: an isosurface; mpi::balanced_slabs) in `volume` as load_even_parts read it, and
// `volume` read again on the ranks whose new slab reaches past the layers they hold (rank 0
// keeps the whole where whole_on_rank0); `times` gets the balance's seconds and the reread's.
std::vector<int64_t> balance_rank_slabs(mpi::Job& job, const InputArgs& in, int threads, bool quiet, bool whole_on_rank0, double lo, double hi,
                                        Volume& volume, mpi::RankTimes& times);

}  // namespace isohull::cli

#endif
