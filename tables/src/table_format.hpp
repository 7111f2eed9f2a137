// The binary table format's internals, shared by the loader (table_format.cpp) and the full
// table build (table_build.cpp): the image is written in one place, so both agree on it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include <isohull/tables/table.hpp>

namespace isohull::tables::format {

// Width in bytes of an edge index for a polytope with this many edges.
uint32_t index_width(size_t edges);

// The image of a full table of poly: entry L has counts[L] simplices, whose edge indices
// (index_width(poly.edges.size()) bytes each, dim per simplex, little endian) are read from
// indices_of(L). Header, sections and checksum as table.hpp documents them.
Table assemble(const Polytope& poly, bool pure_hull, std::span<const uint32_t> counts,
               const std::function<const std::byte*(uint64_t entry)>& indices_of);

}  // namespace isohull::tables::format
