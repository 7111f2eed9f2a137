// Samples an --expr expression on a grid: the float values that evaluating it with muparser
// point by point gives (x, y, z, t, u, v = origin[a] + spacing[a] * i[a] for the grid's axes,
// 0 for the others), bit for bit, from subexpressions hoisted into lower-dimensional tables
// (expression_plan.hpp), evaluated on several threads by muparser's bulk mode or, where a pass is
// plain arithmetic, a column at a time (expression_columns.hpp). Internal to isohull::io.
#pragma once

#include <isohull/io/volume.hpp>

#include <string>

namespace isohull::io_detail {

// out: shape.num_vertices() floats, dense, axis 0 fastest. A parse error throws
// std::runtime_error("--expr: " + muparser's message) before anything is sampled. progress is
// called on the calling thread only, with vertices written.
void sample_expression(const std::string& expression, const GridShape& shape, float* out, int threads, const ReadProgress& progress);

// For the tests: one way alone, without the check of a few hundred vertices against the
// point-by-point values with which sample_expression falls back to muparser alone. false where
// the way does not apply: no hoisted plan, or an expression that assigns.
enum class SampleWay { hoisted, whole, whole_muparser_only };
bool sample_one_way(const std::string& expression, const GridShape& shape, float* out, int threads, SampleWay way);

}  // namespace isohull::io_detail
