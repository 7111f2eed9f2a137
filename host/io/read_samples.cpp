// Samples from a file: mapped where they can be used as they are, otherwise read into a
// buffer of their own by several threads, each swapping the byte order of its own piece while
// the piece is still in cache.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <vector>

#include <isohull/support/piece_pool.hpp>

#include "io_support.hpp"

namespace isohull::io_detail {

namespace {

// Pieces of this many bytes (a multiple of every sample width) are read and swapped in turn.
constexpr uint64_t kPieceBytes = uint64_t(4) << 20;

template <class Word, Word (*Swap)(Word)>
void swap_words(std::byte* p, size_t bytes) {
    for (size_t i = 0; i + sizeof(Word) <= bytes; i += sizeof(Word)) {
        Word w;
        std::memcpy(&w, p + i, sizeof w);
        w = Swap(w);
        std::memcpy(p + i, &w, sizeof w);
    }
}

uint16_t swap16(uint16_t w) { return __builtin_bswap16(w); }
uint32_t swap32(uint32_t w) { return __builtin_bswap32(w); }
uint64_t swap64(uint64_t w) { return __builtin_bswap64(w); }

void swap_piece(std::byte* p, size_t bytes, size_t width) {
    if (width == 2) swap_words<uint16_t, swap16>(p, bytes);
    else if (width == 4) swap_words<uint32_t, swap32>(p, bytes);
    else if (width == 8) swap_words<uint64_t, swap64>(p, bytes);
}

// Runs piece(begin, bytes) over [0, n) in kPieceBytes pieces on options.threads threads;
// progress is reported from the calling thread only, and once at the end: the other threads
// may have taken every piece.
template <class Piece>
void for_each_piece(uint64_t n, const ReadOptions& options, const Piece& piece) {
    const auto pieces = static_cast<int64_t>((n + kPieceBytes - 1) / kPieceBytes);
    std::atomic<uint64_t> done{0};
    PiecePool pool(PiecePool::threads_for(options.threads, pieces));
    pool.run(pieces, [&](int64_t begin, int64_t end, bool calling_thread) {
        for (int64_t p = begin; p < end; ++p) {
            const uint64_t at = static_cast<uint64_t>(p) * kPieceBytes, bytes = std::min(kPieceBytes, n - at);
            piece(at, bytes);
            const uint64_t now = done.fetch_add(bytes) + bytes;
            if (calling_thread && options.progress) options.progress(static_cast<int64_t>(now), static_cast<int64_t>(n));
        }
    });
    if (options.progress) options.progress(static_cast<int64_t>(n), static_cast<int64_t>(n));
}

}  // namespace

FileDescriptor::FileDescriptor(const std::string& path) : fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
    if (fd < 0) fail(path, std::string("cannot open file: ") + std::strerror(errno));
}

FileDescriptor::~FileDescriptor() { ::close(fd); }

void pread_exact(const std::string& path, int fd, std::byte* out, uint64_t n, uint64_t offset) {
    for (uint64_t done = 0; done < n;) {
        const ssize_t got = ::pread(fd, out + done, n - done, static_cast<off_t>(offset + done));
        if (got == 0) fail(path, "file shrank while it was read");
        if (got < 0 && errno != EINTR) fail(path, std::string("read failed: ") + std::strerror(errno));
        if (got > 0) done += static_cast<uint64_t>(got);
    }
}

VolumeData read_samples(const std::string& path, uint64_t offset, uint64_t n, size_t width, bool swap, const ReadOptions& options) {
    swap = swap && width > 1;
    if (options.map && !swap && offset % width == 0) {
        return VolumeData::map_file(path, offset, n, options.progress);
    }
    VolumeData data = VolumeData::allocate(n, path + ": its samples");
    const FileDescriptor file(path);
    ::posix_fadvise(file.fd, static_cast<off_t>(offset), static_cast<off_t>(n), POSIX_FADV_SEQUENTIAL);
    std::byte* out = data.writable();
    for_each_piece(n, options, [&](uint64_t at, uint64_t bytes) {
        pread_exact(path, file.fd, out + at, bytes, offset + at);
        if (swap) swap_piece(out + at, bytes, width);
    });
    return data;
}

VolumeData read_row_pieces(const std::string& path, uint64_t offset, uint64_t rows, uint64_t row_bytes, uint64_t skip, uint64_t keep, size_t width,
                           bool swap, const ReadOptions& options) {
    if (skip + keep > row_bytes) fail(path, "a piece past its row");
    VolumeData data = VolumeData::allocate(rows * keep, path + ": its samples");
    const FileDescriptor file(path);
    std::byte* out = data.writable();
    // A piece of at least kPieceBytes / 8 is read alone; smaller ones with their rows, a run
    // of rows of about kPieceBytes at a time (the skipped bytes would be read ahead anyway).
    const bool alone = keep * 8 >= kPieceBytes;
    const uint64_t run = alone ? 1 : std::max<uint64_t>(1, kPieceBytes / row_bytes);
    const uint64_t runs = (rows + run - 1) / run;
    std::atomic<uint64_t> done{0};
    PiecePool pool(PiecePool::threads_for(options.threads, static_cast<int64_t>(runs)));
    pool.run(static_cast<int64_t>(runs), [&](int64_t begin, int64_t end, bool calling_thread) {
        std::vector<std::byte> rows_read(alone ? 0 : run * row_bytes);
        for (auto k = static_cast<uint64_t>(begin); k < static_cast<uint64_t>(end); ++k) {
            const uint64_t first = k * run, count = std::min(run, rows - first);
            if (alone) {
                pread_exact(path, file.fd, out + first * keep, keep, offset + first * row_bytes + skip);
            } else {
                const uint64_t span = (count - 1) * row_bytes + skip + keep;  // to the last piece's end
                pread_exact(path, file.fd, rows_read.data(), span, offset + first * row_bytes);
                for (uint64_t r = 0; r < count; ++r) std::memcpy(out + (first + r) * keep, rows_read.data() + r * row_bytes + skip, keep);
            }
            if (swap && width > 1) swap_piece(out + first * keep, count * keep, width);
            const uint64_t now = done.fetch_add(count) + count;
            if (calling_thread && options.progress) options.progress(static_cast<int64_t>(now), static_cast<int64_t>(rows));
        }
    });
    if (options.progress) options.progress(static_cast<int64_t>(rows), static_cast<int64_t>(rows));
    return data;
}

void swap_samples(VolumeData& data, size_t width, const ReadOptions& options) {
    if (width < 2) return;
    std::byte* p = data.writable();
    for_each_piece(data.size(), options, [&](uint64_t at, uint64_t bytes) { swap_piece(p + at, bytes, width); });
}

}  // namespace isohull::io_detail
