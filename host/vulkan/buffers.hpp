// The backend's buffers by name, kept between extractions and grown on demand: a grid of the
// same size or smaller allocates nothing. Internal to host/vulkan.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <utility>

#include "context.hpp"

namespace isohull::gpu {

enum class BufferName {
    // Written by the host.
    uniforms,       // shaders/common.glsl's Grid (GridParams)
    field,          // the slab's values, dense
    table_offsets,  // the cube table (or the compact one, 5D and 6D): simplex offsets by case
    table_edges,    // its simplices' cube edges, a byte each
    table_cases,    // 5D and 6D: the compact table's sorted cases
    cube_edges,     // write_simplices' CubeEdge per cube edge
    // Read by the host.
    totals,         // the scans' totals
    cell_codes64_host,
    positions,
    edge_of_vertex,
    simplices,
    // The slicer's (slice_passes.hpp): written by the host...
    slice_params,
    slice_cases,
    mesh_positions,   // the mesh sliced
    mesh_simplices,   // its simplices as 32-bit ids
    mesh_edge_of_vertex,
    // ... and read by it.
    slice_totals,     // the scans' totals and the run's flags
    slice_positions,
    slice_edge_of_vertex,
    slice_pieces,
    // Only the passes touch these: device-local memory, for every name from here on.
    field_device,   // staging: the field, and the outputs, on the device
    positions_device,
    edge_of_vertex_device,
    simplices_device,
    signs,
    flags,
    row_states,
    busy_flags,
    busy_local,
    busy_rows,
    busy_scan,      // levels of the busy flags' scan (index: level)
    busy_count,     // the number of busy rows, which the count pass reads (the host reads its copy in totals)
    dispatch_groups,  // an indirect dispatch's workgroups (shaders/dispatch_args.comp)
    edge_masks,     // each vertex's, a byte
    edge_before,    // each vertex's count of the mesh vertices of its sign word before it, a byte
    word_vertices,  // each sign word's mesh vertices, then their scan within blocks
    vertex_scan,    // levels of that scan
    cell_codes,     // each cell's table entry
    cell_codes64,   // 5D and 6D: each cell's 64-bit case
    word_simplices, // each sign word's simplices (those of the cells above its vertices), then their scan
    simplex_scan,
    word_active,    // each sign word's active cells, then their scan
    active_scan,
    active_cells,   // (cell, first simplex) of each active cell
    // The slicer's scratch arrays, and its staging copies of the mesh and the slice.
    mesh_positions_device,
    mesh_simplices_device,
    mesh_edge_of_vertex_device,
    crossing_counts,  // each simplex's crossed edges, then their scan within blocks
    crossing_scan,
    piece_counts,     // each simplex's kept pieces, then their scan
    piece_scan,
    slice_flags,
    crossing_keys,    // the crossing table: each slot's edge
    crossing_first,   // and that edge's first crossing
    crossing_slot,    // each crossing's slot
    new_vertices,     // each crossing: 1 when first of its edge, then their scan
    new_vertex_scan,
    slice_positions_device,
    slice_edge_of_vertex_device,
    slice_pieces_device,
};

class BufferPool {
public:
    explicit BufferPool(const Context& context) : context_(context) {}
    // Buffer `index` of `name` (the scans' levels), of at least `bytes`: the one kept, or a new
    // one when that is smaller. Throws std::runtime_error beyond the device's binding limit.
    Buffer& get(BufferName name, uint64_t bytes, uint32_t index = 0);
    // One made before by get() (std::logic_error if none was).
    Buffer& at(BufferName name, uint32_t index = 0);
    // How many buffers get() has replaced by larger ones. A replaced buffer is freed at once, so
    // commands recorded before the replacement and not yet submitted would use freed memory.
    uint64_t replaced() const { return replaced_; }

private:
    const Context& context_;
    uint64_t replaced_ = 0;
    std::map<std::pair<BufferName, uint32_t>, std::optional<Buffer>> buffers_;
};

}  // namespace isohull::gpu
