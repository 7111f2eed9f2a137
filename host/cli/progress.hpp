// Progress lines on stderr for long work: only on a terminal, only after the first second,
// at most four updates a second, and erased when done.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace isohull::cli {

class Progress {
public:
    Progress(std::string what, bool quiet) : what_(std::move(what)), enabled_(!quiet && ::isatty(STDERR_FILENO)) {}
    ~Progress() {
        if (shown_) std::fprintf(stderr, "\r\033[K");
    }
    void operator()(uint64_t done, uint64_t total) {
        if (!enabled_) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(250)) return;
        last_ = now;
        shown_ = true;
        std::fprintf(stderr, "\r%s: %llu / %llu (%.0f%%)", what_.c_str(), static_cast<unsigned long long>(done),
                     static_cast<unsigned long long>(total), total ? 100.0 * done / total : 100.0);
    }

private:
    std::string what_;
    bool enabled_;
    bool shown_ = false;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

}  // namespace isohull::cli
