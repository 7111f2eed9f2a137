#include <isohull/mpi/extract_mpi.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <isohull/core/memory_budget.hpp>
#include <isohull/cpu/slabs.hpp>
#include <isohull/support/clock.hpp>

namespace isohull::mpi {

namespace {

Job* g_job = nullptr;

using Clock = std::chrono::steady_clock;

// MPI counts are ints: large arrays go in pieces of 1 GiB.
constexpr size_t kPiece = size_t(1) << 30;

void send_bytes(MPI_Comm comm, const void* data, size_t bytes, int to) {
    for (size_t at = 0; at < bytes; at += kPiece)
        MPI_Send(static_cast<const char*>(data) + at, static_cast<int>(std::min(kPiece, bytes - at)), MPI_BYTE, to, 0, comm);
}

void receive_bytes(MPI_Comm comm, void* data, size_t bytes, int from) {
    for (size_t at = 0; at < bytes; at += kPiece)
        MPI_Recv(static_cast<char*>(data) + at, static_cast<int>(std::min(kPiece, bytes - at)), MPI_BYTE, from, 0, comm, MPI_STATUS_IGNORE);
}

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

SlabReach reach_of_rank(const GridShape& whole, int rank, int ranks) {
    const std::vector<int64_t> b = split_layers(whole, ranks);
    return slab_reach(whole, b[static_cast<size_t>(rank)], b[static_cast<size_t>(rank) + 1]);
}

namespace {

// Rank 0 takes the slabs in order into `out` (the others send theirs), after making room for
// the whole mesh or saying why not, to every rank. `counts`: on rank 0, each rank's owned
// vertices and simplices.
void gather_slabs(MPI_Comm comm, int rank, int size, const SlabMesh& slab, const std::vector<uint64_t>& counts, Mesh& out) {
    const int d = slab.mesh.dim;
    out.dim = d;
    out.positions.clear(), out.simplices.clear(), out.edge_of_vertex.clear();
    std::exception_ptr failure;
    if (rank == 0) {
        try {
            uint64_t vertices = 0, simplices = 0;
            for (int r = 0; r < size; ++r) vertices += counts[2 * r], simplices += counts[2 * r + 1];
            const uint64_t dd = static_cast<uint64_t>(d);
            check_memory((vertices * dd * 4 + vertices * 8 + simplices * dd * 8), "the gathered isosurface's " + std::to_string(vertices) + " vertices");
            out.positions.resize(vertices * dd);
            out.edge_of_vertex.resize(vertices);
            out.simplices.resize(simplices * dd);
        } catch (...) {
            failure = std::current_exception();
        }
    }
    agree(comm, failure);
    if (rank != 0) {
        send_bytes(comm, slab.mesh.positions.data(), slab.mesh.positions.size() * sizeof(float), 0);
        send_bytes(comm, slab.mesh.edge_of_vertex.data(), slab.mesh.edge_of_vertex.size() * sizeof(uint64_t), 0);
        send_bytes(comm, slab.mesh.simplices.data(), slab.mesh.simplices.size() * sizeof(uint64_t), 0);
        return;
    }
    uint64_t v_at = 0, s_at = 0;
    for (int r = 0; r < size; ++r) {
        const uint64_t nv = counts[2 * r], ns = counts[2 * r + 1];
        float* positions = out.positions.data() + v_at * d;
        uint64_t* edges = out.edge_of_vertex.data() + v_at;
        uint64_t* simplices = out.simplices.data() + s_at * d;
        if (r == 0) {
            std::copy(slab.mesh.positions.begin(), slab.mesh.positions.end(), positions);
            std::copy(slab.mesh.edge_of_vertex.begin(), slab.mesh.edge_of_vertex.end(), edges);
            std::copy(slab.mesh.simplices.begin(), slab.mesh.simplices.end(), simplices);
        } else {
            receive_bytes(comm, positions, nv * d * sizeof(float), r);
            receive_bytes(comm, edges, nv * sizeof(uint64_t), r);
            receive_bytes(comm, simplices, ns * d * sizeof(uint64_t), r);
        }
        v_at += nv, s_at += ns;
    }
}

// Each rank's two times, on rank 0.
void gather_times(MPI_Comm comm, int rank, int size, double extract_seconds, double gather_seconds, RankTimes& times) {
    const double mine[2] = {extract_seconds, gather_seconds};
    std::vector<double> both(rank == 0 ? 2 * static_cast<size_t>(size) : 0);
    MPI_Gather(mine, 2, MPI_DOUBLE, both.data(), 2, MPI_DOUBLE, 0, comm);
    times.extract.clear(), times.gather.clear();
    for (int r = 0; rank == 0 && r < size; ++r) times.extract.push_back(both[2 * r]), times.gather.push_back(both[2 * r + 1]);
}

}  // namespace

void extract(MPI_Comm comm, const GridShape& whole, const HeldLayers& held, const ExtractOptions& options, const CpuOptions& cpu, Mesh& out,
             ExtractStats* stats, RankTimes* times) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const auto started = Clock::now();
    SlabMesh slab;
    ExtractStats mine;
    std::exception_ptr failure;
    try {
        const std::vector<int64_t> b = split_layers(whole, size);
        ExtractWorkspace ws;
        extract_slab(whole, held, options, cpu, b[static_cast<size_t>(rank)], b[static_cast<size_t>(rank) + 1], slab, ws, &mine);
    } catch (...) {
        failure = std::current_exception();
    }
    agree(comm, failure);
    const double extract_seconds = seconds_since(started);

    // Each slab's ids count from its first vertex: the vertices before it, by an exclusive scan.
    const auto gather_started = Clock::now();
    uint64_t owned = slab.owned_vertices, offset = 0;
    MPI_Exscan(&owned, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
    if (rank == 0) offset = 0;  // MPI_Exscan leaves rank 0's undefined
    for (uint64_t& v : slab.mesh.simplices) v += offset;
    const uint64_t counts[2] = {owned, slab.mesh.num_simplices()};
    std::vector<uint64_t> all(rank == 0 ? 2 * static_cast<size_t>(size) : 0);
    MPI_Gather(counts, 2, MPI_UINT64_T, all.data(), 2, MPI_UINT64_T, 0, comm);
    int64_t active_total = 0;
    if (stats) MPI_Reduce(&mine.active_cells, &active_total, 1, MPI_INT64_T, MPI_SUM, 0, comm);
    gather_slabs(comm, rank, size, slab, all, out);
    if (stats && rank == 0) *stats = {.cells = whole.num_cells(), .active_cells = active_total};
    if (times) gather_times(comm, rank, size, extract_seconds, seconds_since(gather_started), *times);
}

}  // namespace isohull::mpi
