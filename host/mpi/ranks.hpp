// What the job's steps share: point-to-point transfers of any size and the ranks' slabs.
// Internal to host/mpi.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include <mpi.h>

#include <isohull/core/slabs.hpp>
#include <isohull/mpi/extract_mpi.hpp>
#include <isohull/support/clock.hpp>

namespace isohull::mpi::detail {

// MPI counts are ints: large arrays go in pieces of 1 GiB.
constexpr size_t kPiece = size_t(1) << 30;

inline void send_bytes(MPI_Comm comm, const void* data, size_t bytes, int to) {
    for (size_t at = 0; at < bytes; at += kPiece)
        MPI_Send(static_cast<const char*>(data) + at, static_cast<int>(std::min(kPiece, bytes - at)), MPI_BYTE, to, 0, comm);
}

inline void receive_bytes(MPI_Comm comm, void* data, size_t bytes, int from) {
    for (size_t at = 0; at < bytes; at += kPiece)
        MPI_Recv(static_cast<char*>(data) + at, static_cast<int>(std::min(kPiece, bytes - at)), MPI_BYTE, from, 0, comm, MPI_STATUS_IGNORE);
}

// Runs make_room on rank 0 alone (the gathers' allocation of the whole mesh, after the memory
// budget's check); its failure, agreed on, stops every rank before any transfer.
template <class MakeRoom>
void make_room_on_rank_zero(MPI_Comm comm, int rank, const MakeRoom& make_room) {
    std::exception_ptr failure;
    if (rank == 0) {
        try {
            make_room();
        } catch (...) {
            failure = std::current_exception();
        }
    }
    agree(comm, failure);
}

// The ranks' slabs: the boundaries given, or split_layers' even ones where none are.
inline std::vector<int64_t> slabs_or_even(const GridShape& whole, const std::vector<int64_t>& slabs, int ranks) {
    if (slabs.empty()) return split_layers(whole, ranks);
    if (slabs.size() != static_cast<size_t>(ranks) + 1)
        throw std::invalid_argument("slabs: " + std::to_string(slabs.size()) + " boundaries for " + std::to_string(ranks) + " ranks");
    return slabs;
}

// Each rank runs extract(first_cell, end_cell) on its slab of `slabs` (or the even ones), its
// own time in times->extract (the wait for the slowest rank is the scan's, which shows the
// slabs' imbalance), and the ranks agree on the failures; the scan's clock starts on return.
template <class Extract>
std::chrono::steady_clock::time_point extract_own_slab(MPI_Comm comm, const GridShape& whole, const std::vector<int64_t>& slabs, RankTimes* times,
                                                      const Extract& extract) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const auto started = std::chrono::steady_clock::now();
    std::exception_ptr failure;
    try {
        const std::vector<int64_t> b = slabs_or_even(whole, slabs, size);
        extract(b[static_cast<size_t>(rank)], b[static_cast<size_t>(rank) + 1]);
    } catch (...) {
        failure = std::current_exception();
    }
    if (times) times->extract = seconds_since(started);
    const auto scan_started = std::chrono::steady_clock::now();
    agree(comm, failure);
    return scan_started;
}

}  // namespace isohull::mpi::detail
