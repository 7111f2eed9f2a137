// Full lookup tables in isohull's binary table format, and the lazily filled table for
// polytopes with too many labelings to tabulate.
//
// File layout (little endian), version 1:
//   header, 64 bytes:
//     char[8] magic "ISOHULLT"; u32 version; u32 flags (bit 0: pure hull);
//     u32 polytope kind (0 custom, 1 cube, 2 simplex, 3 pyramid, 4 prism); u32 dim;
//     u32 vertices; u32 edges; u64 entries (= 2^vertices); u64 simplices (all entries);
//     u32 index bytes (1, 2 or 4: width of an edge index); u32 CRC-32 of the body;
//     u64 body bytes
//   body:
//     i64 vertex coordinates [vertices][dim]
//     u32 edges [edges][2]                  (vertex pairs, Polytope::edges)
//     u32 offsets [entries + 1]             (entry L's simplices are offsets[L] .. offsets[L+1])
//     uN  edge indices [simplices][dim]     (oriented as Patch documents)
//     zero padding to a multiple of 4 bytes
// Every section starts 4-byte aligned, so the body can be bound as-is as a GPU storage buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <isohull/tables/patch.hpp>
#include <isohull/tables/polytope.hpp>

namespace isohull::tables {

inline constexpr uint32_t kTableFormatVersion = 1;
inline constexpr size_t kTableHeaderBytes = 64;
// Full tables are built for polytopes with at most this many vertices (2^20 entries).
inline constexpr uint32_t kMaxTabulatedVertices = 20;

// A malformed table file or image; what() is one line.
struct TableError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct TableHeader {
    char magic[8];
    uint32_t version;
    uint32_t flags;
    uint32_t kind;
    uint32_t dim;
    uint32_t num_vertices;
    uint32_t num_edges;
    uint64_t num_entries;
    uint64_t num_simplices;
    uint32_t index_bytes;
    uint32_t checksum;
    uint64_t body_bytes;
};
static_assert(sizeof(TableHeader) == kTableHeaderBytes);

class Table {
public:
    // Checks and wraps a table image. `from_bytes` takes ownership; `view` borrows storage that
    // outlives the table (the built-in tables). Throw TableError.
    static Table from_bytes(std::vector<std::byte> bytes);
    static Table view(std::span<const std::byte> bytes);
    // `view` without the body's checks (checksum, edge and simplex indices), which cost about
    // 4 ms for a 4D table: for images that were checked when they were made, the built-in
    // tables (tests/tables checks each with `view`). The header and section sizes are checked.
    static Table view_prechecked(std::span<const std::byte> bytes);
    // Errors name the file.
    static Table load(const std::string& path);
    // Written to a temporary name and renamed, so a failure never leaves a partial file.
    void save(const std::string& path) const;

    const TableHeader& header() const { return header_; }
    std::span<const std::byte> bytes() const { return bytes_; }
    PolytopeKind kind() const { return static_cast<PolytopeKind>(header_.kind); }
    int dim() const { return static_cast<int>(header_.dim); }
    bool pure_hull() const { return header_.flags & 1u; }
    uint64_t num_entries() const { return header_.num_entries; }
    uint64_t num_simplices() const { return header_.num_simplices; }
    uint32_t num_edges() const { return header_.num_edges; }
    uint32_t num_vertices() const { return header_.num_vertices; }

    // The polytope the table was made for, rebuilt from the stored coordinates and edges.
    Polytope polytope() const;
    std::span<const uint32_t> offsets() const { return offsets_; }
    uint32_t simplex_count(uint64_t labeling) const { return offsets_[labeling + 1] - offsets_[labeling]; }
    // Edge j of the table's simplex s (a global simplex index, offsets()[L] + i).
    uint32_t edge(uint64_t s, int j) const {
        const uint64_t i = s * header_.dim + j;
        switch (header_.index_bytes) {
            case 1: return indices_[i];
            case 2: return reinterpret_cast<const uint16_t*>(indices_)[i];
            default: return reinterpret_cast<const uint32_t*>(indices_)[i];
        }
    }
    Patch entry(uint64_t labeling) const;
    // The raw edge indices, header().index_bytes wide, dim per simplex.
    const uint8_t* index_data() const { return indices_; }

private:
    static Table parse(std::shared_ptr<const std::vector<std::byte>> owned, std::span<const std::byte> bytes, bool check_body = true);
    std::shared_ptr<const std::vector<std::byte>> owned_;
    std::span<const std::byte> bytes_;
    TableHeader header_{};
    std::span<const int64_t> coords_;
    std::span<const uint32_t> edges_;
    std::span<const uint32_t> offsets_;
    const uint8_t* indices_ = nullptr;
};

// Every entry of the generator's polytope (at most kMaxTabulatedVertices vertices), computed
// with `threads` threads (the result does not depend on it). progress, if set, is called
// with the entries done so far.
Table build_table(const PatchGenerator& generator, int threads = 1,
                  const std::function<void(uint64_t done, uint64_t total)>& progress = {});

// Entries computed on first use and kept: the table for cube 5 and 6 (2^32 and 2^64
// labelings) and any polytope with at most 64 vertices. Thread-safe: concurrent first uses
// of one entry may both compute it, and one result is kept. References stay valid for the
// table's lifetime.
class LazyTable {
public:
    explicit LazyTable(PatchGenerator generator);
    const PatchGenerator& generator() const { return generator_; }
    const Patch& entry(uint64_t labeling);
    size_t cached_entries() const;

private:
    static constexpr size_t kShards = 64;
    struct Shard {
        mutable std::shared_mutex mutex;
        std::unordered_map<uint64_t, std::unique_ptr<const Patch>> entries;
    };
    PatchGenerator generator_;
    std::unique_ptr<Shard[]> shards_;
};

}  // namespace isohull::tables
