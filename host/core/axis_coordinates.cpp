#include <isohull/core/axis_coordinates.hpp>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include <isohull/support/piece_pool.hpp>

namespace isohull {

namespace {

template <class T>
float value_at(const ScalarField& f, const std::array<int64_t, kMaxGridDim>& index) {
    int64_t offset = 0;
    for (int a = 0; a < f.shape.dim; ++a) offset += index[a] * f.stride[a];
    T v;
    std::memcpy(&v, static_cast<const unsigned char*>(f.data) + offset * static_cast<int64_t>(sizeof(T)), sizeof v);
    return static_cast<float>(v);
}

// The axes with coordinates, as floats: what the positions are made of.
struct AxisFloats {
    int count = 0;
    std::array<int, kMaxGridDim> axis{};
    std::array<std::vector<float>, kMaxGridDim> c;

    explicit AxisFloats(const GridShape& s) {
        for (int a = 0; a < s.dim; ++a) {
            if (s.coordinates[a].empty()) continue;
            axis[count] = a;
            c[count].assign(s.coordinates[a].begin(), s.coordinates[a].end());
            ++count;
        }
    }
};

template <class T>
void place(const ScalarField& f, const AxisFloats& axes, float iso, Mesh& mesh, int64_t begin, int64_t end) {
    const int d = f.shape.dim;
    for (int64_t v = begin; v < end; ++v) {
        const uint64_t edge = mesh.edge_of_vertex[v];
        const int edge_axis = static_cast<int>(edge % static_cast<uint64_t>(d));
        std::array<int64_t, kMaxGridDim> index{};
        uint64_t rest = edge / static_cast<uint64_t>(d);
        for (int a = 0; a < d; ++a) {
            index[a] = static_cast<int64_t>(rest % static_cast<uint64_t>(f.shape.size[a]));
            rest /= static_cast<uint64_t>(f.shape.size[a]);
        }
        float* pos = mesh.positions.data() + v * d;
        for (int k = 0; k < axes.count; ++k) {
            const int a = axes.axis[k];
            const float lo = axes.c[k][static_cast<size_t>(index[a])];
            if (a != edge_axis) {
                pos[a] = lo;
                continue;
            }
            const float a_val = value_at<T>(f, index);
            auto upper = index;
            ++upper[a];
            const float b_val = value_at<T>(f, upper);
            const float t = (iso - a_val) / (b_val - a_val);
            const float hi = axes.c[k][static_cast<size_t>(index[a] + 1)];
            pos[a] = lo + (hi - lo) * t;
        }
    }
}

// Every vertex of a layered extraction (ExtractOptions::layer_levels), vertices [begin, end):
// the crossing of its layer's level on a spatial edge, where value - level is 0 on a last-axis
// edge (ExtractOptions::layer_levels). The row along axis 0 is decoded once for its run of vertices
// (they come in edge order), so that a vertex costs one division.
template <class T>
void place_on_layers(const ScalarField& f, const AxisFloats& axes, std::span<const double> levels, const std::array<int64_t, kMaxGridDim>& offset, Mesh& mesh,
                     int64_t begin, int64_t end) {
    const int d = f.shape.dim, last = d - 1;
    const auto D = static_cast<uint64_t>(d), n0 = static_cast<uint64_t>(f.shape.size[0]);
    std::array<const std::vector<float>*, kMaxGridDim> coords{};
    std::array<float, kMaxGridDim> origin{}, spacing{};
    for (int a = 0; a < d; ++a) {
        origin[a] = static_cast<float>(f.shape.origin[a]);
        spacing[a] = static_cast<float>(f.shape.spacing[a]);
    }
    for (int k = 0; k < axes.count; ++k) coords[axes.axis[k]] = &axes.c[k];
    const T* data = static_cast<const T*>(f.data);
    uint64_t row_lo = 1, row_hi = 0;  // vertices [row_lo, row_hi): the current row
    std::array<int64_t, kMaxGridDim> index{};
    int64_t row_data = 0;
    float iso = 0, next_iso = 0;
    for (int64_t v = begin; v < end; ++v) {
        const uint64_t edge = mesh.edge_of_vertex[v], lower = edge / D;
        const int axis = static_cast<int>(edge - lower * D);
        if (lower < row_lo || lower >= row_hi) {
            uint64_t rest = lower;
            for (int a = 0; a < d; ++a) {
                index[a] = static_cast<int64_t>(rest % static_cast<uint64_t>(f.shape.size[a]));
                rest /= static_cast<uint64_t>(f.shape.size[a]);
            }
            row_lo = lower - static_cast<uint64_t>(index[0]);
            row_hi = row_lo + n0;
            row_data = 0;
            for (int a = 1; a < d; ++a) row_data += index[a] * f.stride[a];
            const auto k = static_cast<size_t>(index[last]);
            iso = static_cast<float>(levels[k]);
            next_iso = k + 1 < levels.size() ? static_cast<float>(levels[k + 1]) : iso;
        }
        index[0] = static_cast<int64_t>(lower - row_lo);
        const int64_t at = row_data + index[0] * f.stride[0];
        const auto a_val = static_cast<float>(data[at]);
        const auto b_val = static_cast<float>(data[at + f.stride[axis]]);
        const float t = layered_edge_t(a_val, b_val, axis == last, iso, next_iso);
        float* pos = mesh.positions.data() + v * d;
        for (int a = 0; a < d; ++a) {
            const float on = a == axis ? t : 0.0f;
            if (const std::vector<float>* c = coords[a]) {
                const float lo = (*c)[static_cast<size_t>(index[a])];
                pos[a] = a == axis ? lo + ((*c)[static_cast<size_t>(index[a] + 1)] - lo) * t : lo;
            } else {
                pos[a] = uniform_coordinate(origin[a], spacing[a], index[a] + offset[a], on);
            }
        }
    }
}

void place_layered(const ScalarField& field, std::span<const double> layer_levels, Mesh& mesh, PiecePool& pool,
                   const std::array<int64_t, kMaxGridDim>& offset = {}) {
    const AxisFloats axes(field.shape);
    mesh.positions.resize(mesh.edge_of_vertex.size() * static_cast<size_t>(field.shape.dim));
    visit_scalar_type(field.type, [&]<class T>() {
        pool.run(static_cast<int64_t>(mesh.edge_of_vertex.size()),
                 [&](int64_t begin, int64_t end, bool) { place_on_layers<T>(field, axes, layer_levels, offset, mesh, begin, end); });
    });
}

}  // namespace

void place_layered_vertices(const ScalarField& field, std::span<const double> layer_levels, Mesh& mesh, int threads) {
    PiecePool pool(threads);
    place_layered(field, layer_levels, mesh, pool);
}

void place_layered_vertices(const ScalarField& field, std::span<const double> layer_levels, const std::array<int64_t, kMaxGridDim>& index_offset,
                            Mesh& mesh, int threads) {
    for (int a = 0; a < field.shape.dim; ++a)
        if (index_offset[a] != 0 && !field.shape.coordinates[a].empty())
            throw std::invalid_argument("place_layered_vertices: an index offset on axis " + std::to_string(a) + ", which has coordinates of its own");
    PiecePool pool(threads);
    place_layered(field, layer_levels, mesh, pool, index_offset);
}

void check_layer_levels(const GridShape& shape, const ExtractOptions& options) {
    if (options.layer_levels.empty()) return;
    if (shape.dim < 2) throw std::invalid_argument("layer levels need a grid of two axes or more, not " + std::to_string(shape.dim));
    const int64_t layers = shape.size[shape.dim - 1];
    if (static_cast<int64_t>(options.layer_levels.size()) != layers)
        throw std::invalid_argument(std::to_string(options.layer_levels.size()) + " layer levels for " + std::to_string(layers) + " layers along the last axis");
    for (size_t k = 0; k < options.layer_levels.size(); ++k)
        if (!std::isfinite(options.layer_levels[k])) throw std::invalid_argument("layer level " + std::to_string(k) + " is not finite");
}

bool mirrors_orientation(const GridShape& shape) {
    int decreasing = 0;
    for (int a = 0; a < shape.dim; ++a) {
        const auto& c = shape.coordinates[a];
        decreasing += c.empty() ? shape.spacing[a] < 0 : c.size() > 1 && c.back() < c.front();
    }
    return decreasing % 2 == 1;
}

void finish_in_world(const ScalarField& field, const ExtractOptions& options, Mesh& mesh, int threads) {
    if (!needs_world_finish(field.shape, options)) return;
    PiecePool pool(threads);
    if (!options.layer_levels.empty()) {
        place_layered(field, options.layer_levels, mesh, pool);
    } else if (field.shape.rectilinear() && mesh.num_vertices() > 0) {
        const AxisFloats axes(field.shape);
        const auto iso = static_cast<float>(options.isovalue);
        visit_scalar_type(field.type, [&]<class T>() {
            pool.run(static_cast<int64_t>(mesh.num_vertices()),
                     [&](int64_t begin, int64_t end, bool) { place<T>(field, axes, iso, mesh, begin, end); });
        });
    }
    if (mirrors_orientation(field.shape) && mesh.dim >= 2) {
        const auto d = static_cast<size_t>(mesh.dim);
        pool.run(static_cast<int64_t>(mesh.num_simplices()), [&](int64_t begin, int64_t end, bool) {
            for (auto s = static_cast<size_t>(begin); s < static_cast<size_t>(end); ++s) std::swap(mesh.simplices[s * d], mesh.simplices[s * d + 1]);
        });
    }
}

}  // namespace isohull
