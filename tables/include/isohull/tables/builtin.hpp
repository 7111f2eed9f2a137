// The cube tables for dimensions 1 to 4, generated at build time and linked into the library.
#pragma once

#include <isohull/tables/table.hpp>

namespace isohull::tables {

// Throws std::invalid_argument outside 1..4. Checked (checksum, structure) on first use.
const Table& builtin_cube_table(int dim, bool pure_hull = false);

}  // namespace isohull::tables
