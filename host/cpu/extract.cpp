#include "extract.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "isohull/tables/builtin.hpp"
#include "isohull/tables/table.hpp"

namespace isohull {

namespace {

using Index = std::array<int64_t, kMaxGridDim>;

constexpr uint8_t kNegative = 0, kPositive = 1, kMissing = 2;

// The cube table for one dimension, full or lazy, behind one interface.
class CellTable {
public:
    CellTable(int dim, bool pure) : cube_(tables::make_cube(dim)) {
        if (dim <= 4) full_ = &tables::builtin_cube_table(dim, pure);
        else lazy_ = std::make_unique<tables::LazyTable>(tables::PatchGenerator(tables::make_cube(dim), tables::PatchOptions{pure}));
    }
    const tables::Polytope& cube() const { return cube_; }
    // The simplices of `code` as cube edge indices, dim per simplex, into out.
    void simplices(uint64_t code, std::vector<uint32_t>& out) const {
        out.clear();
        if (full_) {
            const int d = full_->dim();
            for (uint32_t s = full_->offsets()[code]; s < full_->offsets()[code + 1]; ++s)
                for (int j = 0; j < d; ++j) out.push_back(full_->edge(s, j));
        } else {
            const auto& p = lazy_->entry(code);
            out.assign(p.edges.begin(), p.edges.end());
        }
    }
    size_t count(uint64_t code) const {
        if (full_) return full_->simplex_count(code);
        return lazy_->entry(code).size();
    }

private:
    tables::Polytope cube_;
    const tables::Table* full_ = nullptr;
    std::unique_ptr<tables::LazyTable> lazy_;
};

// Runs body(begin, end) over [0, n) split into `threads` contiguous parts, in parallel.
template <class Body>
void parallel_ranges(int64_t n, int threads, const Body& body) {
    threads = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads, n)));
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex m;
    for (int t = 0; t < threads; ++t) {
        const int64_t begin = n * t / threads, end = n * (t + 1) / threads;
        auto run = [&, begin, end, t] {
            try {
                body(begin, end, t);
            } catch (...) {
                std::lock_guard lock(m);
                if (!failure) failure = std::current_exception();
            }
        };
        if (t + 1 == threads) run();
        else pool.emplace_back(run);
    }
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
}

struct Grid {
    int d;
    Index size{}, vstride{};  // vertices per axis; linear-index stride per axis
    Index cell_size{};

    explicit Grid(const GridShape& s) : d(s.dim) {
        int64_t st = 1;
        for (int a = 0; a < d; ++a) {
            size[a] = s.size[a];
            vstride[a] = st;
            st *= s.size[a];
            cell_size[a] = s.size[a] - 1;
        }
    }
    Index unravel(int64_t linear, const Index& extent) const {
        Index i{};
        for (int a = 0; a < d; ++a) {
            i[a] = linear % extent[a];
            linear /= extent[a];
        }
        return i;
    }
    int64_t vertex(const Index& i) const {
        int64_t v = 0;
        for (int a = 0; a < d; ++a) v += i[a] * vstride[a];
        return v;
    }
};

}  // namespace

Mesh extract_cpu(const ScalarField& field, const ExtractOptions& options, ExtractStats* stats) {
    const GridShape& shape = field.shape;
    const int d = shape.dim;
    if (d < 1 || d > kMaxGridDim) throw std::invalid_argument("grid dimension " + std::to_string(d) + " out of range (1 to 6)");
    for (int a = 0; a < d; ++a)
        if (shape.size[a] < 1) throw std::invalid_argument("grid axis " + std::to_string(a) + " has no vertices");
    const Grid g(shape);
    const int64_t nv = shape.num_vertices(), nc = shape.num_cells();
    const double iso = options.isovalue;
    const int threads = std::max(1, options.threads);
    const CellTable table(d, options.pure_hull);
    const auto& cube = table.cube();

    // Classify vertices.
    std::vector<uint8_t> sign(static_cast<size_t>(nv));
    std::vector<int> missing_in(threads, 0);
    parallel_ranges(nv, threads, [&](int64_t b, int64_t e, int t) {
        for (int64_t v = b; v < e; ++v) {
            const double x = field.value(g.unravel(v, g.size));
            sign[v] = std::isnan(x) ? kMissing : x >= iso ? kPositive : kNegative;
            missing_in[t] |= std::isnan(x);
        }
    });
    const bool has_missing = std::find(missing_in.begin(), missing_in.end(), 1) != missing_in.end();

    auto cell_is_complete = [&](const Index& c) {
        for (uint32_t u = 0; u < (1u << d); ++u) {
            int64_t v = 0;
            for (int a = 0; a < d; ++a) {
                if (c[a] < 0 || c[a] >= g.cell_size[a]) return false;
                v += (c[a] + ((u >> a) & 1)) * g.vstride[a];
            }
            if (sign[v] == kMissing) return false;
        }
        return true;
    };

    // Mesh vertices: per grid vertex, the mask of its bipolar +axis edges that some NaN-free
    // cell contains, then an exclusive scan of the counts.
    std::vector<uint8_t> edge_mask(static_cast<size_t>(nv), 0);
    std::vector<uint64_t> vertex_base(static_cast<size_t>(nv) + 1, 0);
    std::vector<uint64_t> part_vertices(threads + 1, 0);
    parallel_ranges(nv, threads, [&](int64_t b, int64_t e, int t) {
        uint64_t count = 0;
        for (int64_t v = b; v < e; ++v) {
            if (sign[v] == kMissing) continue;
            const Index i = g.unravel(v, g.size);
            uint8_t mask = 0;
            for (int a = 0; a < d; ++a) {
                if (i[a] + 1 >= g.size[a]) continue;
                const uint8_t other = sign[v + g.vstride[a]];
                if (other == kMissing || other == sign[v]) continue;
                bool used = !has_missing;
                // The cells containing the edge have lower corners i - s for s over the other axes.
                for (uint32_t s = 0; !used && s < (1u << d); ++s) {
                    if ((s >> a) & 1) continue;
                    Index c = i;
                    for (int x = 0; x < d; ++x) c[x] -= (s >> x) & 1;
                    used = cell_is_complete(c);
                }
                if (used) mask |= static_cast<uint8_t>(1u << a);
            }
            edge_mask[v] = mask;
            count += std::popcount(mask);
        }
        part_vertices[t + 1] = count;
    });
    for (int t = 0; t < threads; ++t) part_vertices[t + 1] += part_vertices[t];

    Mesh mesh;
    mesh.dim = d;
    const uint64_t total_vertices = part_vertices[threads];
    mesh.positions.resize(total_vertices * d);
    mesh.edge_of_vertex.resize(total_vertices);
    const float iso_f = static_cast<float>(iso);
    parallel_ranges(nv, threads, [&](int64_t b, int64_t e, int t) {
        uint64_t id = part_vertices[t];
        for (int64_t v = b; v < e; ++v) {
            vertex_base[v] = id;
            if (!edge_mask[v]) continue;
            const Index i = g.unravel(v, g.size);
            const float a_val = static_cast<float>(field.value(i));
            for (int a = 0; a < d; ++a) {
                if (!((edge_mask[v] >> a) & 1)) continue;
                Index j = i;
                ++j[a];
                const float b_val = static_cast<float>(field.value(j));
                const float tt = (iso_f - a_val) / (b_val - a_val);
                float* p = mesh.positions.data() + id * d;
                for (int x = 0; x < d; ++x) {
                    const float index = static_cast<float>(i[x]) + (x == a ? tt : 0.0f);
                    p[x] = static_cast<float>(shape.origin[x]) + static_cast<float>(shape.spacing[x]) * index;
                }
                mesh.edge_of_vertex[id] = static_cast<uint64_t>(v) * d + a;
                ++id;
            }
        }
    });

    // Cells: count simplices per part, scan, then generate in cell order.
    // The cell's labeling (bit u: corner u positive); false for a cell with a NaN corner.
    auto case_code = [&](int64_t cell, int64_t& base, uint64_t& code) {
        base = g.vertex(g.unravel(cell, g.cell_size));
        code = 0;
        for (uint32_t u = 0; u < (1u << d); ++u) {
            int64_t v = base;
            for (int a = 0; a < d; ++a) v += ((u >> a) & 1) * g.vstride[a];
            if (sign[v] == kMissing) return false;
            code |= static_cast<uint64_t>(sign[v]) << u;
        }
        return true;
    };
    std::vector<uint64_t> part_simplices(threads + 1, 0), part_active(threads, 0);
    parallel_ranges(nc, threads, [&](int64_t b, int64_t e, int t) {
        uint64_t count = 0, active = 0, code = 0;
        int64_t base;
        for (int64_t cell = b; cell < e; ++cell) {
            if (!case_code(cell, base, code)) continue;
            const size_t n = table.count(code);
            count += n;
            active += n > 0;
        }
        part_simplices[t + 1] = count;
        part_active[t] = active;
    });
    for (int t = 0; t < threads; ++t) part_simplices[t + 1] += part_simplices[t];
    mesh.simplices.resize(part_simplices[threads] * d);
    // Per cube edge: offset of its lower vertex from the cell's base vertex, and its axis.
    std::vector<int64_t> edge_offset(cube.edges.size());
    std::vector<int> edge_axis(cube.edges.size());
    for (size_t e = 0; e < cube.edges.size(); ++e) {
        auto [u, w] = cube.edges[e];
        edge_axis[e] = std::countr_zero(u ^ w);
        int64_t off = 0;
        for (int a = 0; a < d; ++a) off += ((u >> a) & 1) * g.vstride[a];
        edge_offset[e] = off;
    }
    parallel_ranges(nc, threads, [&](int64_t b, int64_t e, int t) {
        uint64_t* out = mesh.simplices.data() + part_simplices[t] * d;
        std::vector<uint32_t> entry;
        uint64_t code = 0;
        int64_t base;
        for (int64_t cell = b; cell < e; ++cell) {
            if (!case_code(cell, base, code)) continue;
            table.simplices(code, entry);
            for (uint32_t ce : entry) {
                const int64_t v = base + edge_offset[ce];
                const int axis = edge_axis[ce];
                *out++ = vertex_base[v] + std::popcount(static_cast<unsigned>(edge_mask[v] & ((1u << axis) - 1)));
            }
        }
    });
    if (stats) {
        stats->cells = nc;
        stats->active_cells = 0;
        for (uint64_t a : part_active) stats->active_cells += static_cast<int64_t>(a);
    }
    return mesh;
}

}  // namespace isohull
