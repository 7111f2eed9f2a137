// The full-table build: every labeling's patch, computed in work units on the shared thread
// pool and written into one image by the format code.
#include <isohull/tables/table.hpp>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>
#include <string>

#include <isohull/support/piece_pool.hpp>

#include "table_format.hpp"

namespace isohull::tables {

namespace {

// The bits of `bits`, in order, into the set bits of mask.
uint64_t deposit(uint64_t bits, uint64_t mask) {
    uint64_t out = 0;
    for (uint64_t m = mask; m; m &= m - 1, bits >>= 1)
        if (bits & 1) out |= m & -m;
    return out;
}

// Work units: labelings that agree on the generator's prefix vertices (they share the hull of
// the first points, see PatchGenerator::patches), at most kChunk of them a unit.
struct Units {
    static constexpr uint64_t kChunk = 256;
    uint64_t prefix, rest, group_size, per_group, count;

    Units(const PatchGenerator& generator, uint64_t entries)
        : prefix(generator.prefix_vertices() & (entries - 1)),
          rest((entries - 1) & ~prefix),
          group_size(uint64_t(1) << std::popcount(rest)),
          per_group((group_size + kChunk - 1) / kChunk),
          count((entries / group_size) * per_group) {}

    void labelings(uint64_t unit, std::vector<uint64_t>& out) const {
        const uint64_t base = deposit(unit / per_group, prefix);
        const uint64_t first = (unit % per_group) * kChunk, last = std::min(group_size, first + kChunk);
        out.clear();
        for (uint64_t t = first; t < last; ++t) out.push_back(base | deposit(t, rest));
    }
};

// Each work unit's patches go to one buffer of table-width indices (one allocation per unit,
// not per entry); each entry remembers its simplex count and where it went. Units write
// disjoint entries, so threads share this without locks.
struct Collected {
    std::vector<uint32_t> counts;
    std::vector<uint64_t> located;  // unit << 32 | byte offset in the unit's buffer
    std::vector<std::vector<std::byte>> unit_bytes;
};

void collect_unit(const PatchGenerator& generator, uint64_t unit, std::span<const uint64_t> labelings, uint32_t index_bytes,
                  Collected& out) {
    const auto dim = static_cast<size_t>(generator.polytope().dim);
    auto& buffer = out.unit_bytes[unit];
    generator.patches(labelings, [&](size_t i, std::span<const uint32_t> edges) {
        const uint64_t l = labelings[i];
        if (buffer.size() > UINT32_MAX - edges.size() * index_bytes) throw std::length_error("table work unit too large");
        out.counts[l] = static_cast<uint32_t>(edges.size() / dim);
        out.located[l] = unit << 32 | buffer.size();
        buffer.resize(buffer.size() + edges.size() * index_bytes);
        std::byte* at = buffer.data() + buffer.size() - edges.size() * index_bytes;
        for (uint32_t edge : edges) {
            std::memcpy(at, &edge, index_bytes);  // little endian: the low bytes
            at += index_bytes;
        }
    });
}

}  // namespace

Table build_table(const PatchGenerator& generator, int threads, const std::function<void(uint64_t, uint64_t)>& progress) {
    const Polytope& poly = generator.polytope();
    const uint32_t n = poly.num_vertices();
    if (n > kMaxTabulatedVertices)
        throw std::invalid_argument(poly.description() + " has 2^" + std::to_string(n) + " labelings, too many to tabulate (limit 2^" +
                                    std::to_string(kMaxTabulatedVertices) + "); use lazily computed entries");
    const uint64_t entries = uint64_t(1) << n;
    const uint32_t index_bytes = format::index_width(poly.edges.size());
    const Units units(generator, entries);
    Collected collected{std::vector<uint32_t>(entries), std::vector<uint64_t>(entries), std::vector<std::vector<std::byte>>(units.count)};
    std::atomic<uint64_t> done{0};
    PiecePool pool(PiecePool::threads_for(threads, static_cast<int64_t>(units.count)));
    pool.run(static_cast<int64_t>(units.count), [&](int64_t begin, int64_t end, bool calling_thread) {
        std::vector<uint64_t> labelings;
        for (auto unit = static_cast<uint64_t>(begin); unit < static_cast<uint64_t>(end); ++unit) {
            units.labelings(unit, labelings);
            collect_unit(generator, unit, labelings, index_bytes, collected);
            const uint64_t now = done += labelings.size();
            if (calling_thread && progress) progress(now, entries);  // the caller's callback, on the caller's thread
        }
    });
    return format::assemble(poly, generator.options().pure_hull, collected.counts, [&](uint64_t e) {
        return collected.unit_bytes[collected.located[e] >> 32].data() + (collected.located[e] & UINT32_MAX);
    });
}

}  // namespace isohull::tables
