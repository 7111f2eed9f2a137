#include "ranks.hpp"

#ifdef ISOHULL_HAVE_MPI

#include <exception>
#include <functional>
#include <optional>
#include <utility>

namespace isohull::cli {

mpi::Job* job_of_ranks() {
    mpi::Job* job = mpi::Job::current();
    return job && job->size() > 1 ? job : nullptr;
}

Volume load_rank_part(const InputArgs& in, int threads, bool quiet, const mpi::Job& job, const std::vector<int64_t>& slabs, bool whole) {
    const int rank = job.rank(), size = job.size();
    std::function<std::pair<int64_t, int64_t>(const GridShape&)> part;
    if (!whole)
        part = [=](const GridShape& grid) {
            const SlabReach reach = mpi::reach_of_rank(grid, slabs, rank, size);
            return std::pair(reach.first, reach.last);
        };
    return load_volume(in, threads, quiet, part);
}

Volume load_even_parts(const InputArgs& in, int threads, bool quiet, const mpi::Job& job, bool whole_on_rank0) {
    std::optional<Volume> volume;
    std::exception_ptr failure;
    try {
        volume.emplace(load_rank_part(in, threads, quiet, job, {}, whole_on_rank0 && job.rank() == 0));
    } catch (...) {
        failure = std::current_exception();
    }
    mpi::agree(job.comm(), failure);
    return std::move(*volume);
}

}  // namespace isohull::cli

#endif
