#include <isohull/io/volume_data.hpp>

#include <isohull/core/memory_budget.hpp>

#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <isohull/core/large_buffer.hpp>

#include "io_support.hpp"

namespace isohull {

namespace {

// The mappings the SIGBUS handler may repair. A handler can take no lock, so each slot is a
// pair of atomics, published (begin stored last) by the one thread that holds the registry's
// mutex and read by the handler on whatever thread faulted.
struct MappingSlot {
    std::atomic<uintptr_t> begin{0}, end{0};
    std::atomic<bool> damaged{false};
};

constexpr int kMappingSlots = 256;
MappingSlot g_slots[kMappingSlots];
std::mutex g_registry;
std::atomic<uint64_t> g_faults{0};
struct sigaction g_previous_action;
uintptr_t g_page_size = 4096;

// Passes a signal that is not about an isohull mapping on to the handler that was there before.
void forward_signal(int sig, siginfo_t* info, void* context) {
    if ((g_previous_action.sa_flags & SA_SIGINFO) && g_previous_action.sa_sigaction) {
        g_previous_action.sa_sigaction(sig, info, context);
    } else if (g_previous_action.sa_handler != SIG_DFL && g_previous_action.sa_handler != SIG_IGN) {
        g_previous_action.sa_handler(sig);
    } else if (g_previous_action.sa_handler == SIG_DFL || info->si_code > 0) {
        // End the process the way it would have ended without isohull (the kernel does not let
        // a process ignore a fault either).
        struct sigaction dfl {};
        dfl.sa_handler = SIG_DFL;
        ::sigaction(sig, &dfl, nullptr);
        ::raise(sig);
    }
}

// The file behind one of our mappings shrank: the pages from the faulting one to the mapping's
// end are replaced by zero pages (mmap is a plain system call, safe here in practice), the slot
// is marked and the access is retried, now reading zeros.
void on_sigbus(int sig, siginfo_t* info, void* context) {
    if (info->si_code == BUS_ADRERR) {
        const auto addr = reinterpret_cast<uintptr_t>(info->si_addr);
        for (MappingSlot& s : g_slots) {
            const uintptr_t begin = s.begin.load(std::memory_order_acquire), end = s.end.load(std::memory_order_acquire);
            if (begin == 0 || addr < begin || addr >= end) continue;
            const uintptr_t page = addr & ~(g_page_size - 1);
            void* p = ::mmap(reinterpret_cast<void*>(page), end - page, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0);
            if (p == MAP_FAILED) break;
            s.damaged.store(true, std::memory_order_release);
            g_faults.fetch_add(1, std::memory_order_relaxed);
            return;
        }
    }
    forward_signal(sig, info, context);
}

void install_handler_once() {
    static std::once_flag once;
    std::call_once(once, [] {
        g_page_size = static_cast<uintptr_t>(::sysconf(_SC_PAGESIZE));
        struct sigaction action {};
        action.sa_sigaction = on_sigbus;
        action.sa_flags = SA_SIGINFO | SA_RESTART | SA_NODEFER;
        sigemptyset(&action.sa_mask);
        ::sigaction(SIGBUS, &action, &g_previous_action);
    });
}

// A free slot for [begin, end), or -1 when all are taken (the caller then copies instead).
int register_mapping(uintptr_t begin, uintptr_t end) {
    install_handler_once();
    std::lock_guard lock(g_registry);
    for (int i = 0; i < kMappingSlots; ++i) {
        if (g_slots[i].begin.load(std::memory_order_relaxed) != 0) continue;
        g_slots[i].damaged.store(false, std::memory_order_relaxed);
        g_slots[i].end.store(end, std::memory_order_relaxed);
        g_slots[i].begin.store(begin, std::memory_order_release);
        return i;
    }
    return -1;
}

void unregister_mapping(int slot) {
    std::lock_guard lock(g_registry);
    g_slots[slot].begin.store(0, std::memory_order_release);
}

// Maps the file's pages into memory ahead of use, in pieces so that a large cold file shows
// progress; a file that shrank in the meantime reads as zeros past its end (see on_sigbus).
// The first `prefix` bytes (up to the requested offset) are not counted in the progress.
void populate(const std::byte* begin, size_t length, size_t prefix, const std::function<void(int64_t, int64_t)>& progress) {
    constexpr size_t kPiece = size_t(64) << 20;
    for (size_t done = 0; done < length;) {
        auto* p = const_cast<std::byte*>(begin + done);
        const size_t n = std::min(kPiece, length - done);
        if (::madvise(p, n, MADV_POPULATE_READ) != 0) {
            if (errno == EFAULT) return;  // shrank already: the handler takes over on first touch
            // Kernels before 5.14: touch a byte per page instead.
            for (size_t i = 0; i < n; i += g_page_size) static_cast<void>(*static_cast<volatile const std::byte*>(p + i));
        }
        done += n;
        if (progress) progress(static_cast<int64_t>(done - prefix), static_cast<int64_t>(length - prefix));
    }
}

}  // namespace

struct VolumeData::Storage {
    void* base = nullptr;
    size_t length = 0;
    int slot = -1;  // >= 0 for mappings

    Storage() = default;
    Storage(const Storage&) = delete;
    Storage& operator=(const Storage&) = delete;
    ~Storage() {
        if (slot < 0) {
            std::free(base);
            return;
        }
        unregister_mapping(slot);
        ::munmap(base, length);
    }
};

VolumeData VolumeData::allocate(size_t bytes, const std::string& what) {
    check_memory(bytes, what);
    VolumeData d;
    d.storage_ = std::make_shared<Storage>();
    d.storage_->base = allocate_large(bytes);
    d.storage_->length = bytes;
    d.data_ = static_cast<const std::byte*>(d.storage_->base);
    d.size_ = bytes;
    return d;
}

namespace {

VolumeData copied(const std::string& path, uint64_t offset, uint64_t bytes) {
    VolumeData d = VolumeData::allocate(bytes, path + ": its samples");
    const io_detail::FileDescriptor file(path);
    io_detail::pread_exact(path, file.fd, d.writable(), bytes, offset);
    return d;
}

}  // namespace

VolumeData VolumeData::map_file(const std::string& path, uint64_t offset, uint64_t bytes, const std::function<void(int64_t, int64_t)>& progress) {
    void* base = MAP_FAILED;
    size_t length = 0;
    uint64_t start = 0;
    {
        const io_detail::FileDescriptor file(path);  // closed once mapped: the mapping keeps the file
        struct stat st {};
        const bool sized = ::fstat(file.fd, &st) == 0;
        const uint64_t file_bytes = sized ? static_cast<uint64_t>(st.st_size) : 0;
        if (!sized || offset > file_bytes || bytes > file_bytes - offset)
            io_detail::fail(path, "truncated data: " + std::to_string(file_bytes > offset ? file_bytes - offset : 0) + " bytes, expected " +
                                      std::to_string(bytes));
        if (bytes == 0) return allocate(0);
        install_handler_once();
        start = offset & ~static_cast<uint64_t>(g_page_size - 1);
        length = static_cast<size_t>(offset - start + bytes);
        base = ::mmap(nullptr, length, PROT_READ, MAP_PRIVATE, file.fd, static_cast<off_t>(start));
    }
    if (base == MAP_FAILED) return copied(path, offset, bytes);
    const auto b = reinterpret_cast<uintptr_t>(base);
    const int slot = register_mapping(b, b + length);
    if (slot < 0) {  // more mappings alive than the handler can watch: a copy of its own
        ::munmap(base, length);
        return copied(path, offset, bytes);
    }
    auto storage = std::make_shared<Storage>();
    storage->base = base;
    storage->length = length;
    storage->slot = slot;
    ::madvise(base, length, MADV_SEQUENTIAL);
    ::madvise(base, length, MADV_WILLNEED);
    VolumeData d;
    d.storage_ = std::move(storage);
    d.data_ = static_cast<const std::byte*>(base) + (offset - start);
    d.size_ = static_cast<size_t>(bytes);
    populate(static_cast<const std::byte*>(base), length, static_cast<size_t>(offset - start), progress);
    return d;
}

std::byte* VolumeData::writable() const { return mapped() ? nullptr : const_cast<std::byte*>(data_); }

bool VolumeData::mapped() const { return storage_ && storage_->slot >= 0; }

bool VolumeData::intact() const { return !mapped() || !g_slots[storage_->slot].damaged.load(std::memory_order_acquire); }

bool operator==(const VolumeData& a, const VolumeData& b) {
    return a.size_ == b.size_ && (a.size_ == 0 || std::memcmp(a.data_, b.data_, a.size_) == 0);
}

uint64_t mapped_input_faults() { return g_faults.load(std::memory_order_relaxed); }

}  // namespace isohull
