// The crossed edges of a slice, each one slice vertex (slicer.hpp's welding). Internal to
// isohull::slice.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace isohull::slice_detail {

// A crossed mesh edge (lo < hi): one slice vertex before the vertices on the plane are welded.
struct EdgeKey {
    uint64_t lo, hi;  // no initializers: arrays of keys grow without a fill
    bool operator==(const EdgeKey&) const = default;
};

// Each crossed edge's slice vertex (ids given in order: 0, 1, 2, ...). Where the mesh vertices
// of the simplices sliced span a range not much larger than their count (a time layer of an
// extracted mesh, whose vertices are in grid order), a bucket of one cache line per lower vertex
// holds its first 7 edges: a lookup reads one line. Buckets are made as their lower vertices are
// first met (a 32-bit index per vertex of the range, 0 for none), so they lie in the simplices'
// order through memory and only the vertices met cost a line. Otherwise, and for the edges past a bucket's 7, open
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
    // hi[k] (hi - first + 1, never 0) for k < count, 0 past it; hi[7] the count.
    struct alignas(64) Bucket {
        uint32_t hi[8];
        uint32_t id[7];
        uint32_t unused;
    };
    static_assert(sizeof(Bucket) == 64);
    uint64_t first_ = 0;
    bool dense_ = false;
    std::vector<uint32_t> head_;   // per lo - first: 1 + its bucket, or 0
    std::vector<Bucket> buckets_;  // in the order their lower vertices were met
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
    if (dense_) return find_or_add_bucket(lo, hi, next, inserted);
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
    if (dense_) {
        uint32_t& head = head_[lo - first_];
        const auto h = static_cast<uint32_t>(hi - first_ + 1);
        if (head == 0) {
            buckets_.emplace_back();  // zeroed
            head = static_cast<uint32_t>(buckets_.size());
            Bucket& b = buckets_.back();
            b.hi[7] = 1;
            b.hi[0] = h;
            b.id[0] = static_cast<uint32_t>(next);
            *inserted = true;
            return next;
        }
        Bucket& b = buckets_[head - 1];
        // All 7 slots at once: the unused ones hold 0, which no edge has.
#if defined(__SSE2__)
        const __m128i key = _mm_set1_epi32(static_cast<int>(h));
        const __m128i lo4 = _mm_cmpeq_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(b.hi)), key);
        const __m128i hi4 = _mm_cmpeq_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(b.hi + 4)), key);
        const auto found = static_cast<uint32_t>(_mm_movemask_ps(_mm_castsi128_ps(lo4)) | _mm_movemask_ps(_mm_castsi128_ps(hi4)) << 4) & 0x7f;
#else
        uint32_t found = 0;
        for (int k = 0; k < 7; ++k) found |= static_cast<uint32_t>(b.hi[k] == h) << k;
#endif
        if (found) {
            *inserted = false;
            return b.id[std::countr_zero(found)];
        }
        const uint32_t count = b.hi[7];
        if (count < 7) {
            b.hi[count] = h;
            b.id[count] = static_cast<uint32_t>(next);
            b.hi[7] = count + 1;
            *inserted = true;
            return next;
        }
    }
    return find_or_add_slot({lo, hi}, next, inserted);
}

}  // namespace isohull::slice_detail
