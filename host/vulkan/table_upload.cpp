#include "table_upload.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace isohull::gpu {

const CellTable& TableUploader::cell_table(int dim, bool pure) {
    auto& t = cell_tables_[{dim, pure}];
    if (!t) t = std::make_unique<CellTable>(dim, pure);
    return *t;
}

void TableUploader::upload(std::span<const uint32_t> offsets, std::span<const uint8_t> edges) {
    std::memcpy(buffers_.get(BufferName::table_offsets, offsets.size_bytes()).data(), offsets.data(), offsets.size_bytes());
    // A lazy table's entries may have no edges at all (an empty span's data() is null, which
    // memcpy may not be given, even for 0 bytes: UBSan found it in VulkanExtract.SlabsGiveTheSameOutput).
    auto& edge_bytes = buffers_.get(BufferName::table_edges, edges.size_bytes());
    if (!edges.empty()) std::memcpy(edge_bytes.data(), edges.data(), edges.size_bytes());
}

void TableUploader::upload_full(int dim, bool pure) {
    if (full_ == std::pair{dim, pure}) return;
    const tables::Table& t = *cell_table(dim, pure).full();
    if (t.header().index_bytes != 1) throw std::logic_error("vulkan: a full table with edge indices beyond a byte");
    upload(t.offsets(), {t.index_data(), t.num_simplices() * static_cast<size_t>(dim)});
    full_ = {dim, pure};
}

uint64_t TableUploader::upload_compact(int dim, bool pure, std::span<const uint64_t> codes) {
    const CellTable& table = cell_table(dim, pure);
    std::vector<uint64_t> cases(codes.begin(), codes.end());
    std::sort(cases.begin(), cases.end());
    cases.erase(std::unique(cases.begin(), cases.end()), cases.end());
    if (!cases.empty() && cases.front() == 0) cases.erase(cases.begin());
    std::vector<uint32_t> offsets{0, 0};
    std::vector<uint8_t> edges;
    for (uint64_t c : cases) {
        const tables::Patch& p = table.lazy_entry(c);
        for (uint32_t e : p.edges) {
            if (e > 255) throw std::logic_error("vulkan: cube edge index beyond a byte");
            edges.push_back(static_cast<uint8_t>(e));
        }
        offsets.push_back(offsets.back() + static_cast<uint32_t>(p.size()));
    }
    std::memcpy(buffers_.get(BufferName::table_cases, cases.size() * 8).data(), cases.data(), cases.size() * 8);
    upload(offsets, edges);
    full_.reset();
    return cases.size();
}

void TableUploader::upload_cube_edges(int dim, bool pure, const GridParams& grid) {
    const tables::Polytope& cube = cell_table(dim, pure).cube();
    auto* out = buffers_.get(BufferName::cube_edges, cube.edges.size() * sizeof(CubeEdge)).as<CubeEdge>();
    for (size_t e = 0; e < cube.edges.size(); ++e) {
        const auto [u, w] = cube.edges[e];
        out[e] = CubeEdge{grid.corner_offset[u], (1u << std::countr_zero(u ^ w)) - 1, static_cast<uint32_t>(u)};
    }
}

}  // namespace isohull::gpu
