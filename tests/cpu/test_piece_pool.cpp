// The extractor's thread pool: every index of a pass exactly once, for any thread count, pass
// after pass; the first exception of a piece reaches the caller and the pool stays usable; a
// thread that cannot be started is an exception, not a terminated process.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <new>
#include <stdexcept>
#include <system_error>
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

// Run in a child process: caps the address space a few thread stacks above what the process
// holds, so that a pool of 4,096 threads stops starting after a few. Exits 0 when the
// constructor throws std::system_error, 2 when every thread started, 3 when the cap cannot be
// set, 4 on std::bad_alloc. A constructor that left its started threads running hung here, its
// condition variables destroyed under them (or, past that, std::terminate on their joinable
// std::threads): the alarm ends that.
[[noreturn]] void start_threads_past_the_cap() {
    alarm(30);
    long pages = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
        std::fclose(f);
    }
    rlimit stack{}, space{};
    if (pages <= 0 || getrlimit(RLIMIT_STACK, &stack) != 0 || getrlimit(RLIMIT_AS, &space) != 0) _exit(3);
    const auto page = static_cast<rlim_t>(sysconf(_SC_PAGESIZE));
    // glibc gives a thread RLIMIT_STACK's soft limit of stack, 2 MiB where that is unlimited.
    const rlim_t per_thread = (stack.rlim_cur == RLIM_INFINITY ? rlim_t(2) << 20 : stack.rlim_cur) + page;
    const rlim_t cap = std::min(static_cast<rlim_t>(pages) * page + 3 * per_thread + (rlim_t(16) << 20), space.rlim_max);
    const rlimit limit{cap, space.rlim_max};
    if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(3);
    try {
        PiecePool pool(4096);
    } catch (const std::system_error&) {
        _exit(0);
    } catch (const std::bad_alloc&) {
        _exit(4);
    }
    _exit(2);
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define ISOHULL_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ISOHULL_TEST_SANITIZED 1
#endif

TEST(PiecePool, AThreadThatCannotStartIsAnException) {
#ifdef ISOHULL_TEST_SANITIZED
    GTEST_SKIP() << "the sanitizers reserve more address space than the cap leaves";
#else
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_EXIT(start_threads_past_the_cap(), testing::ExitedWithCode(0), "");
#endif
}

}  // namespace
}  // namespace isohull
