// The ranks of an MPI job writing one mesh file together: each makes the same header from the
// whole mesh's counts, its own records, and puts them at their place by MPI-IO (an all-gather of
// the ranks' byte counts for each array gives every rank its offset and the array's size).
#include <isohull/mpi/extract_mpi.hpp>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <isohull/core/memory_budget.hpp>
#include <isohull/support/atomic_write.hpp>
#include <isohull/support/piece_pool.hpp>

#include "ranks.hpp"

namespace isohull::mpi {

namespace {

using detail::kPiece;  // MPI counts are ints: large writes go in pieces

std::string mpi_error(int code) {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    return std::string(text, static_cast<size_t>(length));
}

// One file's sink on one rank. A failure (a write refused, no memory for the records) is kept,
// not thrown, so that the rank goes on taking part in every collective of the file's arrays;
// the ranks agree on it once the file is closed.
class MpiFileSink final : public MeshSink {
public:
    MpiFileSink(MPI_Comm comm, MPI_File file, const std::string& target, int threads)
        : comm_(comm), file_(file), target_(target), threads_(std::max(threads, 1)), pool_(threads_) {
        MPI_Comm_rank(comm, &rank_);
        MPI_Comm_size(comm, &size_);
        sizes_.resize(static_cast<size_t>(size_));
    }

    void common(std::string_view bytes) override {
        if (rank_ == 0) write_at(at_, bytes.data(), bytes.size());
        at_ += bytes.size();
    }

    void own(const void* data, size_t size) override { own_runs({std::string_view(static_cast<const char*>(data), size)}); }

    // Formatted in one run of records a thread, each a chunk at a time into the run's bytes,
    // which take what they need rather than the records' bound.
    void own_records(size_t n, size_t max_bytes, const Format& format) override {
        const auto runs = static_cast<size_t>(std::min<int64_t>(threads_, std::max<int64_t>(1, static_cast<int64_t>(n >> 16))));
        std::vector<std::string> bytes(runs);
        try {
            pool_.run(static_cast<int64_t>(runs), [&](int64_t rb, int64_t re, bool) {
                const size_t per_chunk = std::max<size_t>(1, kChunkBytes / max_bytes);
                std::unique_ptr<char[]> chunk(new char[per_chunk * max_bytes + kFormatScratch]);
                for (auto r = static_cast<size_t>(rb); r < static_cast<size_t>(re); ++r)
                    for (size_t begin = n * r / runs, end = n * (r + 1) / runs; begin < end; begin += per_chunk) {
                        const char* stop = format(chunk.get(), begin, std::min(end, begin + per_chunk));
                        bytes[r].append(chunk.get(), static_cast<size_t>(stop - chunk.get()));
                    }
            });
        } catch (const std::bad_alloc&) {
            fail("no memory for this rank's " + std::to_string(n) + " records");
        }
        std::vector<std::string_view> views(bytes.begin(), bytes.end());
        own_runs(views);
    }

    const std::string& failure() const { return failure_; }

private:
    static constexpr size_t kChunkBytes = size_t(256) << 10;

    // This rank's bytes of an array, in runs that follow each other: an all-gather of the ranks'
    // byte counts gives each its offset and the array's size.
    void own_runs(const std::vector<std::string_view>& runs) {
        uint64_t mine = 0;
        for (const std::string_view r : runs) mine += r.size();
        if (!failure_.empty()) mine = 0;
        MPI_Allgather(&mine, 1, MPI_UINT64_T, sizes_.data(), 1, MPI_UINT64_T, comm_);
        uint64_t before = 0, total = 0;
        for (int r = 0; r < size_; ++r) (r < rank_ ? before : total) += sizes_[static_cast<size_t>(r)];
        total += before;
        uint64_t at = at_ + before;
        for (const std::string_view r : runs)
            if (failure_.empty()) write_at(at, r.data(), r.size()), at += r.size();
        at_ += total;
    }

    void fail(const std::string& what) {
        if (failure_.empty()) failure_ = target_ + ": " + what;
    }

    void write_at(uint64_t offset, const void* data, size_t size) {
        for (size_t done = 0; done < size && failure_.empty(); done += kPiece) {
            const int count = static_cast<int>(std::min(kPiece, size - done));
            MPI_Status status;
            const int code = MPI_File_write_at(file_, static_cast<MPI_Offset>(offset + done), static_cast<const char*>(data) + done, count, MPI_BYTE, &status);
            int written = 0;
            if (code == MPI_SUCCESS) MPI_Get_count(&status, MPI_BYTE, &written);
            if (code != MPI_SUCCESS) fail("write failed: " + mpi_error(code));
            else if (written != count) fail("write failed: " + std::to_string(written) + " of " + std::to_string(count) + " bytes written");
        }
    }

    MPI_Comm comm_;
    MPI_File file_;
    std::string target_, failure_;
    int threads_;
    PiecePool pool_;
    int rank_ = 0, size_ = 1;
    uint64_t at_ = 0;  // where the next array starts: the same on every rank
    std::vector<uint64_t> sizes_;
};

// The temporary names, rank 0's (its process id), on every rank.
std::vector<std::string> temporary_names(MPI_Comm comm, int rank, const std::vector<MeshFile>& files) {
    std::vector<std::string> names;
    for (const MeshFile& f : files) {
        std::string name = rank == 0 ? temporary_path(f.path) : std::string();
        int length = static_cast<int>(name.size());
        MPI_Bcast(&length, 1, MPI_INT, 0, comm);
        name.resize(static_cast<size_t>(length));
        MPI_Bcast(name.data(), length, MPI_CHAR, 0, comm);
        names.push_back(std::move(name));
    }
    return names;
}

// Collective: one file written by every rank to `name`; throws (on every rank) as agree does.
void write_one(MPI_Comm comm, const MeshFile& file, const std::string& name, int threads) {
    MPI_File handle;
    int code = MPI_File_open(comm, name.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY, MPI_INFO_NULL, &handle);
    std::exception_ptr failure;
    if (code != MPI_SUCCESS) failure = std::make_exception_ptr(std::runtime_error(file.path + ": cannot create file: " + mpi_error(code)));
    agree(comm, failure);
    MpiFileSink sink(comm, handle, file.path, threads);
    try {
        file.write(sink);
    } catch (...) {
        failure = std::current_exception();
    }
    code = MPI_File_close(&handle);
    if (!failure && !sink.failure().empty()) failure = std::make_exception_ptr(std::runtime_error(sink.failure()));
    if (!failure && code != MPI_SUCCESS) failure = std::make_exception_ptr(std::runtime_error(file.path + ": write failed: " + mpi_error(code)));
    agree(comm, failure);
}

}  // namespace

void write_files(MPI_Comm comm, const std::vector<MeshFile>& files, int threads) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    const std::vector<std::string> names = temporary_names(comm, rank, files);
    // Rank 0 removes the temporaries if a signal ends it; the others' bytes are in its files.
    std::vector<std::unique_ptr<RemovedOnSignal>> held;
    for (const std::string& name : names)
        if (rank == 0) held.push_back(std::make_unique<RemovedOnSignal>(name));
    size_t written = 0;
    std::exception_ptr failure;
    try {
        for (; written < files.size(); ++written) write_one(comm, files[written], names[written], threads);
    } catch (...) {
        failure = std::current_exception();
    }
    // Every rank is here, having agreed on the same failure or on none: rank 0 renames or
    // removes, and tells the others how that went.
    std::exception_ptr renaming;
    if (rank == 0) {
        size_t renamed = 0;
        if (!failure) {
            for (; renamed < files.size(); ++renamed)
                if (std::rename(names[renamed].c_str(), files[renamed].path.c_str()) != 0) {
                    renaming = std::make_exception_ptr(std::runtime_error(files[renamed].path + ": cannot rename temporary file"));
                    break;
                }
        }
        if (failure || renaming) {
            for (size_t k = 0; k < renamed; ++k) std::remove(files[k].path.c_str());
            for (size_t k = renamed; k < files.size(); ++k) std::remove(names[k].c_str());
        }
    }
    if (failure) std::rethrow_exception(failure);
    agree(comm, renaming);
}

void write_pieces(MPI_Comm comm, const std::string& pvtu, const RankMesh& part, int threads) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const std::string piece_path = pvtu_piece_path(pvtu, rank);
    std::exception_ptr failure;
    try {
        // The part renumbered from 0, the shared vertices after its own.
        Mesh piece;
        piece.dim = part.mesh.dim;
        piece.positions.reserve(part.mesh.positions.size() + part.shared_positions.size());
        piece.positions = part.mesh.positions;
        piece.positions.insert(piece.positions.end(), part.shared_positions.begin(), part.shared_positions.end());
        piece.simplices = part.mesh.simplices;
        for (uint64_t& v : piece.simplices) v -= part.part.first_vertex;
        write_mesh_files(mesh_files(piece_path, piece, whole_mesh_part(piece)), threads);
    } catch (...) {
        failure = std::current_exception();
    }
    std::exception_ptr indexing;
    try {
        agree(comm, failure);
        if (rank == 0)
            try {
                write_mesh_files({{pvtu, [&](MeshSink& out) { out.common(pvtu_text(pvtu, part.mesh.dim, size)); }}});
            } catch (...) {
                indexing = std::current_exception();
            }
        agree(comm, indexing);
    } catch (...) {
        std::remove(piece_path.c_str());  // every rank its own: a failure leaves no piece
        throw;
    }
}

}  // namespace isohull::mpi
