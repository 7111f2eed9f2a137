// The CPU extractor: the passes of host/README.md ("The passes"), here over rows of grid
// vertices (lines along axis 0) held as 64-bit sign words (sign_words.hpp):
//  classify_vertices  each vertex's sign into its row's words, and whether the row is uniform;
//  (mark_complete_cells, with NaN: the cells with no missing corner);
//  count_edges        per row, its bipolar edges along each axis (XOR of neighbouring words),
//                     skipping rows that are not busy (uniform with their neighbours);
//  scan_vertices      each row's first mesh vertex, and slots for the rows that have some;
//  place_vertices     those rows' edge words again, kept with each word's first mesh vertex,
//                     and the positions;
//  count_simplices    per row of cells, the non-uniform cells (a few word operations for 64
//                     cells) and their simplices;
//  scan_simplices     each cell row's first simplex;
//  write_simplices    each table edge mapped to its mesh vertex by counting the bipolar edges
//                     before it in its word.
// Rows go to the threads in pieces taken in turn (support/piece_pool.hpp); every output
// position comes from a scan, so the bytes do not depend on the thread count.
#include <isohull/cpu/extract.hpp>

#include <algorithm>
#include <atomic>
#include <bit>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include <isohull/core/axis_coordinates.hpp>
#include <isohull/core/large_buffer.hpp>
#include <isohull/core/memory_budget.hpp>
#include <isohull/core/cell_table.hpp>
#include <isohull/support/piece_pool.hpp>
#include "sign_words.hpp"

// The simplex pass counts bits (std::popcount) for every vertex it writes: on x86-64 it is
// compiled twice, the POPCNT instruction chosen at load time where the processor has it.
// Not under ThreadSanitizer: the clones' resolver runs while the program is relocated, before
// the TSan runtime is set up, and its instrumented code crashes the program at load.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_THREAD__)
#define ISOHULL_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define ISOHULL_POPCNT_CLONES
#endif

namespace isohull {

namespace {

using Index = std::array<int64_t, kMaxGridDim>;

// The grid as rows along axis 0, in linear order, each row `words` sign words long.
struct RowGrid {
    int d = 0;
    int64_t n0 = 0, words = 0;  // vertices and sign words per row
    int64_t vrows = 0, crows = 0;  // rows of vertices and of cells
    Index size{}, vstride{}, dstride{}, rstride{};  // vertices per axis; strides of vertices, data (elements), rows
    Index vertex_extent{}, cell_extent{}, crstride{};  // vertices and cells per axis; cell-row strides

    RowGrid(const ScalarField& field) : d(field.shape.dim), n0(field.shape.size[0]), words((n0 + 63) / 64) {
        int64_t st = 1, cst = 1;
        for (int a = 0; a < d; ++a) {
            size[a] = vertex_extent[a] = field.shape.size[a];
            cell_extent[a] = size[a] - 1;
            vstride[a] = st;
            rstride[a] = st / n0;
            dstride[a] = field.stride[a];
            st *= size[a];
            if (a > 0) crstride[a] = cst, cst *= std::max<int64_t>(cell_extent[a], 1);
        }
        vrows = field.shape.num_vertices() / n0;
        crows = n0 > 1 ? field.shape.num_cells() / (n0 - 1) : 0;
    }

    // The vertex rows of a cell's corners above its base row: corner row k (0 to 2^(d-1) - 1)
    // is one row further along axis j where bit j - 1 of k is set.
    int64_t corner_row(uint32_t k) const {
        int64_t rows = 0;
        for (int a = 1; a < d; ++a) rows += ((k >> (a - 1)) & 1) * rstride[a];
        return rows;
    }
};

// Rows r, r + 1, ... of vertices or of cells (as `extent` says) in order: the linear index, data
// offset and vertex row of each row's first vertex, and the row's coordinates on axes 1..d-1,
// kept up to date without a division per row.
struct RowCursor {
    const RowGrid& g;
    const Index& extent;
    int64_t linear = 0, data = 0, vrow = 0;
    Index coord{};

    RowCursor(const RowGrid& grid, const Index& ext, int64_t r) : g(grid), extent(ext) {
        for (int a = 1; a < g.d; ++a) {
            coord[a] = r % extent[a];
            r /= extent[a];
            linear += coord[a] * g.vstride[a];
            data += coord[a] * g.dstride[a];
            vrow += coord[a] * g.rstride[a];
        }
    }
    void next() {
        for (int a = 1; a < g.d; ++a) {
            linear += g.vstride[a];
            data += g.dstride[a];
            vrow += g.rstride[a];
            if (++coord[a] < extent[a]) return;
            linear -= extent[a] * g.vstride[a];
            data -= extent[a] * g.dstride[a];
            vrow -= extent[a] * g.rstride[a];
            coord[a] = 0;
        }
    }
};

// Grows a scratch buffer to hold n elements (contents unspecified).
template <class T>
T* ensure(LargeBuffer<T>& b, size_t n) {
    if (b.size() < n) b = LargeBuffer<T>(n);
    return b.data();
}

// The bytes a resize of `v` to n elements allocates.
template <class V>
uint64_t growth(const V& v, uint64_t n) {
    return n > v.capacity() ? (n - v.capacity()) * sizeof(typename V::value_type) : 0;
}

// scan_simplices: the cell rows' simplex counts[0, n) into their exclusive prefix sums (each row's first
// simplex), the total into counts[n].
uint64_t scan_simplices(uint64_t* counts, int64_t n) {
    uint64_t sum = 0;
    for (int64_t i = 0; i < n; ++i) sum += std::exchange(counts[i], sum);
    counts[n] = sum;
    return sum;
}

// Rows done over all passes, reported by the calling thread.
struct PassProgress {
    const std::function<void(int64_t, int64_t)>& report;
    int64_t total = 0;
    std::atomic<int64_t> done{0};
    void rows_done(int64_t n, bool calling_thread) {
        const int64_t now = done.fetch_add(n, std::memory_order_relaxed) + n;
        if (calling_thread && report) report(now, total);
    }
};

// Scratch of one extraction, as plain pointers into the workspace.
struct Planes {
    uint64_t* positive;      // per vertex row: sign words
    uint64_t* missing;       // per vertex row: NaN words (read only when the field has NaN)
    uint64_t* complete;      // per cell row: cells with no NaN corner (only when the field has NaN)
    uint64_t* vertex_words;  // per word of a row with mesh vertices: its first mesh vertex, then its bipolar edges per axis
    uint64_t* row_slot;      // per vertex row with mesh vertices: where its vertex words are (in rows)
    uint8_t* row_state;      // per vertex row: all negative, all positive, or kRowMixed (mixed or NaN)
    uint64_t* row_first;     // per vertex row: its first mesh vertex (vrows + 1 entries)
    uint64_t* cell_row_first;  // per cell row: its first simplex (crows + 1 entries)
    bool has_missing;
};

// What a vertex is labelled against: one threshold, or with layer levels one a layer of the
// last axis, positive below it where `below` (ExtractOptions::layers_below).
template <class T>
struct Labels {
    std::vector<Threshold<T>> thresholds;
    bool layered = false, below = false;

    explicit Labels(const ExtractOptions& o) : layered(!o.layer_levels.empty()), below(o.layers_below && layered) {
        if (!layered) thresholds.emplace_back(o.isovalue);
        for (double level : o.layer_levels) thresholds.emplace_back(level);
    }
};

// classify_vertices over vertex rows [b, e) of the first layer (with one isovalue, the whole
// grid) and the same rows of every later layer: signs into words. A row is labelled against
// each level while its values (one set, where the last axis has stride 0) are in cache.
// Returns whether a value was NaN.
template <class T>
bool classify_vertices(const RowGrid& g, const Planes& p, const T* data, const Labels<T>& labels, int64_t b, int64_t e) {
    const int64_t W = g.words, layers = static_cast<int64_t>(labels.thresholds.size()), per_layer = g.vrows / layers;
    std::vector<uint8_t> bytes(static_cast<size_t>(W) * 64, 0);
    bool missing = false;
    RowCursor row(g, g.vertex_extent, b);
    for (int64_t first = b; first < e; ++first, row.next())
        for (int64_t k = 0; k < layers; ++k) {
            const int64_t r = first + k * per_layer;
            uint64_t* positive = p.positive + r * W;
            uint64_t* nan = p.missing ? p.missing + r * W : nullptr;
            const T* in = data + row.data + (labels.layered ? k * g.dstride[g.d - 1] : 0);
            RowSigns signs = classify_row(in, g.n0, g.dstride[0], labels.thresholds[static_cast<size_t>(k)], bytes.data(), positive, nan);
            if (labels.below) {  // positive where not >= the level, missing still missing
                for (int64_t w = 0; w < W; ++w) positive[w] = ~positive[w] & ~(nan ? nan[w] : 0) & bits_below(g.n0, w);
                if (signs.state != kRowMixed) signs.state = signs.state == kPositive ? kNegative : kPositive;
            }
            p.row_state[r] = signs.state;
            missing |= signs.has_nan;
        }
    return missing;
}

// With NaN, over cell rows [b, e): the cells whose corners are all numbers. A grid edge is a
// mesh vertex only if such a cell contains it.
void mark_complete_cells(const RowGrid& g, const Planes& p, int64_t b, int64_t e) {
    const int64_t W = g.words;
    RowCursor cell(g, g.cell_extent, b);
    for (int64_t cr = b; cr < e; ++cr, cell.next()) {
        for (int64_t w = 0; w < W; ++w) p.complete[cr * W + w] = bits_below(g.n0 - 1, w);
        for (uint32_t k = 0; k < (1u << (g.d - 1)); ++k) {
            const uint64_t* nan = p.missing + (cell.vrow + g.corner_row(k)) * W;
            for (int64_t w = 0; w < W; ++w) p.complete[cr * W + w] &= ~(nan[w] | next_vertex_bits(nan, w, W));
        }
    }
}

// With NaN: the cells holding an edge from vertex row `coord` along `axis`, as bits of the
// edge's x: those of the cell rows at coord minus any set of the other axes (and at x - 1 too,
// for the axes past 0).
uint64_t complete_cells_around(const RowGrid& g, const Planes& p, const Index& coord, int axis, int64_t w) {
    uint64_t used = 0;
    for (uint32_t s = 0; s < (1u << (g.d - 1)); ++s) {
        int64_t cr = 0;
        bool valid = true;
        for (int a = 1; a < g.d && valid; ++a) {
            const int64_t c = coord[a] - ((s >> (a - 1)) & 1);
            valid = c >= 0 && c < g.cell_extent[a] && !(a == axis && c != coord[a]);
            cr += c * g.crstride[a];
        }
        if (!valid) continue;
        const uint64_t* row = p.complete + cr * g.words;
        used |= row[w] | (axis == 0 ? 0 : previous_vertex_bits(row, w));
    }
    return used;
}

// The bipolar edges along each axis from row r's vertices, word by word: out[w * (d + 1) + 1 + a]
// for axis a. Returns their count.
ISOHULL_POPCNT_CLONES uint64_t row_edges(const RowGrid& g, const Planes& p, int64_t r, const Index& coord, uint64_t* out) {
    const int64_t W = g.words, S = g.d + 1;
    const uint64_t* pos = p.positive + r * W;
    uint64_t count = 0;
    for (int64_t w = 0; w < W; ++w, out += S) {
        out[1] = (pos[w] ^ next_vertex_bits(pos, w, W)) & bits_below(g.n0 - 1, w);
        for (int a = 1; a < g.d; ++a) out[1 + a] = coord[a] + 1 < g.size[a] ? pos[w] ^ pos[w + g.rstride[a] * W] : 0;
        for (int a = 0; a < g.d; ++a) {
            if (p.has_missing) out[1 + a] &= complete_cells_around(g, p, coord, a, w);
            count += static_cast<uint64_t>(std::popcount(out[1 + a]));
        }
    }
    return count;
}

// Whether row r has no bipolar edge for sure: it and its next rows along every other axis are
// uniform with one sign.
bool quiet_row(const RowGrid& g, const Planes& p, int64_t r, const Index& coord) {
    const uint8_t s = p.row_state[r];
    if (s == kRowMixed) return false;
    for (int a = 1; a < g.d; ++a)
        if (coord[a] + 1 < g.size[a] && p.row_state[r + g.rstride[a]] != s) return false;
    return true;
}

// count_edges over vertex rows [b, e): each row's count of bipolar edges (its mesh vertices).
void count_edges(const RowGrid& g, const Planes& p, int64_t b, int64_t e) {
    std::vector<uint64_t> words(static_cast<size_t>(g.words * (g.d + 1)));
    RowCursor row(g, g.vertex_extent, b);
    for (int64_t r = b; r < e; ++r, row.next()) p.row_first[r] = quiet_row(g, p, r, row.coord) ? 0 : row_edges(g, p, r, row.coord, words.data());
}

// scan_vertices: the rows' first mesh vertices, and the slots of the rows that have some. Returns the
// mesh vertices and the slots.
std::pair<uint64_t, uint64_t> scan_vertices(const RowGrid& g, const Planes& p) {
    uint64_t sum = 0, slots = 0;
    for (int64_t r = 0; r < g.vrows; ++r) {
        p.row_slot[r] = slots;
        slots += p.row_first[r] != 0;
        sum += std::exchange(p.row_first[r], sum);
    }
    p.row_first[g.vrows] = sum;
    return {sum, slots};
}

// Whether place_vertices places a layered field's vertices itself: on uniform axes. On
// rectilinear ones they get only their edges, and finish_in_world places them.
bool places_layered_vertices(const GridShape& shape) { return !shape.rectilinear(); }

// Where a mesh vertex goes: t = (iso - a) / (b - a) in float (with layer levels,
// layered_edge_t at its layer's levels), position = origin + spacing * (index + t) on the edge's
// axis.
struct VertexPlacement {
    float iso;
    std::vector<float> levels;  // the layer levels as floats; empty for one isovalue
    std::array<float, kMaxGridDim> origin{}, spacing{};
    bool positions = true;
    int64_t first_layer = 0, first_vertex = 0;  // CpuOptions::first_layer, and its linear index in the larger grid
};

// place_vertices over vertex rows [b, e): each row's vertex words (edges and first mesh vertices), and
// its mesh vertices in order (x, then axis).
template <class T>
void place_vertices(const RowGrid& g, const Planes& p, const T* data, const VertexPlacement& at, int64_t b, int64_t e, Mesh& mesh) {
    const int d = g.d;
    const int64_t W = g.words, S = d + 1, s0 = g.dstride[0];
    // A row's words are made a few rows ahead, where the values of its vertices along the slower
    // axes (last read long before) are asked for, once per cache line.
    constexpr int64_t kAhead = 16;
    const int line_rest = s0 == 1 ? static_cast<int>(64 / sizeof(T)) - 1 : 0;  // values in a line after an aligned one
    RowCursor ahead(g, g.vertex_extent, b);
    int64_t q = b;
    auto prepare = [&] {
        if (q < e && p.row_first[q] != p.row_first[q + 1]) {
            uint64_t* words = p.vertex_words + p.row_slot[q] * W * S;
            row_edges(g, p, q, ahead.coord, words);
            for (int64_t w = 0; w < W; ++w)
                for (int a = 0; a < d; ++a)
                    for (uint64_t bits = words[w * S + 1 + a]; bits;) {
                        const int x = std::countr_zero(bits);
                        __builtin_prefetch(data + ahead.data + (64 * w + x) * s0 + g.dstride[a]);
                        bits &= ~((uint64_t(2) << (x | line_rest)) - 1);
                    }
        }
        ++q;
        ahead.next();
    };
    for (int64_t i = 0; i < kAhead; ++i) prepare();
    RowCursor row(g, g.vertex_extent, b);
    for (int64_t r = b; r < e; ++r, row.next()) {
        prepare();
        uint64_t id = p.row_first[r];
        if (id == p.row_first[r + 1]) continue;
        const int64_t lin = row.linear, off = row.data;
        Index coord = row.coord;
        float level = at.iso, next_level = at.iso;
        if (!at.levels.empty()) {
            const auto k = static_cast<size_t>(coord[d - 1]);
            level = at.levels[k];
            next_level = at.levels[std::min(k + 1, at.levels.size() - 1)];
        }
        for (int64_t w = 0; w < W; ++w) {
            uint64_t* word = p.vertex_words + (p.row_slot[r] * W + w) * S;
            word[0] = id;
            uint64_t any = 0;
            for (int a = 0; a < d; ++a) any |= word[1 + a];
            while (any) {
                const int bit = std::countr_zero(any);
                any &= any - 1;
                const int64_t x = 64 * w + bit;
                coord[0] = x;
                const int64_t dv = off + x * s0;
                const float a_val = static_cast<float>(data[dv]);
                for (int a = 0; a < d; ++a) {
                    if (!((word[1 + a] >> bit) & 1)) continue;
                    if (!at.positions) {
                        mesh.edge_of_vertex[id++] = static_cast<uint64_t>(lin + x + at.first_vertex) * d + a;
                        continue;
                    }
                    const float b_val = static_cast<float>(data[dv + g.dstride[a]]);
                    const float tt = at.levels.empty() ? (at.iso - a_val) / (b_val - a_val) : layered_edge_t(a_val, b_val, a == d - 1, level, next_level);
                    float* pos = mesh.positions.data() + id * d;
                    for (int k = 0; k < d; ++k)
                        pos[k] = uniform_coordinate(at.origin[k], at.spacing[k], coord[k] + (k == d - 1 ? at.first_layer : 0), k == a ? tt : 0.0f);
                    mesh.edge_of_vertex[id] = static_cast<uint64_t>(lin + x + at.first_vertex) * d + a;
                    ++id;
                }
            }
        }
    }
}

// The cell rows' view: row of cells `cr` has its base vertices in vertex row r, its corners in
// the 2^(D-1) vertex rows r + corner_row[k] (RowGrid::corner_row).
template <int D>
struct CellRows {
    static constexpr uint32_t kRows = 1u << (D - 1);
    const RowGrid& g;
    const Planes& p;
    std::array<int64_t, kRows> corner_row{};

    CellRows(const RowGrid& grid, const Planes& planes) : g(grid), p(planes) {
        for (uint32_t k = 0; k < kRows; ++k) corner_row[k] = g.corner_row(k);
    }

    // Whether the cells based in vertex row r may be active: not when all their corner rows
    // share one sign.
    bool busy(int64_t r) const {
        const uint8_t s = p.row_state[r];
        if (s == kRowMixed) return true;
        for (uint32_t k = 1; k < kRows; ++k)
            if (p.row_state[r + corner_row[k]] != s) return true;
        return false;
    }

    // Calls f(x, code) for each non-uniform cell of the row with no NaN corner, in x order;
    // bit u of code is corner u's sign, corner u lying on the far side along axis j where bit j
    // of u is set.
    template <class F>
    [[gnu::always_inline]] void for_each_cell(int64_t cr, int64_t r, F&& f) const {
        const int64_t W = g.words;
        std::array<const uint64_t*, kRows> row;
        for (uint32_t k = 0; k < kRows; ++k) row[k] = p.positive + (r + corner_row[k]) * W;
        for (int64_t w = 0; w < W; ++w) {
            std::array<uint64_t, kRows> lo, hi;  // corners at x and at x + 1
            uint64_t all = ~uint64_t(0), any = 0;
            for (uint32_t k = 0; k < kRows; ++k) {
                lo[k] = row[k][w];
                hi[k] = next_vertex_bits(row[k], w, W);
                all &= lo[k] & hi[k];
                any |= lo[k] | hi[k];
            }
            uint64_t cells = (any & ~all) & (p.has_missing ? p.complete[cr * W + w] : bits_below(g.n0 - 1, w));
            while (cells) {
                const int x = std::countr_zero(cells);
                cells &= cells - 1;
                uint64_t code = 0;
                if (x < 63)  // corner x + 1 is the next bit of the same word
                    for (uint32_t k = 0; k < kRows; ++k) code |= ((lo[k] >> x) & 3) << (2 * k);
                else
                    for (uint32_t k = 0; k < kRows; ++k) code |= ((lo[k] >> x) & 1) << (2 * k) | ((hi[k] >> x) & 1) << (2 * k + 1);
                f(64 * w + x, code);
            }
        }
    }
};

// count_simplices over cell rows [b, e): each row's count of simplices. Returns the active cells.
template <int D>
int64_t count_simplices(const CellRows<D>& cells, const CellTable& table, int64_t b, int64_t e) {
    int64_t active = 0;
    RowCursor cell(cells.g, cells.g.cell_extent, b);
    for (int64_t cr = b; cr < e; ++cr, cell.next()) {
        uint64_t count = 0;
        const int64_t r = cell.vrow;
        if (cells.busy(r))
            cells.for_each_cell(cr, r, [&](int64_t, uint64_t code) __attribute__((always_inline)) {
                const size_t n = table.count(code);
                count += n;
                active += n != 0;
            });
        cells.p.cell_row_first[cr] = count;
    }
    return active;
}

// write_simplices over cell rows [b, e). A mesh vertex's id is its word's first vertex plus the
// bipolar edges before it (lower x, or the same x and a lower axis), so the edges leaving one
// grid vertex have consecutive ids. Each cell's ids are made once, per lower corner of its
// bipolar edges (D popcounts for up to D edges), before the table's simplices are written as
// lookups: a 4D cell's dozen or so distinct vertices serve its 20 to 30 simplex vertices.
template <int D>
ISOHULL_POPCNT_CLONES void write_simplices(const CellRows<D>& cells, const CellTable& table, int64_t b, int64_t e, uint64_t* simplices) {
    constexpr uint32_t kCorners = 1u << D;
    constexpr uint32_t kEdges = D << (D - 1), kNoEdge = kEdges;  // kNoEdge: a slot nobody reads
    const Planes& p = cells.p;
    const int64_t W = cells.g.words;
    // edge_at[u * D + a]: the cube edge from corner u along axis a, kNoEdge where u is its upper
    // end; lower[a]: the corners with bit a clear, as a mask over the code's corner bits.
    std::array<uint16_t, kCorners * D> edge_at;
    edge_at.fill(static_cast<uint16_t>(kNoEdge));
    const auto& cube = table.cube();
    for (size_t ce = 0; ce < cube.edges.size(); ++ce) {
        const auto [u, w] = cube.edges[ce];
        edge_at[std::min(u, w) * D + static_cast<uint32_t>(std::countr_zero(u ^ w))] = static_cast<uint16_t>(ce);
    }
    std::array<uint64_t, D> lower{};
    for (uint32_t u = 0; u < kCorners; ++u)
        for (int a = 0; a < D; ++a)
            if (!((u >> a) & 1)) lower[a] |= uint64_t(1) << u;
    std::array<uint64_t, kEdges + 1> id;
    RowCursor cell(cells.g, cells.g.cell_extent, b);
    for (int64_t cr = b; cr < e; ++cr, cell.next()) {
        const int64_t r = cell.vrow;
        if (!cells.busy(r)) continue;
        uint64_t* out = simplices + p.cell_row_first[cr] * D;
        std::array<const uint64_t*, CellRows<D>::kRows> words;  // of the corner rows (those with mesh vertices)
        for (uint32_t k = 0; k < words.size(); ++k) words[k] = p.vertex_words + p.row_slot[r + cells.corner_row[k]] * W * (D + 1);
        cells.for_each_cell(cr, r, [&](int64_t x, uint64_t code) __attribute__((always_inline)) {
            uint64_t ends = 0;  // the lower corners of the cell's bipolar edges
            for (int a = 0; a < D; ++a) ends |= (code ^ (code >> (1u << a))) & lower[a];
            while (ends) {
                const auto u = static_cast<uint32_t>(std::countr_zero(ends));
                ends &= ends - 1;
                const int64_t vx = x + (u & 1);
                const uint64_t* word = words[u >> 1] + (vx >> 6) * (D + 1);
                const int bit = static_cast<int>(vx & 63);
                const uint64_t before = (uint64_t(1) << bit) - 1;
                uint64_t next = word[0];
                for (int a = 0; a < D; ++a) next += static_cast<uint64_t>(std::popcount(word[1 + a] & before));
                for (int a = 0; a < D; ++a) {  // a non-bipolar or outward edge's slot is never read
                    id[edge_at[u * D + static_cast<uint32_t>(a)]] = next;
                    next += (word[1 + a] >> bit) & 1;
                }
            }
            table.for_each_edge(code, [&](uint32_t ce) __attribute__((always_inline)) { *out++ = id[ce]; });
        });
    }
}

// count_simplices, scan_simplices, write_simplices. Returns the active cells.
template <int D>
int64_t generate_cells(const RowGrid& g, const Planes& p, PiecePool& pool, const CellTable& table, Mesh& mesh, PassProgress& progress) {
    const CellRows<D> cells(g, p);
    std::atomic<int64_t> active{0};
    pool.run(g.crows, [&](int64_t b, int64_t e, bool calling_thread) {
        active += count_simplices<D>(cells, table, b, e);
        progress.rows_done(e - b, calling_thread);
    });
    const uint64_t simplices = scan_simplices(p.cell_row_first, g.crows);
    check_memory(growth(mesh.simplices, simplices * D), "the isosurface's " + std::to_string(simplices) + " simplices");
    mesh.simplices.resize(simplices * D);
    pool.run(g.crows, [&](int64_t b, int64_t e, bool calling_thread) {
        write_simplices<D>(cells, table, b, e, mesh.simplices.data());
        progress.rows_done(e - b, calling_thread);
    });
    return active;
}

template <class T>
void extract_typed(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu, Mesh& mesh, ExtractWorkspace& ws,
                   ExtractStats* stats) {
    const RowGrid g(field);
    const int d = g.d;
    const size_t row_words = static_cast<size_t>(g.vrows * g.words);
    PiecePool pool(PiecePool::threads_for(cpu.threads, g.vrows));
    const CellTable table(d, options.pure_hull);
    const T* data = static_cast<const T*>(field.data);

    Planes p{};
    p.positive = ensure(ws.positive, row_words);
    if (std::is_floating_point_v<T>) p.missing = ensure(ws.missing, row_words);
    p.row_slot = ensure(ws.row_slot, static_cast<size_t>(g.vrows));
    p.row_state = ensure(ws.row_state, static_cast<size_t>(g.vrows));
    p.row_first = ensure(ws.row_first, static_cast<size_t>(g.vrows) + 1);
    p.cell_row_first = ensure(ws.cell_row_first, static_cast<size_t>(g.crows) + 1);
    PassProgress progress{cpu.progress, 3 * g.vrows + 2 * g.crows};

    std::atomic<bool> has_missing{false};
    const Labels<T> labels(options);
    const auto layers = static_cast<int64_t>(labels.thresholds.size());
    pool.run(g.vrows / layers, [&](int64_t b, int64_t e, bool calling_thread) {
        if (classify_vertices(g, p, data, labels, b, e)) has_missing = true;
        progress.rows_done((e - b) * layers, calling_thread);
    });
    p.has_missing = has_missing;
    if (p.has_missing) {
        p.complete = ensure(ws.complete, static_cast<size_t>(std::max<int64_t>(g.crows, 1) * g.words));
        pool.run(g.crows, [&](int64_t b, int64_t e, bool) { mark_complete_cells(g, p, b, e); });
    }
    pool.run(g.vrows, [&](int64_t b, int64_t e, bool calling_thread) {
        count_edges(g, p, b, e);
        progress.rows_done(e - b, calling_thread);
    });
    const auto [total_vertices, busy_rows] = scan_vertices(g, p);
    p.vertex_words = ensure(ws.vertex_words, static_cast<size_t>(busy_rows * g.words * (d + 1)));

    mesh.dim = d;
    check_memory(growth(mesh.positions, total_vertices * d) + growth(mesh.edge_of_vertex, total_vertices),
                 "the isosurface's " + std::to_string(total_vertices) + " vertices");
    mesh.positions.resize(total_vertices * d);
    mesh.edge_of_vertex.resize(total_vertices);
    VertexPlacement at{.iso = static_cast<float>(options.isovalue), .positions = !labels.layered || places_layered_vertices(field.shape), .first_layer = cpu.first_layer};
    for (double level : options.layer_levels) at.levels.push_back(static_cast<float>(level));
    at.first_vertex = cpu.first_layer;
    for (int a = 0; a + 1 < d; ++a) at.first_vertex *= field.shape.size[a];
    for (int a = 0; a < d; ++a) {
        at.origin[a] = static_cast<float>(field.shape.origin[a]);
        at.spacing[a] = static_cast<float>(field.shape.spacing[a]);
    }
    pool.run(g.vrows, [&](int64_t b, int64_t e, bool calling_thread) {
        place_vertices(g, p, data, at, b, e, mesh);
        progress.rows_done(e - b, calling_thread);
    });

    int64_t active = 0;
    switch (d) {
        case 1: active = generate_cells<1>(g, p, pool, table, mesh, progress); break;
        case 2: active = generate_cells<2>(g, p, pool, table, mesh, progress); break;
        case 3: active = generate_cells<3>(g, p, pool, table, mesh, progress); break;
        case 4: active = generate_cells<4>(g, p, pool, table, mesh, progress); break;
        case 5: active = generate_cells<5>(g, p, pool, table, mesh, progress); break;
        default: active = generate_cells<6>(g, p, pool, table, mesh, progress); break;
    }
    if (progress.report) progress.report(progress.total, progress.total);
    if (stats) {
        stats->cells = field.shape.num_cells();
        stats->active_cells = active;
    }
}

}  // namespace

void extract_cpu(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu, Mesh& out, ExtractWorkspace& ws,
                 ExtractStats* stats) {
    check_grid_shape(field.shape);
    check_layer_levels(field.shape, options);
    if (cpu.direct && !options.layer_levels.empty()) throw std::invalid_argument("the direct construction takes one isovalue, not layer levels");
    if (cpu.first_layer != 0 && (cpu.first_layer < 0 || cpu.direct || needs_world_finish(field.shape, options)))
        throw std::invalid_argument("a slab of a larger grid (first_layer) is extracted by table lookup, with one isovalue, on uniform increasing axes");
    if (field.shape.num_cells() == 0) {
        // No cell holds an edge (an axis of one vertex): no mesh vertex, as for an edge whose
        // cells all touch NaN.
        out.dim = field.shape.dim;
        out.positions.clear();
        out.simplices.clear();
        out.edge_of_vertex.clear();
        if (stats) *stats = {};
        if (cpu.direct && cpu.direct_stats) *cpu.direct_stats = {};
        return;
    }
    visit_scalar_type(field.type, [&]<class T>() { extract_typed<T>(field, options, cpu, out, ws, stats); });
    if (cpu.direct) apply_direct_patches(field, options, cpu, out, cpu.direct_stats);
    // Layered vertices placed by place_vertices leave finish_in_world only the orientation.
    ExtractOptions rest = options;
    if (places_layered_vertices(field.shape)) rest.layer_levels = {};
    finish_in_world(field, rest, out, cpu.threads);
}

Mesh extract_cpu(const ScalarField& field, const ExtractOptions& options, const CpuOptions& cpu, ExtractStats* stats) {
    Mesh mesh;
    ExtractWorkspace ws;
    extract_cpu(field, options, cpu, mesh, ws, stats);
    return mesh;
}

}  // namespace isohull
