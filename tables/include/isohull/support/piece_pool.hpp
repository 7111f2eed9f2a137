// The one thread pool of the project, used by every layer (the CPU extractor's passes, the
// full-table build). Threads are started once per pool and kept between runs: an extraction's
// passes follow each other within milliseconds, and starting a thread costs tens of
// microseconds on this kind of machine. Each run goes over [0, n) in pieces that the threads,
// the calling one included, take in turn: the work is uneven (after row skipping it sits in
// few rows; table entries differ widely in cost), which fixed ranges per thread would leave to
// one of them.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace isohull {

class PiecePool {
public:
    // Throws what starting a thread throws (std::system_error when the system refuses one), after
    // stopping the threads already started.
    explicit PiecePool(int threads) : threads_(std::max(threads, 1)) {
        try {
            for (int t = 1; t < threads_; ++t) workers_.emplace_back([this] { work(); });
        } catch (...) {
            stop();
            throw;
        }
    }
    ~PiecePool() { stop(); }
    PiecePool(const PiecePool&) = delete;
    PiecePool& operator=(const PiecePool&) = delete;

    // A thread for every `per_thread` units of work, at most `requested`, at least one: a small
    // job is done before more threads would have started.
    static int threads_for(int64_t requested, int64_t work, int64_t per_thread = 1) {
        return static_cast<int>(std::clamp<int64_t>(requested, 1, std::max<int64_t>(1, work / per_thread)));
    }

    // Runs body(begin, end, calling_thread) over [0, n) in pieces (32 per thread) and returns
    // when all are done; rethrows the first exception a piece threw.
    template <class Body>
    void run(int64_t n, const Body& body) {
        if (n <= 0) return;
        const int64_t pieces = std::min<int64_t>(n, int64_t(threads_) * 32);
        std::atomic<int64_t> next{0};
        std::exception_ptr failure;
        std::mutex failure_m;
        auto job = [&](bool calling_thread) {
            try {
                for (int64_t p; (p = next.fetch_add(1)) < pieces;) body(n * p / pieces, n * (p + 1) / pieces, calling_thread);
            } catch (...) {
                std::lock_guard lock(failure_m);
                if (!failure) failure = std::current_exception();
                next = pieces;
            }
        };
        if (workers_.empty()) {
            job(true);
        } else {
            {
                std::lock_guard lock(m_);
                job_ = job;
                busy_ = static_cast<int>(workers_.size());
                generation_.fetch_add(1, std::memory_order_release);
            }
            wake_.notify_all();
            job(true);
            spin_while([&] { return busy_.load(std::memory_order_acquire) != 0; });
            std::unique_lock lock(m_);
            done_.wait(lock, [&] { return busy_ == 0; });
            job_ = nullptr;
        }
        if (failure) std::rethrow_exception(failure);
    }

private:
    void stop() {
        {
            std::lock_guard lock(m_);
            stop_ = true;
        }
        wake_.notify_all();
        for (auto& w : workers_) w.join();
    }

    // Waiting threads spin a little before they sleep: passes follow each other closely, and a
    // sleeping thread takes long to wake on a virtual machine.
    template <class Pred>
    static void spin_while(const Pred& pred) {
        for (int i = 0; i < 4000 && pred(); ++i) {
#if defined(__x86_64__) || defined(__i386__)
            __builtin_ia32_pause();
#else
            std::this_thread::yield();
#endif
        }
    }

    void work() {
        uint64_t seen = 0;
        for (;;) {
            spin_while([&] { return generation_.load(std::memory_order_acquire) == seen && !stop_.load(std::memory_order_relaxed); });
            std::function<void(bool)> job;
            {
                std::unique_lock lock(m_);
                wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
                if (stop_) return;
                seen = generation_;
                job = job_;
            }
            job(false);
            std::lock_guard lock(m_);
            if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) done_.notify_one();
        }
    }

    int threads_;
    std::vector<std::thread> workers_;
    std::mutex m_;
    std::condition_variable wake_, done_;
    std::function<void(bool)> job_;
    std::atomic<uint64_t> generation_{0};
    std::atomic<int> busy_{0};
    std::atomic<bool> stop_{false};
};

}  // namespace isohull
