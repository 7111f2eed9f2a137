#include <isohull/core/grid.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace isohull {

std::string_view scalar_type_name(ScalarType t) {
    switch (t) {
        case ScalarType::u8: return "u8";
        case ScalarType::i8: return "i8";
        case ScalarType::u16: return "u16";
        case ScalarType::i16: return "i16";
        case ScalarType::u32: return "u32";
        case ScalarType::i32: return "i32";
        case ScalarType::f32: return "f32";
        case ScalarType::f64: return "f64";
    }
    return "?";
}

size_t scalar_type_size(ScalarType t) {
    return visit_scalar_type(t, []<class C>() { return sizeof(C); });
}

int64_t GridShape::num_vertices() const {
    int64_t n = 1;
    for (int a = 0; a < dim; ++a) n *= size[a];
    return n;
}

int64_t GridShape::num_cells() const {
    int64_t n = 1;
    for (int a = 0; a < dim; ++a) {
        if (size[a] < 2) return 0;
        n *= size[a] - 1;
    }
    return n;
}

bool GridShape::rectilinear() const {
    for (int a = 0; a < dim; ++a)
        if (!coordinates[a].empty()) return true;
    return false;
}

double GridShape::coordinate(int axis, int64_t i) const {
    const auto& c = coordinates[axis];
    return c.empty() ? origin[axis] + spacing[axis] * static_cast<double>(i) : c[static_cast<size_t>(i)];
}

namespace {

void check_coordinates(const GridShape& shape, int a) {
    const auto& c = shape.coordinates[a];
    const std::string axis = "grid axis " + std::to_string(a);
    if (c.size() != static_cast<size_t>(shape.size[a]))
        throw std::invalid_argument(axis + " has " + std::to_string(c.size()) + " coordinates for " + std::to_string(shape.size[a]) + " vertices");
    for (size_t i = 0; i < c.size(); ++i)
        if (!std::isfinite(c[i])) throw std::invalid_argument(axis + ": coordinate " + std::to_string(i) + " is not finite");
    const bool increasing = c.size() < 2 || c[1] > c[0];
    for (size_t i = 1; i < c.size(); ++i)
        if (increasing ? !(c[i] > c[i - 1]) : !(c[i] < c[i - 1]))
            throw std::invalid_argument(axis + ": coordinates are not strictly monotonic at " + std::to_string(i));
}

}  // namespace

void check_grid_shape(const GridShape& shape) {
    if (shape.dim < 1 || shape.dim > kMaxGridDim)
        throw std::invalid_argument("grid dimension " + std::to_string(shape.dim) + " out of range (1 to " + std::to_string(kMaxGridDim) + ")");
    for (int a = 0; a < shape.dim; ++a)
        if (shape.size[a] < 1) throw std::invalid_argument("grid axis " + std::to_string(a) + " has no vertices");
    for (int a = 0; a < shape.dim; ++a) {
        if (!shape.coordinates[a].empty()) {
            check_coordinates(shape, a);
            continue;
        }
        if (!std::isfinite(shape.origin[a])) throw std::invalid_argument("grid axis " + std::to_string(a) + ": the origin is not finite");
        if (shape.size[a] > 1 && (!std::isfinite(shape.spacing[a]) || shape.spacing[a] == 0)) {
            char text[48];
            std::snprintf(text, sizeof text, "%.9g", shape.spacing[a]);
            throw std::invalid_argument("grid axis " + std::to_string(a) + " has spacing " + text + " (it must be finite and not zero)");
        }
    }
}

ScalarField ScalarField::dense(const GridShape& shape, ScalarType type, const void* data) {
    check_grid_shape(shape);
    ScalarField f;
    f.shape = shape;
    f.type = type;
    f.data = data;
    int64_t s = 1;
    for (int a = 0; a < shape.dim; ++a) {
        f.stride[a] = s;
        s *= shape.size[a];
    }
    return f;
}

double ScalarField::value(const std::array<int64_t, kMaxGridDim>& index) const {
    int64_t offset = 0;
    for (int a = 0; a < shape.dim; ++a) offset += index[a] * stride[a];
    const auto* p = static_cast<const unsigned char*>(data) + offset * static_cast<int64_t>(scalar_type_size(type));
    return visit_scalar_type(type, [&]<class C>() {
        C v;
        std::memcpy(&v, p, sizeof v);
        return static_cast<double>(v);
    });
}

}  // namespace isohull
