// Seconds since a moment on the steady clock: what --stats and the viewer's panel report.
#pragma once

#include <chrono>

namespace isohull {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace isohull
