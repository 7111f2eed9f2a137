// A pass's muparser bytecode run a token at a time over a whole column of points, where every
// token is one that C++ computes as muparser's ParseCmdCodeBulk does: values, variables,
// variable*constant+constant and its powers, + - * /, comparisons, && ||, and calls of the same
// function pointers with one or two arguments. muparser's own loop dispatches every token at
// every point, some 2 ns each here; a column op is one loop over the points, vectorized.
//
// The same operations on the same doubles give the same doubles, with one exception: when both
// operands are NaN, which NaN (which sign bit) comes out depends on the operand order the
// compiler chose, in muparser's build and in this one. A NaN's sign never reaches a result that
// is not NaN (comparisons, conversions to bool and the built-in functions ignore it), so a
// column whose results hold no NaN is exact, and one that does is left to muparser.
// Internal to isohull::io.
#pragma once

#include <muParser.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace isohull::io_detail {

// The identity the passes call through (kIdentityName): a column program skips it.
double pass_identity(double v);

bool holds_nan(const double* column, int64_t n);

class ColumnProgram {
public:
    // Nothing where the bytecode holds a token this does not run (^, ?:, functions of more
    // arguments, ...). variables: the arrays its variable tokens point to.
    static std::optional<ColumnProgram> compile(const mu::ParserByteCode& code, const std::vector<double*>& variables, int64_t bulk);

    // The results of points 0..n of the variables: exact where holds_nan is false.
    const double* run(int64_t n);

private:
    struct Step {
        mu::ECmdCode cmd;
        const double* variable = nullptr;
        double factor = 0, offset = 0;  // cmVARMUL; cmVAL: offset
        mu::generic_callable_type fun{};
        int argc = 0;
    };
    std::vector<Step> steps_;
    std::vector<std::vector<double>> scratch_;  // a column per stack level
    std::vector<const double*> stack_;
};

}  // namespace isohull::io_detail
