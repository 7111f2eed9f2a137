// Built with -ffp-contract=off (host/CMakeLists.txt): a*b+c must round twice, as in muparser.
#include "expression_columns.hpp"

#include <algorithm>

namespace isohull::io_detail {
namespace {

bool is_binary(mu::ECmdCode c) {
    switch (c) {
        case mu::cmLE:
        case mu::cmGE:
        case mu::cmNEQ:
        case mu::cmEQ:
        case mu::cmLT:
        case mu::cmGT:
        case mu::cmADD:
        case mu::cmSUB:
        case mu::cmMUL:
        case mu::cmDIV:
        case mu::cmLAND:
        case mu::cmLOR: return true;
        default: return false;
    }
}

bool is_push(mu::ECmdCode c) {
    return c == mu::cmVAL || c == mu::cmVAR || c == mu::cmVARMUL || c == mu::cmVARPOW2 || c == mu::cmVARPOW3 || c == mu::cmVARPOW4;
}

// One loop per operator, so that each vectorizes.
template <class Op>
void each(double* r, const double* a, const double* b, int64_t n, Op op) {
    for (int64_t i = 0; i < n; ++i) r[i] = op(a[i], b[i]);
}

// ParseCmdCodeBulk's binary operators, as it writes them.
void binary(mu::ECmdCode c, double* r, const double* a, const double* b, int64_t n) {
    switch (c) {
        case mu::cmLE: return each(r, a, b, n, [](double p, double q) { return double(p <= q); });
        case mu::cmGE: return each(r, a, b, n, [](double p, double q) { return double(p >= q); });
        case mu::cmNEQ: return each(r, a, b, n, [](double p, double q) { return double(p != q); });
        case mu::cmEQ: return each(r, a, b, n, [](double p, double q) { return double(p == q); });
        case mu::cmLT: return each(r, a, b, n, [](double p, double q) { return double(p < q); });
        case mu::cmGT: return each(r, a, b, n, [](double p, double q) { return double(p > q); });
        case mu::cmADD: return each(r, a, b, n, [](double p, double q) { return p + q; });
        case mu::cmSUB: return each(r, a, b, n, [](double p, double q) { return p - q; });
        case mu::cmMUL: return each(r, a, b, n, [](double p, double q) { return p * q; });
        case mu::cmDIV: return each(r, a, b, n, [](double p, double q) { return p / q; });
        case mu::cmLAND: return each(r, a, b, n, [](double p, double q) { return double(p && q); });
        case mu::cmLOR: return each(r, a, b, n, [](double p, double q) { return double(p || q); });
        default: return;
    }
}

// The tokens that push a column: a variable's own array, or one computed into r.
const double* push(const mu::ECmdCode c, const double* v, double factor, double offset, double* r, int64_t n) {
    switch (c) {
        case mu::cmVAR: return v;
        case mu::cmVAL: std::fill_n(r, n, offset); break;
        case mu::cmVARMUL:
            for (int64_t i = 0; i < n; ++i) r[i] = v[i] * factor + offset;
            break;
        case mu::cmVARPOW2:
            for (int64_t i = 0; i < n; ++i) r[i] = v[i] * v[i];
            break;
        case mu::cmVARPOW3:
            for (int64_t i = 0; i < n; ++i) r[i] = v[i] * v[i] * v[i];
            break;
        default:
            for (int64_t i = 0; i < n; ++i) r[i] = v[i] * v[i] * v[i] * v[i];
            break;
    }
    return r;
}

}  // namespace

double pass_identity(double v) { return v; }

std::optional<ColumnProgram> ColumnProgram::compile(const mu::ParserByteCode& code, const std::vector<double*>& variables, int64_t bulk) {
    ColumnProgram p;
    const mu::SToken* t = code.GetBase();
    int depth = 0, max_depth = 0;
    for (size_t k = 0; k < code.GetSize() && t[k].Cmd != mu::cmEND; ++k) {
        Step s{t[k].Cmd};
        if (is_push(s.cmd)) {
            if (s.cmd != mu::cmVAL && std::find(variables.begin(), variables.end(), t[k].Val.ptr) == variables.end()) return std::nullopt;
            s.variable = t[k].Val.ptr;
            s.factor = t[k].Val.data;
            s.offset = t[k].Val.data2;
            ++depth;
        } else if (is_binary(s.cmd) && depth >= 2) {
            --depth;
        } else if (s.cmd == mu::cmFUNC && (t[k].Fun.argc == 1 || t[k].Fun.argc == 2) && depth >= t[k].Fun.argc) {
            s.fun = t[k].Fun.cb;
            s.argc = t[k].Fun.argc;
            if (s.argc == 1 && s.fun._pRawFun == reinterpret_cast<mu::erased_fun_type>(pass_identity) && !s.fun._pUserData) continue;
            depth -= s.argc - 1;
        } else {
            return std::nullopt;
        }
        max_depth = std::max(max_depth, depth);
        p.steps_.push_back(s);
    }
    if (depth != 1) return std::nullopt;
    p.scratch_.assign(max_depth, std::vector<double>(bulk));
    p.stack_.resize(max_depth);
    return p;
}

const double* ColumnProgram::run(int64_t n) {
    size_t d = 0;
    for (const Step& s : steps_) {
        if (is_push(s.cmd)) {
            stack_[d] = push(s.cmd, s.variable, s.factor, s.offset, scratch_[d].data(), n);
            ++d;
        } else if (s.cmd != mu::cmFUNC) {
            --d;
            binary(s.cmd, scratch_[d - 1].data(), stack_[d - 1], stack_[d], n);
            stack_[d - 1] = scratch_[d - 1].data();
        } else if (s.argc == 1) {
            double* r = scratch_[d - 1].data();
            for (int64_t i = 0; i < n; ++i) r[i] = s.fun.call_fun<1>(stack_[d - 1][i]);
            stack_[d - 1] = r;
        } else {
            --d;
            double* r = scratch_[d - 1].data();
            for (int64_t i = 0; i < n; ++i) r[i] = s.fun.call_fun<2>(stack_[d - 1][i], stack_[d][i]);
            stack_[d - 1] = r;
        }
    }
    return stack_[0];
}

bool holds_nan(const double* column, int64_t n) {
    bool nan = false;
    for (int64_t i = 0; i < n; ++i) nan |= column[i] != column[i];  // no early exit: it vectorizes
    return nan;
}

}  // namespace isohull::io_detail
