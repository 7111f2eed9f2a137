// The --expr sampler against muparser evaluated point by point, bit for bit: expressions whose
// subexpressions are hoisted into tables and ones that go to muparser whole, next to the
// optimizer's rewrites, on grids of 1 to 6 axes (odd sizes, axes of one vertex) and 1 to 3
// threads.
#include <gtest/gtest.h>
#include <muParser.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "host/io/expression_columns.hpp"
#include "host/io/expression_plan.hpp"
#include "host/io/expression_sampler.hpp"
#include "host/io/expression_tree.hpp"
#include "support/muparser_reference.hpp"

namespace isohull::io_detail {
namespace {

GridShape grid(const std::vector<int64_t>& dims, double lo = -1, double hi = 1) {
    GridShape s;
    s.dim = static_cast<int>(dims.size());
    for (int a = 0; a < s.dim; ++a) {
        s.size[a] = dims[a];
        s.origin[a] = lo + 0.125 * a;  // axes differ, so that x-y is not 0 on the diagonal only
        s.spacing[a] = dims[a] > 1 ? (hi - lo) / static_cast<double>(dims[a] - 1) : 1.0;
    }
    return s;
}

void expect_same(const std::vector<float>& want, const std::vector<float>& got, const std::string& what) {
    size_t n = 0;
    while (n < want.size() && std::memcmp(&want[n], &got[n], sizeof(float)) == 0) ++n;
    EXPECT_EQ(n, want.size()) << what << ": vertex " << n << " is " << (n < got.size() ? got[n] : 0) << ", not "
                              << (n < want.size() ? want[n] : 0);
}

// The sampler, and each of its ways alone: the check inside the sampler would otherwise hide a
// wrong way behind the fallback.
void expect_exact(const std::string& expression, const GridShape& s, int threads) {
    const std::vector<float> want = test::point_by_point(expression, s);
    const std::string what = expression + " on a " + std::to_string(s.dim) + "-D grid of " + std::to_string(s.num_vertices()) +
                             " vertices, " + std::to_string(threads) + " threads";
    std::vector<float> got(want.size(), 12345.0f);
    sample_expression(expression, s, got.data(), threads, {});
    expect_same(want, got, what);
    for (auto [way, name] : {std::pair(SampleWay::hoisted, "hoisted plan"), std::pair(SampleWay::whole, "whole expression"),
                             std::pair(SampleWay::whole_muparser_only, "muparser alone")}) {
        std::fill(got.begin(), got.end(), 12345.0f);
        if (sample_one_way(expression, s, got.data(), threads, way)) expect_same(want, got, what + ", " + name);
    }
}

const std::vector<std::string> kExpressions = {
    "sin(8*_pi*x)*cos(8*_pi*y)+sin(8*_pi*y)*cos(8*_pi*z)+sin(8*_pi*z)*cos(8*_pi*x)",
    "x^2+y^2+z^2",
    "sin(3*x)+cos(2*y)+z*t-u+v",
    // variable*constant+constant and the other rewrites, on both sides of a hoisted subtree
    "sin(x)*2+1", "2*sin(x)+1", "(sin(x)*y)*2+1", "2*(3*sin(x)+1)+y", "(x*2+1)*y+sin(z)", "sin(x)-(y*2+1)",
    "x*2+1+sin(y)*3", "sin(x)+sin(x)", "sin(x)*2+sin(x)", "sin(x)+sin(x)*y", "x*x+sin(y)*sin(y)+z", "sin(y)*0+z",
    "(y^0)*sin(x)+z", "sin(x)^0+y", "sin(x)^2+cos(y)^2+z", "sin(x)^1*y", "x/sin(y+1)+y/3", "4*sin(x)/2+y",
    // signs and powers
    "-sin(x)", "-sin(x)*y", "-x^2+y", "x^2", "2^x^2", "2^-x*3+y", "-(-x)*sin(y)", "-(-(x))+sin(y)", "+sin(x)*2+y",
    "+(x*y)*2+z", "x^3+y^4*z", "(x+y)^2^0.5",
    // functions, conditions, constants
    "sqrt(abs(sin(x)*y))", "x>0 ? sin(y) : cos(z)", "x>0 ? y>0 ? 1 : 2 : z", "x==y ? 1 : sin(z)",
    "x>0 && y<0.5 || z>=0.25", "(x<y)+(y!=z)*2+(x<=0)", "min(x,y)+max(sin(x),z,1)", "sum(x,y,z,1)*avg(x,2)",
    "min(1,2)*x+y", "sin(1)+cos(2)*x", "atan2(y,x)*z", "rint(x*3)+sign(y)*z", "exp(-(x^2+y^2)*4)*cos(z)",
    "1e-3*x+2.5E2*sin(y)", ".5*x+y", "_pi*x+_e", "sinh(x)+cosh(y)*tanh(z)+log10(abs(x)+1)",
    // infinities and NaN, of both signs (-sqrt(x) is a positive NaN)
    "1/(x-y)", "sqrt(x)*y+z", "log(x)+y", "0/0*x", "sqrt(x)+(-sqrt(y))*z", "-sqrt(x)-sqrt(y)", "sign(sqrt(x)-(-sqrt(y)))+z",
    // no axis, or one beyond the grid's
    "1", "x", "t", "t+sin(t)*x", "sin(t)*2+y",
    // left to muparser whole: several results; assignment, with a value carried between points
    "sin(x), y*z+sin(x)", "x = x*2, x+sin(y)", "t = t+1, t*x+y",
};

TEST(ExpressionSampler, EqualsPointByPoint) {
    const std::vector<GridShape> grids = {grid({17, 9, 12}), grid({1, 7, 5}), grid({6, 1, 1}), grid({33}),
                                          grid({15, 8}, 0.1, 2), grid({3, 4, 2, 3, 2, 3}), grid({1})};
    for (const std::string& e : kExpressions)
        for (const GridShape& s : grids)
            for (int threads : {1, 3}) expect_exact(e, s, threads);
}

TEST(ExpressionSampler, EqualsPointByPointOnLargerGrids) {
    for (int threads : {1, 2, 3}) {
        expect_exact(kExpressions[0], grid({64, 48, 40}), threads);
        expect_exact(kExpressions[1], grid({70, 50, 30}), threads);
        expect_exact(kExpressions[2], grid({7, 6, 5, 6, 5, 4}), threads);
        expect_exact("x^2+y^2+z^2+t^2", grid({20, 19, 18, 17}), threads);
    }
}

TEST(ExpressionSampler, DeepNestingGoesToMuparserWhole) {
    std::string e = "x";
    for (int k = 0; k <= kMaxExprDepth; ++k) e = "sin(" + e + ")";
    EXPECT_FALSE(hoisted_plan(e + "+y", grid({9, 8})));
    expect_exact(e + "+y", grid({9, 8}), 2);
}

TEST(ExpressionSampler, HoistsWhatDependsOnFewerAxes) {
    const std::optional<Plan> gyroid = hoisted_plan(kExpressions[0], grid({256, 256, 256}));
    ASSERT_TRUE(gyroid);
    ASSERT_EQ(gyroid->tables.size(), 9u);  // six sines and cosines, three products
    const Pass& last = gyroid->passes.back();
    EXPECT_EQ(last.text, "(((__h0)+(__h1))+(__h2))");
    const std::optional<Plan> sphere = hoisted_plan(kExpressions[1], grid({256, 256, 256}));
    ASSERT_TRUE(sphere);
    EXPECT_EQ(sphere->passes.back().text, "((__h0)+((z)^(2)))");
    // Beside a value the table's variable would be folded with it: read through __id.
    EXPECT_EQ(hoisted_plan("sin(x)*(y^0)", grid({8, 8}))->passes.back().text, "((__id(__h0))*((y)^(0)))");
    EXPECT_FALSE(hoisted_plan("x = 2, x+y", grid({8, 8})));
    EXPECT_FALSE(hoisted_plan("x, y", grid({8, 8})));
}

TEST(ExpressionSampler, ParseErrorsBeforeAnyWork) {
    std::vector<float> out(12, 7.0f);
    try {
        sample_expression("x^^2", grid({3, 4}), out.data(), 2, {});
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("--expr: ", 0), 0u) << e.what();
    }
    EXPECT_EQ(out, std::vector<float>(12, 7.0f));
    EXPECT_THROW(sample_expression("sin(w)", grid({3}), out.data(), 1, {}), std::runtime_error);
    // A sign after a comma at the end, which muparser takes (found by tests/fuzz/fuzz_expression:
    // the sampler's tree read "x-.1,-" as 0.1, muparser as 0), is refused as muparser refuses
    // "x-"; with its operand it is sampled.
    for (const std::string e : {"x-.1,-", "1,+ ", "x=1,-", "x-"}) {
        try {
            sample_expression(e, grid({3, 4}), out.data(), 1, {});
            ADD_FAILURE() << e << ": no error";
        } catch (const std::runtime_error& error) {
            EXPECT_EQ(std::string(error.what()).rfind("--expr: Unexpected end of expression at position ", 0), 0u) << error.what();
        }
    }
    expect_exact("x-.1,-y", grid({3, 4}), 1);
    // Control characters, which muparser skips or stops at (the fuzzer's "x-.1,-\1\0\0-z").
    for (const std::string& e : {std::string("x-.1,-\1\0\0-z", 11), std::string("x+\0011"), std::string("x\x7f")}) {
        try {
            sample_expression(e, grid({3, 4}), out.data(), 1, {});
            ADD_FAILURE() << e << ": no error";
        } catch (const std::runtime_error& error) {
            EXPECT_EQ(std::string(error.what()).rfind("--expr: Unexpected control character ", 0), 0u) << error.what();
        }
    }
}

// Reports come from the calling thread only, so that the callback need not be thread-safe; it
// reports when it has evaluated a piece itself (with more threads than cores the others may take
// them all), and at the end.
TEST(ExpressionSampler, ReportsProgressOnTheCallingThread) {
    const GridShape s = grid({128, 128, 64});
    std::vector<float> out(s.num_vertices());
    for (int threads : {1, 3}) {
        std::vector<std::pair<int64_t, int64_t>> calls;
        bool elsewhere = false;
        const auto caller = std::this_thread::get_id();
        sample_expression(kExpressions[0], s, out.data(), threads, [&](int64_t done, int64_t total) {
            elsewhere = elsewhere || std::this_thread::get_id() != caller;
            calls.emplace_back(done, total);
        });
        EXPECT_FALSE(elsewhere);
        ASSERT_FALSE(calls.empty());
        for (size_t i = 1; i < calls.size(); ++i) EXPECT_LT(calls[i - 1].first, calls[i].first);
        EXPECT_EQ(calls.back(), std::pair(s.num_vertices(), s.num_vertices()));
        if (threads == 1) {
            EXPECT_EQ(calls.size(), 16u);  // every 65,536 vertices
        }
    }
}

// Column programs against muparser's bulk mode on the same arrays, over pairs of awkward
// values: signed zeros, subnormals, infinities, NaNs of both signs. Where a column holds a NaN
// the sampler asks muparser instead; elsewhere every bit must agree.
TEST(ExpressionColumns, EqualMuparserInBulkMode) {
    const std::vector<double> specials = {0.0, -0.0, 1.0, -1.0, 0.1, 3.0, -2.5, 1e-310, -1e-310, 1e308, -1e308,
                                          INFINITY, -INFINITY, NAN, -NAN};
    std::vector<double> a, b;
    for (double p : specials)
        for (double q : specials) a.push_back(p), b.push_back(q);
    const int n = static_cast<int>(a.size());
    for (const char* text : {"a+b", "a-b", "a*b", "a/b", "a*2+1", "(a*3-1)*2", "2*a+b/3", "a+a", "a*a", "a^3*b^4", "a<b", "a<=b",
                             "a>b", "a>=b", "a==b", "a!=b", "a&&b", "a||b", "-a*b", "sin(a)*b", "atan2(a,b)", "__id(a)*__id(b)+1"}) {
        mu::Parser parser;
        parser.DefineFun(kIdentityName, pass_identity, false);
        parser.DefineVar("a", a.data());
        parser.DefineVar("b", b.data());
        parser.SetExpr(text);
        parser.Eval();
        std::optional<ColumnProgram> program = ColumnProgram::compile(parser.GetByteCode(), {a.data(), b.data()}, n);
        ASSERT_TRUE(program) << text;
        std::vector<double> want(n);
        parser.Eval(want.data(), n);
        const double* got = program->run(n);
        for (int i = 0; i < n; ++i) {
            if (std::isnan(want[i])) {
                EXPECT_TRUE(std::isnan(got[i])) << text << " at " << a[i] << ", " << b[i];
            } else {
                EXPECT_EQ(std::bit_cast<uint64_t>(got[i]), std::bit_cast<uint64_t>(want[i])) << text << " at " << a[i] << ", " << b[i];
            }
        }
        EXPECT_EQ(holds_nan(got, n), std::any_of(want.begin(), want.end(), [](double v) { return std::isnan(v); })) << text;
    }
    for (const char* text : {"a^b", "a>0 ? a : b", "min(a,b)", "sum(a,b,a)"}) {
        mu::Parser parser;
        parser.DefineVar("a", a.data());
        parser.DefineVar("b", b.data());
        parser.SetExpr(text);
        parser.Eval();
        EXPECT_FALSE(ColumnProgram::compile(parser.GetByteCode(), {a.data(), b.data()}, n)) << text;
    }
}

}  // namespace
}  // namespace isohull::io_detail
