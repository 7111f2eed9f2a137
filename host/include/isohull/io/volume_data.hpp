// Where a volume's samples live: a buffer of its own (uninitialised, huge-page advised, for
// data that must be decoded, swapped or computed) or a read-only mapping of the file they
// were read from (raw samples in native byte order, which the extractors read in place).
// Copies share the bytes.
//
// A mapped file that shrinks while it is mapped would raise SIGBUS on the next touch of a page
// past its new end. isohull catches that signal for its own mappings: the lost pages are
// replaced by zeros, the mapping is marked damaged (intact() turns false) and the process goes
// on, so that the caller can discard the result and report the file. Signals for addresses
// outside isohull's mappings go to the handler that was there before.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace isohull {

class VolumeData {
public:
    VolumeData() = default;

    // `bytes` uninitialised bytes to fill through writable().
    // Checked first against the memory available (check_memory; `what` names the data).
    static VolumeData allocate(size_t bytes, const std::string& what = "a volume");
    // Bytes [offset, offset + bytes) of the file, mapped read-only and read ahead (progress:
    // bytes done, total, now and then). A file that cannot be mapped (some file systems) is
    // copied instead. Throws std::runtime_error naming the file when it cannot be opened or is
    // shorter than that.
    static VolumeData map_file(const std::string& path, uint64_t offset, uint64_t bytes,
                               const std::function<void(int64_t, int64_t)>& progress = {});

    const std::byte* data() const { return data_; }
    // The bytes of an allocate()d buffer; nullptr for a mapping.
    std::byte* writable() const;
    size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    bool mapped() const;
    // False once the mapped file was found shorter than the mapping (its lost pages read as
    // zeros from then on). Always true for buffers of its own.
    bool intact() const;

    // The same bytes.
    friend bool operator==(const VolumeData& a, const VolumeData& b);

private:
    struct Storage;
    std::shared_ptr<Storage> storage_;
    const std::byte* data_ = nullptr;
    size_t size_ = 0;
};

// How many times since the process started a mapped input was found to have shrunk (each
// time, a SIGBUS caught): for callers that hold only a view of a volume, to tell whether the
// samples they read were damaged.
uint64_t mapped_input_faults();

}  // namespace isohull
