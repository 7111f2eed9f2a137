// The cube table of one dimension behind one interface, for every backend: the built-in full
// tables up to 4D, lazily evaluated entries for 5D and 6D. This is the one place where the
// choice is made.
#pragma once

#include <cstdint>
#include <memory>

#include <isohull/tables/builtin.hpp>
#include <isohull/tables/table.hpp>

namespace isohull {

class CellTable {
public:
    // The largest dimension served by a built-in full table.
    static constexpr int kMaxFullDim = tables::kMaxBuiltinCubeDim;

    CellTable(int dim, bool pure) : cube_(tables::make_cube(dim)), dim_(dim), pure_(pure) {
        if (dim <= kMaxFullDim) full_ = &tables::builtin_cube_table(dim, pure);
        else lazy_ = std::make_unique<tables::LazyTable>(tables::PatchGenerator(tables::make_cube(dim), tables::PatchOptions{.pure_hull = pure}));
    }
    int dim() const { return dim_; }
    bool pure_hull() const { return pure_; }
    const tables::Polytope& cube() const { return cube_; }
    // The full table (up to kMaxFullDim), or null when entries are computed lazily.
    const tables::Table* full() const { return full_; }
    // Entry `code` from the lazy table (only when full() is null); computed on first use and
    // kept for the table's lifetime (thread-safe).
    const tables::Patch& lazy_entry(uint64_t code) const { return lazy_->entry(code); }

    size_t count(uint64_t code) const { return full_ ? full_->simplex_count(code) : lazy_->entry(code).size(); }
    // Calls f(cube_edge) for each vertex of each simplex of `code`, in table order.
    template <class F>
    [[gnu::always_inline]] void for_each_edge(uint64_t code, F&& f) const {
        if (full_) {
            const uint64_t begin = full_->offsets()[code] * static_cast<uint64_t>(dim_), end = full_->offsets()[code + 1] * static_cast<uint64_t>(dim_);
            if (full_->header().index_bytes == 1) {  // the cube tables up to 4D: edge indices are bytes
                const uint8_t* idx = full_->index_data();
                for (uint64_t i = begin; i < end; ++i) f(idx[i]);
            } else {
                for (uint64_t i = begin; i < end; ++i) f(full_->edge(i / dim_, static_cast<int>(i % dim_)));
            }
        } else {
            for (uint32_t e : lazy_->entry(code).edges) f(e);
        }
    }

private:
    tables::Polytope cube_;
    int dim_;
    bool pure_;
    const tables::Table* full_ = nullptr;
    std::unique_ptr<tables::LazyTable> lazy_;
};

}  // namespace isohull
