// Every compute pipeline of the backend, made once per Context, under the pass names of
// host/README.md. Internal to host/vulkan.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <isohull/core/grid.hpp>

#include "context.hpp"

namespace isohull::gpu {

// The scan's kernels (scan_*.comp), shared by the extraction's passes and the slicer's.
struct ScanKernels {
    explicit ScanKernels(const Context& context);
    const Kernel local32, local64, add64;
};

class Kernels {
public:
    explicit Kernels(const Context& context);

    // The ballot variant where subgroups are 32 lanes or more, or ISOHULL_VULKAN_BALLOTS=1 asks
    // for it (the tests, on lavapipe's 8 lanes); else one invocation a word.
    const Kernel& classify_vertices(ScalarType type) const { return classify_vertices_[static_cast<size_t>(type)]; }
    // Over every sign word, or (listed_rows) those of the busy rows listed.
    const Kernel& place_vertices(ScalarType type, bool listed_rows) const {
        return (listed_rows ? place_vertices_busy_ : place_vertices_)[static_cast<size_t>(type)];
    }
    // The variant for a full table or (lazy, 5D and 6D) the 64-bit cases only, over every row
    // or the busy rows listed.
    const Kernel& count_edges_and_simplices(bool lazy, bool listed_rows) const { return count_edges_and_simplices_[(lazy ? 2 : 0) + (listed_rows ? 1 : 0)]; }

    const Kernel summarize_rows, busy_rows, compact_rows, dispatch_args;
    const Kernel lookup_cells, compact_cells, compact_cells_busy, write_simplices;
    const ScanKernels scan;

private:
    bool ballots_;
    std::vector<Kernel> classify_vertices_, place_vertices_, place_vertices_busy_;  // by ScalarType
    std::vector<Kernel> count_edges_and_simplices_;  // by variant: lazy * 2 + listed_rows
};

}  // namespace isohull::gpu
