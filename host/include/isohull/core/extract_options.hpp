// What every backend's extraction takes and reports: the settings that change the output
// (isovalue, table variant) and the counts it gives. Backend-specific settings live beside
// each backend (CpuOptions, VulkanOptions); none of them changes the output.
#pragma once

#include <cstdint>

namespace isohull {

struct ExtractOptions {
    double isovalue = 0;
    bool pure_hull = false;  // tables without the opposite-corner exception (tables/README.md)
};

struct ExtractStats {
    int64_t cells = 0;
    int64_t active_cells = 0;  // cells that produced at least one simplex
};

}  // namespace isohull
