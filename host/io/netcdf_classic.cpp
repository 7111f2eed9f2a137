// Where a variable's data starts in a classic-format NetCDF file (CDF-1, CDF-2, CDF-5): the
// `begin` that its header entry records. libnetcdf reads the part of a variable that lies past
// the end of a truncated file as zeros and reports no error, so the reader compares where the
// data ends with the file's size itself; libnetcdf offers no call that tells the offset.
//
// The header (NetCDF classic format specification): magic "CDF" + version, numrecs, the
// dimensions, the global attributes, then the variables, each with its name, dimension ids,
// attributes, type, vsize and begin. Integers are big endian; counts and sizes take 8 bytes in
// CDF-5, offsets 8 bytes in CDF-2 and CDF-5; names and attribute values are padded to 4 bytes.
#include <algorithm>
#include <fstream>
#include <vector>

#include "io_support.hpp"
#include "netcdf_classic.hpp"

namespace isohull::io_detail {

namespace {

constexpr uint64_t kMaxName = 256;  // NC_MAX_NAME

constexpr uint64_t kDimensionTag = 0x0A, kVariableTag = 0x0B, kAttributeTag = 0x0C;

uint64_t pad4(uint64_t n) { return (n + 3) & ~uint64_t(3); }

// Bytes per value of NetCDF external type `type` (1 to 11), 0 for anything else.
uint64_t type_size(uint64_t type) {
    static constexpr uint64_t sizes[] = {0, 1, 1, 2, 4, 4, 8, 1, 2, 4, 8, 8};
    return type < std::size(sizes) ? sizes[type] : 0;
}

// Reads the header's fields in order, refusing any that would run past the end of the file.
class HeaderReader {
public:
    HeaderReader(const std::string& path, uint64_t size) : path_(path), in_(path, std::ios::binary), size_(size) {
        char magic[4] = {};
        in_.read(magic, 4);
        version_ = static_cast<unsigned char>(magic[3]);
        if (!in_ || magic[0] != 'C' || magic[1] != 'D' || magic[2] != 'F' || (version_ != 1 && version_ != 2 && version_ != 5))
            fail(path_, "not a classic NetCDF file (bad magic)");
        at_ = 4;
    }

    // A big-endian integer of `bytes` bytes.
    uint64_t word(int bytes) {
        need(static_cast<uint64_t>(bytes));
        unsigned char b[8] = {};
        in_.read(reinterpret_cast<char*>(b), bytes);
        if (!in_) fail(path_, "cannot read the NetCDF header");
        uint64_t w = 0;
        for (int i = 0; i < bytes; ++i) w = w << 8 | b[i];
        at_ += static_cast<uint64_t>(bytes);
        return w;
    }
    uint64_t count() { return word(version_ == 5 ? 8 : 4); }
    uint64_t offset() { return word(version_ == 1 ? 4 : 8); }

    void skip(uint64_t bytes) {
        need(bytes);
        in_.seekg(static_cast<std::streamoff>(bytes), std::ios::cur);
        at_ += bytes;
    }
    // libnetcdf 4.9 copies a name into the caller's NC_MAX_NAME + 1 bytes by the name's own
    // length (nc_inq_dimname's strncpy): a longer one overflows the buffer, so it is refused here.
    void skip_name() {
        const uint64_t n = count();
        if (n > kMaxName) fail(path_, "corrupt NetCDF header (a name of " + std::to_string(n) + " bytes at byte " + std::to_string(at_) + "; at most 256)");
        skip(pad4(bounded(n, 1)));
    }

    // A list's tag and length; an absent list is two zeros.
    uint64_t list(uint64_t tag) {
        const uint64_t t = word(4), n = count();
        if (t != tag && (t != 0 || n != 0)) fail(path_, "corrupt NetCDF header (bad list tag at byte " + std::to_string(at_) + ")");
        return n;
    }

    void skip_attributes() {
        for (uint64_t n = list(kAttributeTag), i = 0; i < n; ++i) {
            skip_name();
            const uint64_t size = type_size(word(4));
            if (size == 0) fail(path_, "corrupt NetCDF header (bad attribute type at byte " + std::to_string(at_) + ")");
            skip(pad4(bounded(count(), size) * size));
        }
    }

    // n items of `bytes` bytes each, refused when they could not fit in the file.
    uint64_t bounded(uint64_t n, uint64_t bytes) const {
        if (n > (size_ - at_) / bytes) truncated();
        return n;
    }
    int dimension_id_bytes() const { return version_ == 5 ? 8 : 4; }

private:
    void need(uint64_t bytes) const {
        if (bytes > size_ - at_) truncated();
    }
    [[noreturn]] void truncated() const {
        fail(path_, "truncated NetCDF header (at byte " + std::to_string(at_) + " of " + std::to_string(size_) + ")");
    }

    const std::string& path_;
    std::ifstream in_;
    uint64_t size_, at_ = 0;
    int version_ = 0;
};

}  // namespace

std::vector<uint64_t> classic_data_offsets(const std::string& path, uint64_t file_size) {
    HeaderReader h(path, file_size);
    h.count();  // numrecs
    std::vector<uint64_t> lengths;  // 0: the record dimension
    for (uint64_t n = h.list(kDimensionTag), i = 0; i < n; ++i) {
        h.skip_name();
        lengths.push_back(h.count());
        if (lengths.back() >> 62) fail(path, "corrupt NetCDF header (dimension " + std::to_string(i) + " of length " + std::to_string(lengths.back()) + ")");
    }
    h.skip_attributes();
    std::vector<uint64_t> begins;
    for (uint64_t n = h.list(kVariableTag), i = 0; i < n; ++i) {
        h.skip_name();
        const uint64_t ndims = h.bounded(h.count(), static_cast<uint64_t>(h.dimension_id_bytes()));
        // libnetcdf 4.9 multiplies the lengths in a signed 64-bit product and divides by it
        // (NC_check_vlen): one that wraps to 0 is SIGFPE, not an error. Refused here when the
        // variable's values would not fit in 2^62 (no file is that large).
        unsigned __int128 values = 1;
        for (uint64_t k = 0; k < ndims; ++k) {
            const uint64_t id = h.word(h.dimension_id_bytes());
            if (id >= lengths.size()) fail(path, "corrupt NetCDF header (variable " + std::to_string(i) + " names dimension " + std::to_string(id) + ")");
            if (lengths[id] != 0) values = std::min<unsigned __int128>(values * lengths[id], uint64_t(1) << 62);
        }
        if (values >= uint64_t(1) << 62) fail(path, "corrupt NetCDF header (variable " + std::to_string(i) + " has more than 2^62 values)");
        h.skip_attributes();
        // libnetcdf 4.9 takes a type beyond the classic ones (12, NC_STRING, say) and divides
        // by its size, 0, while it checks the variable's size: SIGFPE, not an error.
        if (type_size(h.word(4)) == 0) fail(path, "corrupt NetCDF header (bad type of variable " + std::to_string(i) + ")");
        h.count();  // vsize: saturated for large variables, so the reader computes sizes itself
        begins.push_back(h.offset());
    }
    return begins;
}

}  // namespace isohull::io_detail
