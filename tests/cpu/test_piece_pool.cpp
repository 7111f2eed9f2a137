// The extractor's thread pool: every index of a pass exactly once, for any thread count, pass
// after pass; the first exception of a piece reaches the caller and the pool stays usable.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include <isohull/support/piece_pool.hpp>

namespace isohull {
namespace {

TEST(PiecePool, EveryIndexOnceInEveryPass) {
    for (int threads : {1, 2, 3, 8}) {
        PiecePool pool(threads);
        for (int64_t n : {0, 1, 5, 63, 64, 1000, 100003}) {
            std::vector<std::atomic<int>> seen(static_cast<size_t>(n));
            std::atomic<int> calling{0};
            pool.run(n, [&](int64_t b, int64_t e, bool calling_thread) {
                ASSERT_LE(b, e);
                for (int64_t i = b; i < e; ++i) seen[i]++;
                calling += calling_thread;
            });
            for (int64_t i = 0; i < n; ++i) ASSERT_EQ(seen[i].load(), 1) << "threads " << threads << " n " << n << " i " << i;
            if (n > 0 && threads == 1) {
                EXPECT_GT(calling.load(), 0);  // alone, the calling thread does it all
            }
        }
    }
}

TEST(PiecePool, ExceptionsReachTheCaller) {
    PiecePool pool(2);
    EXPECT_THROW(pool.run(1000, [](int64_t b, int64_t, bool) {
        if (b > 500) throw std::runtime_error("piece failed");
    }), std::runtime_error);
    std::atomic<int64_t> sum{0};
    pool.run(100, [&](int64_t b, int64_t e, bool) { sum += e - b; });
    EXPECT_EQ(sum.load(), 100);
}

}  // namespace
}  // namespace isohull
