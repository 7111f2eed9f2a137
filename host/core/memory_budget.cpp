#include <isohull/core/memory_budget.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace isohull {

namespace {

std::atomic<uint64_t> g_budget{0};

// The first number in the file, or UINT64_MAX when it is absent, "max" or unreadable.
uint64_t read_number(const char* path) {
    std::ifstream in(path);
    std::string word;
    if (!(in >> word)) return UINT64_MAX;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(word.c_str(), &end, 10);
    return end != word.c_str() && *end == '\0' ? v : UINT64_MAX;
}

uint64_t mem_available() {
    std::ifstream in("/proc/meminfo");
    std::string line;
    while (std::getline(in, line)) {
        unsigned long long kib = 0;
        if (std::sscanf(line.c_str(), "MemAvailable: %llu kB", &kib) == 1) return kib * 1024;
    }
    return UINT64_MAX;
}

// The process's cgroup (v2: the one line "0::/path"; v1: the memory controller's line).
std::string cgroup_dir(bool v2) {
    std::ifstream in("/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line)) {
        if (v2 && line.rfind("0::", 0) == 0) return "/sys/fs/cgroup" + line.substr(3);
        const auto colon = line.find(':'), second = line.find(':', colon + 1);
        if (!v2 && colon != std::string::npos && second != std::string::npos) {
            const std::string controllers = line.substr(colon + 1, second - colon - 1);
            if (("," + controllers + ",").find(",memory,") != std::string::npos) return "/sys/fs/cgroup/memory" + line.substr(second + 1);
        }
    }
    return {};
}

// The cgroup's limit less its usage, or UINT64_MAX without a limit.
uint64_t cgroup_room() {
    uint64_t room = UINT64_MAX;
    if (const std::string dir = cgroup_dir(true); !dir.empty()) {
        const uint64_t max = read_number((dir + "/memory.max").c_str()), used = read_number((dir + "/memory.current").c_str());
        if (max != UINT64_MAX && used != UINT64_MAX) room = max > used ? max - used : 0;
    }
    if (const std::string dir = cgroup_dir(false); !dir.empty() && room == UINT64_MAX) {
        const uint64_t max = read_number((dir + "/memory.limit_in_bytes").c_str()), used = read_number((dir + "/memory.usage_in_bytes").c_str());
        // v1 reports "no limit" as a huge page-rounded number.
        if (max < (uint64_t(1) << 62) && used != UINT64_MAX) room = max > used ? max - used : 0;
    }
    return room;
}

uint64_t address_space_room() {
    rlimit r{};
    if (::getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return UINT64_MAX;
    const uint64_t pages = read_number("/proc/self/statm");
    const uint64_t size = pages == UINT64_MAX ? 0 : pages * static_cast<uint64_t>(::sysconf(_SC_PAGESIZE));
    return r.rlim_cur > size ? r.rlim_cur - size : 0;
}

}  // namespace

namespace {

// The process's resident memory.
uint64_t resident_bytes() {
    std::ifstream in("/proc/self/statm");
    uint64_t size = 0, resident = 0;
    if (!(in >> size >> resident)) return 0;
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
