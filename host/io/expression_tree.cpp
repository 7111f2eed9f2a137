#include "expression_tree.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>

namespace isohull::io_detail {
namespace {

constexpr std::array<const char*, 6> kVariables = {"x", "y", "z", "t", "u", "v"};
// muparser's built-in functions (Parser::InitFun).
constexpr std::array<const char*, 26> kFunctions = {"sin",  "cos",  "tan",   "asin",  "acos",  "atan", "atan2", "sinh", "cosh",
                                                    "tanh", "asinh", "acosh", "atanh", "log2", "log10", "log",  "ln",   "exp",
                                                    "sqrt", "sign", "rint",  "abs",   "sum",   "avg",  "min",  "max"};
// muparser's built-in operator strings in its order (ParserBase::c_DefaultOprt): the first one
// the text starts with is the token, so "<=" is never read as "<" then "=".
constexpr std::array<const char*, 18> kOperators = {"<=", ">=", "!=", "==", "<", ">", "+", "-", "*",
                                                    "/",  "^",  "&&", "||", "=", "(", ")", "?", ":"};

bool is_function(const std::string& name) {
    return std::any_of(kFunctions.begin(), kFunctions.end(), [&](const char* f) { return name == f; });
}

bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// muparser's precedences (EOprtPrecedence): signs (infix operators) sit with * and /, below ^.
int binary_precedence(const std::string& op) {
    if (op == "||") return 1;
    if (op == "&&") return 2;
    if (op == "+" || op == "-") return 5;
    if (op == "*" || op == "/") return 6;
    if (op == "^") return 7;
    return 4;  // comparisons
}
constexpr int kInfixPrecedence = 6;

class Reader {
public:
    explicit Reader(const std::string& text) : s_(text) {}

    std::optional<ExprTree> read() {
        arg_counts_.push_back(1);
        while (ok_ && step()) {
        }
        if (!ok_ || !ops_.empty() || values_.size() != 1 || arg_counts_.size() != 1 || arg_counts_[0] != 1) return std::nullopt;
        tree_.root = values_[0];
        return std::move(tree_);
    }

private:
    struct Op {
        enum class Type { binary, infix, function, open, if_, else_ } type;
        std::string text;
    };

    // Reads one token and does what CreateRPN does with it; false at the end.
    bool step() {
        while (pos_ < s_.size() && static_cast<unsigned char>(s_[pos_]) >= 1 && static_cast<unsigned char>(s_[pos_]) <= 0x20) ++pos_;
        const bool after_open = last_was_open_;
        last_was_open_ = false;
        if (pos_ >= s_.size()) {
            apply_remaining();
            return false;
        }
        const char c = s_[pos_];
        if (is_digit(c) || c == '.') return number();
        if (is_name_char(c)) return name();
        if (c == ',') {
            ++pos_;
            if (!ops_.empty() && ops_.back().type == Op::Type::if_) return fail();
            ++arg_counts_.back();
            apply_remaining();
            operand_expected_ = true;
            return true;
        }
        for (const char* op : kOperators)
            if (s_.compare(pos_, std::strlen(op), op) == 0) {
                pos_ += std::strlen(op);
                return symbol(op, after_open);
            }
        return fail();
    }

    bool symbol(const std::string& op, bool after_open) {
        if (op == "(") {
            arg_counts_.push_back(1);
            ops_.push_back({Op::Type::open, op});
            last_was_open_ = true;
        } else if (op == ")") {
            close(after_open);
            operand_expected_ = false;
            return true;
        } else if (op == "?") {
            arg_counts_.push_back(1);
            push_operator({Op::Type::if_, op});
        } else if (op == ":") {
            if (arg_counts_.size() < 2 || arg_counts_.back() > 1) return fail();
            arg_counts_.pop_back();
            apply_remaining();
            ops_.push_back({Op::Type::else_, op});
        } else if (op == "=") {
            return fail();  // assignment
        } else if (operand_expected_) {
            // Where an operand is due, muparser reads + and - as its sign operators.
            if (op != "-" && op != "+") return fail();
            ops_.push_back({Op::Type::infix, op});
        } else {
            push_operator({Op::Type::binary, op});
        }
        operand_expected_ = true;
        return true;
    }

    // As libstdc++'s num_get reads a double: digits, a point, digits, an exponent.
    bool number() {
        const size_t start = pos_;
        size_t digits = 0;
        for (; pos_ < s_.size() && is_digit(s_[pos_]); ++pos_) ++digits;
        if (pos_ < s_.size() && s_[pos_] == '.')
            for (++pos_; pos_ < s_.size() && is_digit(s_[pos_]); ++pos_) ++digits;
        if (digits == 0) return fail();
        if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
            size_t e = pos_ + 1;
            if (e < s_.size() && (s_[e] == '+' || s_[e] == '-')) ++e;
            if (e >= s_.size() || !is_digit(s_[e])) return fail();
            for (pos_ = e; pos_ < s_.size() && is_digit(s_[pos_]); ++pos_) {
            }
        }
        return leaf({ExprNode::Kind::number, s_.substr(start, pos_ - start)});
    }

    bool name() {
        const size_t start = pos_;
        while (pos_ < s_.size() && is_name_char(s_[pos_])) ++pos_;
        const std::string n = s_.substr(start, pos_ - start);
        if (is_function(n)) {
            if (pos_ >= s_.size() || s_[pos_] != '(' || !operand_expected_) return fail();
            ops_.push_back({Op::Type::function, n});
            return true;
        }
        if (n == "_pi" || n == "_e") return leaf({ExprNode::Kind::constant, n});
        for (size_t a = 0; a < kVariables.size(); ++a)
            if (n == kVariables[a]) return leaf({ExprNode::Kind::variable, n, static_cast<int>(a)});
        return fail();
    }

    bool leaf(ExprNode node) {
        if (!operand_expected_) return fail();
        operand_expected_ = false;
        return make(std::move(node), 0);
    }

    void close(bool after_open) {
        if (arg_counts_.size() < 2) return void(fail());
        if (after_open) --arg_counts_.back();
        apply_remaining();
        if (ops_.empty() || ops_.back().type != Op::Type::open) return void(fail());
        const int n = arg_counts_.back();
        arg_counts_.pop_back();
        ops_.pop_back();
        const bool function = !ops_.empty() && ops_.back().type == Op::Type::function;
        if (n > 1 && !function) return void(fail());
        if (function) {
            const std::string f = ops_.back().text;
            ops_.pop_back();
            make({ExprNode::Kind::call, f}, n);
        }
    }

    // A binary operator or '?': first apply what binds tighter on the stack (CreateRPN's loop).
    void push_operator(Op op) {
        const int p2 = op.type == Op::Type::if_ ? 0 : binary_precedence(op.text);
        while (ok_ && !ops_.empty() && (ops_.back().type == Op::Type::binary || ops_.back().type == Op::Type::infix)) {
            const Op& top = ops_.back();
            const int p1 = top.type == Op::Type::infix ? kInfixPrecedence : binary_precedence(top.text);
            if (top.type == op.type && top.text == op.text) {
                if (op.text == "^" ? p1 <= p2 : p1 < p2) break;  // ^ is right-associative, the rest left
            } else if (p1 < p2) {
                break;
            }
            apply_top();
        }
        ops_.push_back(std::move(op));
    }

    // CreateRPN's ApplyRemainingOprt: down to the enclosing '(' or '?'.
    void apply_remaining() {
        while (ok_ && !ops_.empty() && ops_.back().type != Op::Type::open && ops_.back().type != Op::Type::if_) {
            if (ops_.back().type == Op::Type::else_)
                apply_if_else();
            else if (ops_.back().type == Op::Type::function)
                fail();
            else
                apply_top();
        }
    }

    void apply_top() {
        const Op op = ops_.back();
        ops_.pop_back();
        if (op.type == Op::Type::infix)
            make({ExprNode::Kind::unary, op.text}, 1);
        else
            make({ExprNode::Kind::binary, op.text}, 2);
    }

    void apply_if_else() {
        while (ok_ && !ops_.empty() && ops_.back().type == Op::Type::else_) {
            ops_.pop_back();
            if (ops_.empty() || ops_.back().type != Op::Type::if_) return void(fail());
            ops_.pop_back();
            make({ExprNode::Kind::ternary, "?"}, 3);
        }
    }

    // A node over the last n values.
    bool make(ExprNode node, int n) {
        if (n < 0 || values_.size() < static_cast<size_t>(n)) return fail();
        node.args.assign(values_.end() - n, values_.end());
        values_.resize(values_.size() - n);
        int d = 1;
        for (int a : node.args) d = std::max(d, depth_[a] + 1);
        if (d > kMaxExprDepth) return fail();
        depth_.push_back(d);
        values_.push_back(static_cast<int>(tree_.nodes.size()));
        tree_.nodes.push_back(std::move(node));
        return true;
    }

    bool fail() {
        ok_ = false;
        return false;
    }

    const std::string& s_;
    size_t pos_ = 0;
    bool ok_ = true, operand_expected_ = true, last_was_open_ = false;
    std::vector<Op> ops_;
    std::vector<int> values_, arg_counts_, depth_;
    ExprTree tree_;
};

// Appends rather than concatenates: cheaper, and GCC 12 warns about "(" + string (-Wrestrict).
void print_into(std::string& s, const ExprTree& t, int i, const std::function<std::optional<std::string>(int)>& replace) {
    if (replace)
        if (auto r = replace(i)) {
            s += *r;
            return;
        }
    const ExprNode& n = t.nodes[i];
    auto arg = [&](size_t k) { print_into(s, t, n.args[k], replace); };
    s += '(';
    switch (n.kind) {
        case ExprNode::Kind::number:
        case ExprNode::Kind::constant:
        case ExprNode::Kind::variable:
            s += n.text;
            break;
        case ExprNode::Kind::unary:
            s += n.text;
            arg(0);
            break;
        case ExprNode::Kind::binary:
            arg(0);
            s += n.text;
            arg(1);
            break;
        case ExprNode::Kind::ternary:
            arg(0);
            s += '?';
            arg(1);
            s += ':';
            arg(2);
            break;
        case ExprNode::Kind::call:
            s += n.text;
            s += '(';
            for (size_t k = 0; k < n.args.size(); ++k) {
                if (k) s += ',';
                arg(k);
            }
            s += ')';
            break;
    }
    s += ')';
}

}  // namespace

std::string ExprTree::print(int node, const std::function<std::optional<std::string>(int)>& replace) const {
    std::string s;
    print_into(s, *this, node, replace);
    return s;
}

std::optional<ExprTree> read_expression_tree(const std::string& expression) { return Reader(expression).read(); }

}  // namespace isohull::io_detail
