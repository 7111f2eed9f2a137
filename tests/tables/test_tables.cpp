// Table totals (the reference implementation's and the Modified Marching Cubes table's),
// the built-in tables, the binary format and the lazy table.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <thread>

#include <isohull/tables/builtin.hpp>
#include <isohull/tables/table.hpp>
#include "patch_checks.hpp"

namespace isohull::tables {
namespace {

struct Totals {
    uint64_t simplices = 0, max = 0;
};

Totals totals(const Table& t) {
    Totals r;
    for (uint64_t l = 0; l < t.num_entries(); ++l) {
        r.simplices += t.simplex_count(l);
        r.max = std::max<uint64_t>(r.max, t.simplex_count(l));
    }
    return r;
}



TEST(Tables, Cube3MatchesModifiedMarchingCubes) {
    const Totals def = totals(builtin_cube_table(3));
    EXPECT_EQ(def.simplices, 820u);
    EXPECT_EQ(def.max, 5u);
    const Totals pure = totals(builtin_cube_table(3, true));
    EXPECT_EQ(pure.simplices, 836u);
    EXPECT_EQ(pure.max, 6u);
}

TEST(Tables, Cube4MatchesReferenceTable) {
    const Table& def = builtin_cube_table(4);
    EXPECT_EQ(def.num_entries(), 65536u);
    const Totals t = totals(def);
    EXPECT_EQ(t.simplices, 856864u);
    EXPECT_EQ(t.max, 26u);
    EXPECT_NEAR(static_cast<double>(t.simplices) / 65536.0, 13.0747, 5e-5);
    const Table& pure = builtin_cube_table(4, true);
    EXPECT_EQ(totals(pure).simplices, 856960u);
    // Only the 8 opposite-corner entries differ: 2 corner pieces instead of a 14-tetrahedron tube.
    int differing = 0;
    for (uint64_t l = 0; l < 65536; ++l) {
        if (def.entry(l) == pure.entry(l)) continue;
        ++differing;
        EXPECT_EQ(std::popcount(l), 2) << l;
        EXPECT_EQ(def.simplex_count(l), 2u) << l;
        EXPECT_EQ(pure.simplex_count(l), 14u) << l;
    }
    EXPECT_EQ(differing, 8);
}

TEST(Tables, OppositePairsTakeTheirComplementsPatchFlipped) {
    for (int d = 2; d <= 4; ++d) {
        PatchGenerator gen(make_cube(d));
        PatchGenerator pure(make_cube(d), PatchOptions{true});
        const uint32_t n = 1u << d;
        int count = 0;
        for (uint32_t v = 0; v < n; ++v) {
            const uint64_t l = (uint64_t(1) << v) | (uint64_t(1) << (v ^ (n - 1)));
            if (v > (v ^ (n - 1))) continue;
            ++count;
            ASSERT_TRUE(gen.takes_complement({&l, 1}));
            const uint64_t complement = ((n == 64 ? 0 : (uint64_t(1) << n)) - 1) & ~l;
            Patch expected = pure.patch(complement);
            for (size_t s = 0; s < expected.size(); ++s) std::swap(expected.edges[s * d + d - 2], expected.edges[s * d + d - 1]);
            EXPECT_EQ(gen.patch(l), expected) << "cube " << d << " labeling " << l;
        }
        EXPECT_EQ(count, 1 << (d - 1));
    }
}

TEST(Tables, BuiltinTablesEqualFreshGeneration) {
    for (int d = 1; d <= 4; ++d)
        for (bool pure : {false, true}) {
            const Table fresh = build_table(PatchGenerator(make_cube(d), PatchOptions{pure}), 2);
            const Table& builtin = builtin_cube_table(d, pure);
            ASSERT_EQ(fresh.bytes().size(), builtin.bytes().size());
            EXPECT_EQ(std::memcmp(fresh.bytes().data(), builtin.bytes().data(), fresh.bytes().size()), 0) << d << pure;
            EXPECT_EQ(builtin.pure_hull(), pure);
            // Parsed without the body's checks (view_prechecked), which the image passes.
            EXPECT_NO_THROW(Table::view(builtin_cube_table_image(d, pure))) << d << pure;
        }
    EXPECT_THROW(builtin_cube_table(5), std::invalid_argument);
}

// Tables are built with patches(), which walks the labelings' candidate sets as a trie and
// rolls the hull back to marks between branches; every entry must equal patch() computed alone.
TEST(Tables, SharedPrefixEntriesEqualSingleEntries) {
    for (bool pure : {false, true}) {
        const PatchGenerator gen(make_cube(4), PatchOptions{pure});
        const Table& t = builtin_cube_table(4, pure);
        for (uint64_t l = 0; l < t.num_entries(); ++l) ASSERT_EQ(t.entry(l), gen.patch(l)) << l;
    }
    for (const Polytope& p : {make_simplex(7), make_pyramid(4), make_prism(4), make_custom_polytope(2, {0, 0, 4, 0, 4, 2, 0, 2, 2, 3})}) {
        const PatchGenerator gen(p);
        const Table t = build_table(gen, 2);
        for (uint64_t l = 0; l < t.num_entries(); ++l) ASSERT_EQ(t.entry(l), gen.patch(l)) << p.description() << " " << l;
        std::vector<uint64_t> some = {5, 3, 5, 0, t.num_entries() - 1, 6};
        const auto batch = gen.patches(some);
        for (size_t i = 0; i < some.size(); ++i) EXPECT_EQ(batch[i], gen.patch(some[i]));
    }
    // Cube 5 (a pencil for each new facet's plane): labelings that share many levels, the
    // opposite-corner ones and repeats, in one batch.
    const PatchGenerator gen(make_cube(5));
    std::mt19937_64 rng(7);
    std::vector<uint64_t> batch_labelings;
    for (int i = 0; i < 600; ++i) {
        const uint64_t common = rng() & 0xffff;
        for (int j = 0; j < 3; ++j) batch_labelings.push_back(common | ((rng() & 0xffff) << 16));
    }
    batch_labelings.insert(batch_labelings.end(), {0, 0xffffffffu, 1u | (1u << 31), batch_labelings[5], batch_labelings[5]});
    const auto batch = gen.patches(batch_labelings);
    for (size_t i = 0; i < batch_labelings.size(); ++i) ASSERT_EQ(batch[i], gen.patch(batch_labelings[i])) << batch_labelings[i];
}

TEST(Tables, ThreadCountDoesNotChangeTheTable) {
    const PatchGenerator gen(make_prism(4));
    const Table one = build_table(gen, 1), three = build_table(gen, 3);
    ASSERT_EQ(one.bytes().size(), three.bytes().size());
    EXPECT_EQ(std::memcmp(one.bytes().data(), three.bytes().data(), one.bytes().size()), 0);
}

// The build's work units run on the shared thread pool: progress is reported from the calling
// thread only, never decreasing, and an exception thrown there reaches build_table's caller.
TEST(Tables, BuildReportsProgressOnTheCallingThreadAndPassesExceptionsOn) {
    const PatchGenerator gen(make_cube(4));
    const auto caller = std::this_thread::get_id();
    uint64_t last = 0;
    bool elsewhere = false, wrong = false;
    const Table t = build_table(gen, 3, [&](uint64_t done, uint64_t total) {
        elsewhere |= std::this_thread::get_id() != caller;
        wrong |= done <= last || done > total || total != 65536;
        last = done;
    });
    EXPECT_FALSE(elsewhere);
    EXPECT_FALSE(wrong);
    const Table& builtin = builtin_cube_table(4);
    ASSERT_EQ(t.bytes().size(), builtin.bytes().size());
    EXPECT_EQ(std::memcmp(t.bytes().data(), builtin.bytes().data(), t.bytes().size()), 0);

    uint64_t one_thread_last = 0;
    const Table prism = build_table(PatchGenerator(make_prism(4)), 1, [&](uint64_t done, uint64_t) { one_thread_last = done; });
    EXPECT_EQ(one_thread_last, prism.num_entries());  // one thread: every unit is the caller's
    // One thread, so that the throwing report surely runs (with more, the workers could take
    // every piece); exceptions from the pool's other threads are PiecePool's tests.
    EXPECT_THROW(build_table(gen, 1, [](uint64_t, uint64_t) { throw std::runtime_error("stop"); }), std::runtime_error);
}

TEST(Tables, OtherPolytopesTabulate) {
    for (int d = 1; d <= 10; ++d) {
        const Table t = build_table(PatchGenerator(make_simplex(d)), 2);
        EXPECT_EQ(t.num_entries(), uint64_t(1) << (d + 1));
        EXPECT_EQ(t.simplex_count(0), 0u);
        EXPECT_EQ(t.simplex_count(t.num_entries() - 1), 0u);
        EXPECT_EQ(t.simplex_count(1), 1u);  // one positive vertex: one simplex around it
        EXPECT_EQ(t.polytope().coords, make_simplex(d).coords);
    }
    EXPECT_EQ(build_table(PatchGenerator(make_pyramid(4))).num_entries(), 512u);
    EXPECT_THROW(build_table(PatchGenerator(make_cube(5))), std::invalid_argument);
}

class TableFiles : public ::testing::Test {
protected:
    std::filesystem::path dir = std::filesystem::temp_directory_path() / ("isohull-tables-" + std::to_string(::getpid()));
    void SetUp() override { std::filesystem::create_directories(dir); }
    void TearDown() override { std::filesystem::remove_all(dir); }
    std::string write(const std::string& name, std::span<const std::byte> bytes) {
        const auto p = (dir / name).string();
        std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        return p;
    }
    static std::string error_of(const std::string& path) {
        try {
            Table::load(path);
        } catch (const TableError& e) {
            return e.what();
        }
        return "";
    }
};

TEST_F(TableFiles, SaveAndLoadRoundTrip) {
    const Table& t = builtin_cube_table(3);
    const auto path = (dir / "cube3.ihtb").string();
    t.save(path);
    const Table loaded = Table::load(path);
    for (uint64_t l = 0; l < 256; ++l) EXPECT_EQ(loaded.entry(l), t.entry(l));
    EXPECT_EQ(loaded.header().version, kTableFormatVersion);
    for (const auto& e : std::filesystem::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "cube3.ihtb");  // no temporaries left
}

TEST_F(TableFiles, MalformedFilesGiveOneLineErrors) {
    const auto good = builtin_cube_table(3).bytes();
    std::vector<std::byte> b(good.begin(), good.end());

    EXPECT_NE(error_of((dir / "missing.ihtb").string()).find("cannot open"), std::string::npos);
    const std::string truncated = error_of(write("truncated.ihtb", std::span(b).first(b.size() - 10)));
    EXPECT_NE(truncated.find("truncated"), std::string::npos) << truncated;
    EXPECT_NE(error_of(write("short.ihtb", std::span(b).first(20))).find("truncated"), std::string::npos);

    auto version = b;
    version[8] = std::byte{7};
    const std::string v = error_of(write("version.ihtb", version));
    EXPECT_NE(v.find("unsupported table version 7"), std::string::npos) << v;

    auto corrupt = b;
    corrupt[b.size() - 8] ^= std::byte{1};
    const std::string c = error_of(write("corrupt.ihtb", corrupt));
    EXPECT_NE(c.find("checksum"), std::string::npos) << c;
    EXPECT_NE(c.find("corrupt.ihtb"), std::string::npos) << c;

    auto magic = b;
    magic[0] = std::byte{'X'};
    EXPECT_NE(error_of(write("magic.ihtb", magic)).find("not an isohull table"), std::string::npos);

    auto longer = b;
    longer.push_back(std::byte{0});
    EXPECT_NE(error_of(write("long.ihtb", longer)).find("expected"), std::string::npos);

    // A header claiming an absurd table is refused before anything large is allocated.
    auto huge = b;
    const uint64_t entries = uint64_t(1) << 40;
    std::memcpy(huge.data() + 32, &entries, 8);
    const std::string huge_path = write("huge.ihtb", huge);
    EXPECT_EQ(error_of(huge_path), huge_path + ": bad entry count 1099511627776 for 8 vertices");

    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        const std::string msg = error_of(e.path().string());
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
}

TEST(LazyTables, MatchFullTablesAndShareEntriesAcrossThreads) {
    LazyTable lazy(PatchGenerator(make_cube(4)));
    const Table& full = builtin_cube_table(4);
    std::vector<std::thread> threads;
    std::atomic<int> mismatches{0};
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            std::mt19937_64 rng(t);
            for (int i = 0; i < 3000; ++i) {
                const uint64_t l = rng() % 2048;  // overlapping labelings: concurrent first uses
                if (!(lazy.entry(l) == full.entry(l))) ++mismatches;
            }
        });
    for (auto& t : threads) t.join();
    EXPECT_EQ(mismatches.load(), 0);
    EXPECT_LE(lazy.cached_entries(), 2048u);
    const Patch* first = &lazy.entry(5);
    EXPECT_EQ(first, &lazy.entry(5));  // memoized: the same object
}

TEST(LazyTables, Cube5And6EntriesAreValid) {
    for (int d : {5, 6}) {
        LazyTable lazy(PatchGenerator(make_cube(d)));
        const Polytope cube = make_cube(d);
        std::mt19937_64 rng(d);
        for (int i = 0; i < 20; ++i) {
            uint64_t l = rng();
            if (d == 5) l &= 0xffffffffu;
            EXPECT_EQ(testing::check_patch(cube, {&l, 1}, lazy.entry(l)), "") << d << " " << l;
        }
        EXPECT_EQ(lazy.cached_entries(), 20u);
    }
    EXPECT_THROW(LazyTable(PatchGenerator(make_cube(7))), std::invalid_argument);
    // Labelings with bits beyond the last vertex are refused, not misread.
    const PatchGenerator cube3(make_cube(3));
    EXPECT_THROW(cube3.patch(256), std::invalid_argument);
    const uint64_t words[2] = {1, 2};
    EXPECT_THROW(PatchGenerator(make_cube(7)).patch(std::span<const uint64_t>(words, 1)), std::invalid_argument);
    EXPECT_THROW(cube3.patches(std::vector<uint64_t>{1, 512}), std::invalid_argument);
}

// The 5D and 6D cell tables' entries are filled by the extraction's threads as cells need
// them: threads asking for the same new entries at once get one object each, equal to a serial
// generation (the ThreadSanitizer run of .ci/sanitizers runs this).
TEST(LazyTables, Cube5And6EntriesBuiltConcurrently) {
    for (int d : {5, 6}) {
        const PatchGenerator gen(make_cube(d));
        LazyTable lazy(PatchGenerator(make_cube(d)));
        std::mt19937_64 rng(d + 100);
        std::vector<uint64_t> labelings(6);
        for (auto& l : labelings) l = d == 5 ? rng() & 0xffffffffu : rng();
        std::vector<std::vector<const Patch*>> got(3);
        std::vector<std::thread> threads;
        for (int t = 0; t < 3; ++t)
            threads.emplace_back([&, t] {
                for (size_t i = 0; i < labelings.size(); ++i) got[t].push_back(&lazy.entry(labelings[(i + t) % labelings.size()]));
            });
        for (auto& t : threads) t.join();
        EXPECT_EQ(lazy.cached_entries(), labelings.size());
        for (size_t i = 0; i < labelings.size(); ++i) {
            const Patch* p = &lazy.entry(labelings[i]);
            EXPECT_EQ(*p, gen.patch(labelings[i])) << d << "D " << labelings[i];
            for (int t = 0; t < 3; ++t) EXPECT_EQ(got[t][(i + labelings.size() - t) % labelings.size()], p) << d << "D thread " << t;
        }
    }
}

}  // namespace
}  // namespace isohull::tables
