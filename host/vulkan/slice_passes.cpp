#include "slice_passes.hpp"

#include <span>

// SPIR-V of shaders/slice_*.comp (host/vulkan/CMakeLists.txt).
#include "spirv/slice_count.h"
#include "spirv/slice_mark.h"
#include "spirv/slice_place.h"
#include "spirv/slice_weld.h"
#include "spirv/slice_write.h"

namespace isohull::gpu {

SliceKernels::SliceKernels(const Context& context)
    : classify_simplices(context, spirv_slice_count, 7),
      weld_crossings(context, spirv_slice_weld, 8),
      mark_vertices(context, spirv_slice_mark, 3),
      write_pieces(context, spirv_slice_write, 12),
      place_slice_vertices(context, spirv_slice_place, 11),
      scan(context) {}

void ClassifySimplices::record(const SliceTarget& t) const {
    const BufferRef b[] = {mesh.positions, mesh.simplices, mesh.cases, edge_of_vertex, crossing_counts, piece_counts, flags};
    t.recorder.dispatch(t.kernels.classify_simplices, t.params, b, simplices);
}

void WeldCrossings::record(const SliceTarget& t) const {
    const BufferRef b[] = {mesh.positions, mesh.simplices, mesh.cases, crossing_local, crossing_sums, keys, first, slot_of};
    t.recorder.dispatch(t.kernels.weld_crossings, t.params, b, simplices);
}

void MarkVertices::record(const SliceTarget& t) const {
    const BufferRef b[] = {first, slot_of, new_vertices};
    t.recorder.dispatch(t.kernels.mark_vertices, t.params, b, crossings);
}

void WritePieces::record(const SliceTarget& t) const {
    const BufferRef b[] = {mesh.positions, mesh.simplices, mesh.cases, crossing_local, crossing_sums, piece_local, piece_sums,
                           first,          slot_of,        vertex_local, vertex_sums, pieces};
    t.recorder.dispatch(t.kernels.write_pieces, t.params, b, simplices);
}

void PlaceSliceVertices::record(const SliceTarget& t) const {
    const BufferRef b[] = {mesh.positions, mesh.simplices, mesh.cases, mesh_edge_of_vertex, keys, first, slot_of, vertex_local,
                           vertex_sums, positions, edge_of_vertex};
    t.recorder.dispatch(t.kernels.place_slice_vertices, t.params, b, crossings);
}

}  // namespace isohull::gpu
