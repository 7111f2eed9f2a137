#include "table_command.hpp"

#include <gmpxx.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <vector>

#include <isohull/core/memory_budget.hpp>
#include <isohull/support/atomic_write.hpp>
#include <isohull/support/clock.hpp>
#include <isohull/tables/patch.hpp>
#include <isohull/tables/polytope.hpp>
#include <isohull/tables/table.hpp>
#include "progress.hpp"

#include "parse.hpp"

namespace isohull::cli {

using namespace isohull::tables;

namespace {

struct TableArgs {
    std::string polytope;
    int dim = 0;
    std::string vertices;
    std::string out;
    std::string json;
    bool stats = false;
    uint64_t sample = 0;
    uint64_t seed = 1;
    std::string entries;
    bool pure_hull = false;
    int threads = 1;
    bool quiet = false;
};

using Labeling = std::vector<uint64_t>;

std::string decimal(const Labeling& l) {
    if (l.size() == 1) return std::to_string(l[0]);
    mpz_class v = 0;
    for (size_t w = l.size(); w-- > 0;) {
        v <<= 64;
        v += mpz_class(std::to_string(l[w]));
    }
    return v.get_str();
}

Labeling parse_labeling(const std::string& text, uint32_t vertices) {
    mpz_class v;
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || v.set_str(text, 10) != 0)
        throw std::invalid_argument("--entries: '" + text + "' is not a decimal labeling");
    if (mpz_sizeinbase(v.get_mpz_t(), 2) > vertices && v != 0)
        throw std::invalid_argument("--entries: labeling " + text + " needs more than the polytope's " + std::to_string(vertices) + " vertex bits");
    Labeling l((vertices + 63) / 64, 0);
    for (size_t w = 0; w < l.size(); ++w) {
        mpz_class word = v & mpz_class("18446744073709551615");
        l[w] = std::stoull(word.get_str());
        v >>= 64;
    }
    return l;
}

// "x,y,z;x,y,z;..." into a coordinate list.
std::vector<int64_t> parse_vertices(const std::string& text, int dim) {
    std::vector<int64_t> coords;
    std::stringstream points(text);
    std::string point;
    size_t index = 0;
    while (std::getline(points, point, ';')) {
        std::stringstream cs(point);
        std::string c;
        int n = 0;
        while (std::getline(cs, c, ',')) {
            size_t used = 0;
            long long value = 0;
            try {
                value = std::stoll(c, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used == 0 || c.find_first_not_of(" ", used) != std::string::npos)
                throw std::invalid_argument("--vertices: vertex " + std::to_string(index) + " has a non-integer coordinate '" + c + "'");
            coords.push_back(value);
            ++n;
        }
        if (n != dim)
            throw std::invalid_argument("--vertices: vertex " + std::to_string(index) + " has " + std::to_string(n) + " coordinates, expected " +
                                        std::to_string(dim));
        ++index;
    }
    return coords;
}

void write_simplices(std::ostream& out, const Patch& p) {
    out << '[';
    for (size_t s = 0; s < p.size(); ++s) {
        out << (s ? ",[" : "[");
        for (int j = 0; j < p.dim; ++j) out << (j ? "," : "") << p.simplex(s)[j];
        out << ']';
    }
    out << ']';
}

void write_polytope_json(std::ostream& out, const Polytope& poly, bool pure) {
    out << "{\"polytope\":\"" << kind_name(poly.kind) << "\",\"dim\":" << poly.dim << ",\"pure_hull\":" << (pure ? "true" : "false")
        << ",\n\"vertices\":[";
    for (uint32_t v = 0; v < poly.num_vertices(); ++v) {
        out << (v ? ",[" : "[");
        for (int j = 0; j < poly.dim; ++j) out << (j ? "," : "") << poly.vertex(v)[j];
        out << ']';
    }
    out << "],\n\"edges\":[";
    for (size_t e = 0; e < poly.edges.size(); ++e) out << (e ? ",[" : "[") << poly.edges[e].first << ',' << poly.edges[e].second << ']';
    out << "],\n\"entries\":";
}

struct Summary {
    uint64_t entries = 0, simplices = 0, max = 0;
    void add(size_t n) {
        ++entries;
        simplices += n;
        max = std::max<uint64_t>(max, n);
    }
};

void print_stats(const Polytope& poly, bool pure, const Summary& s, double seconds, const std::string& extra) {
    std::printf("{\"polytope\":\"%s\",\"dim\":%d,\"pure_hull\":%s,\"vertices\":%u,\"edges\":%zu,\"entries\":%llu,"
                "\"simplices_total\":%llu,\"max_simplices\":%llu,\"mean_simplices\":%.6f,\"seconds\":%.6f%s}\n",
                std::string(kind_name(poly.kind)).c_str(), poly.dim, pure ? "true" : "false", poly.num_vertices(), poly.edges.size(),
                static_cast<unsigned long long>(s.entries), static_cast<unsigned long long>(s.simplices), static_cast<unsigned long long>(s.max),
                s.entries ? static_cast<double>(s.simplices) / s.entries : 0.0, seconds, extra.c_str());
}

Summary summarize(const Table& t) {
    Summary s;
    for (uint64_t l = 0; l < t.num_entries(); ++l) s.add(t.simplex_count(l));
    return s;
}

// The whole table as JSON, written into a stream.
std::function<void(std::ostream&)> full_json(const Polytope& poly, const Table& t) {
    return [&poly, &t](std::ostream& out) {
        write_polytope_json(out, poly, t.pure_hull());
        out << "[\n";
        for (uint64_t l = 0; l < t.num_entries(); ++l) {
            if (l) out << ",\n";
            write_simplices(out, t.entry(l));
        }
        out << "\n]}\n";
    };
}

// --out and --json, either or both: both or neither are written.
void write_table_files(const std::string& out, const std::string& json, const Polytope& poly, const Table& t) {
    std::vector<std::pair<std::string, std::function<void(std::ostream&)>>> files;
    if (!out.empty())
        files.emplace_back(out, [&t](std::ostream& o) { o.write(reinterpret_cast<const char*>(t.bytes().data()), static_cast<std::streamsize>(t.bytes().size())); });
    if (!json.empty()) files.emplace_back(json, full_json(poly, t));
    if (!files.empty()) write_files_atomically(files);
}

Polytope requested_polytope(const TableArgs& a) {
    const PolytopeKind kind = parse_kind(a.polytope);
    if (kind == PolytopeKind::custom && a.vertices.empty()) throw std::invalid_argument("a custom polytope needs --vertices");
    if (kind != PolytopeKind::custom && !a.vertices.empty()) throw std::invalid_argument("--vertices is only for the custom polytope");
    check_offered_dim(kind, a.dim);
    return kind == PolytopeKind::custom ? make_custom_polytope(a.dim, parse_vertices(a.vertices, a.dim)) : make_polytope(kind, a.dim);
}

void run_full_table(const TableArgs& a, const Polytope& poly, const PatchGenerator& gen) {
    const uint32_t n = poly.num_vertices();
    if (n > kMaxTabulatedVertices)
        throw std::invalid_argument(poly.description() + " has 2^" + std::to_string(n) +
                                    " labelings, too many to tabulate: use --sample N or --entries L1,L2,...");
    Progress progress("table " + poly.description(), a.quiet);
    const auto t0 = std::chrono::steady_clock::now();
    Table t = build_table(gen, a.threads, [&](uint64_t done, uint64_t total) { progress(done, total); });
    const double seconds = seconds_since(t0);
    write_table_files(a.out, a.json, poly, t);
    if (a.stats) print_stats(poly, a.pure_hull, summarize(t), seconds, ",\"threads\":" + std::to_string(a.threads));
    else if (a.out.empty() && a.json.empty())
        std::fprintf(stderr, "isohull: generated %llu entries; nothing written (give --out, --json or --stats)\n",
                     static_cast<unsigned long long>(t.num_entries()));
}

// The labelings of --entries (parsed up front: a bad one fails before any work), or --sample N
// random ones, made one at a time: a million samples need no more memory than one.
class RequestedLabelings {
public:
    RequestedLabelings(const TableArgs& a, uint32_t vertices) : a_(a), vertices_(vertices), rng_(a.seed) {
        std::stringstream list(a.entries);
        std::string item;
        while (!a.entries.empty() && std::getline(list, item, ',')) listed_.push_back(parse_labeling(item, vertices));
    }
    uint64_t count() const { return a_.entries.empty() ? a_.sample : listed_.size(); }
    // The next labeling into l; false after the last.
    bool next(Labeling& l) {
        if (done_ == count()) return false;
        if (!a_.entries.empty()) {
            l = listed_[done_++];
            return true;
        }
        l.assign((vertices_ + 63) / 64, 0);
        for (auto& w : l) w = rng_();
        if (vertices_ % 64) l.back() &= (uint64_t(1) << (vertices_ % 64)) - 1;
        ++done_;
        return true;
    }

private:
    const TableArgs& a_;
    uint32_t vertices_;
    std::mt19937_64 rng_;
    std::vector<Labeling> listed_;
    uint64_t done_ = 0;
};

// Each requested labeling's patch, into the summary and, with `json`, written there as it is
// made (a labeling sampled twice is written once). Returns the seconds spent making patches.
double make_entries(const TableArgs& a, const Polytope& poly, const PatchGenerator& gen, Summary& s, std::ostream* json) {
    RequestedLabelings labelings(a, poly.num_vertices());
    // The labelings written, to skip repeats: at most one per distinct labeling.
    const uint64_t distinct = poly.num_vertices() >= 63 ? labelings.count() : std::min<uint64_t>(labelings.count(), uint64_t(1) << poly.num_vertices());
    if (json) check_memory(distinct * 96, "--json's index of " + std::to_string(distinct) + " labelings");
    std::unordered_set<std::string> seen;
    Progress progress("entries of " + poly.description(), a.quiet);
    if (json) {
        write_polytope_json(*json, poly, a.pure_hull);
        *json << "{\n";
    }
    double seconds = 0;
    Labeling l;
    for (uint64_t done = 0; labelings.next(l);) {
        const auto t0 = std::chrono::steady_clock::now();
        const Patch p = gen.patch(l);
        seconds += seconds_since(t0);
        s.add(p.size());
        progress(++done, labelings.count());
        if (!json) continue;
        std::string key = decimal(l);
        if (!seen.insert(key).second) continue;
        *json << (seen.size() == 1 ? "" : ",\n") << '"' << key << "\":";
        write_simplices(*json, p);
    }
    if (json) *json << "\n}}\n";
    return seconds;
}

void run_entries(const TableArgs& a, const Polytope& poly, const PatchGenerator& gen) {
    if (!a.out.empty()) throw std::invalid_argument("--out writes a full table: not with --sample or --entries");
    if (!a.stats && a.json.empty()) throw std::invalid_argument("--sample and --entries need --stats or --json");
    Summary s;
    double seconds = 0;
    if (a.json.empty()) seconds = make_entries(a, poly, gen, s, nullptr);
    else write_file_atomically(a.json, [&](std::ostream& out) { seconds = make_entries(a, poly, gen, s, &out); });
    if (a.stats) {
        char extra[160];
        std::snprintf(extra, sizeof extra, ",\"seconds_per_entry\":%.9f,\"sampled\":%s", s.entries ? seconds / static_cast<double>(s.entries) : 0.0,
                      a.sample ? "true" : "false");
        std::string more = extra;
        if (a.sample) more += ",\"seed\":" + std::to_string(a.seed);
        print_stats(poly, a.pure_hull, s, seconds, more);
    }
}

void run_table(const TableArgs& a) {
    if (a.sample && !a.entries.empty()) throw std::invalid_argument("--sample and --entries exclude each other");
    const Polytope poly = requested_polytope(a);
    const PatchGenerator gen(poly, PatchOptions{.pure_hull = a.pure_hull});
    if (!a.sample && a.entries.empty()) run_full_table(a, poly, gen);
    else run_entries(a, poly, gen);
}

void run_table_info(const std::string& file, const std::string& json) {
    Table t = Table::load(file);
    Polytope poly;
    try {
        poly = t.polytope();
    } catch (const std::exception& e) {
        throw TableError(file + ": " + e.what());
    }
    write_table_files("", json, poly, t);
    std::string extra = ",\"file\":\"";
    for (char c : file) {
        if (c == '"' || c == '\\') extra += '\\';
        extra += c;
    }
    extra += "\",\"version\":" + std::to_string(t.header().version);
    print_stats(poly, t.pure_hull(), summarize(t), 0.0, extra);
}

}  // namespace

void add_table_commands(CLI::App& app) {
    auto args = std::make_shared<TableArgs>();
    CLI::App* table = app.add_subcommand("table", "Generate the canonical isosurface table of a convex polytope");
    table->footer(
        "\nA labeling is a bit set over the polytope's vertices: bit v set means vertex v is positive\n"
        "(value >= isovalue). Each entry lists the patch's (d-1)-simplices as polytope edge indices,\n"
        "oriented so that the normal points towards the negative vertices.\n"
        "Polytopes: cube [0,2]^d; simplex conv(0, 2e_i); pyramid over [0,2]^(d-1) with apex (1,..,1,2);\n"
        "prism (d-1)-simplex x [0,2]; custom from --vertices.\n"
        "Examples:\n"
        "  isohull table cube 4 --out cube4.ihtb --json cube4.json --stats\n"
        "  isohull table cube 5 --stats --sample 1000\n"
        "  isohull table cube 6 --json entries.json --entries 1,4294967296\n"
        "  isohull table custom 2 --vertices '0,0;4,0;4,2;0,2;2,3' --stats");
    table->add_option("POLYTOPE", args->polytope, "cube | simplex | pyramid | prism | custom")->required();
    table->add_option("DIM", args->dim, "dimension (1 to 16; cube 1 to 12)")->required();
    table->add_option("--vertices", args->vertices, "custom polytope's integer vertices, 'x,y,..;x,y,..;...' (at most 64)");
    table->add_option("--out", args->out, "write the full table in isohull's binary format (.ihtb)")->check(file_name_given());
    table->add_option("--json", args->json, "write the table (or the chosen entries) as JSON")->check(file_name_given());
    table->add_flag("--stats", args->stats, "print a JSON summary on stdout (with the generation time in seconds)");
    table->add_option("--sample", args->sample, "evaluate N random labelings instead of the full table (the way for cube 5 and up)")
        ->transform(whole_number(1, uint64_t(1) << 32));
    table->add_option("--seed", args->seed, "random seed for --sample")->capture_default_str()->check(unsigned_digits());
    table->add_option("--entries", args->entries, "evaluate only these labelings (decimal, comma separated); JSON keyed by labeling");
    table->add_flag("--pure-hull", args->pure_hull, "no exception for the cube's opposite-corner labelings (see README)");
    table->add_option("--threads", args->threads, "threads for a full table (the output does not depend on it)")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    table->add_flag("--quiet", args->quiet, "no progress on stderr");
    table->callback([args] { run_table(*args); });

    auto file = std::make_shared<std::string>();
    auto json = std::make_shared<std::string>();
    CLI::App* info = app.add_subcommand("table-info", "Check a binary table file and print its summary as JSON");
    info->add_option("FILE", *file, "table written by 'isohull table --out'")->required();
    info->add_option("--json", *json, "also write the table as JSON")->check(file_name_given());
    info->callback([file, json] { run_table_info(*file, *json); });
}

}  // namespace isohull::cli
