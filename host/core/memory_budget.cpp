#include <isohull/core/memory_budget.hpp>

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace isohull {

namespace {

std::atomic<uint64_t> g_budget{0};

// Up to size - 1 bytes of the file, NUL-terminated, with one open, read and close. A check
// runs before every large allocation, twice an extraction: on the VM of tests/bench, where a
// file read costs 6 to 20 us, reading through std::ifstream (and /proc/self/cgroup twice) made
// a check 110 us. False when the file cannot be read.
bool read_file(const char* path, char* buf, size_t size) {
    int fd = -1;
    while ((fd = ::open(path, O_RDONLY | O_CLOEXEC)) < 0 && errno == EINTR) {
    }
    if (fd < 0) return false;
    ssize_t n = -1;
    while ((n = ::read(fd, buf, size - 1)) < 0 && errno == EINTR) {
    }
    ::close(fd);
    if (n < 0) return false;
    buf[n] = '\0';
    return true;
}

// The first number in the file, or UINT64_MAX when it is absent, "max" or unreadable.
uint64_t read_number(const std::string& path) {
    char buf[64];
    if (path.empty() || !read_file(path.c_str(), buf, sizeof buf)) return UINT64_MAX;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(buf, &end, 10);
    return end != buf && (*end == '\0' || std::isspace(static_cast<unsigned char>(*end))) ? v : UINT64_MAX;
}

uint64_t mem_available() {
    char buf[1024];  // MemAvailable is the third line
    if (!read_file("/proc/meminfo", buf, sizeof buf)) return UINT64_MAX;
    const char* line = std::strstr(buf, "MemAvailable:");
    unsigned long long kib = 0;
    return line && std::sscanf(line, "MemAvailable: %llu kB", &kib) == 1 ? kib * 1024 : UINT64_MAX;
}

// The process's memory cgroup's limit and usage files: v2's memory.max and memory.current, and
// v1's memory controller's, read in that order (empty where /proc/self/cgroup names none).
// Named once: a process moved to another cgroup is measured against its first.
struct CgroupFiles {
    std::string v2_max, v2_current, v1_limit, v1_usage;
};

CgroupFiles find_cgroup_files() {
    CgroupFiles f;
    std::ifstream in("/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("0::", 0) == 0) {  // v2: the one line "0::/path"
            const std::string dir = "/sys/fs/cgroup" + line.substr(3);
            f.v2_max = dir + "/memory.max", f.v2_current = dir + "/memory.current";  // may appear later
            continue;
        }
        const auto colon = line.find(':'), second = line.find(':', colon + 1);
        if (colon == std::string::npos || second == std::string::npos || !f.v1_limit.empty()) continue;
        const std::string controllers = line.substr(colon + 1, second - colon - 1);
        if (("," + controllers + ",").find(",memory,") != std::string::npos) {
            const std::string dir = "/sys/fs/cgroup/memory" + line.substr(second + 1);
            f.v1_limit = dir + "/memory.limit_in_bytes", f.v1_usage = dir + "/memory.usage_in_bytes";
        }
    }
    return f;
}

// The cgroup's limit less its usage, or UINT64_MAX without a limit. The usage is read only
// under a limit.
uint64_t cgroup_room() {
    static const CgroupFiles f = find_cgroup_files();
    if (const uint64_t max = read_number(f.v2_max); max != UINT64_MAX)
        if (const uint64_t used = read_number(f.v2_current); used != UINT64_MAX) return max > used ? max - used : 0;
    // v1 reports "no limit" as a huge page-rounded number.
    if (const uint64_t max = read_number(f.v1_limit); max < (uint64_t(1) << 62))
        if (const uint64_t used = read_number(f.v1_usage); used != UINT64_MAX) return max > used ? max - used : 0;
    return UINT64_MAX;
}

uint64_t address_space_room() {
    rlimit r{};
    if (::getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return UINT64_MAX;
    const uint64_t pages = read_number("/proc/self/statm");
    const uint64_t size = pages == UINT64_MAX ? 0 : pages * static_cast<uint64_t>(::sysconf(_SC_PAGESIZE));
    return r.rlim_cur > size ? r.rlim_cur - size : 0;
}

// The process's resident memory.
uint64_t resident_bytes() {
    char buf[128];
    unsigned long long size = 0, resident = 0;
    if (!read_file("/proc/self/statm", buf, sizeof buf) || std::sscanf(buf, "%llu %llu", &size, &resident) != 2) return 0;
    return resident * static_cast<uint64_t>(::sysconf(_SC_PAGESIZE));
}

}  // namespace

MemoryAvailable available_memory() {
    if (const uint64_t budget = g_budget.load()) {
        const uint64_t used = resident_bytes();
        return {budget > used ? budget - used : 0, "a budget of " + format_bytes(budget) + ", " + format_bytes(used) + " of it in use"};
    }
    MemoryAvailable m{mem_available(), "MemAvailable"};
    if (const uint64_t c = cgroup_room(); c < m.bytes) m = {c, "the cgroup's limit"};
    if (const uint64_t a = address_space_room(); a < m.bytes) m = {a, "ulimit -v"};
    return m;
}

void set_memory_budget(uint64_t bytes) { g_budget.store(bytes); }

void check_memory(uint64_t bytes, const std::string& what) {
    const MemoryAvailable m = available_memory();
    if (bytes <= m.bytes) return;
    throw MemoryError(what + " needs " + format_bytes(bytes) + " of memory, and " + format_bytes(m.bytes) + " is available (" + m.source + ")");
}

std::string format_bytes(uint64_t bytes) {
    static const char* const units[] = {"KiB", "MiB", "GiB", "TiB", "PiB"};
    if (bytes < 1024) return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
    double v = static_cast<double>(bytes) / 1024;
    int u = 0;
    for (; v >= 1024 && u < 4; ++u) v /= 1024;
    char text[32];
    std::snprintf(text, sizeof text, v < 10 ? "%.1f %s" : "%.0f %s", v, units[u]);
    return text;
}

uint64_t parse_bytes(const std::string& text) {
    std::istringstream in(text);
    double v = 0;
    std::string unit;
    if (!(in >> v) || !std::isfinite(v) || v <= 0) throw std::invalid_argument("'" + text + "' is not a size (e.g. 8G, 512M)");
    in >> unit;
    std::string rest;
    if (in >> rest) throw std::invalid_argument("'" + text + "' is not a size (e.g. 8G, 512M)");
    std::transform(unit.begin(), unit.end(), unit.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    if (unit.size() > 1 && unit.back() == 'B') unit.pop_back();
    if (unit.size() == 2 && unit[1] == 'I') unit.pop_back();  // GiB, MiB: the same powers of 1024
    const std::string units = "KMGTP";
    double scale = 1;
    if (!unit.empty() && unit != "B") {
        const auto k = units.find(unit);
        if (unit.size() != 1 || k == std::string::npos) throw std::invalid_argument("'" + text + "': unknown unit (K, M, G, T)");
        scale = std::pow(1024.0, static_cast<double>(k + 1));
    }
    const double bytes = v * scale;
    if (bytes >= 1.8e19) throw std::invalid_argument("'" + text + "' is too large");
    return static_cast<uint64_t>(bytes);
}

}  // namespace isohull
