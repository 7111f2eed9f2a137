// The crossed edges of a slice, each one slice vertex (slicer.hpp's welding). Internal to
// isohull::slice.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace isohull::slice_detail {

// A crossed mesh edge (lo < hi): one slice vertex before the vertices on the plane are welded.
struct EdgeKey {
    uint64_t lo = 0, hi = 0;
    bool operator==(const EdgeKey&) const = default;
};

// Each crossed edge's slice vertex (ids given in order: 0, 1, 2, ...). Where the mesh vertices
// of the simplices sliced span a range not much larger than their count (a time layer of an
// extracted mesh, whose vertices are in grid order), a bucket of one cache line per lower vertex
// over that range holds its first 7 edges: a lookup reads one line, and lookups follow the
// simplices' order through memory. Otherwise, and for the edges past a bucket's 7, open
// addressing, grown at half load. In front, the last 64 edges met, direct mapped. Either way its
// memory follows the slice's size, not the whole mesh's.
class EdgeMap {
public:
    // For keys with lo in [first, last], from `simplices` simplices; true when it has buckets
    // over that range.
    bool prepare(uint64_t first, uint64_t last, uint64_t simplices);
    // The id stored for key (lo, hi), or `next` (the count of ids so far) stored now (and
    // *inserted set). The key comes in two words: a struct argument costs a store-forwarding stall.
    uint64_t find_or_add(uint64_t lo, uint64_t hi, uint64_t next, bool* inserted);
    void clear();

private:
    struct Slot {
        EdgeKey key{UINT64_MAX, UINT64_MAX};  // empty
        uint64_t id = 0;
    };
    struct alignas(64) Bucket {
        uint32_t count;
        uint32_t hi[7];  // hi - first
        uint32_t id[7];
    };
    static_assert(sizeof(Bucket) == 64);
    uint64_t first_ = 0;
    std::vector<Bucket> buckets_;  // per lo - first
    std::vector<Slot> slots_;      // open addressing
    size_t used_ = 0;
    void grow();
    uint64_t find_or_add_slot(EdgeKey key, uint64_t next, bool* inserted);
    uint64_t find_or_add_bucket(uint64_t lo, uint64_t hi, uint64_t next, bool* inserted);
    // The edges met last, direct mapped: neighbouring simplices share most of theirs.
    struct Recent {
        uint64_t lo = UINT64_MAX, hi = UINT64_MAX, id = 0;
    };
    static constexpr size_t kRecent = 64;
    std::array<Recent, kRecent> recent_{};
};

// Hot: one call per crossed edge of every simplex, inlined into the simplex loop.
inline uint64_t EdgeMap::find_or_add(uint64_t lo, uint64_t hi, uint64_t next, bool* inserted) {
    Recent& r = recent_[(lo * 0x9E3779B1u + hi) & (kRecent - 1)];
    if (r.lo == lo && r.hi == hi) {
        *inserted = false;
        return r.id;
    }
    const uint64_t id = find_or_add_bucket(lo, hi, next, inserted);
    r = {lo, hi, id};
    return id;
}

inline uint64_t EdgeMap::find_or_add_bucket(uint64_t lo, uint64_t hi, uint64_t next, bool* inserted) {
    if (!buckets_.empty()) {
        Bucket& b = buckets_[lo - first_];
        const auto h = static_cast<uint32_t>(hi - first_);
        for (uint32_t k = 0; k < b.count; ++k)
            if (b.hi[k] == h) {
                *inserted = false;
                return b.id[k];
            }
        if (b.count < 7) {
            b.hi[b.count] = h;
            b.id[b.count++] = static_cast<uint32_t>(next);
            *inserted = true;
            return next;
        }
    }
    return find_or_add_slot({lo, hi}, next, inserted);
}

}  // namespace isohull::slice_detail
