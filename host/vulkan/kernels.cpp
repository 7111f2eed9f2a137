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
#include "spirv/compact_cells.h"
#include "spirv/compact_rows.h"
#include "spirv/count_edges_and_simplices.h"
#include "spirv/count_edges_and_simplices_busy.h"
#include "spirv/count_edges_and_simplices_lazy.h"
#include "spirv/count_edges_and_simplices_lazy_busy.h"
#include "spirv/lookup_cells.h"
#include "spirv/place_vertices_0.h"
#include "spirv/place_vertices_1.h"
#include "spirv/place_vertices_2.h"
#include "spirv/place_vertices_3.h"
#include "spirv/place_vertices_4.h"
#include "spirv/place_vertices_5.h"
#include "spirv/place_vertices_6.h"
#include "spirv/place_vertices_7.h"
#include "spirv/scan_add64.h"
#include "spirv/scan_local32.h"
#include "spirv/scan_local32_packed.h"
#include "spirv/scan_local64.h"
#include "spirv/summarize_rows.h"
#include "spirv/write_simplices.h"

namespace isohull::gpu {

namespace {

// The row kernel variant for rows of n vertices: the narrowest of 256, 128, 64, 32 lanes
// that holds a row, the other lanes taking the next rows.
size_t row_shape(int64_t n) { return n > 128 ? 0 : n > 64 ? 1 : n > 32 ? 2 : 3; }

}  // namespace

ScanKernels::ScanKernels(const Context& context)
    : local32(context, spirv_scan_local32, 2),
      local32_packed(context, spirv_scan_local32_packed, 2),
      local64(context, spirv_scan_local64, 2),
      add64(context, spirv_scan_add64, 2) {}

Kernels::Kernels(const Context& context)
    : summarize_rows(context, spirv_summarize_rows, 2),
      busy_rows(context, spirv_busy_rows, 3),
      compact_rows(context, spirv_compact_rows, 4),
      lookup_cells(context, spirv_lookup_cells, 5),
      compact_cells(context, spirv_compact_cells, 5),
      write_simplices(context, spirv_write_simplices, 11),
      scan(context) {
    const std::span<const uint32_t> classify[] = {spirv_classify_vertices_0, spirv_classify_vertices_1, spirv_classify_vertices_2,
                                                  spirv_classify_vertices_3, spirv_classify_vertices_4, spirv_classify_vertices_5,
                                                  spirv_classify_vertices_6, spirv_classify_vertices_7};
    const std::span<const uint32_t> place[] = {spirv_place_vertices_0, spirv_place_vertices_1, spirv_place_vertices_2,
                                               spirv_place_vertices_3, spirv_place_vertices_4, spirv_place_vertices_5,
                                               spirv_place_vertices_6, spirv_place_vertices_7};
    for (const auto& c : classify) classify_vertices_.emplace_back(context, c, 3);
    for (const auto& c : place) place_vertices_.emplace_back(context, c, 6);
    // Index lazy * 2 + listed_rows; the lazy variants bind no table, the busy ones the row list.
    const std::span<const uint32_t> counts[] = {spirv_count_edges_and_simplices, spirv_count_edges_and_simplices_busy,
                                                spirv_count_edges_and_simplices_lazy, spirv_count_edges_and_simplices_lazy_busy};
    const uint32_t bindings[] = {7, 8, 5, 6};
    for (size_t v = 0; v < 4; ++v)
        for (uint32_t per : {1u, 2u, 4u, 8u}) count_edges_and_simplices_[v].emplace_back(context, counts[v], bindings[v], per);
}

const Kernel& Kernels::count_edges_and_simplices(bool lazy, bool listed_rows, int64_t row_length) const {
    return count_edges_and_simplices_[(lazy ? 2 : 0) + (listed_rows ? 1 : 0)][row_shape(row_length)];
}

}  // namespace isohull::gpu
