// The binary table format (layout in table.hpp): reading and checking an image, writing one.
#include <isohull/tables/table.hpp>

#include <algorithm>
#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <isohull/support/atomic_write.hpp>

#include "table_format.hpp"

namespace isohull::tables {

static_assert(std::endian::native == std::endian::little, "the table format is little endian");

namespace {

constexpr char kMagic[8] = {'I', 'S', 'O', 'H', 'U', 'L', 'L', 'T'};

size_t align4(size_t n) { return (n + 3) & ~size_t(3); }

struct Layout {
    size_t coords = 0, edges = 0, offsets = 0, indices = 0, end = 0;
};

// Section offsets within the body; false when the sizes overflow.
bool layout(const TableHeader& h, Layout& l) {
    const unsigned __int128 coords = static_cast<unsigned __int128>(h.num_vertices) * h.dim * 8;
    const unsigned __int128 edges = static_cast<unsigned __int128>(h.num_edges) * 8;
    const unsigned __int128 offsets = (static_cast<unsigned __int128>(h.num_entries) + 1) * 4;
    const unsigned __int128 indices = static_cast<unsigned __int128>(h.num_simplices) * h.dim * h.index_bytes;
    const unsigned __int128 total = coords + edges + offsets + indices + 4;
    if (total > (unsigned __int128)1 << 48) return false;
    l.coords = 0;
    l.edges = static_cast<size_t>(coords);
    l.offsets = l.edges + static_cast<size_t>(edges);
    l.indices = l.offsets + static_cast<size_t>(offsets);
    l.end = align4(l.indices + static_cast<size_t>(indices));
    return true;
}

// CRC-32 (ISO-HDLC, the one of zlib and PNG), eight bytes a step ("slicing by 8"): the table
// library needs no other library for its checksum, and checking the built-in 4D table on first
// use stays near a millisecond.
struct CrcTables {
    uint32_t t[8][256];
    constexpr CrcTables() : t{} {
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[0][i] = c;
        }
        for (uint32_t i = 0; i < 256; ++i)
            for (int k = 1; k < 8; ++k) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xff];
    }
};
constexpr CrcTables kCrc;
static_assert(kCrc.t[0][1] == 0x77073096u && kCrc.t[0][255] == 0x2D02EF8Du);

uint32_t crc(std::span<const std::byte> body) {
    const auto* p = reinterpret_cast<const unsigned char*>(body.data());
    size_t n = body.size();
    uint32_t c = 0xFFFFFFFFu;
    for (; n >= 8; p += 8, n -= 8) {
        const uint32_t lo = c ^ (uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24);
        c = kCrc.t[7][lo & 0xff] ^ kCrc.t[6][(lo >> 8) & 0xff] ^ kCrc.t[5][(lo >> 16) & 0xff] ^ kCrc.t[4][lo >> 24] ^ kCrc.t[3][p[4]] ^
            kCrc.t[2][p[5]] ^ kCrc.t[1][p[6]] ^ kCrc.t[0][p[7]];
    }
    for (; n > 0; ++p, --n) c = kCrc.t[0][(c ^ *p) & 0xff] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

}  // namespace

uint32_t format::index_width(size_t edges) { return edges <= 256 ? 1 : edges <= 65536 ? 2 : 4; }

Table Table::parse(std::shared_ptr<const std::vector<std::byte>> owned, std::span<const std::byte> bytes, bool check_body) {
    if (bytes.size() < kTableHeaderBytes)
        throw TableError("truncated table: " + std::to_string(bytes.size()) + " bytes, shorter than the 64-byte header");
    Table t;
    std::memcpy(&t.header_, bytes.data(), kTableHeaderBytes);
    const TableHeader& h = t.header_;
    if (std::memcmp(h.magic, kMagic, 8) != 0) throw TableError("not an isohull table (bad magic)");
    if (h.version != kTableFormatVersion)
        throw TableError("unsupported table version " + std::to_string(h.version) + " (this build reads version " +
                         std::to_string(kTableFormatVersion) + ")");
    if (h.dim < 1 || h.dim > static_cast<uint32_t>(kMaxDim)) throw TableError("bad dimension " + std::to_string(h.dim));
    if (h.kind > static_cast<uint32_t>(PolytopeKind::prism)) throw TableError("bad polytope kind " + std::to_string(h.kind));
    if (h.num_vertices == 0 || h.num_vertices > kMaxTabulatedVertices || h.num_entries != (uint64_t(1) << h.num_vertices))
        throw TableError("bad entry count " + std::to_string(h.num_entries) + " for " + std::to_string(h.num_vertices) + " vertices");
    if (h.index_bytes != format::index_width(h.num_edges)) throw TableError("bad index width " + std::to_string(h.index_bytes));
    Layout l;
    if (!layout(h, l)) throw TableError("section sizes overflow");
    const size_t body = bytes.size() - kTableHeaderBytes;
    if (h.body_bytes != body || body != l.end)
        throw TableError(body < l.end ? "truncated table: body has " + std::to_string(body) + " bytes, expected " + std::to_string(l.end)
                                      : "table has " + std::to_string(body) + " body bytes, expected " + std::to_string(l.end));
    const auto payload = bytes.subspan(kTableHeaderBytes);
    if (check_body && crc(payload) != h.checksum) throw TableError("checksum mismatch (corrupt table)");
    const std::byte* b = payload.data();
    t.coords_ = {reinterpret_cast<const int64_t*>(b + l.coords), static_cast<size_t>(h.num_vertices) * h.dim};
    t.edges_ = {reinterpret_cast<const uint32_t*>(b + l.edges), static_cast<size_t>(h.num_edges) * 2};
    t.offsets_ = {reinterpret_cast<const uint32_t*>(b + l.offsets), static_cast<size_t>(h.num_entries) + 1};
    t.indices_ = reinterpret_cast<const uint8_t*>(b + l.indices);
    t.owned_ = std::move(owned);
    t.bytes_ = bytes;
    if (!check_body) return t;
    for (uint32_t e : t.edges_)
        if (e >= h.num_vertices) throw TableError("edge names vertex " + std::to_string(e) + " of " + std::to_string(h.num_vertices));
    if (t.offsets_[0] != 0 || t.offsets_.back() != h.num_simplices) throw TableError("offsets do not cover the simplices");
    for (size_t i = 1; i < t.offsets_.size(); ++i)
        if (t.offsets_[i] < t.offsets_[i - 1]) throw TableError("offsets decrease at entry " + std::to_string(i - 1));
    for (uint64_t s = 0; s < h.num_simplices; ++s)
        for (uint32_t j = 0; j < h.dim; ++j)
            if (t.edge(s, static_cast<int>(j)) >= h.num_edges) throw TableError("simplex " + std::to_string(s) + " names a missing edge");
    return t;
}

Table Table::from_bytes(std::vector<std::byte> bytes) {
    auto owned = std::make_shared<const std::vector<std::byte>>(std::move(bytes));
    return parse(owned, std::span<const std::byte>(*owned));
}

Table Table::view(std::span<const std::byte> bytes) { return parse(nullptr, bytes); }
Table Table::view_prechecked(std::span<const std::byte> bytes) { return parse(nullptr, bytes, false); }

Table Table::load(const std::string& path) {
    // A directory opens and a FIFO blocks: only a regular file has the size read below.
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) throw TableError(path + ": not a regular file");
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw TableError(path + ": cannot open file");
    const auto size = static_cast<std::streamoff>(in.tellg());
    if (size < 0) throw TableError(path + ": cannot read file");
    // Read the header first: its sizes bound the file before anything large is allocated.
    std::vector<std::byte> bytes(static_cast<size_t>(std::min<std::streamoff>(size, kTableHeaderBytes)));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    try {
        if (size > static_cast<std::streamoff>(kTableHeaderBytes)) {
            TableHeader h;
            std::memcpy(&h, bytes.data(), kTableHeaderBytes);
            Layout l;
            // Not a table, or one of another version: said from the header, before the body is read.
            if (std::memcmp(h.magic, kMagic, 8) != 0 || h.version != kTableFormatVersion) return from_bytes(std::move(bytes));
            if (layout(h, l) && static_cast<uint64_t>(size) > kTableHeaderBytes + l.end)
                throw TableError("table has " + std::to_string(size - kTableHeaderBytes) + " body bytes, expected " + std::to_string(l.end));
            bytes.resize(static_cast<size_t>(size));
            in.read(reinterpret_cast<char*>(bytes.data()) + kTableHeaderBytes, size - static_cast<std::streamoff>(kTableHeaderBytes));
            if (!in) throw TableError("read failed");
        }
        return from_bytes(std::move(bytes));
    } catch (const TableError& e) {
        throw TableError(path + ": " + e.what());
    }
}

void Table::save(const std::string& path) const {
    write_file_atomically(path, [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(bytes_.data()), static_cast<std::streamsize>(bytes_.size()));
    });
}

Polytope Table::polytope() const {
    Polytope p = kind() == PolytopeKind::custom ? make_custom_polytope(dim(), {coords_.begin(), coords_.end()})
                                                : make_polytope(kind(), dim());
    bool same_edges = p.edges.size() == num_edges();
    for (size_t e = 0; same_edges && e < p.edges.size(); ++e)
        same_edges = p.edges[e].first == edges_[2 * e] && p.edges[e].second == edges_[2 * e + 1];
    if (!std::equal(p.coords.begin(), p.coords.end(), coords_.begin(), coords_.end()) || !same_edges)
        throw TableError("vertex coordinates or edges do not match the " + p.description());
    return p;
}

Patch Table::entry(uint64_t labeling) const {
    if (labeling >= num_entries()) throw std::out_of_range("labeling " + std::to_string(labeling) + " out of range");
    Patch p;
    p.dim = dim();
    for (uint32_t s = offsets_[labeling]; s < offsets_[labeling + 1]; ++s)
        for (int j = 0; j < p.dim; ++j) p.edges.push_back(edge(s, j));
    return p;
}

Table format::assemble(const Polytope& poly, bool pure_hull, std::span<const uint32_t> counts,
                       const std::function<const std::byte*(uint64_t)>& indices_of) {
    TableHeader h{};
    std::memcpy(h.magic, kMagic, 8);
    h.version = kTableFormatVersion;
    h.flags = pure_hull ? 1u : 0u;
    h.kind = static_cast<uint32_t>(poly.kind);
    h.dim = static_cast<uint32_t>(poly.dim);
    h.num_vertices = poly.num_vertices();
    h.num_edges = static_cast<uint32_t>(poly.edges.size());
    h.num_entries = counts.size();
    for (uint32_t c : counts) h.num_simplices += c;
    if (h.num_simplices > UINT32_MAX) throw std::invalid_argument("table too large for 32-bit offsets");
    h.index_bytes = format::index_width(poly.edges.size());
    Layout l;
    layout(h, l);
    h.body_bytes = l.end;
    std::vector<std::byte> bytes(kTableHeaderBytes + l.end);
    std::byte* b = bytes.data() + kTableHeaderBytes;
    for (size_t i = 0; i < poly.coords.size(); ++i) std::memcpy(b + l.coords + 8 * i, &poly.coords[i], 8);
    for (size_t e = 0; e < poly.edges.size(); ++e) {
        const uint32_t pair[2] = {poly.edges[e].first, poly.edges[e].second};
        std::memcpy(b + l.edges + 8 * e, pair, 8);
    }
    uint32_t offset = 0;
    size_t at = l.indices;
    for (uint64_t e = 0; e < counts.size(); ++e) {
        std::memcpy(b + l.offsets + 4 * e, &offset, 4);
        offset += counts[e];
        const size_t size = static_cast<size_t>(counts[e]) * h.dim * h.index_bytes;
        if (size) std::memcpy(b + at, indices_of(e), size);
        at += size;
    }
    std::memcpy(b + l.offsets + 4 * counts.size(), &offset, 4);
    h.checksum = crc(std::span<const std::byte>(b, l.end));
    std::memcpy(bytes.data(), &h, kTableHeaderBytes);
    return Table::from_bytes(std::move(bytes));
}
}  // namespace isohull::tables
