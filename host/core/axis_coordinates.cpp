#include <isohull/core/axis_coordinates.hpp>

#include <cstring>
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

}  // namespace

bool mirrors_orientation(const GridShape& shape) {
    int decreasing = 0;
    for (int a = 0; a < shape.dim; ++a) {
        const auto& c = shape.coordinates[a];
        decreasing += c.empty() ? shape.spacing[a] < 0 : c.size() > 1 && c.back() < c.front();
    }
    return decreasing % 2 == 1;
}

void finish_in_world(const ScalarField& field, double isovalue, Mesh& mesh, int threads) {
    if (!needs_world_finish(field.shape)) return;
    PiecePool pool(threads);
    if (field.shape.rectilinear() && mesh.num_vertices() > 0) {
        const AxisFloats axes(field.shape);
        const auto iso = static_cast<float>(isovalue);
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
