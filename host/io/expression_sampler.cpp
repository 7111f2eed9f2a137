#include "expression_sampler.hpp"

#include <muParser.h>
#ifdef ISOHULL_IO_OPENMP
#include <omp.h>
#endif

#include <isohull/support/piece_pool.hpp>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "expression_columns.hpp"
#include "expression_plan.hpp"

namespace isohull::io_detail {
namespace {

constexpr int64_t kReportEvery = 65536;  // vertices between progress reports
// Points per bulk Eval, which compiles the expression on every call: enough to make that
// negligible, few enough that a worker's variables stay in the L2 cache.
constexpr int64_t kMaxBulk = 65536, kMinBulk = 4096, kBulkBytes = int64_t(4) << 20;
// Points per run of a column program, which compiles nothing: its columns stay in the L1 and L2
// caches (measured on the gyroid at 256^3, one thread: 8192 points 0.05 s, 65536 0.09 s).
constexpr int64_t kColumnChunk = 8192;

// GridShape::coordinate: origin + spacing * i, or a listed coordinate (the layers of a larger
// grid that expression_volume samples alone).
double coordinate(const GridShape& s, int a, int64_t i) { return s.coordinate(a, i); }

// Debian's muparser is built with OpenMP: every bulk Eval opens a team of omp_get_max_threads()
// threads, which beside the sampler's own threads oversubscribes the cores (on 2 cores a team of
// two was no faster than one even alone). Each thread that evaluates asks for teams of one; the
// calling thread gets its setting back.
#ifdef ISOHULL_IO_OPENMP
class OpenMpTeamsOfOne {
public:
    OpenMpTeamsOfOne() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
    ~OpenMpTeamsOfOne() { omp_set_num_threads(saved_); }
    OpenMpTeamsOfOne(const OpenMpTeamsOfOne&) = delete;
    OpenMpTeamsOfOne& operator=(const OpenMpTeamsOfOne&) = delete;
    static void on_this_thread() { omp_set_num_threads(1); }

private:
    int saved_;
};
#else
struct OpenMpTeamsOfOne {
    static void on_this_thread() {}
};
#endif

// The evaluation the sampler must equal: the reference for its check, and the way for
// expressions that assign, where a variable beyond the grid's axes keeps its value from one
// point to the next.
class PointByPoint {
public:
    explicit PointByPoint(const std::string& expression) {
        // muparser refuses an expression that ends in a sign ("x-": "Unexpected end of
        // expression") but for one after a comma ("1,-"), which it evaluates as the sign of
        // the previous result and a 0; the sampler's tree reads it otherwise (found by
        // tests/fuzz/fuzz_expression). Refused here with muparser's own words.
        // Control characters (a NUL, say, from Python) are skipped or end the text for muparser
        // and not for the tree: refused too.
        for (size_t i = 0; i < expression.size(); ++i) {
            const unsigned char ch = static_cast<unsigned char>(expression[i]);
            if ((ch < 0x20 && !std::isspace(ch)) || ch == 0x7f)
                throw mu::Parser::exception_type("Unexpected control character " + std::to_string(ch) + " at position " + std::to_string(i + 1));
        }
        const size_t last = expression.find_last_not_of(" \t\n\r\f\v");
        if (last != std::string::npos && (expression[last] == '-' || expression[last] == '+'))
            throw mu::Parser::exception_type("Unexpected end of expression at position " + std::to_string(expression.size() + 1));
        for (int a = 0; a < kMaxGridDim; ++a) parser_.DefineVar(kVariableNames[a], &var_[a]);
        parser_.SetExpr(expression);
        parser_.Eval();  // parse errors surface here
    }
    double at(const GridShape& s, const std::array<int64_t, kMaxGridDim>& i) {
        for (int a = 0; a < s.dim; ++a) var_[a] = coordinate(s, a, i[a]);
        return parser_.Eval();
    }
    bool assigns() const {
        const mu::ParserByteCode& code = parser_.GetByteCode();
        return std::any_of(code.GetBase(), code.GetBase() + code.GetSize(), [](const mu::SToken& t) { return t.Cmd == mu::cmASSIGN; });
    }
    std::vector<int> used_variables() const {
        const mu::varmap_type& names = parser_.GetUsedVar();
        std::vector<int> used;
        for (int a = 0; a < kMaxGridDim; ++a)
            if (names.count(kVariableNames[a])) used.push_back(a);
        return used;
    }

private:
    double var_[kMaxGridDim] = {};
    mu::Parser parser_;
};

// Vertices written, reported on the calling thread every kReportEvery or so and at the end,
// each count higher than the last (a rerun after a failed check reports nothing new until then).
class Progress {
public:
    Progress(const ReadProgress& report, int64_t total) : report_(report), total_(total) {}
    void add(int64_t n, bool calling_thread) {
        const int64_t done = written_.fetch_add(n) + n;
        if (calling_thread && (done >= next_ || done == total_)) report(done);
    }
    void restart() { written_ = 0; }
    void finish() { report(total_); }

private:
    void report(int64_t done) {
        if (!report_ || done <= reported_) return;
        report_(done, total_);
        reported_ = done;
        next_ = (done / kReportEvery + 1) * kReportEvery;
    }
    const ReadProgress& report_;
    const int64_t total_;
    std::atomic<int64_t> written_{0};
    int64_t reported_ = 0, next_ = kReportEvery;  // the calling thread's
};

void sample_point_by_point(PointByPoint& f, const GridShape& s, float* out, Progress& progress) {
    std::array<int64_t, kMaxGridDim> i{};
    const int64_t total = s.num_vertices();
    for (int64_t n = 0, counted = 0; n < total; ++n) {
        out[n] = static_cast<float>(f.at(s, i));
        for (int a = 0; a < s.dim && ++i[a] == s.size[a]; ++a) i[a] = 0;
        if ((n + 1) % kReportEvery == 0 || n + 1 == total) {
            progress.add(n + 1 - counted, true);
            counted = n + 1;
        }
    }
}

// A pass's sub-grid: its axes in order, with their sizes (one axis of size 1 for 0-D).
struct SubGrid {
    int n = 0;
    std::array<int, kMaxGridDim> axis{};
    std::array<int64_t, kMaxGridDim> size{};
    int64_t count = 1;
};

SubGrid sub_grid(const GridShape& s, AxisSet axes) {
    SubGrid g;
    g.size.fill(1);
    for (int a = 0; a < s.dim; ++a)
        if (axes >> a & 1) {
            g.axis[g.n] = a;
            g.size[g.n++] = s.size[a];
            g.count *= s.size[a];
        }
    return g;
}

// Where a pass variable's values come from: a table over some of the sub-grid's axes (the
// coordinates are a table over one axis), read at sum_j i_j * stride[j]; no data: zeros.
struct Source {
    const double* data = nullptr;
    std::array<int64_t, kMaxGridDim> stride{};
};

Source source_in(const SubGrid& g, const double* data, AxisSet axes, const GridShape& s) {
    Source src{data};
    for (int j = 0; j < g.n; ++j) {
        if (!(axes >> g.axis[j] & 1)) continue;
        src.stride[j] = 1;
        for (int b = 0; b < g.axis[j]; ++b)
            if (axes >> b & 1) src.stride[j] *= s.size[b];
    }
    return src;
}

struct Worker {
    mu::Parser parser;
    std::vector<std::vector<double>> values;  // one per pass variable
    std::vector<double> results;
    std::optional<ColumnProgram> columns;  // where the pass's bytecode is plain arithmetic

    // The values of points 0..n, from what fill() left in values.
    const double* evaluate(int64_t n) {
        if (columns)
            if (const double* r = columns->run(n); !holds_nan(r, n)) return r;
        parser.Eval(results.data(), static_cast<int>(n));
        return results.data();
    }
};

std::unique_ptr<Worker> make_worker(const Pass& pass, int64_t bulk, bool columns) {
    auto w = std::make_unique<Worker>();
    w->parser.DefineFun(kIdentityName, pass_identity, false);  // false: never folded away
    w->values.assign(pass.vars.size(), std::vector<double>(bulk, 0.0));
    std::vector<double*> arrays;
    for (size_t v = 0; v < pass.vars.size(); ++v) {
        arrays.push_back(w->values[v].data());
        w->parser.DefineVar(pass.vars[v].name, arrays.back());
    }
    w->results.resize(bulk);
    w->parser.SetExpr(pass.text);
    w->parser.Eval();  // compiles
    if (columns) w->columns = ColumnProgram::compile(w->parser.GetByteCode(), arrays, bulk);
    return w;
}

// The variables of the points start .. start+len of the sub-grid, a run along its first axis at
// a time.
void fill(Worker& w, const std::vector<Source>& sources, const SubGrid& g, int64_t start, int64_t len) {
    std::array<int64_t, kMaxGridDim> i{};
    for (int j = 0; j < g.n; ++j) {
        i[j] = start % g.size[j];
        start /= g.size[j];
    }
    for (int64_t k = 0; k < len;) {
        const int64_t run = std::min(len - k, g.size[0] - i[0]);
        for (size_t v = 0; v < sources.size(); ++v) {
            const Source& src = sources[v];
            if (!src.data) continue;
            int64_t base = 0;
            for (int j = 1; j < g.n; ++j) base += i[j] * src.stride[j];
            double* to = w.values[v].data() + k;
            if (src.stride[0])
                std::copy_n(src.data + base + i[0], run, to);
            else
                std::fill_n(to, run, src.data[base]);
        }
        k += run;
        i[0] += run;
        for (int j = 0; j + 1 < g.n && i[j] == g.size[j]; ++j) {
            i[j] = 0;
            ++i[j + 1];
        }
    }
}

// Runs plans on one pool: tables filled and freed in order, the field written with progress;
// without columns, muparser evaluates everything.
class Runner {
public:
    Runner(const GridShape& shape, int threads, float* out, Progress& progress)
        : shape_(shape), pool_(threads), out_(out), progress_(progress) {
        for (int a = 0; a < shape.dim; ++a) {
            coordinates_[a].resize(shape.size[a]);
            for (int64_t i = 0; i < shape.size[a]; ++i) coordinates_[a][i] = coordinate(shape, a, i);
        }
    }

    void run(const Plan& plan, bool columns) {
        columns_ = columns;
        tables_.assign(plan.tables.size(), {});
        std::vector<size_t> last_use(plan.tables.size(), 0);
        for (size_t p = 0; p < plan.passes.size(); ++p)
            for (const PassVar& v : plan.passes[p].vars)
                if (v.source == PassVar::Source::table) last_use[v.index] = p;
        for (size_t p = 0; p < plan.passes.size(); ++p) {
            const Pass& pass = plan.passes[p];
            if (pass.output >= 0) tables_[pass.output].assign(sub_grid(shape_, plan.tables[pass.output]).count, 0.0);
            run_pass(pass, plan);
            for (const PassVar& v : pass.vars)
                if (v.source == PassVar::Source::table && last_use[v.index] == p) std::vector<double>().swap(tables_[v.index]);
        }
    }

private:
    void run_pass(const Pass& pass, const Plan& plan) {
        const SubGrid g = sub_grid(shape_, pass.axes);
        std::vector<Source> sources;
        for (const PassVar& v : pass.vars) {
            if (v.source == PassVar::Source::zero)
                sources.push_back({});
            else if (v.source == PassVar::Source::axis)
                sources.push_back(source_in(g, coordinates_[v.index].data(), AxisSet(1) << v.index, shape_));
            else
                sources.push_back(source_in(g, tables_[v.index].data(), plan.tables[v.index], shape_));
        }
        const int64_t bytes_per_point = 8 * int64_t(pass.vars.size() + 1);
        const int64_t bulk = std::min(g.count, std::clamp(kBulkBytes / bytes_per_point, kMinBulk, kMaxBulk));
        double* table = pass.output >= 0 ? tables_[pass.output].data() : nullptr;
        std::mutex idle_m;
        std::vector<std::unique_ptr<Worker>> idle;  // parsers are not thread-safe: one per thread
        idle.push_back(make_worker(pass, bulk, columns_));
        const int64_t chunk = idle[0]->columns ? std::min(bulk, kColumnChunk) : bulk;
        pool_.run((g.count + chunk - 1) / chunk, [&](int64_t begin, int64_t end, bool calling_thread) {
            OpenMpTeamsOfOne::on_this_thread();
            std::unique_ptr<Worker> w;
            {
                std::lock_guard lock(idle_m);
                if (!idle.empty()) {
                    w = std::move(idle.back());
                    idle.pop_back();
                }
            }
            if (!w) w = make_worker(pass, bulk, columns_);
            for (int64_t c = begin; c < end; ++c) {
                const int64_t start = c * chunk, len = std::min(chunk, g.count - start);
                fill(*w, sources, g, start, len);
                const double* r = w->evaluate(len);
                if (table) {
                    std::copy_n(r, len, table + start);
                } else {
                    for (int64_t k = 0; k < len; ++k) out_[start + k] = static_cast<float>(r[k]);
                    progress_.add(len, calling_thread);
                }
            }
            std::lock_guard lock(idle_m);
            idle.push_back(std::move(w));
        });
    }

    const GridShape& shape_;
    PiecePool pool_;
    float* out_;
    Progress& progress_;
    std::array<std::vector<double>, kMaxGridDim> coordinates_;
    std::vector<std::vector<double>> tables_;
    bool columns_ = true;
};

// The field at the grid's corners and at a few hundred vertices spread by a fixed pseudo-random
// sequence, against the point-by-point evaluation: the net under the plan's reasoning.
bool matches_reference(const std::string& expression, const GridShape& s, const float* out) {
    PointByPoint reference(expression);
    std::array<int64_t, kMaxGridDim> i{};
    auto same = [&] {
        int64_t n = 0;
        for (int a = s.dim - 1; a >= 0; --a) n = n * s.size[a] + i[a];
        return std::bit_cast<uint32_t>(static_cast<float>(reference.at(s, i))) == std::bit_cast<uint32_t>(out[n]);
    };
    for (int c = 0; c < (1 << s.dim); ++c) {
        for (int a = 0; a < s.dim; ++a) i[a] = (c >> a & 1) ? s.size[a] - 1 : 0;
        if (!same()) return false;
    }
    uint64_t state = 0x9e3779b97f4a7c15;
    for (int k = 0; k < 256; ++k) {
        for (int a = 0; a < s.dim; ++a) {
            state = state * 6364136223846793005u + 1442695040888963407u;
            i[a] = static_cast<int64_t>((state >> 33) % static_cast<uint64_t>(s.size[a]));
        }
        if (!same()) return false;
    }
    return true;
}

}  // namespace

bool sample_one_way(const std::string& expression, const GridShape& shape, float* out, int threads, SampleWay way) {
    PointByPoint f(expression);
    const std::optional<Plan> plan =
        way == SampleWay::hoisted ? hoisted_plan(expression, shape) : std::optional(whole_plan(expression, shape, f.used_variables()));
    if (!plan || f.assigns()) return false;
    const ReadProgress none;
    Progress report(none, shape.num_vertices());
    OpenMpTeamsOfOne teams;
    Runner(shape, threads, out, report).run(*plan, way != SampleWay::whole_muparser_only);
    return true;
}

void sample_expression(const std::string& expression, const GridShape& shape, float* out, int threads, const ReadProgress& progress) {
    std::optional<PointByPoint> f;
    try {
        f.emplace(expression);
    } catch (const mu::Parser::exception_type& e) {
        throw std::runtime_error("--expr: " + e.GetMsg());
    }
    Progress report(progress, shape.num_vertices());
    if (f->assigns()) {
        sample_point_by_point(*f, shape, out, report);
        return report.finish();
    }
    OpenMpTeamsOfOne teams;
    Runner runner(shape, threads, out, report);
    const Plan whole = whole_plan(expression, shape, f->used_variables());
    const std::optional<Plan> hoisted = hoisted_plan(expression, shape);
    try {
        runner.run(hoisted ? *hoisted : whole, true);
        if (matches_reference(expression, shape, out)) return report.finish();
    } catch (const mu::ParserError&) {  // a pass muparser refuses: the plan is wrong, not the expression
    }
    // Never seen: muparser alone, in bulk mode, which evaluates as it does point by point.
    report.restart();
    runner.run(whole, false);
    report.finish();
}

}  // namespace isohull::io_detail
