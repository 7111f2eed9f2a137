#include "passes.hpp"

#include <vector>

namespace isohull::gpu {

void ClassifyVertices::record(const PassTarget& t) const {
    t.recorder.fill(flags, 0, 4, 0);
    const BufferRef b[] = {field, signs, flags};
    t.recorder.dispatch(t.kernels.classify_vertices(type), t.grid, b, words);
}

void BusyRows::record(const PassTarget& t) const {
    const Buffer& states = t.buffers.get(BufferName::row_states, rows * 4);
    const Buffer& busy = t.buffers.get(BufferName::busy_flags, rows * 4);
    const Buffer& busy_local = t.buffers.get(BufferName::busy_local, rows * 4);  // the flags again, scanned
    {
        const BufferRef b[] = {signs, states};
        t.recorder.dispatch(t.kernels.summarize_rows, t.grid, b, rows);
    }
    {
        const BufferRef b[] = {states, busy, busy_local};
        t.recorder.dispatch(t.kernels.busy_rows, t.grid, b, rows);
    }
    const Buffer& sums = Scan{busy_local, rows, BufferName::busy_scan}.record(t);
    const BufferRef b[] = {busy, busy_local, sums, list};
    t.recorder.dispatch(t.kernels.compact_rows, t.grid, b, rows);
    t.recorder.copy(sums, (rows + 1023) / 1024 * 8, count, 0, 8);
}

void CountEdgesAndSimplices::record(const PassTarget& t) const {
    // The rows not listed have no mesh vertex and no active cell: their words count none, and
    // (lazy) their cells have case 0, which the host reads. Their masks and entries are left as
    // they were (see read_totals, 1D).
    if (busy_rows) {
        for (const Buffer* b : {&word_vertices, &word_simplices, &word_active, cell_codes64})
            if (b) t.recorder.fill(*b, 0, VK_WHOLE_SIZE, 0);
    }
    std::vector<BufferRef> b = {signs, flags, edge_masks, edge_before, word_vertices};
    if (cell_codes64) {
        b.push_back(*cell_codes64);
    } else {
        b.insert(b.end(), {*table_offsets, cell_codes, word_simplices, word_active});
    }
    // One invocation per sign word of each row classified.
    const uint64_t per_row = ClassifyVertices::words_per_row(shape.size[0]);
    const Kernel& kernel = t.kernels.count_edges_and_simplices(cell_codes64 != nullptr, busy_rows != nullptr);
    if (!busy_rows) return t.recorder.dispatch(kernel, t.grid, b, rows * per_row);
    // The busy rows' words, as many as the device found: no read back to the host between.
    const Buffer& groups = t.buffers.get(BufferName::dispatch_groups, 12);
    const BufferRef args[] = {*busy_count, groups};
    t.recorder.dispatch(t.kernels.dispatch_args, t.grid, args, 1, 1, per_row);
    b.insert(b.end(), {*busy_rows, *busy_count});
    t.recorder.dispatch_indirect(kernel, t.grid, b, groups, rows * per_row);
}

void LookupCells::record(const PassTarget& t) const {
    const BufferRef b[] = {cell_codes64, table_cases, table_offsets, cell_codes, word_simplices, word_active};
    t.recorder.dispatch(t.kernels.lookup_cells, t.grid, b, words, 256, cases);
}

const Buffer& Scan::record(Recorder& recorder, const ScanKernels& kernels, const Buffer& uniforms, BufferPool& buffers) const {
    std::vector<uint64_t> counts;  // elements per level, each with one extra for the total
    for (uint64_t m = count; counts.empty() || m > 1024;) {
        m = (m + 1023) / 1024 + 1;
        counts.push_back(m);
    }
    counts.push_back(1);
    std::vector<const Buffer*> level;
    for (size_t k = 0; k < counts.size(); ++k) {
        level.push_back(&buffers.get(levels, counts[k] * 8, static_cast<uint32_t>(k)));
        if (counts[k] > 1) recorder.fill(*level.back(), (counts[k] - 1) * 8, 8, 0);  // the extra element's count
    }
    const BufferRef up[] = {values, *level[0]};
    recorder.dispatch(kernels.local32, uniforms, up, count, 1024);
    for (size_t k = 0; k + 1 < counts.size(); ++k) {
        const BufferRef b[] = {*level[k], *level[k + 1]};
        recorder.dispatch(kernels.local64, uniforms, b, counts[k], 1024);
    }
    for (size_t k = counts.size() - 1; k-- > 1;) {
        const BufferRef b[] = {*level[k - 1], *level[k]};
        recorder.dispatch(kernels.add64, uniforms, b, counts[k - 1]);
    }
    return *level[0];
}

void CompactCells::record(const PassTarget& t) const {
    std::vector<BufferRef> b = {cell_codes, table_offsets, word_active, active_sums, word_simplices, simplex_sums, active_cells};
    if (busy_rows) b.push_back(*busy_rows);
    t.recorder.dispatch(busy_rows ? t.kernels.compact_cells_busy : t.kernels.compact_cells, t.grid, b, busy_rows ? rows * words_per_row : words, 256,
                        words);
}

void PlaceVertices::record(const PassTarget& t) const {
    if (vertices == 0) return;
    std::vector<BufferRef> b = {field, edge_masks, word_vertices, vertex_sums, positions, edge_of_vertex};
    if (busy_rows) b.push_back(*busy_rows);
    t.recorder.dispatch(t.kernels.place_vertices(type, busy_rows != nullptr), t.grid, b, busy_rows ? rows * words_per_row : words, 256, vertices);
}

void WriteSimplices::record(const PassTarget& t) const {
    const BufferRef b[] = {active_cells, cell_codes, table_offsets, table_edges, cube_edges, edge_masks, edge_before, word_vertices,
                           vertex_sums, simplices};
    t.recorder.dispatch(t.kernels.write_simplices, t.grid, b, active);
}

}  // namespace isohull::gpu
