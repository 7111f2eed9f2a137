// How the sampler evaluates an --expr expression: muparser passes in bulk mode, each over a
// sub-grid (some of the grid's axes), each filling a table of doubles for the passes after it or,
// the last one, the field. A subexpression that depends on fewer axes than the pass it sits in is
// hoisted: evaluated once per point of its own sub-grid, and read back per point through a
// variable. For the gyroid sin(8*_pi*x)*cos(8*_pi*y)+... that is six 1-D tables, three 2-D
// tables of their products, and a last pass of two additions per vertex.
//
// Bit for bit the same values as evaluating the expression point by point, because muparser's
// bytecode optimizer (ParserByteCode::AddOp, AddFun) only rewrites tokens that stand for values,
// variables or variable*constant+constant (cmVAL, cmVAR, cmVARMUL; cmVARPOW* are never rewritten
// again), and only when they are the last tokens of both operands. A subtree whose bytecode ends
// in any other token (a function call, an operator that stayed) compiles alone as it does in
// place, and its parent compiles the same around it as around __id(h) (a function call that the
// optimizer may not fold) or, where the parent cannot fold a variable with the other operand, h.
// Only such subtrees are hoisted; their kind is asked of muparser, and the tree must compile to
// the expression's own bytecode. Internal to isohull::io.
#pragma once

#include <isohull/core/grid.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace isohull::io_detail {

using AxisSet = uint32_t;  // bit a: axis a

inline constexpr const char* kVariableNames[kMaxGridDim] = {"x", "y", "z", "t", "u", "v"};
// The identity the passes call, to be defined non-optimizable.
inline constexpr const char* kIdentityName = "__id";

struct PassVar {
    enum class Source { axis, zero, table };
    Source source = Source::axis;
    int index = 0;     // the axis or the table
    std::string name;  // as the pass's text calls it
};

struct Pass {
    std::string text;  // muparser syntax
    AxisSet axes = 0;  // the sub-grid it runs over
    std::vector<PassVar> vars;
    int output = -1;   // the table it fills; -1: the field
};

struct Plan {
    std::vector<Pass> passes;     // in order: a pass reads tables that earlier ones filled
    std::vector<AxisSet> tables;  // each table's axes; dense doubles, the lowest axis fastest
};

AxisSet all_axes(const GridShape& shape);

// The expression in one pass over the grid, as muparser reads it: always exact. used_variables
// are the variables (0..5) the expression names.
Plan whole_plan(const std::string& expression, const GridShape& shape, const std::vector<int>& used_variables);

// The plan with hoisted subexpressions, or nothing where the expression cannot be read as a tree
// (read_expression_tree) or the tree does not compile to the expression's bytecode.
std::optional<Plan> hoisted_plan(const std::string& expression, const GridShape& shape);

}  // namespace isohull::io_detail
