// A layered field's signs (ExtractOptions::layer_levels) as a field of its own, for a backend
// that labels against one isovalue (the Vulkan shaders): extracted at 0, it gives the layered
// extraction's mesh, since the extractors' meshes depend on the signs alone; the positions are
// then placed on the host (core/axis_coordinates.hpp). Internal to the extractor layer.
#pragma once

#include <isohull/core/extract_options.hpp>
#include <isohull/core/grid.hpp>
#include <isohull/core/large_buffer.hpp>

namespace isohull::extractor_detail {

// +1 where the layered labelling says positive, -1 where negative: int8 where the values have
// no NaN (a quarter of floats' memory, most of this pass's time being fresh pages), float with
// NaN where they have some.
struct LayerSigns {
    LargeBuffer<int8_t> small;
    LargeBuffer<float> wide;
    // The signs over the layered field's grid, dense.
    ScalarField field(const GridShape& shape) const {
        return small.size() ? ScalarField::dense(shape, ScalarType::i8, small.data()) : ScalarField::dense(shape, ScalarType::f32, wide.data());
    }
};

LayerSigns layer_signs(const ScalarField& layered, const ExtractOptions& options, int threads);

}  // namespace isohull::extractor_detail
