#include <isohull/tables/builtin.hpp>

#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

extern "C" {
#define ISOHULL_TABLE(name) extern const std::byte name[]; extern const std::byte name##_end[];
ISOHULL_TABLE(isohull_cube1_default)
ISOHULL_TABLE(isohull_cube1_pure)
ISOHULL_TABLE(isohull_cube2_default)
ISOHULL_TABLE(isohull_cube2_pure)
ISOHULL_TABLE(isohull_cube3_default)
ISOHULL_TABLE(isohull_cube3_pure)
ISOHULL_TABLE(isohull_cube4_default)
ISOHULL_TABLE(isohull_cube4_pure)
#undef ISOHULL_TABLE
}

namespace isohull::tables {

namespace {

std::span<const std::byte> image(const std::byte* begin, const std::byte* end) { return {begin, static_cast<size_t>(end - begin)}; }

}  // namespace

std::span<const std::byte> builtin_cube_table_image(int dim, bool pure_hull) {
#define ISOHULL_CASE(d) \
    case d: return pure_hull ? image(isohull_cube##d##_pure, isohull_cube##d##_pure_end) : image(isohull_cube##d##_default, isohull_cube##d##_default_end);
    switch (dim) {
        ISOHULL_CASE(1)
        ISOHULL_CASE(2)
        ISOHULL_CASE(3)
        ISOHULL_CASE(4)
        default: break;
    }
#undef ISOHULL_CASE
    throw std::invalid_argument("no built-in cube table for dimension " + std::to_string(dim) + " (built in: 1 to 4)");
}

const Table& builtin_cube_table(int dim, bool pure_hull) {
    // Each table on its first use alone: a process that asks for one 4D table does not parse the other.
    static std::once_flag once[kMaxBuiltinCubeDim][2];
    static std::optional<Table> tables[kMaxBuiltinCubeDim][2];
    const std::span<const std::byte> bytes = builtin_cube_table_image(dim, pure_hull);
    std::call_once(once[dim - 1][pure_hull], [&] { tables[dim - 1][pure_hull] = Table::view_prechecked(bytes); });
    return *tables[dim - 1][pure_hull];
}

}  // namespace isohull::tables
