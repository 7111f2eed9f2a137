#include "extract.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <vector>

#include "../core/large_buffer.hpp"
#include "isohull/tables/builtin.hpp"
#include "isohull/tables/table.hpp"

namespace isohull {

namespace {

using Index = std::array<int64_t, kMaxGridDim>;

constexpr uint8_t kNegative = 0, kPositive = 1, kMissing = 2;

// The cube table for one dimension, full or lazy, behind one interface.
class CellTable {
public:
    CellTable(int dim, bool pure) : cube_(tables::make_cube(dim)), dim_(dim) {
        if (dim <= 4) full_ = &tables::builtin_cube_table(dim, pure);
        else lazy_ = std::make_unique<tables::LazyTable>(tables::PatchGenerator(tables::make_cube(dim), tables::PatchOptions{pure}));
    }
    const tables::Polytope& cube() const { return cube_; }
    size_t count(uint64_t code) const { return full_ ? full_->simplex_count(code) : lazy_->entry(code).size(); }
    // Calls f(cube_edge) for each vertex of each simplex of `code`, in table order.
    template <class F>
    void for_each_edge(uint64_t code, F&& f) const {
        if (full_) {
            const uint64_t begin = full_->offsets()[code] * static_cast<uint64_t>(dim_), end = full_->offsets()[code + 1] * static_cast<uint64_t>(dim_);
            if (full_->header().index_bytes == 1) {  // the cube tables up to 4D: edge indices are bytes
                const uint8_t* idx = full_->index_data();
                for (uint64_t i = begin; i < end; ++i) f(idx[i]);
            } else {
                for (uint64_t i = begin; i < end; ++i) f(full_->edge(i / dim_, static_cast<int>(i % dim_)));
            }
        } else {
            for (uint32_t e : lazy_->entry(code).edges) f(e);
        }
    }

private:
    tables::Polytope cube_;
    int dim_;
    const tables::Table* full_ = nullptr;
    std::unique_ptr<tables::LazyTable> lazy_;
};

// Runs body(begin, end, part) over [0, n) split into `parts` contiguous ranges, in parallel.
template <class Body>
void parallel_ranges(int64_t n, int parts, const Body& body) {
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex m;
    for (int t = 0; t < parts; ++t) {
        const int64_t begin = n * t / parts, end = n * (t + 1) / parts;
        auto run = [&, begin, end, t] {
            try {
                body(begin, end, t);
            } catch (...) {
                std::lock_guard lock(m);
                if (!failure) failure = std::current_exception();
            }
        };
        if (t + 1 == parts) run();
        else pool.emplace_back(run);
    }
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
}

// The grid walked row by row along axis 0: a row is a line of vertices (or cells) with the
// other coordinates fixed; rows come in linear order.
struct Rows {
    int d = 0;
    int64_t n0 = 0;                  // vertices per row
    Index size{}, vstride{}, dstride{};  // vertices per axis, linear strides, data strides (elements)

    // Linear index and data offset of the first vertex of row r (rows of vertices or cells, as
    // `extent` says), and optionally the row's coordinates on axes 1..d-1.
    void row_start(int64_t r, const Index& extent, int64_t& linear, int64_t& data, Index* coord = nullptr) const {
        linear = 0;
        data = 0;
        for (int a = 1; a < d; ++a) {
            const int64_t c = r % extent[a];
            r /= extent[a];
            linear += c * vstride[a];
            data += c * dstride[a];
            if (coord) (*coord)[a] = c;
        }
    }
};

// The sign of a value, exactly as `double(value) >= iso` (and kMissing for NaN), with the
// isovalue turned into a threshold of the value's own type so that the test is one compare:
// for floats the smallest float >= iso, for integers ceil(iso) clamped to the type's range.
template <class T>
struct Threshold {
    T value{};
    bool none = false, all = false;  // integers: the threshold lies past the type's range
    explicit Threshold(double iso) {
        if constexpr (std::is_same_v<T, double>) {
            value = iso;
        } else if constexpr (std::is_same_v<T, float>) {
            float f = static_cast<float>(iso);
            if (static_cast<double>(f) < iso) f = std::nextafter(f, std::numeric_limits<float>::infinity());
            value = f;
            none = std::isnan(iso);
        } else {
            const double c = std::ceil(iso);
            none = std::isnan(iso) || c > static_cast<double>(std::numeric_limits<T>::max());
            all = !none && c <= static_cast<double>(std::numeric_limits<T>::min());
            if (!none && !all) value = static_cast<T>(c);
        }
    }
    uint8_t sign(T v) const {
        if constexpr (std::is_floating_point_v<T>) {
            // NaN: not >= anything, and v != v: kMissing (2). A NaN isovalue: nothing positive.
            return static_cast<uint8_t>((!none && v >= value ? kPositive : kNegative) | (v != v ? kMissing : 0));
        } else {
            return static_cast<uint8_t>(all || (!none && v >= value) ? kPositive : kNegative);
        }
    }
};

template <class T>
double as_double(const void* base, int64_t offset) {
    return static_cast<double>(static_cast<const T*>(base)[offset]);
}

// Grows a scratch buffer to hold n elements (contents unspecified).
template <class T>
T* ensure(LargeBuffer<T>& b, size_t n) {
    if (b.size() < n) b = LargeBuffer<T>(n);
    return b.data();
}

// Popcount of a byte, by table (no library call on baseline x86-64).
constexpr std::array<uint8_t, 256> kPopcount8 = [] {
    std::array<uint8_t, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = static_cast<uint8_t>(std::popcount(static_cast<unsigned>(i)));
    return t;
}();

// Rows done over all passes, reported by the calling thread (the last part of each pass runs
// there, see parallel_ranges).
struct PassProgress {
    const std::function<void(int64_t, int64_t)>& report;
    int64_t total = 0;
    std::atomic<int64_t> done{0};
    void row_done(bool calling_thread) {
        const int64_t now = done.fetch_add(1, std::memory_order_relaxed) + 1;
        if (calling_thread && report) report(now, total);
    }
};

// Spreads the bits of v to the even positions (bit k to bit 2k).
inline uint64_t interleave(uint64_t v) {
    static constexpr auto kSpread = [] {
        std::array<uint16_t, 256> t{};
        for (uint32_t b = 0; b < 256; ++b)
            for (int k = 0; k < 8; ++k) t[b] |= static_cast<uint16_t>(((b >> k) & 1u) << (2 * k));
        return t;
    }();
    uint64_t out = 0;
    for (int i = 0; v; ++i, v >>= 8) out |= static_cast<uint64_t>(kSpread[v & 255]) << (16 * i);
    return out;
}

// The cell passes, with the dimension fixed at compile time: per part, count the simplices
// of the cells' cases; scan; generate them in cell order, each table edge mapped to its mesh
// vertex (the lower grid vertex's first id plus its lower-axis edges).
template <int D>
void generate_cells(const uint8_t* sign, const uint8_t* row_state, const uint8_t* edge_mask, const uint64_t* row_first, const uint32_t* local_id, const Rows& g,
                    const Index& cell_extent,
                    int64_t crows, int parts, const CellTable& table, Mesh& mesh, std::vector<uint64_t>& part_active,
                    PassProgress& progress) {
    constexpr uint32_t kCorners = 1u << D;
    std::array<int64_t, kCorners> corner{};
    for (uint32_t u = 0; u < kCorners; ++u)
        for (int a = 0; a < D; ++a) corner[u] += ((u >> a) & 1) * g.vstride[a];
    // Corners with bit 0 clear lie in the cell's x column, the others in column x + 1, which is
    // the next cell's x column: along a row each column's signs are gathered once.
    constexpr uint32_t kHalf = kCorners / 2;
    auto column = [&](int64_t v, uint64_t& bits, uint8_t& flags) {
        bits = 0;
        flags = 0;
        for (uint32_t k = 0; k < kHalf; ++k) {
            const uint8_t s = sign[v + corner[2 * k]];
            flags |= s;
            bits |= static_cast<uint64_t>(s & 1) << k;
        }
    };
    const int64_t cells_per_row = g.n0 - 1;
    // The active cells (base vertex and case) of each part, compacted in cell order, so that
    // generation visits only them.
    struct Active {
        int64_t base;  // the cell's lowest vertex
        int64_t row;   // that vertex's row
        uint64_t code;
    };
    // Pieces of rows taken in turn by the threads: after trimming the work sits in few rows,
    // which fixed ranges per thread would leave to one of them. Cells come out in piece order,
    // the same for any thread count.
    const int64_t pieces = parts == 1 ? 1 : std::min<int64_t>(crows, int64_t(parts) * 32);
    std::vector<uint64_t> piece_simplices(static_cast<size_t>(pieces) + 1, 0);
    std::vector<std::vector<Active>> active_cells(static_cast<size_t>(pieces));
    std::atomic<int64_t> next_piece{0};
    parallel_ranges(parts, parts, [&](int64_t, int64_t, int t) {
      for (int64_t piece; (piece = next_piece.fetch_add(1)) < pieces;) {
        const int64_t b = crows * piece / pieces, e = crows * (piece + 1) / pieces;
        uint64_t count = 0, code = 0;
        auto& active = active_cells[piece];
        for (int64_t r = b; r < e; ++r) {
            int64_t lin, off;
            g.row_start(r, cell_extent, lin, off);
            const int64_t vrow = lin / g.n0;
            // The cells of this row touch 2^(D-1) vertex rows: when those are uniform with one
            // sign, none is active.
            bool uniform = row_state[vrow] != kMissing;
            for (uint32_t k = 1; uniform && k < kHalf; ++k) uniform = row_state[vrow + corner[2 * k] / g.n0] == row_state[vrow];
            if (uniform) {
                progress.row_done(t + 1 == parts);
                continue;
            }
            uint64_t lo, hi;
            uint8_t lo_flags, hi_flags;
            column(lin, lo, lo_flags);
            for (int64_t x = 0; x < cells_per_row; ++x) {
                column(lin + x + 1, hi, hi_flags);
                const bool complete = ((lo_flags | hi_flags) & kMissing) == 0;
                code = interleave(lo) | interleave(hi) << 1;
                lo = hi;
                lo_flags = hi_flags;
                if (!complete || code == 0) continue;
                const size_t n = table.count(code);
                if (n == 0) continue;
                count += n;
                active.push_back({lin + x, vrow, code});
            }
            progress.row_done(t + 1 == parts);
        }
        piece_simplices[piece + 1] = count;
      }
    });
    for (int64_t p = 0; p < pieces; ++p) piece_simplices[p + 1] += piece_simplices[p];
    std::fill(part_active.begin(), part_active.end(), 0);
    for (const auto& a : active_cells) part_active[0] += a.size();
    mesh.simplices.resize(piece_simplices[pieces] * D);
    const auto& cube = table.cube();
    std::vector<int64_t> edge_offset(cube.edges.size()), edge_row(cube.edges.size());
    std::vector<uint8_t> below_axis(cube.edges.size());  // mask of the axes below the edge's
    for (size_t ce = 0; ce < cube.edges.size(); ++ce) {
        auto [u, w] = cube.edges[ce];
        edge_offset[ce] = corner[u];
        edge_row[ce] = corner[u] / g.n0;  // rows between the cell's base vertex and the edge's
        below_axis[ce] = static_cast<uint8_t>((1u << std::countr_zero(u ^ w)) - 1);
    }
    next_piece = 0;
    parallel_ranges(parts, parts, [&](int64_t, int64_t, int) {
        for (int64_t piece; (piece = next_piece.fetch_add(1)) < pieces;) {
            uint64_t* out = mesh.simplices.data() + piece_simplices[piece] * D;
            for (const Active& c : active_cells[piece])
                table.for_each_edge(c.code, [&](uint32_t ce) {
                    const int64_t v = c.base + edge_offset[ce];
                    *out++ = row_first[c.row + edge_row[ce]] + local_id[v] + kPopcount8[edge_mask[v] & below_axis[ce]];
                });
        }
    });
    if (progress.report) progress.report(progress.total, progress.total);
}

template <class T>
void extract_typed(const ScalarField& field, const ExtractOptions& options, Mesh& mesh, ExtractWorkspace& ws, ExtractStats* stats) {
    const GridShape& shape = field.shape;
    const int d = shape.dim;
    const T* data = static_cast<const T*>(field.data);
    Rows g;
    g.d = d;
    g.n0 = shape.size[0];
    int64_t st = 1;
    Index cell_extent{}, vertex_extent{};
    for (int a = 0; a < d; ++a) {
        g.size[a] = shape.size[a];
        g.vstride[a] = st;
        g.dstride[a] = field.stride[a];
        st *= shape.size[a];
        vertex_extent[a] = shape.size[a];
        cell_extent[a] = shape.size[a] - 1;
    }
    const int64_t nv = shape.num_vertices(), nc = shape.num_cells();
    const int64_t vrows = nv / g.n0, crows = g.n0 > 1 ? nc / (g.n0 - 1) : 0;
    const double iso = options.isovalue;
    const int threads = static_cast<int>(std::clamp<int64_t>(options.threads, 1, std::max<int64_t>(1, vrows)));
    const CellTable table(d, options.pure_hull);
    const int64_t s0 = g.dstride[0];

    PassProgress progress{options.progress, 3 * vrows + crows};

    // Classify vertices, and sum each row up: rows whose vertices and neighbours along the
    // other axes share one sign carry no mesh vertex and no active cell, and are skipped
    // below (most rows, for a compact surface in a large grid).
    uint8_t* const sign = ensure(ws.sign, static_cast<size_t>(nv));
    uint8_t* const row_state = ensure(ws.row_state, static_cast<size_t>(vrows));
    uint8_t* const row_quiet = ensure(ws.row_quiet, static_cast<size_t>(vrows));
    std::vector<uint8_t> missing_in(threads, 0);
    const Threshold<T> threshold(iso);
    parallel_ranges(vrows, threads, [&](int64_t b, int64_t e, int t) {
        uint8_t missing = 0;
        for (int64_t r = b; r < e; ++r) {
            int64_t lin, off;
            g.row_start(r, vertex_extent, lin, off);
            const T* p = data + off;
            uint8_t* out = sign + lin;
            uint8_t all = 0xff, any = 0;
            // Branch-free, and for the usual unit stride a loop the compiler vectorizes.
            auto classify = [&](int64_t stride) {
                for (int64_t x = 0; x < g.n0; ++x) {
                    const uint8_t o = threshold.sign(p[x * stride]);
                    out[x] = o;
                    all &= o;
                    any |= o;
                }
            };
            if (s0 == 1) classify(1);
            else classify(s0);
            missing |= any >> 1;  // kMissing is bit 1
            row_state[r] = all == any && any != kMissing ? any : kMissing;
            progress.row_done(t + 1 == threads);
        }
        missing_in[t] = missing;
    });
    const bool has_missing = std::find(missing_in.begin(), missing_in.end(), 1) != missing_in.end();

    // Row r (of vertices, coordinates `coord` on axes 1..) is quiet when it and its next rows
    // along each other axis are uniform with one sign: no edge from it is bipolar.
    Index rstride{};  // row-index strides
    for (int a = 1; a < d; ++a) rstride[a] = g.vstride[a] / g.n0;
    auto quiet_row = [&](int64_t r, const Index& coord) {
        const uint8_t s = row_state[r];
        if (s == kMissing) return false;
        for (int a = 1; a < d; ++a)
            if (coord[a] + 1 < g.size[a] && row_state[r + rstride[a]] != s) return false;
        return true;
    };

    auto cell_is_complete = [&](const Index& c) {
        for (int a = 0; a < d; ++a)
            if (c[a] < 0 || c[a] >= cell_extent[a]) return false;
        int64_t base = 0;
        for (int a = 0; a < d; ++a) base += c[a] * g.vstride[a];
        for (uint32_t u = 0; u < (1u << d); ++u) {
            int64_t v = base;
            for (int a = 0; a < d; ++a) v += ((u >> a) & 1) * g.vstride[a];
            if (sign[v] == kMissing) return false;
        }
        return true;
    };

    // Mesh vertices: per grid vertex the mask of its bipolar +axis edges that some NaN-free
    // cell contains; an exclusive scan of the counts numbers them.
    uint8_t* const edge_mask = ensure(ws.edge_mask, static_cast<size_t>(nv));
    std::vector<uint64_t> part_vertices(threads + 1, 0);
    parallel_ranges(vrows, threads, [&](int64_t b, int64_t e, int t) {
        uint64_t count = 0;
        for (int64_t r = b; r < e; ++r) {
            int64_t lin, off;
            Index coord{};
            g.row_start(r, vertex_extent, lin, off, &coord);
            row_quiet[r] = quiet_row(r, coord);
            if (row_quiet[r]) {  // no mesh vertex: the next pass skips the row too
                std::fill(edge_mask + lin, edge_mask + lin + g.n0, uint8_t(0));
                progress.row_done(t + 1 == threads);
                continue;
            }
            for (int64_t x = 0; x < g.n0; ++x) {
                const int64_t v = lin + x;
                const uint8_t sv = sign[v];
                edge_mask[v] = 0;
                if (sv == kMissing) continue;
                uint8_t mask = 0;
                for (int a = 0; a < d; ++a) {
                    if ((a == 0 ? x : coord[a]) + 1 >= g.size[a]) continue;
                    const uint8_t other = sign[v + g.vstride[a]];
                    if (other == kMissing || other == sv) continue;
                    bool used = !has_missing;
                    for (uint32_t s = 0; !used && s < (1u << d); ++s) {
                        if ((s >> a) & 1) continue;
                        Index c = coord;
                        c[0] = x;
                        for (int k = 0; k < d; ++k) c[k] -= (s >> k) & 1;
                        used = cell_is_complete(c);
                    }
                    mask |= static_cast<uint8_t>(used) << a;
                }
                edge_mask[v] = mask;
                count += kPopcount8[mask];
            }
            progress.row_done(t + 1 == threads);
        }
        part_vertices[t + 1] = count;
    });
    for (int t = 0; t < threads; ++t) part_vertices[t + 1] += part_vertices[t];

    // Vertex ids and positions: the id of v's first edge vertex is row_first[row] + local_id[v].
    mesh.dim = d;
    const uint64_t total_vertices = part_vertices[threads];
    mesh.positions.resize(total_vertices * d);
    mesh.edge_of_vertex.resize(total_vertices);
    uint64_t* const row_first = ensure(ws.row_first, static_cast<size_t>(vrows));
    uint32_t* const local_id = ensure(ws.local_id, static_cast<size_t>(nv));
    const float iso_f = static_cast<float>(iso);
    std::array<float, kMaxGridDim> origin{}, spacing{};
    for (int a = 0; a < d; ++a) {
        origin[a] = static_cast<float>(shape.origin[a]);
        spacing[a] = static_cast<float>(shape.spacing[a]);
    }
    parallel_ranges(vrows, threads, [&](int64_t b, int64_t e, int t) {
        uint64_t id = part_vertices[t];
        for (int64_t r = b; r < e; ++r) {
            int64_t lin, off;
            Index coord{};
            g.row_start(r, vertex_extent, lin, off, &coord);
            row_first[r] = id;
            if (row_quiet[r]) {  // no mesh vertex (local ids are read only for vertices with edges)
                progress.row_done(t + 1 == threads);
                continue;
            }
            for (int64_t x = 0; x < g.n0; ++x) {
                const int64_t v = lin + x;
                local_id[v] = static_cast<uint32_t>(id - row_first[r]);
                const uint8_t mask = edge_mask[v];
                if (!mask) continue;
                coord[0] = x;
                const int64_t dv = off + x * s0;
                const float a_val = static_cast<float>(data[dv]);
                for (int a = 0; a < d; ++a) {
                    if (!((mask >> a) & 1)) continue;
                    const float b_val = static_cast<float>(data[dv + g.dstride[a]]);
                    const float tt = (iso_f - a_val) / (b_val - a_val);
                    float* p = mesh.positions.data() + id * d;
                    for (int k = 0; k < d; ++k) {
                        const float index = static_cast<float>(coord[k]) + (k == a ? tt : 0.0f);
                        p[k] = origin[k] + spacing[k] * index;
                    }
                    mesh.edge_of_vertex[id] = static_cast<uint64_t>(v) * d + a;
                    ++id;
                }
            }
            progress.row_done(t + 1 == threads);
        }
    });

    const int cell_parts = static_cast<int>(std::clamp<int64_t>(threads, 1, std::max<int64_t>(1, crows)));
    std::vector<uint64_t> part_active(cell_parts, 0);
    switch (d) {
        case 1: generate_cells<1>(sign, row_state, edge_mask, row_first, local_id, g, cell_extent, crows, cell_parts, table, mesh, part_active, progress); break;
        case 2: generate_cells<2>(sign, row_state, edge_mask, row_first, local_id, g, cell_extent, crows, cell_parts, table, mesh, part_active, progress); break;
        case 3: generate_cells<3>(sign, row_state, edge_mask, row_first, local_id, g, cell_extent, crows, cell_parts, table, mesh, part_active, progress); break;
        case 4: generate_cells<4>(sign, row_state, edge_mask, row_first, local_id, g, cell_extent, crows, cell_parts, table, mesh, part_active, progress); break;
        case 5: generate_cells<5>(sign, row_state, edge_mask, row_first, local_id, g, cell_extent, crows, cell_parts, table, mesh, part_active, progress); break;
        default: generate_cells<6>(sign, row_state, edge_mask, row_first, local_id, g, cell_extent, crows, cell_parts, table, mesh, part_active, progress); break;
    }
    if (stats) {
        stats->cells = nc;
        stats->active_cells = 0;
        for (uint64_t a : part_active) stats->active_cells += static_cast<int64_t>(a);
    }
}

}  // namespace

void extract_cpu(const ScalarField& field, const ExtractOptions& options, Mesh& out, ExtractWorkspace& ws, ExtractStats* stats) {
    const GridShape& shape = field.shape;
    const int d = shape.dim;
    if (d < 1 || d > kMaxGridDim) throw std::invalid_argument("grid dimension " + std::to_string(d) + " out of range (1 to 6)");
    for (int a = 0; a < d; ++a)
        if (shape.size[a] < 1) throw std::invalid_argument("grid axis " + std::to_string(a) + " has no vertices");
    switch (field.type) {
        case ScalarType::u8: return extract_typed<uint8_t>(field, options, out, ws, stats);
        case ScalarType::i8: return extract_typed<int8_t>(field, options, out, ws, stats);
        case ScalarType::u16: return extract_typed<uint16_t>(field, options, out, ws, stats);
        case ScalarType::i16: return extract_typed<int16_t>(field, options, out, ws, stats);
        case ScalarType::u32: return extract_typed<uint32_t>(field, options, out, ws, stats);
        case ScalarType::i32: return extract_typed<int32_t>(field, options, out, ws, stats);
        case ScalarType::f32: return extract_typed<float>(field, options, out, ws, stats);
        case ScalarType::f64: return extract_typed<double>(field, options, out, ws, stats);
    }
    throw std::invalid_argument("unknown scalar type");
}

Mesh extract_cpu(const ScalarField& field, const ExtractOptions& options, ExtractStats* stats) {
    Mesh mesh;
    ExtractWorkspace ws;
    extract_cpu(field, options, mesh, ws, stats);
    return mesh;
}

}  // namespace isohull
