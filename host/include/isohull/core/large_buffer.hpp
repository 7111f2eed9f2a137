// Uninitialized scratch arrays for the extraction passes. On this kind of machine a first
// touch of fresh memory costs a page fault per 4 KiB (4 us), which dominates one-shot runs:
// large buffers are 2 MiB aligned and advised for transparent huge pages (THP "madvise" mode),
// and they are not zero-filled, since every pass writes each element before reading it. One
// huge-page fault (the kernel clearing 2 MiB, 270 us) costs what 67 small ones do, so blocks
// from 512 KiB up are rounded up to whole huge pages: at most 1.5 MiB unused for 128 faults.
// (The memory checks count the elements asked for, not the rounding.)
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace isohull {

// Uninitialized memory for `bytes` bytes, released with std::free: blocks of 512 KiB and more
// are whole 2 MiB pages, aligned and advised for huge pages.
inline void* allocate_large(size_t bytes) {
    constexpr size_t kHuge = size_t(2) << 20, kHugeFrom = size_t(512) << 10;
    void* p = nullptr;
    if (bytes >= kHugeFrom) {
        const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
        p = std::aligned_alloc(kHuge, rounded);
        if (p) ::madvise(p, rounded, MADV_HUGEPAGE);
    } else {
        p = std::malloc(std::max<size_t>(bytes, 1));
    }
    if (!p) throw std::bad_alloc();
    return p;
}

template <class T>
class LargeBuffer {
    static_assert(std::is_trivially_copyable_v<T>);

public:
    LargeBuffer() = default;
    explicit LargeBuffer(size_t n) : data_(static_cast<T*>(allocate_large(n * sizeof(T)))), size_(n) {}
    ~LargeBuffer() { std::free(data_); }
    LargeBuffer(const LargeBuffer&) = delete;
    LargeBuffer& operator=(const LargeBuffer&) = delete;
    LargeBuffer(LargeBuffer&& o) noexcept : data_(o.data_), size_(o.size_) { o.data_ = nullptr, o.size_ = 0; }
    LargeBuffer& operator=(LargeBuffer&& o) noexcept {
        std::swap(data_, o.data_);
        std::swap(size_, o.size_);
        return *this;
    }

    T* data() { return data_; }
    const T* data() const { return data_; }
    size_t size() const { return size_; }
    T& operator[](size_t i) { return data_[i]; }
    const T& operator[](size_t i) const { return data_[i]; }

private:
    T* data_ = nullptr;
    size_t size_ = 0;
};

// A std::allocator that leaves elements default-initialized (no zero fill on resize) and
// advises large blocks for transparent huge pages: the mesh's output arrays are written once,
// in full, by the extraction passes.
template <class T>
struct OutputAllocator {
    using value_type = T;
    OutputAllocator() = default;
    template <class U>
    OutputAllocator(const OutputAllocator<U>&) noexcept {}

    T* allocate(size_t n) { return static_cast<T*>(allocate_large(n * sizeof(T))); }
    void deallocate(T* p, size_t) noexcept { std::free(p); }

    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        if constexpr (sizeof...(Args) == 0) ::new (static_cast<void*>(p)) U;  // default-init: no zeroing
        else ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    friend bool operator==(const OutputAllocator&, const OutputAllocator&) { return true; }
};

template <class T>
using OutputVector = std::vector<T, OutputAllocator<T>>;

}  // namespace isohull
