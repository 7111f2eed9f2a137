#include "kernels.hpp"

// SPIR-V of shaders/*.comp, compiled at build time (host/vulkan/CMakeLists.txt).
#include "spirv/busy_rows.h"
#include "spirv/classify_vertices_0.h"
#include "spirv/classify_vertices_1.h"
#include "spirv/classify_vertices_2.h"
#include "spirv/classify_vertices_3.h"
#include "spirv/classify_vertices_4.h"
#include "spirv/classify_vertices_5.h"
#include "spirv/classify_vertices_6.h"
#include "spirv/classify_vertices_7.h"
#include "spirv/classify_vertices_ballot_0.h"
#include "spirv/classify_vertices_ballot_1.h"
#include "spirv/classify_vertices_ballot_2.h"
#include "spirv/classify_vertices_ballot_3.h"
#include "spirv/classify_vertices_ballot_4.h"
#include "spirv/classify_vertices_ballot_5.h"
#include "spirv/classify_vertices_ballot_6.h"
#include "spirv/classify_vertices_ballot_7.h"
#include "spirv/compact_cells.h"
#include "spirv/compact_cells_busy.h"
#include "spirv/compact_rows.h"
#include "spirv/count_edges_and_simplices.h"
#include "spirv/count_edges_and_simplices_busy.h"
#include "spirv/count_edges_and_simplices_lazy.h"
#include "spirv/count_edges_and_simplices_lazy_busy.h"
#include "spirv/dispatch_args.h"
#include "spirv/lookup_cells.h"
#include "spirv/place_vertices_0.h"
#include "spirv/place_vertices_1.h"
#include "spirv/place_vertices_2.h"
#include "spirv/place_vertices_3.h"
#include "spirv/place_vertices_4.h"
#include "spirv/place_vertices_5.h"
#include "spirv/place_vertices_6.h"
#include "spirv/place_vertices_7.h"
#include "spirv/place_vertices_busy_0.h"
#include "spirv/place_vertices_busy_1.h"
#include "spirv/place_vertices_busy_2.h"
#include "spirv/place_vertices_busy_3.h"
#include "spirv/place_vertices_busy_4.h"
#include "spirv/place_vertices_busy_5.h"
#include "spirv/place_vertices_busy_6.h"
#include "spirv/place_vertices_busy_7.h"
#include "spirv/scan_add64.h"
#include "spirv/scan_local32.h"
#include "spirv/scan_local64.h"
#include "spirv/summarize_rows.h"
#include "spirv/write_simplices.h"

#include <cstdlib>
#include <string_view>

namespace isohull::gpu {

ScanKernels::ScanKernels(const Context& context)
    : local32(context, spirv_scan_local32, 2),
      local64(context, spirv_scan_local64, 2),
      add64(context, spirv_scan_add64, 2) {}

Kernels::Kernels(const Context& context)
    : summarize_rows(context, spirv_summarize_rows, 2),
      busy_rows(context, spirv_busy_rows, 3),
      compact_rows(context, spirv_compact_rows, 4),
      dispatch_args(context, spirv_dispatch_args, 2),
      lookup_cells(context, spirv_lookup_cells, 6),
      compact_cells(context, spirv_compact_cells, 7),
      compact_cells_busy(context, spirv_compact_cells_busy, 8),
      write_simplices(context, spirv_write_simplices, 10),
      scan(context),
      ballots_(context.subgroup_size() >= 32 || std::string_view(std::getenv("ISOHULL_VULKAN_BALLOTS") ? std::getenv("ISOHULL_VULKAN_BALLOTS") : "") == "1") {
    const std::span<const uint32_t> by_word[] = {spirv_classify_vertices_0, spirv_classify_vertices_1, spirv_classify_vertices_2,
                                                 spirv_classify_vertices_3, spirv_classify_vertices_4, spirv_classify_vertices_5,
                                                 spirv_classify_vertices_6, spirv_classify_vertices_7};
    const std::span<const uint32_t> by_ballot[] = {spirv_classify_vertices_ballot_0, spirv_classify_vertices_ballot_1, spirv_classify_vertices_ballot_2,
                                                   spirv_classify_vertices_ballot_3, spirv_classify_vertices_ballot_4, spirv_classify_vertices_ballot_5,
                                                   spirv_classify_vertices_ballot_6, spirv_classify_vertices_ballot_7};
    const auto& classify = ballots_ ? by_ballot : by_word;
    const std::span<const uint32_t> place[] = {spirv_place_vertices_0, spirv_place_vertices_1, spirv_place_vertices_2,
                                               spirv_place_vertices_3, spirv_place_vertices_4, spirv_place_vertices_5,
                                               spirv_place_vertices_6, spirv_place_vertices_7};
    for (const auto& c : classify) classify_vertices_.emplace_back(context, c, 3);
    const std::span<const uint32_t> place_busy[] = {spirv_place_vertices_busy_0, spirv_place_vertices_busy_1, spirv_place_vertices_busy_2,
                                                    spirv_place_vertices_busy_3, spirv_place_vertices_busy_4, spirv_place_vertices_busy_5,
                                                    spirv_place_vertices_busy_6, spirv_place_vertices_busy_7};
    for (const auto& c : place) place_vertices_.emplace_back(context, c, 6);
    for (const auto& c : place_busy) place_vertices_busy_.emplace_back(context, c, 7);
    // Index lazy * 2 + listed_rows; the lazy variants bind no table, the busy ones the row list.
    const std::span<const uint32_t> counts[] = {spirv_count_edges_and_simplices, spirv_count_edges_and_simplices_busy,
                                                spirv_count_edges_and_simplices_lazy, spirv_count_edges_and_simplices_lazy_busy};
    const uint32_t bindings[] = {9, 11, 6, 8};
    for (size_t v = 0; v < 4; ++v) count_edges_and_simplices_.emplace_back(context, counts[v], bindings[v]);
}

}  // namespace isohull::gpu
