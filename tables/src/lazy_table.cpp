// Entries computed on first use and kept, in shards with their own locks.
#include <isohull/tables/table.hpp>

namespace isohull::tables {

LazyTable::LazyTable(PatchGenerator generator) : generator_(std::move(generator)), shards_(new Shard[kShards]) {
    if (generator_.labeling_words() != 1)
        throw std::invalid_argument("lazy tables take polytopes with at most 64 vertices (" + generator_.polytope().description() + ")");
}

const Patch& LazyTable::entry(uint64_t labeling) {
    Shard& shard = shards_[(labeling * 0x9E3779B97F4A7C15ull) >> 58];
    {
        std::shared_lock lock(shard.mutex);
        auto it = shard.entries.find(labeling);
        if (it != shard.entries.end()) return *it->second;
    }
    auto patch = std::make_unique<const Patch>(generator_.patch(labeling));  // outside the lock
    std::unique_lock lock(shard.mutex);
    auto [it, inserted] = shard.entries.try_emplace(labeling, std::move(patch));
    return *it->second;
}

size_t LazyTable::cached_entries() const {
    size_t n = 0;
    for (size_t s = 0; s < kShards; ++s) {
        std::shared_lock lock(shards_[s].mutex);
        n += shards_[s].entries.size();
    }
    return n;
}

}  // namespace isohull::tables
