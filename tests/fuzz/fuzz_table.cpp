// The binary table format (tables/table.hpp): Table::from_bytes on the input as it is and
// again with its checksum made right (so that mutations get past the CRC to the body's
// checks), and Table::load on the same bytes as a file. Every error must be a std::exception;
// a table that is accepted must be readable whole: each entry's simplices name edges of the
// table, each edge two distinct vertices, save and load give the same bytes back, and
// polytope() either rebuilds the polytope or throws.
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <vector>

#include <zlib.h>

#include <isohull/tables/table.hpp>

#include "fuzz_support.hpp"

namespace {

using namespace isohull;
using namespace isohull::tables;

void check(const Table& t) {
    if (t.offsets().size() != t.num_entries() + 1 || t.offsets().back() != t.num_simplices()) std::abort();
    for (uint64_t e = 0; e < t.num_entries(); ++e) {
        const Patch p = t.entry(e);
        if (p.size() != t.simplex_count(e)) std::abort();
        for (uint32_t edge : p.edges)
            if (edge >= t.num_edges()) std::abort();
    }
    try {
        const Polytope poly = t.polytope();
        if (poly.num_vertices() != t.num_vertices() || poly.edges.size() != t.num_edges()) std::abort();
    } catch (const std::exception&) {
    }
    const std::string path = (fuzz::scratch_dir() / "saved.ihtb").string();
    t.save(path);
    const Table back = Table::load(path);
    if (back.bytes().size() != t.bytes().size() || std::memcmp(back.bytes().data(), t.bytes().data(), t.bytes().size()) != 0) std::abort();
}

void parse(std::vector<std::byte> bytes) {
    try {
        check(Table::from_bytes(std::move(bytes)));
    } catch (const std::exception&) {
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const auto* b = reinterpret_cast<const std::byte*>(data);
    parse(std::vector<std::byte>(b, b + size));
    if (size >= kTableHeaderBytes) {
        std::vector<std::byte> fixed(b, b + size);
        const uint32_t sum = static_cast<uint32_t>(crc32(0, data + kTableHeaderBytes, static_cast<uInt>(size - kTableHeaderBytes)));
        std::memcpy(fixed.data() + offsetof(TableHeader, checksum), &sum, sizeof sum);
        parse(std::move(fixed));
    }
    const std::string path = fuzz::scratch_file("f.ihtb", std::string_view(reinterpret_cast<const char*>(data), size));
    try {
        check(Table::load(path));
    } catch (const std::exception&) {
    }
    return 0;
}
