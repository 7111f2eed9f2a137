#include "ranks.hpp"

#ifdef ISOHULL_HAVE_MPI

#include <chrono>
#include <exception>
#include <functional>
#include <optional>
#include <utility>

#include <isohull/support/clock.hpp>

#include "step.hpp"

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

std::vector<int64_t> balance_rank_slabs(mpi::Job& job, const InputArgs& in, int threads, bool quiet, bool whole_on_rank0, double lo, double hi,
                                        Volume& volume, mpi::RankTimes& times) {
    const auto started = std::chrono::steady_clock::now();
    std::vector<int64_t> slabs;
    {
        const Step step("balancing the ranks' slabs");
        slabs = mpi::balanced_band_slabs(job.comm(), volume.shape, {volume.held_field(), volume.first_layer}, lo, hi, threads);
    }
    const SlabReach reach = mpi::reach_of_rank(volume.shape, slabs, job.rank(), job.size());
    const int64_t held = volume.held_field().shape.size[volume.shape.dim - 1];
    times.balance = seconds_since(started);
    // Only the ranks whose slab grew read again; then all agree on how that went.
    std::exception_ptr failure;
    const bool whole = whole_on_rank0 && job.rank() == 0;
    if (!whole && (reach.first < volume.first_layer || reach.last >= volume.first_layer + held)) {
        const auto t_read = std::chrono::steady_clock::now();
        try {
            volume = Volume();  // the even slab's layers go before the balanced slab's come
            volume = load_rank_part(in, threads, quiet, job, slabs, false);
        } catch (...) {
            failure = std::current_exception();
        }
        times.read += seconds_since(t_read);
    }
    mpi::agree(job.comm(), failure);
    return slabs;
}

}  // namespace isohull::cli

#endif
