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

// One more byte coming out after `expected` means the stream is longer than claimed.
void refuse_extra_output(const std::string& path, z_stream& z, uint64_t expected) {
    unsigned char probe;
    z.next_out = &probe;
    z.avail_out = 1;
    inflate(&z, Z_NO_FLUSH);
    if (z.avail_out == 0) {
        inflateEnd(&z);
        fail(path, more_than(expected));
    }
}

void inflate_with_zlib(const std::string& path, const std::byte* in, size_t in_size, std::byte* out, uint64_t expected,
                       const ReadProgress& progress) {
    z_stream z{};
    if (inflateInit2(&z, 32 + MAX_WBITS) != Z_OK) fail(path, "cannot start gzip decoding");
    z.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in));
    z.avail_in = static_cast<uInt>(std::min<size_t>(in_size, UINT32_MAX));
    uint64_t produced = 0;
    int rc = Z_OK;
    while (rc == Z_OK) {
        const uint64_t room = std::min<uint64_t>(expected - produced, kProgressChunk);
        if (room == 0) {
            refuse_extra_output(path, z, expected);
            break;
        }
        z.next_out = reinterpret_cast<Bytef*>(out + produced);
        z.avail_out = static_cast<uInt>(room);
        rc = inflate(&z, Z_NO_FLUSH);
        produced += room - z.avail_out;
        if (progress) progress(static_cast<int64_t>(produced), static_cast<int64_t>(expected));
    }
    const std::string message = z.msg ? z.msg : "corrupt stream";
    inflateEnd(&z);
    if (rc == Z_BUF_ERROR) fail(path, "truncated gzip data: " + std::to_string(produced) + " bytes decoded, expected " + std::to_string(expected));
    if (rc != Z_STREAM_END && rc != Z_OK) fail(path, "bad gzip data (" + message + ")");
    if (produced != expected) fail(path, "gzip data holds " + std::to_string(produced) + " bytes, expected " + std::to_string(expected));
}

}  // namespace

VolumeData gunzip_range(const std::string& path, const std::byte* packed, size_t packed_size, uint64_t from, uint64_t count,
                        const ReadProgress& progress) {
    VolumeData data = VolumeData::allocate(count, path + ": the decoded layers");
    std::byte* out = data.writable();
    z_stream z{};
    if (inflateInit2(&z, 32 + MAX_WBITS) != Z_OK) fail(path, "cannot start gzip decoding");
    std::unique_ptr<z_stream, decltype(&inflateEnd)> ending(&z, &inflateEnd);
    std::vector<std::byte> scratch(std::min<uint64_t>(from, kProgressChunk));
    const std::byte* in = packed;
    size_t in_left = packed_size;
    uint64_t produced = 0;  // decoded bytes, those dropped before `from` included
    const uint64_t end = from + count;
    while (produced < end) {
        if (z.avail_in == 0 && in_left > 0) {  // avail_in is 32 bits: the input in pieces
            const auto piece = static_cast<uInt>(std::min<size_t>(in_left, UINT32_MAX));
            z.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in));
            z.avail_in = piece;
            in += piece, in_left -= piece;
        }
        // Before `from`, into the scratch that is dropped; then into the layers' place.
        std::byte* to = produced < from ? scratch.data() : out + (produced - from);
        const uint64_t room = std::min<uint64_t>(produced < from ? std::min<uint64_t>(from - produced, scratch.size()) : end - produced, kProgressChunk);
        z.next_out = reinterpret_cast<Bytef*>(to);
        z.avail_out = static_cast<uInt>(room);
        const int rc = inflate(&z, Z_NO_FLUSH);
        produced += room - z.avail_out;
        if (progress) progress(static_cast<int64_t>(std::min(produced, end)), static_cast<int64_t>(end));
        if (rc == Z_STREAM_END) {
            // Another gzip member may follow (concatenated files), as libdeflate's path takes.
            const std::byte* next = reinterpret_cast<const std::byte*>(z.next_in);
            const size_t left = z.avail_in + in_left;
            if (produced < end && left >= 2 && next[0] == std::byte{0x1f} && next[1] == std::byte{0x8b}) {
                inflateReset(&z);
                continue;
            }
            break;
        }
        if (rc == Z_BUF_ERROR && z.avail_in == 0 && in_left == 0) break;
        if (rc != Z_OK) fail(path, "bad gzip data (" + std::string(z.msg ? z.msg : "corrupt stream") + ")");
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
