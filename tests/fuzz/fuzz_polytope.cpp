// The table generator on custom polytopes, a few labelings an input: byte 0 gives the dimension
// (bit 0: 3D, else 2D), the variant (bit 1: pure hull) and the number of points (bits 2-4: 1 to
// 8); then the points, a byte a coordinate (-8..8); then 1 to 16 labelings, a byte each (its
// low bits, one a point). make_custom_polytope may refuse the points (std::invalid_argument:
// repeated, interior or flat points); when it accepts them each labeling's patch must pass the
// independent checker (tests/tables/patch_checks.hpp: simplices, bipolar edges,
// pseudo-manifold with its boundary on the polytope's boundary, orientation, convexity,
// separation), and the generator's batch path (patches(): labelings sharing the hull of their
// common first points, as the table build runs) must give the same patches. The generator
// throwing anything is a failure: its logic_errors are excluded by the paper's lemmas.
//
// A labeling an input rather than the whole table: the whole table of an 8-point polytope (256
// patches, each checked, then the table built and parsed back) ran 12 inputs a second, too few
// for the fuzzer to explore; full tables of custom polytopes are the unit tests' (Patches.*).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <vector>

#include <isohull/tables/patch.hpp>
#include <isohull/tables/polytope.hpp>

#include "tables/patch_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace isohull::tables;
    if (size < 1) return -1;
    const int dim = 2 + (data[0] & 1);
    const bool pure_hull = data[0] & 2;
    const size_t points = 1 + ((data[0] >> 2) & 7);
    const size_t first_labeling = 1 + points * static_cast<size_t>(dim);
    if (points < static_cast<size_t>(dim) + 1 || size <= first_labeling || size > first_labeling + 16) return -1;
    std::vector<int64_t> coords(points * dim);
    for (size_t i = 0; i < coords.size(); ++i) coords[i] = static_cast<int64_t>(data[1 + i] % 17) - 8;  // -8..8
    Polytope poly;
    try {
        poly = make_custom_polytope(dim, coords);
    } catch (const std::invalid_argument&) {
        return 0;
    }
    const PatchGenerator generator(poly, PatchOptions{.pure_hull = pure_hull});
    const uint64_t mask = (uint64_t(1) << poly.num_vertices()) - 1;
    std::vector<uint64_t> labelings;
    for (size_t i = first_labeling; i < size; ++i) labelings.push_back(data[i] & mask);
    const std::vector<Patch> batch = generator.patches(labelings);
    if (batch.size() != labelings.size()) std::abort();
    for (size_t k = 0; k < labelings.size(); ++k) {
        const Patch patch = generator.patch(labelings[k]);
        const uint64_t words[1] = {labelings[k]};
        testing::CheckOptions options;
        options.complemented = generator.takes_complement(words);
        const std::string failure = testing::check_patch(poly, words, patch, options);
        if (!failure.empty()) {
            std::fprintf(stderr, "%s, labeling %llu: %s\n", poly.description().c_str(), static_cast<unsigned long long>(labelings[k]), failure.c_str());
            std::abort();
        }
        if (batch[k] != patch) {
            std::fprintf(stderr, "%s, labeling %llu: patches() differs from patch()\n", poly.description().c_str(), static_cast<unsigned long long>(labelings[k]));
            std::abort();
        }
    }
    return 0;
}
