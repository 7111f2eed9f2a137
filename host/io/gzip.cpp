// gzip-encoded samples. The header gives the decoded size, so the whole stream can go through
// libdeflate's whole-buffer decoder (several times faster than zlib's streaming one) straight
// into the volume's buffer. zlib stays for what libdeflate does not take (zlib-wrapped
// streams) and gives the message when the data is bad, since it can say how far it got.
#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "io_support.hpp"

namespace isohull::io_detail {

namespace {

// zlib's report of progress, once per this many decoded bytes.
constexpr uint64_t kProgressChunk = uint64_t(64) << 20;

std::string more_than(uint64_t expected) { return "gzip data holds more than the " + std::to_string(expected) + " bytes the header claims"; }

bool is_gzip_member(const std::byte* p, size_t n) { return n >= 2 && p[0] == std::byte{0x1f} && p[1] == std::byte{0x8b}; }

// Decodes the gzip members one after the other; false when libdeflate rejects one (zlib then
// decides). Bytes after the last member that do not start another are ignored, as zlib does.
bool inflate_members(const std::string& path, const std::byte* in, size_t in_size, std::byte* out, uint64_t expected) {
    const std::unique_ptr<libdeflate_decompressor, decltype(&libdeflate_free_decompressor)> d(libdeflate_alloc_decompressor(),
                                                                                             &libdeflate_free_decompressor);
    if (!d) fail(path, "cannot start gzip decoding");
    uint64_t produced = 0;
    do {
        size_t used_in = 0, used_out = 0;
        const auto rc = libdeflate_gzip_decompress_ex(d.get(), in, in_size, out + produced, expected - produced, &used_in, &used_out);
        if (rc == LIBDEFLATE_INSUFFICIENT_SPACE) fail(path, more_than(expected));
        if (rc != LIBDEFLATE_SUCCESS) return false;
        produced += used_out;
        in += used_in;
        in_size -= used_in;
    } while (is_gzip_member(in, in_size));
    if (produced != expected) fail(path, "gzip data holds " + std::to_string(produced) + " bytes, expected " + std::to_string(expected));
    return true;
}

// zlib's streaming decoder over a whole buffer of gzip (or zlib) data: the input fed in pieces
// of at most 4 GiB (avail_in is 32 bits), concatenated gzip members taken one after the other
// as libdeflate's path takes them.
class Inflater {
public:
    Inflater(const std::string& path, const std::byte* in, size_t in_size) : path_(path), in_(in), in_left_(in_size) {
        if (inflateInit2(&z_, 32 + MAX_WBITS) != Z_OK) fail(path, "cannot start gzip decoding");
    }
    ~Inflater() { inflateEnd(&z_); }
    Inflater(const Inflater&) = delete;
    Inflater& operator=(const Inflater&) = delete;

    // Up to `room` decoded bytes at `to` (room within 32 bits), added to `produced`; zlib's code.
    int step(std::byte* to, uint64_t room, uint64_t& produced) {
        if (z_.avail_in == 0 && in_left_ > 0) {
            const auto piece = static_cast<uInt>(std::min<size_t>(in_left_, UINT32_MAX));
            z_.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in_));
            z_.avail_in = piece;
            in_ += piece, in_left_ -= piece;
        }
        z_.next_out = reinterpret_cast<Bytef*>(to);
        z_.avail_out = static_cast<uInt>(room);
        const int rc = inflate(&z_, Z_NO_FLUSH);
        produced += room - z_.avail_out;
        return rc;
    }

    // At a member's end: whether another gzip member follows (then decoding goes on into it).
    bool next_member() {
        const auto* next = reinterpret_cast<const std::byte*>(z_.next_in);
        if (z_.avail_in > 0 ? !is_gzip_member(next, z_.avail_in + in_left_) : !is_gzip_member(in_, in_left_)) return false;
        inflateReset(&z_);
        return true;
    }

    bool input_spent() const { return z_.avail_in == 0 && in_left_ == 0; }
    std::string message() const { return z_.msg ? z_.msg : "corrupt stream"; }

    // One more byte coming out after `expected` means the stream is longer than claimed.
    void refuse_extra_output(uint64_t expected) {
        std::byte probe;
        uint64_t more = 0;
        step(&probe, 1, more);
        if (more) fail(path_, more_than(expected));
    }

private:
    const std::string& path_;
    z_stream z_{};
    const std::byte* in_;
    size_t in_left_;
};

void inflate_with_zlib(const std::string& path, const std::byte* in, size_t in_size, std::byte* out, uint64_t expected,
                       const ReadProgress& progress) {
    Inflater z(path, in, in_size);
    uint64_t produced = 0;
    int rc = Z_OK;
    while (rc == Z_OK) {
        const uint64_t room = std::min<uint64_t>(expected - produced, kProgressChunk);
        if (room == 0) {
            z.refuse_extra_output(expected);
            break;
        }
        rc = z.step(out + produced, room, produced);
        if (progress) progress(static_cast<int64_t>(produced), static_cast<int64_t>(expected));
        if (rc == Z_STREAM_END && produced < expected && z.next_member()) rc = Z_OK;
    }
    if (rc == Z_BUF_ERROR) fail(path, "truncated gzip data: " + std::to_string(produced) + " bytes decoded, expected " + std::to_string(expected));
    if (rc != Z_STREAM_END && rc != Z_OK) fail(path, "bad gzip data (" + z.message() + ")");
    if (produced != expected) fail(path, "gzip data holds " + std::to_string(produced) + " bytes, expected " + std::to_string(expected));
}

}  // namespace

VolumeData gunzip_range(const std::string& path, const std::byte* packed, size_t packed_size, uint64_t from, uint64_t count,
                        const ReadProgress& progress) {
    VolumeData data = VolumeData::allocate(count, path + ": the decoded layers");
    std::byte* out = data.writable();
    Inflater z(path, packed, packed_size);
    std::vector<std::byte> scratch(std::min<uint64_t>(from, kProgressChunk));
    uint64_t produced = 0;  // decoded bytes, those dropped before `from` included
    const uint64_t end = from + count;
    while (produced < end) {
        // Before `from`, into the scratch that is dropped; then into the layers' place.
        std::byte* to = produced < from ? scratch.data() : out + (produced - from);
        const uint64_t room = std::min<uint64_t>(produced < from ? std::min<uint64_t>(from - produced, scratch.size()) : end - produced, kProgressChunk);
        const int rc = z.step(to, room, produced);
        if (progress) progress(static_cast<int64_t>(std::min(produced, end)), static_cast<int64_t>(end));
        if (rc == Z_STREAM_END) {
            if (produced < end && z.next_member()) continue;
            break;
        }
        if (rc == Z_BUF_ERROR && z.input_spent()) break;
        if (rc != Z_OK) fail(path, "bad gzip data (" + z.message() + ")");
    }
    if (produced < end) fail(path, "truncated gzip data: " + std::to_string(produced) + " bytes decoded, layers up to byte " + std::to_string(end) + " asked for");
    return data;
}

VolumeData gunzip(const std::string& path, const std::byte* packed, size_t packed_size, uint64_t expected, const ReadProgress& progress) {
    VolumeData data = VolumeData::allocate(expected, path + ": the decoded data");
    if (is_gzip_member(packed, packed_size) && inflate_members(path, packed, packed_size, data.writable(), expected)) {
        if (progress) progress(static_cast<int64_t>(expected), static_cast<int64_t>(expected));
        return data;
    }
    inflate_with_zlib(path, packed, packed_size, data.writable(), expected, progress);
    return data;
}

}  // namespace isohull::io_detail
