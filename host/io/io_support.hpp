// What host/io's readers and writers share: one-line errors naming the file, size checks made
// before anything is allocated, reading samples (mapped, or copied and swapped in parallel),
// gzip inflation, and the extension that picks a format. Internal to isohull::io.
#pragma once

#include <isohull/io/volume.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace isohull::io_detail {

[[noreturn]] void fail(const std::string& path, const std::string& what);

std::string lower(std::string s);
std::string trim(const std::string& s);
// The extension with its dot, lower case: what the formats are chosen by.
std::string lower_extension(const std::string& path);

// The number that is all of `text`, or nothing (junk after it, out of range).
std::optional<double> whole_double(const std::string& text);
std::optional<int64_t> whole_int(const std::string& text);

// parse_scalar_type, its message prefixed with the file.
ScalarType scalar_type_in(const std::string& path, const std::string& name);

// Shape from sizes (axis 0 fastest), refusing absurd sizes before anything is allocated.
GridShape checked_shape(const std::string& path, const std::vector<int64_t>& dims, ScalarType type);

// Strides of a dense volume with axis 0 fastest.
void dense_strides(Volume& v);
uint64_t byte_count(const Volume& v);
// ReadOptions::layers for this volume's grid, checked (std::runtime_error naming the file), or
// none; and what a reader of dense layers (C order) reads of them: the bytes from `offset` and
// their count, the volume told which layers it holds.
std::optional<std::pair<int64_t, int64_t>> wanted_layers(const std::string& path, const Volume& v, const ReadOptions& options);
void read_layers_only(Volume& v, const std::pair<int64_t, int64_t>& layers, uint64_t& offset, uint64_t& bytes);
// The volume told that its data holds those layers alone (for a reader that reads them itself).
void hold_read_layers(Volume& v, const std::pair<int64_t, int64_t>& layers);
// For a reader that read every layer: the view of those asked for.
void hold_layers(const std::string& path, Volume& v, const ReadOptions& options);

// A file open for reading, closed however the read ends; "cannot open file: <reason>" fails.
struct FileDescriptor {
    int fd;
    explicit FileDescriptor(const std::string& path);
    ~FileDescriptor();
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
};

// Reads exactly n bytes at offset; a file that ends first "shrank while it was read".
void pread_exact(const std::string& path, int fd, std::byte* out, uint64_t n, uint64_t offset);

// Fails with "cannot open file: <reason>" when the file cannot be sized.
uint64_t file_size(const std::string& path);

// The n bytes of samples of `width` bytes each at `offset`: mapped when they are in native
// order (swap false), aligned to their width and options.map allows; otherwise copied on
// options.threads threads, each swapping the byte order of its own piece.
VolumeData read_samples(const std::string& path, uint64_t offset, uint64_t n, size_t width, bool swap, const ReadOptions& options);

// The bytes [skip, skip + keep) of each of `rows` rows of `row_bytes` at `offset`, one after
// the other in a buffer of their own (a Fortran-order array's layers of its first axis: a
// piece of every row), swapped as read_samples swaps. Reads whole runs of rows where the
// pieces are a small part of them, row by row where they are large.
VolumeData read_row_pieces(const std::string& path, uint64_t offset, uint64_t rows, uint64_t row_bytes, uint64_t skip, uint64_t keep, size_t width,
                           bool swap, const ReadOptions& options);

// Byte-swaps the samples of a buffer of its own in place, on options.threads threads.
void swap_samples(VolumeData& data, size_t width, const ReadOptions& options);

// Inflates gzip (or zlib) data that must expand to exactly `expected` bytes.
VolumeData gunzip(const std::string& path, const std::byte* packed, size_t packed_size, uint64_t expected, const ReadProgress& progress);
// The decoded bytes [from, from + count) alone (the layers a rank of an MPI job reads): zlib's
// streaming decoder drops the bytes before them as it goes and stops after them, so that the
// memory is the layers' and the time the stream's up to their end. The stream past them is
// not read (its length is not checked).
VolumeData gunzip_range(const std::string& path, const std::byte* packed, size_t packed_size, uint64_t from, uint64_t count, const ReadProgress& progress);

}  // namespace isohull::io_detail
