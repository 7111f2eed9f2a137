// The cube tables for dimensions 1 to 4, generated at build time and linked into the library.
#pragma once

#include <cstddef>
#include <span>

#include <isohull/tables/table.hpp>

namespace isohull::tables {

// The cube tables built in: dimensions 1 to kMaxBuiltinCubeDim (tables/CMakeLists.txt makes them).
inline constexpr int kMaxBuiltinCubeDim = 4;

// Throws std::invalid_argument outside 1..kMaxBuiltinCubeDim. Parsed on first use, each table
// alone, with the header's checks only (Table::view_prechecked): the images were checked when
// they were built, and tests/tables checks them again with Table::view.
const Table& builtin_cube_table(int dim, bool pure_hull = false);

// The image behind builtin_cube_table(dim, pure_hull).
std::span<const std::byte> builtin_cube_table_image(int dim, bool pure_hull = false);

}  // namespace isohull::tables
