// A mesh's boundary as the tests read it: its ridges ((d-2)-faces of its (d-1)-simplices) that
// lie in one simplex only, each as its sorted vertex ids. For the test suites and the
// experiment programs in tests/bench.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include <isohull/core/grid.hpp>

namespace isohull::test {

// The boundary ridges of m, in lexicographic order.
inline std::vector<std::vector<uint64_t>> boundary_ridges(const Mesh& m) {
    const int d = m.dim;
    std::map<std::vector<uint64_t>, int> count;
    for (size_t s = 0; s < m.num_simplices(); ++s)
        for (int skip = 0; skip < d; ++skip) {
            std::vector<uint64_t> r;
            for (int j = 0; j < d; ++j)
                if (j != skip) r.push_back(m.simplices[s * d + j]);
            std::sort(r.begin(), r.end());
            ++count[r];
        }
    std::vector<std::vector<uint64_t>> out;
    for (const auto& [r, c] : count)
        if (c == 1) out.push_back(r);
    return out;
}

}  // namespace isohull::test
