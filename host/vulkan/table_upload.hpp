// The cube table on the device, read by the shaders in the binary format of tables/ (simplex
// offsets by case, then each simplex's cube edges as bytes). Internal to host/vulkan.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <utility>

#include <isohull/core/cell_table.hpp>

#include "buffers.hpp"
#include "slabs.hpp"

namespace isohull::gpu {

// shaders/write_simplices.comp's CubeEdge.
struct CubeEdge {
    int64_t offset;  // the edge's lower corner, from the cell's lowest vertex
    uint32_t below;  // the mask of the axes below the edge's own
    uint32_t corner;  // the lower corner (bit a: +1 on axis a)
};

class TableUploader {
public:
    explicit TableUploader(BufferPool& buffers) : buffers_(buffers) {}
    // Up to 4D: the built-in table into table_offsets and table_edges, unless it is there.
    void upload_full(int dim, bool pure);
    // 5D and 6D: the distinct nonzero cases among `codes`, their lazy entries (computed once
    // and kept between calls) as a compact table: table_cases (sorted), table_offsets (entry 0
    // the empty one, for case 0; entry k + 1 for table_cases[k]) and table_edges. Returns the
    // number of cases.
    uint64_t upload_compact(int dim, bool pure, std::span<const uint64_t> codes);
    // The cube's edges with the slab's corner offsets into cube_edges.
    void upload_cube_edges(int dim, bool pure, const GridParams& grid);

private:
    const CellTable& cell_table(int dim, bool pure);
    void upload(std::span<const uint32_t> offsets, std::span<const uint8_t> edges);

    BufferPool& buffers_;
    std::map<std::pair<int, bool>, std::unique_ptr<CellTable>> cell_tables_;
    std::optional<std::pair<int, bool>> full_;  // the full table in the buffers, if one is
};

}  // namespace isohull::gpu
