// The clocks of the commands' --stats: seconds since a moment, and the process's start.
#pragma once

#include <chrono>

#include <isohull/support/clock.hpp>

namespace isohull::cli {

using isohull::seconds_since;

// Taken while the program's statics are set up, before main: wall_seconds covers nearly the
// whole process, its start and the release of its buffers included.
inline const std::chrono::steady_clock::time_point g_process_start = std::chrono::steady_clock::now();

}  // namespace isohull::cli
