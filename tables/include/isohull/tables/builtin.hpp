// The cube tables for dimensions 1 to 4, generated at build time and linked into the library.
#pragma once

#include <isohull/tables/table.hpp>

namespace isohull::tables {

// The cube tables built in: dimensions 1 to kMaxBuiltinCubeDim (tables/CMakeLists.txt makes them).
inline constexpr int kMaxBuiltinCubeDim = 4;

// Throws std::invalid_argument outside 1..kMaxBuiltinCubeDim. Checked (checksum, structure) on first use.
const Table& builtin_cube_table(int dim, bool pure_hull = false);

}  // namespace isohull::tables
