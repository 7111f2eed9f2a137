#include <isohull/mpi/extract_mpi.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <isohull/core/memory_budget.hpp>
#include <isohull/cpu/slabs.hpp>
#include <isohull/support/clock.hpp>

#include "ranks.hpp"

namespace isohull::mpi {

using detail::receive_bytes;
using detail::send_bytes;
using detail::slabs_or_even;

namespace {

Job* g_job = nullptr;

}  // namespace

bool launched() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
        if (std::getenv(name)) return true;
    return false;
}

Job::Job(int& argc, char**& argv) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
    MPI_Comm_rank(node, &rank_on_node_);
    MPI_Comm_free(&node);
    g_job = this;
}

Job::~Job() {
    g_job = nullptr;
    MPI_Finalize();
}

Job* Job::current() { return g_job; }

void agree(MPI_Comm comm, std::exception_ptr failure) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const int mine = failure ? rank : size;
    int first = size;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == size) return;
    std::string message;
    if (rank == first) {
        try {
            std::rethrow_exception(failure);
        } catch (const std::exception& e) {
            message = e.what();
        } catch (...) {
            message = "unknown error";
        }
    }
    int length = static_cast<int>(message.size());
    MPI_Bcast(&length, 1, MPI_INT, first, comm);
    message.resize(static_cast<size_t>(length));
    MPI_Bcast(message.data(), length, MPI_CHAR, first, comm);
    throw std::runtime_error(size > 1 ? message + " (rank " + std::to_string(first) + ")" : message);
}


SlabReach reach_of_rank(const GridShape& whole, const std::vector<int64_t>& slabs, int rank, int ranks) {
    const std::vector<int64_t> b = slabs_or_even(whole, slabs, ranks);
    return slab_reach(whole, b[static_cast<size_t>(rank)], b[static_cast<size_t>(rank) + 1]);
}

std::vector<int64_t> balanced_slabs(MPI_Comm comm, const GridShape& whole, const HeldLayers& held, double isovalue, int threads) {
    return balanced_band_slabs(comm, whole, held, isovalue, isovalue, threads);
}

std::vector<int64_t> balanced_band_slabs(MPI_Comm comm, const GridShape& whole, const HeldLayers& held, double lo, double hi, int threads) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const int64_t layers = whole.size[whole.dim - 1] - 1;
    std::vector<int64_t> mine(static_cast<size_t>(layers), 0), active(static_cast<size_t>(layers), 0);
    std::exception_ptr failure;
    try {
        const std::vector<int64_t> b = split_layers(whole, size);
        const int64_t first = b[static_cast<size_t>(rank)], end = b[static_cast<size_t>(rank) + 1];
        const std::vector<int64_t> counted = active_band_cells_per_layer(whole, held, lo, hi, first, end, threads);
        std::copy(counted.begin(), counted.end(), mine.begin() + first);
    } catch (...) {
        failure = std::current_exception();
    }
    agree(comm, failure);
    // Each layer counted by one rank, zero on the others: the sum is the whole grid's.
    MPI_Allreduce(mine.data(), active.data(), static_cast<int>(layers), MPI_INT64_T, MPI_SUM, comm);
    return balanced_layers(active, whole.num_cells() / layers, size);
}

std::vector<RankTimes> gather_times(MPI_Comm comm, const RankTimes& mine) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    constexpr int kSteps = 5;
    const double steps[kSteps] = {mine.read, mine.balance, mine.extract, mine.scan, mine.write};
    std::vector<double> all(rank == 0 ? kSteps * static_cast<size_t>(size) : 0);
    MPI_Gather(steps, kSteps, MPI_DOUBLE, all.data(), kSteps, MPI_DOUBLE, 0, comm);
    std::vector<RankTimes> times;
    for (size_t r = 0; r < all.size(); r += kSteps) times.push_back({all[r], all[r + 1], all[r + 2], all[r + 3], all[r + 4]});
    return times;
}

void gather(MPI_Comm comm, const RankMesh& part, Mesh& out) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const Mesh& mine = part.mesh;
    const int d = mine.dim;
    out.dim = d;
    out.positions.clear(), out.simplices.clear(), out.edge_of_vertex.clear();
    const uint64_t counts[2] = {mine.num_vertices(), mine.num_simplices()};
    std::vector<uint64_t> all(rank == 0 ? 2 * static_cast<size_t>(size) : 0);
    MPI_Gather(counts, 2, MPI_UINT64_T, all.data(), 2, MPI_UINT64_T, 0, comm);
    detail::make_room_on_rank_zero(comm, rank, [&] {
        const uint64_t dd = static_cast<uint64_t>(d), vertices = part.part.vertices, simplices = part.part.simplices;
        check_memory((vertices * dd * 4 + vertices * 8 + simplices * dd * 8), "the gathered isosurface's " + std::to_string(vertices) + " vertices");
        out.positions.resize(vertices * dd);
        out.edge_of_vertex.resize(vertices);
        out.simplices.resize(simplices * dd);
    });
    if (rank != 0) {
        send_bytes(comm, mine.positions.data(), mine.positions.size() * sizeof(float), 0);
        send_bytes(comm, mine.edge_of_vertex.data(), mine.edge_of_vertex.size() * sizeof(uint64_t), 0);
        send_bytes(comm, mine.simplices.data(), mine.simplices.size() * sizeof(uint64_t), 0);
        return;
    }
    uint64_t v_at = 0, s_at = 0;
    for (int r = 0; r < size; ++r) {
        const uint64_t nv = all[2 * r], ns = all[2 * r + 1];
        float* positions = out.positions.data() + v_at * d;
        uint64_t* edges = out.edge_of_vertex.data() + v_at;
        uint64_t* simplices = out.simplices.data() + s_at * d;
        if (r == 0) {
            std::copy(mine.positions.begin(), mine.positions.end(), positions);
            std::copy(mine.edge_of_vertex.begin(), mine.edge_of_vertex.end(), edges);
            std::copy(mine.simplices.begin(), mine.simplices.end(), simplices);
        } else {
            receive_bytes(comm, positions, nv * d * sizeof(float), r);
            receive_bytes(comm, edges, nv * sizeof(uint64_t), r);
            receive_bytes(comm, simplices, ns * d * sizeof(uint64_t), r);
        }
        v_at += nv, s_at += ns;
    }
}

void extract(MPI_Comm comm, const GridShape& whole, const std::vector<int64_t>& slabs, const HeldLayers& held, const ExtractOptions& options,
             const CpuOptions& cpu, RankMesh& out, ExtractStats* stats, RankTimes* times) {
    ExtractWorkspace ws;
    const SlabExtraction on_cpu = [&](int64_t first_cell, int64_t end_cell, SlabMesh& slab, ExtractStats& slab_stats) {
        extract_slab(whole, held, options, cpu, first_cell, end_cell, slab, ws, &slab_stats);
    };
    extract(comm, whole, slabs, on_cpu, out, stats, times);
}

void extract(MPI_Comm comm, const GridShape& whole, const std::vector<int64_t>& slabs, const SlabExtraction& extract_slab, RankMesh& out,
             ExtractStats* stats, RankTimes* times) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    SlabMesh slab;
    ExtractStats mine;
    const auto scan_started =
        detail::extract_own_slab(comm, whole, slabs, times, [&](int64_t first_cell, int64_t end_cell) { extract_slab(first_cell, end_cell, slab, mine); });

    // Each slab's ids count from its first vertex: the vertices before it, by an exclusive scan
    // (an all-gather of the counts, which gives the totals too).
    const uint64_t counts[2] = {slab.owned_vertices, slab.mesh.num_simplices()};
    std::vector<uint64_t> all(2 * static_cast<size_t>(size));
    MPI_Allgather(counts, 2, MPI_UINT64_T, all.data(), 2, MPI_UINT64_T, comm);
    MeshPart part;
    for (int r = 0; r < size; ++r) {
        if (r < rank) part.first_vertex += all[2 * r], part.first_simplex += all[2 * r + 1];
        part.vertices += all[2 * r], part.simplices += all[2 * r + 1];
    }
    for (uint64_t& v : slab.mesh.simplices) v += part.first_vertex;
    if (stats) {
        int64_t active = 0;
        MPI_Allreduce(&mine.active_cells, &active, 1, MPI_INT64_T, MPI_SUM, comm);
        *stats = {.cells = whole.num_cells(), .active_cells = active};
    }
    out.mesh = std::move(slab.mesh);
    out.shared_positions = std::move(slab.shared_positions);
    out.part = part;
    out.slabs = slabs_or_even(whole, slabs, size);
    if (times) times->scan = seconds_since(scan_started);
}

}  // namespace isohull::mpi
