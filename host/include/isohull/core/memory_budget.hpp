// What the process may still allocate, checked before each large allocation: a run that cannot
// fit is refused up front with what it needs and what there is, instead of failing halfway or
// being killed by the kernel once overcommitted pages are touched.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace isohull {

struct MemoryAvailable {
    uint64_t bytes = 0;
    std::string source;  // "MemAvailable", "the cgroup's limit", "ulimit -v" or "a budget of 8.0 GiB, 1.2 GiB of it in use"
};

// The least of: /proc/meminfo's MemAvailable, the cgroup's limit less its usage (v2 memory.max,
// or v1 memory.limit_in_bytes), and the address-space limit (RLIMIT_AS) less the process's
// size; or, with a budget set, the budget less the process's resident memory.
MemoryAvailable available_memory();

// A budget for the whole process in place of what available_memory finds (0: find it again).
void set_memory_budget(uint64_t bytes);

// Thrown by check_memory; also what an allocation failure becomes where a step is named.
class MemoryError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Throws MemoryError "WHAT needs N GiB of memory, and M GiB is available (SOURCE)" when `bytes`
// is more than available_memory().
void check_memory(uint64_t bytes, const std::string& what);

// "1.5 GiB", "320 MiB", "12 KiB", "17 bytes".
std::string format_bytes(uint64_t bytes);

// "8G", "512M", "1.5G", "100k", "4096" (bytes) as bytes; throws std::invalid_argument otherwise.
uint64_t parse_bytes(const std::string& text);

}  // namespace isohull
