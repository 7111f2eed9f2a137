// Welding crossed edges into slice vertices: the bucket range and the open-addressing fallback.
#include "edge_map.hpp"

#include <algorithm>

namespace isohull::slice_detail {

namespace {

uint64_t mix(EdgeKey k) {
    uint64_t h = k.lo * 0x9E3779B97F4A7C15ull ^ (k.hi + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 32;
    h *= 0xD6E8FEB86659FD93ull;
    return h ^ (h >> 32);
}

}  // namespace

bool EdgeMap::prepare(uint64_t first, uint64_t last, uint64_t simplices) {
    clear();
    slots_.assign(size_t(1) << 8, Slot{});
    // Buckets hold 32-bit ids and offsets: at most 9 crossings a simplex (d = 6).
    const bool dense = first <= last && last - first < 8 * simplices + (uint64_t(1) << 16) && last - first < (uint64_t(1) << 31) &&
                       simplices < (uint64_t(1) << 28);
    if (dense) {
        first_ = first;
        dense_ = true;
        head_.assign(last - first + 1, 0);
    }
    return dense;
}

void EdgeMap::clear() {
    recent_.fill(Recent{});
    dense_ = false;
    head_.clear();
    buckets_.clear();
    slots_.clear();
    used_ = 0;
}

void EdgeMap::grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    const size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
        if (s.key.lo == UINT64_MAX) continue;
        size_t i = mix(s.key) & mask;
        while (slots_[i].key.lo != UINT64_MAX) i = (i + 1) & mask;
        slots_[i] = s;
    }
}

uint64_t EdgeMap::find_or_add_slot(EdgeKey key, uint64_t next, bool* inserted) {
    if ((used_ + 1) * 2 > slots_.size()) grow();
    const size_t mask = slots_.size() - 1;
    for (size_t i = mix(key) & mask;; i = (i + 1) & mask) {
        Slot& s = slots_[i];
        if (s.key == key) {
            *inserted = false;
            return s.id;
        }
        if (s.key.lo == UINT64_MAX) {
            s = {key, next};
            ++used_;
            *inserted = true;
            return next;
        }
    }
}

}  // namespace isohull::slice_detail
