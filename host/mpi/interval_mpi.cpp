// Interval volumes across the ranks: each rank its slab of f's last axis (interval_slab), whose
// own vertices are a run of each level's and whose simplices a run of each band's in the whole
// mesh; an all-gather of the runs' lengths places every run (run k of every rank before run
// k + 1 of any), and the writers write a part's runs each at its place (MeshPart's runs).
#include <isohull/mpi/extract_mpi.hpp>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include <isohull/core/memory_budget.hpp>
#include <isohull/support/clock.hpp>

#include "ranks.hpp"

namespace isohull::mpi {

namespace {

// Every rank's counts (n values each), in rank order.
std::vector<std::vector<uint64_t>> all_gather_counts(MPI_Comm comm, const std::vector<uint64_t>& mine, int ranks) {
    std::vector<uint64_t> flat(mine.size() * static_cast<size_t>(ranks));
    MPI_Allgather(mine.data(), static_cast<int>(mine.size()), MPI_UINT64_T, flat.data(), static_cast<int>(mine.size()), MPI_UINT64_T, comm);
    std::vector<std::vector<uint64_t>> out(static_cast<size_t>(ranks));
    for (size_t r = 0; r < out.size(); ++r) out[r].assign(flat.begin() + static_cast<int64_t>(r * mine.size()), flat.begin() + static_cast<int64_t>((r + 1) * mine.size()));
    return out;
}

std::vector<MeshRun> runs(const std::vector<uint64_t>& first, const std::vector<uint64_t>& count) {
    std::vector<MeshRun> out;
    for (size_t k = 0; k < first.size(); ++k) out.push_back({first[k], count[k]});
    return out;
}

uint64_t total(const std::vector<std::vector<uint64_t>>& counts) {
    uint64_t sum = 0;
    for (const auto& c : counts)
        for (const uint64_t x : c) sum += x;
    return sum;
}

// A part's records of `record` bytes, its runs one after the other at `from`, each to its place in `to`.
void place_runs(const char* from, const std::vector<MeshRun>& runs, size_t record, char* to) {
    for (const MeshRun& r : runs) {
        std::copy_n(from, r.count * record, to + r.first * record);
        from += r.count * record;
    }
}

}  // namespace

void interval(MPI_Comm comm, const GridShape& whole, const std::vector<int64_t>& slabs, size_t levels, const IntervalSlabExtraction& extract_slab,
              RankSolidMesh& out, ExtractStats* stats, RankTimes* times) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    IntervalSlab slab;
    ExtractStats mine;
    const auto scan_started = detail::extract_own_slab(comm, whole, slabs, times, [&](int64_t first_cell, int64_t end_cell) {
        extract_slab(first_cell, end_cell, slab, mine);
        if (slab.level_vertices.size() != levels || slab.band_simplices.size() + 1 != levels)
            throw std::logic_error("interval across ranks: a slab of " + std::to_string(slab.level_vertices.size()) + " levels, not " + std::to_string(levels));
    });

    // Where each rank's run of each level and band begins: all runs k before runs k + 1.
    const auto level_counts = all_gather_counts(comm, slab.level_vertices, size);
    const auto band_counts = all_gather_counts(comm, slab.band_simplices, size);
    const auto vertex_first = interval_run_starts(level_counts), simplex_first = interval_run_starts(band_counts);
    const auto r = static_cast<size_t>(rank);
    number_interval_slab(slab, vertex_first[r], r + 1 < vertex_first.size() ? vertex_first[r + 1] : std::vector<uint64_t>{});
    out.part = {.vertices = total(level_counts),
                .simplices = total(band_counts),
                .vertex_runs = runs(vertex_first[r], level_counts[r]),
                .simplex_runs = runs(simplex_first[r], band_counts[r])};
    if (stats) {
        int64_t sums[2] = {0, 0};
        const int64_t counted[2] = {mine.cells, mine.active_cells};
        MPI_Allreduce(counted, sums, 2, MPI_INT64_T, MPI_SUM, comm);
        *stats = {.cells = sums[0], .active_cells = sums[1]};
    }
    out.mesh = std::move(slab.mesh);
    out.slabs = detail::slabs_or_even(whole, slabs, size);
    if (times) times->scan = seconds_since(scan_started);
}

void gather(MPI_Comm comm, const RankSolidMesh& part, SolidMesh& out) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const SolidMesh& mine = part.mesh;
    const int d = mine.dim;
    const size_t corners = static_cast<size_t>(d + 1), levels = part.part.vertex_runs.size();
    out = SolidMesh{};
    out.dim = d;
    // Rank 0 learns every rank's runs: first and count of each, levels then bands.
    std::vector<uint64_t> my_runs;
    for (const MeshRun& x : part.part.vertex_runs) my_runs.insert(my_runs.end(), {x.first, x.count});
    for (const MeshRun& x : part.part.simplex_runs) my_runs.insert(my_runs.end(), {x.first, x.count});
    std::vector<uint64_t> all(rank == 0 ? my_runs.size() * static_cast<size_t>(size) : 0);
    MPI_Gather(my_runs.data(), static_cast<int>(my_runs.size()), MPI_UINT64_T, all.data(), static_cast<int>(my_runs.size()), MPI_UINT64_T, 0, comm);
    detail::make_room_on_rank_zero(comm, rank, [&] {
        const uint64_t nv = part.part.vertices, ns = part.part.simplices;
        check_memory(nv * (d * 4 + 8) + ns * (corners * 8 + 4), "the gathered interval volume's " + std::to_string(nv) + " vertices");
        out.positions.resize(nv * d);
        out.edge_of_vertex.resize(nv);
        out.simplices.resize(ns * corners);
        out.band.resize(ns);
    });
    if (rank != 0) {
        detail::send_bytes(comm, mine.positions.data(), mine.positions.size() * sizeof(float), 0);
        detail::send_bytes(comm, mine.edge_of_vertex.data(), mine.edge_of_vertex.size() * sizeof(uint64_t), 0);
        detail::send_bytes(comm, mine.simplices.data(), mine.simplices.size() * sizeof(uint64_t), 0);
        detail::send_bytes(comm, mine.band.data(), mine.band.size() * sizeof(int32_t), 0);
        return;
    }
    SolidMesh from;  // a rank's part, received
    for (int q = 0; q < size; ++q) {
        std::vector<MeshRun> vruns, sruns;
        const uint64_t* at = all.data() + static_cast<size_t>(q) * my_runs.size();
        uint64_t nv = 0, ns = 0;
        for (size_t k = 0; k < levels; ++k, at += 2) vruns.push_back({at[0], at[1]}), nv += at[1];
        for (size_t k = 0; k < my_runs.size() / 2 - levels; ++k, at += 2) sruns.push_back({at[0], at[1]}), ns += at[1];
        const SolidMesh* p = &mine;
        if (q != 0) {
            from.positions.resize(nv * d), from.edge_of_vertex.resize(nv), from.simplices.resize(ns * corners), from.band.resize(ns);
            detail::receive_bytes(comm, from.positions.data(), nv * d * sizeof(float), q);
            detail::receive_bytes(comm, from.edge_of_vertex.data(), nv * sizeof(uint64_t), q);
            detail::receive_bytes(comm, from.simplices.data(), ns * corners * sizeof(uint64_t), q);
            detail::receive_bytes(comm, from.band.data(), ns * sizeof(int32_t), q);
            p = &from;
        }
        place_runs(reinterpret_cast<const char*>(p->positions.data()), vruns, d * sizeof(float), reinterpret_cast<char*>(out.positions.data()));
        place_runs(reinterpret_cast<const char*>(p->edge_of_vertex.data()), vruns, sizeof(uint64_t), reinterpret_cast<char*>(out.edge_of_vertex.data()));
        place_runs(reinterpret_cast<const char*>(p->simplices.data()), sruns, corners * sizeof(uint64_t), reinterpret_cast<char*>(out.simplices.data()));
        place_runs(reinterpret_cast<const char*>(p->band.data()), sruns, sizeof(int32_t), reinterpret_cast<char*>(out.band.data()));
    }
}

}  // namespace isohull::mpi
