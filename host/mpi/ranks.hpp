// What the job's steps share: point-to-point transfers of any size and the ranks' slabs.
// Internal to host/mpi.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <mpi.h>

#include <isohull/core/slabs.hpp>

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

// The ranks' slabs: the boundaries given, or split_layers' even ones where none are.
inline std::vector<int64_t> slabs_or_even(const GridShape& whole, const std::vector<int64_t>& slabs, int ranks) {
    if (slabs.empty()) return split_layers(whole, ranks);
    if (slabs.size() != static_cast<size_t>(ranks) + 1)
        throw std::invalid_argument("slabs: " + std::to_string(slabs.size()) + " boundaries for " + std::to_string(ranks) + " ranks");
    return slabs;
}

}  // namespace isohull::mpi::detail
