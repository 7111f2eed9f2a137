#include "expression_plan.hpp"

#include <muParser.h>

#include <algorithm>
#include <bit>
#include <map>

#include "expression_tree.hpp"

namespace isohull::io_detail {
namespace {

using Bytecode = std::vector<mu::SToken>;

// Compiles texts with muparser, x..v defined, to read the bytecode it makes of them.
class Compiler {
public:
    Compiler() {
        for (int a = 0; a < kMaxGridDim; ++a) parser_.DefineVar(kVariableNames[a], &dummy_[a]);
    }
    // Without the end marker; throws mu::ParserError where muparser refuses the text.
    Bytecode compile(const std::string& text) {
        parser_.SetExpr(text);
        parser_.Eval();
        const mu::ParserByteCode& code = parser_.GetByteCode();
        return Bytecode(code.GetBase(), code.GetBase() + code.GetSize() - 1);
    }

private:
    double dummy_[kMaxGridDim] = {};
    mu::Parser parser_;
};

bool same_token(const mu::SToken& a, const mu::SToken& b) {
    if (a.Cmd != b.Cmd) return false;
    auto same = [](double p, double q) { return std::bit_cast<uint64_t>(p) == std::bit_cast<uint64_t>(q); };
    switch (a.Cmd) {
        case mu::cmVAL: return same(a.Val.data2, b.Val.data2);
        case mu::cmVAR:
        case mu::cmVARPOW2:
        case mu::cmVARPOW3:
        case mu::cmVARPOW4: return a.Val.ptr == b.Val.ptr;
        case mu::cmVARMUL: return a.Val.ptr == b.Val.ptr && same(a.Val.data, b.Val.data) && same(a.Val.data2, b.Val.data2);
        case mu::cmFUNC:
            return a.Fun.argc == b.Fun.argc && a.Fun.cb._pRawFun == b.Fun.cb._pRawFun && a.Fun.cb._pUserData == b.Fun.cb._pUserData;
        case mu::cmIF:
        case mu::cmELSE: return a.Oprt.offset == b.Oprt.offset;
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
        case mu::cmPOW:
        case mu::cmLAND:
        case mu::cmLOR:
        case mu::cmENDIF: return true;
        default: return false;  // assignment, strings, bulk functions: not what a tree prints
    }
}

bool same_bytecode(const Bytecode& a, const Bytecode& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), same_token);
}

// The tokens the optimizer may still rewrite when they end an operand (see the header).
bool foldable(mu::ECmdCode last) { return last == mu::cmVAL || last == mu::cmVAR || last == mu::cmVARMUL; }
bool is_power(mu::ECmdCode last) { return last == mu::cmVARPOW2 || last == mu::cmVARPOW3 || last == mu::cmVARPOW4; }

class Planner {
public:
    Planner(const ExprTree& tree, const GridShape& shape, Compiler& compiler) : t_(tree), shape_(shape), compiler_(compiler) {
        const int n = static_cast<int>(t_.nodes.size());
        deps_.assign(n, 0);
        has_var_.assign(n, false);
        parent_.assign(n, -1);
        last_.assign(n, std::nullopt);
        for (int i = 0; i < n; ++i) {  // arguments come before their node
            const ExprNode& node = t_.nodes[i];
            if (node.kind == ExprNode::Kind::variable) {
                has_var_[i] = true;
                if (node.variable < shape_.dim) deps_[i] = AxisSet(1) << node.variable;
            }
            for (int a : node.args) {
                deps_[i] |= deps_[a];
                has_var_[i] = has_var_[i] || has_var_[a];
                parent_[a] = i;
            }
        }
    }

    Plan plan() {
        const AxisSet grid = all_axes(shape_);
        Pass field{.axes = grid};
        // The whole expression may depend on fewer axes: then it is a table, spread over the grid.
        const bool spread = deps_[t_.root] != grid && 2 * count(deps_[t_.root]) <= count(grid);
        field.text = spread ? hoist(t_.root, field) : emit(t_.root, field);
        plan_.passes.push_back(std::move(field));
        return std::move(plan_);
    }

private:
    // The node's text in a pass, its hoisted subtrees read from tables.
    std::string emit(int top, Pass& pass) {
        return t_.print(top, [&](int i) -> std::optional<std::string> {
            if (i != top && worth_a_table(i, pass.axes)) return hoist(i, pass);
            if (t_.nodes[i].kind == ExprNode::Kind::variable) use_variable(t_.nodes[i].variable, pass);
            return std::nullopt;
        });
    }

    bool worth_a_table(int i, AxisSet axes) {
        const AxisSet d = deps_[i];
        if (d == axes || 2 * count(d) > count(axes) || !has_var_[i] || t_.nodes[i].args.empty()) return false;
        const mu::ECmdCode last = last_token(i);
        return !foldable(last) && !is_power(last);  // a lone x^2 is no cheaper from a table
    }

    std::string hoist(int i, Pass& pass) {
        const int table = table_for(i);
        const std::string name = "__h" + std::to_string(pass.vars.size());
        pass.vars.push_back({PassVar::Source::table, table, name});
        std::string text = "(";
        if (plain_variable_fits(i)) return text.append(name).append(")");
        return text.append(kIdentityName).append("(").append(name).append("))");
    }

    // Where the parent could not fold a variable either: an argument, a condition or branch, an
    // operand beside anything but a value (the variable is new, so no x+x or x*x rewrite), the
    // whole expression. A unary + vanishes from the bytecode and leaves its operand to the
    // grandparent, so there __id stays.
    bool plain_variable_fits(int i) {
        const int p = parent_[i];
        if (p < 0) return true;
        const ExprNode& parent = t_.nodes[p];
        if (parent.kind == ExprNode::Kind::unary) return parent.text == "-";
        if (parent.kind != ExprNode::Kind::binary) return true;
        const int sibling = parent.args[0] == i ? parent.args[1] : parent.args[0];
        return last_token(sibling) != mu::cmVAL;
    }

    int table_for(int i) {
        const std::string key = t_.print(i);
        if (auto it = memo_.find(key); it != memo_.end()) return it->second;
        const int table = static_cast<int>(plan_.tables.size());
        plan_.tables.push_back(deps_[i]);
        Pass pass{.axes = deps_[i], .output = table};
        pass.text = emit(i, pass);  // plans the tables it reads first
        plan_.passes.push_back(std::move(pass));
        memo_[key] = table;
        return table;
    }

    void use_variable(int a, Pass& pass) {
        for (const PassVar& v : pass.vars)
            if (v.name == kVariableNames[a]) return;
        pass.vars.push_back({a < shape_.dim ? PassVar::Source::axis : PassVar::Source::zero, a, kVariableNames[a]});
    }

    mu::ECmdCode last_token(int i) {
        if (!last_[i]) last_[i] = compiler_.compile(t_.print(i)).back().Cmd;
        return *last_[i];
    }

    int64_t count(AxisSet axes) const {
        int64_t n = 1;
        for (int a = 0; a < shape_.dim; ++a)
            if (axes >> a & 1) n *= shape_.size[a];
        return n;
    }

    const ExprTree& t_;
    const GridShape& shape_;
    Compiler& compiler_;
    std::vector<AxisSet> deps_;
    std::vector<bool> has_var_;
    std::vector<int> parent_;
    std::vector<std::optional<mu::ECmdCode>> last_;
    std::map<std::string, int> memo_;  // subtree text -> its table
    Plan plan_;
};

}  // namespace

AxisSet all_axes(const GridShape& shape) { return (AxisSet(1) << shape.dim) - 1; }

Plan whole_plan(const std::string& expression, const GridShape& shape, const std::vector<int>& used_variables) {
    Pass pass{.text = expression, .axes = all_axes(shape)};
    for (int a : used_variables) pass.vars.push_back({a < shape.dim ? PassVar::Source::axis : PassVar::Source::zero, a, kVariableNames[a]});
    return Plan{.passes = {pass}};
}

std::optional<Plan> hoisted_plan(const std::string& expression, const GridShape& shape) {
    const std::optional<ExprTree> tree = read_expression_tree(expression);
    if (!tree) return std::nullopt;
    try {
        Compiler compiler;
        if (!same_bytecode(compiler.compile(expression), compiler.compile(tree->print(tree->root)))) return std::nullopt;
        return Planner(*tree, shape, compiler).plan();
    } catch (const mu::ParserError&) {
        return std::nullopt;
    }
}

}  // namespace isohull::io_detail
