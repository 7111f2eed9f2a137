#include <isohull/support/atomic_write.hpp>

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace isohull {

namespace {

// The paths the signal handler removes: a fixed table, so that the handler reads plain memory
// and calls unlink and rmdir alone (both async-signal-safe). A slot is free (0), being filled
// (1: the handler skips it), or held (2 a file, 3 a folder).
constexpr int kSlots = 4096;  // a --frames run holds every frame's files
constexpr size_t kPathBytes = 1024;
struct Slot {
    std::atomic<int> state{0};
    char path[kPathBytes];
};
std::array<Slot, kSlots> g_slots;

extern "C" void remove_held_paths(int sig) {
    for (int pass : {2, 3})
        for (Slot& s : g_slots)
            if (s.state.load(std::memory_order_acquire) == pass) pass == 2 ? ::unlink(s.path) : ::rmdir(s.path);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

void install_handlers() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
            struct sigaction old {};
            if (::sigaction(sig, nullptr, &old) != 0 || (old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
            struct sigaction sa {};
            sa.sa_handler = remove_held_paths;
            sigemptyset(&sa.sa_mask);
            ::sigaction(sig, &sa, nullptr);
        }
    });
}

// Beside path: its folder and a name of fixed length, unique in this process.
std::string temporary_name(const std::string& path) {
    static std::atomic<uint64_t> next{0};
    const size_t slash = path.rfind('/');
    const std::string folder = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    return folder + ".isohull-" + std::to_string(::getpid()) + "-" + std::to_string(next++) + ".tmp";
}

struct Temporary {
    std::string target, name;
    std::unique_ptr<RemovedOnSignal> held;
};

// Writes one temporary file; throws naming the target.
void write_temporary(Temporary& t, const std::function<void(std::ostream&)>& write) {
    t.held = std::make_unique<RemovedOnSignal>(t.name);
    std::ofstream out(t.name, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(t.target + ": cannot create file: " + std::strerror(errno));
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(t.target + ": write failed: " + std::strerror(errno));
}

}  // namespace

RemovedOnSignal::RemovedOnSignal(const std::string& path, bool folder) {
    install_handlers();
    if (path.size() >= kPathBytes) return;
    for (int k = 0; k < kSlots; ++k) {
        int free = 0;
        if (!g_slots[k].state.compare_exchange_strong(free, 1, std::memory_order_acq_rel)) continue;
        std::memcpy(g_slots[k].path, path.c_str(), path.size() + 1);
        g_slots[k].state.store(folder ? 3 : 2, std::memory_order_release);
        slot_ = k;
        return;
    }
}

RemovedOnSignal::~RemovedOnSignal() {
    if (slot_ >= 0) g_slots[slot_].state.store(0, std::memory_order_release);
}

std::string temporary_path(const std::string& path) { return temporary_name(path); }

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) { write_files_atomically({{path, write}}); }

void write_files_atomically(const std::vector<std::pair<std::string, std::function<void(std::ostream&)>>>& files) {
    std::vector<Temporary> temporaries;
    for (const auto& f : files) temporaries.push_back({f.first, temporary_name(f.first), nullptr});
    size_t written = 0, renamed = 0;
    try {
        for (; written < files.size(); ++written) write_temporary(temporaries[written], files[written].second);
        for (; renamed < files.size(); ++renamed) {
            const Temporary& t = temporaries[renamed];
            if (std::rename(t.name.c_str(), t.target.c_str()) != 0) throw std::runtime_error(t.target + ": cannot rename temporary file: " + std::strerror(errno));
        }
    } catch (...) {
        // The files renamed already go too (an older file they replaced is lost with them).
        for (size_t k = 0; k < renamed; ++k) std::remove(files[k].first.c_str());
        for (size_t k = renamed; k <= written && k < files.size(); ++k) std::remove(temporaries[k].name.c_str());
        throw;
    }
}

}  // namespace isohull
