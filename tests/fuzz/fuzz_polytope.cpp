// The table generator on custom polytopes: the input gives a dimension (2 or 3), the table
// variant and up to 8 points with small integer coordinates; make_custom_polytope may refuse
// them (std::invalid_argument: repeated, interior or flat points), and when it accepts them
// every labeling's patch must pass the independent checker (tests/tables/patch_checks.hpp:
// simplices, bipolar edges, pseudo-manifold with its boundary on the polytope's boundary,
// orientation, convexity, separation), and the full table built from the generator must hold
// the same patches and be read back by Table::from_bytes. The generator throwing anything is
// a failure: its logic_errors are excluded by the paper's lemmas.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <vector>

#include <isohull/tables/patch.hpp>
#include <isohull/tables/polytope.hpp>
#include <isohull/tables/table.hpp>

#include "tables/patch_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace isohull::tables;
    if (size < 2) return -1;
    const int dim = 2 + (data[0] & 1);
    const bool pure_hull = data[0] & 2;
    const size_t points = std::min<size_t>((size - 1) / dim, 8);
    if (points < static_cast<size_t>(dim) + 1) return -1;
    std::vector<int64_t> coords(points * dim);
    for (size_t i = 0; i < coords.size(); ++i) coords[i] = static_cast<int64_t>(data[1 + i] % 17) - 8;  // -8..8
    Polytope poly;
    try {
        poly = make_custom_polytope(dim, coords);
    } catch (const std::invalid_argument&) {
        return 0;
    }
    const PatchGenerator generator(poly, PatchOptions{.pure_hull = pure_hull});
    const uint64_t entries = uint64_t(1) << poly.num_vertices();
    const Table table = build_table(generator);
    if (table.num_entries() != entries || table.num_edges() != poly.edges.size()) std::abort();
    const Table back = Table::from_bytes(std::vector<std::byte>(table.bytes().begin(), table.bytes().end()));
    for (uint64_t labeling = 0; labeling < entries; ++labeling) {
        const Patch patch = generator.patch(labeling);
        const uint64_t words[1] = {labeling};
        testing::CheckOptions options;
        options.complemented = generator.takes_complement(words);
        const std::string failure = testing::check_patch(poly, words, patch, options);
        if (!failure.empty()) {
            std::fprintf(stderr, "%s, labeling %llu: %s\n", poly.description().c_str(), static_cast<unsigned long long>(labeling), failure.c_str());
            std::abort();
        }
        if (table.entry(labeling) != patch || back.entry(labeling) != patch) std::abort();
    }
    return 0;
}
