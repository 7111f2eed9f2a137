// An --expr expression as the tree muparser 2.3.3 makes of it: read with muparser's tokens,
// precedences and shunting-yard steps (ParserTokenReader::ReadNextToken, ParserBase::CreateRPN),
// so that every subtree is a subexpression that muparser would also see. The sampler does not
// take that on trust: it checks that the tree, printed with full parentheses, compiles to the
// bytecode of the expression as written (expression_plan.cpp). Internal to isohull::io.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace isohull::io_detail {

struct ExprNode {
    enum class Kind { number, constant, variable, unary, binary, call, ternary };
    Kind kind = Kind::number;
    std::string text;       // the number as written, the name, the operator or the function
    int variable = -1;      // variable: 0..5 for x, y, z, t, u, v
    std::vector<int> args;  // operands, arguments, or condition, then, else; all before this node
};

struct ExprTree {
    std::vector<ExprNode> nodes;
    int root = -1;

    // The subtree with every node in parentheses; where replace(i) gives a text, that stands for
    // node i and its subtree.
    std::string print(int node, const std::function<std::optional<std::string>(int)>& replace = {}) const;
};

// Deeper trees are left to muparser whole: printing and planning recurse.
inline constexpr int kMaxExprDepth = 200;

// The tree, or nothing where the expression uses what this reading does not cover: assignment,
// several comma-separated results, names other than muparser's built-in functions, _pi, _e and
// x, y, z, t, u, v, or nesting deeper than kMaxExprDepth. Expects an expression muparser accepts.
std::optional<ExprTree> read_expression_tree(const std::string& expression);

}  // namespace isohull::io_detail
