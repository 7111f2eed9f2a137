#include <isohull/tables/builtin.hpp>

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

const Table& builtin_cube_table(int dim, bool pure_hull) {
#define ISOHULL_CASE(d)                                                                                  \
    case d: {                                                                                            \
        static const Table def = Table::view(image(isohull_cube##d##_default, isohull_cube##d##_default_end)); \
        static const Table pure = Table::view(image(isohull_cube##d##_pure, isohull_cube##d##_pure_end));      \
        return pure_hull ? pure : def;                                                                   \
    }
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

}  // namespace isohull::tables
