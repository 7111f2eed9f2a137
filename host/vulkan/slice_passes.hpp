// The slicing passes (shaders/slice_*.comp; host/README.md, "Slicing"), one object each, as
// passes.hpp has the extraction's: slicer.cpp's loop over a run of simplices turned into
// classify, scan, weld, scan, generate. Internal to host/vulkan.
#pragma once

#include <cstddef>
#include <cstdint>

#include "buffers.hpp"
#include "context.hpp"
#include "kernels.hpp"

namespace isohull::gpu {

// shaders/slice.glsl's uniform block Slice, in std140.
struct SliceParams {
    uint32_t dim = 0;
    int32_t axis = -1, want_sign = 1;
    uint32_t on_above = 0, has_grid = 0, pad[3] = {};
    uint64_t begin = 0, simplex_base = 0, edge_limit = 0, table_mask = 0;
    double normal[8] = {};
    double offset[4] = {};
    double frame[40] = {};  // row i at 8 i
    uint64_t size[8] = {};
};
static_assert(offsetof(SliceParams, begin) == 32 && offsetof(SliceParams, normal) == 64 && offsetof(SliceParams, offset) == 128 &&
              offsetof(SliceParams, frame) == 160 && offsetof(SliceParams, size) == 480 && sizeof(SliceParams) == 544);

// cut_cases.hpp's table as shaders/slice.glsl reads it: kCaseBytes a case.
inline constexpr size_t kCaseBytes = 64;

class SliceKernels {
public:
    explicit SliceKernels(const Context& context);
    const Kernel classify_simplices, weld_crossings, mark_vertices, write_pieces, place_slice_vertices;
    const ScanKernels scan;
};

struct SliceTarget {
    Recorder& recorder;
    const SliceKernels& kernels;
    const Buffer& params;  // SliceParams, padded to GridParams' size for the scans
    BufferPool& buffers;
};

// What every pass that reads the mesh binds first: its positions, the run's simplices (a
// window of the index array) and the cut cases.
struct MeshBindings {
    BufferRef positions, simplices, cases;
};

// Each simplex's crossed edges and kept pieces; flags[0] what the run met.
struct ClassifySimplices {
    MeshBindings mesh;
    BufferRef edge_of_vertex, crossing_counts, piece_counts, flags;
    uint64_t simplices;
    void record(const SliceTarget& t) const;
};

// Each crossing's slot in the crossing table (keys all ones, first all ones before), each
// slot's first crossing.
struct WeldCrossings {
    MeshBindings mesh;
    BufferRef crossing_local, crossing_sums, keys, first, slot_of;
    uint64_t simplices;
    void record(const SliceTarget& t) const;
};

// Each crossing: 1 when it is its edge's first.
struct MarkVertices {
    BufferRef first, slot_of, new_vertices;
    uint64_t crossings;
    void record(const SliceTarget& t) const;
};

// Each simplex's kept pieces over the slice's vertex ids.
struct WritePieces {
    MeshBindings mesh;
    BufferRef crossing_local, crossing_sums, piece_local, piece_sums, first, slot_of, vertex_local, vertex_sums, pieces;
    uint64_t simplices;
    void record(const SliceTarget& t) const;
};

// Each slice vertex's position and grid face.
struct PlaceSliceVertices {
    MeshBindings mesh;
    BufferRef mesh_edge_of_vertex, keys, first, slot_of, vertex_local, vertex_sums, positions, edge_of_vertex;
    uint64_t crossings;
    void record(const SliceTarget& t) const;
};

}  // namespace isohull::gpu
