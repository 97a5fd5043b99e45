// An allocator for std::vector whose storage starts on an `Alignment`-byte boundary (a
// power of two), e.g. a cache line, so that fixed-size groups of records map onto whole
// lines. C++17 aligned operator new; copies of the vector are aligned too.
#pragma once

#include <cstddef>
#include <new>

namespace glint {

template <typename T, std::size_t Alignment>
struct AlignedAllocator {
    static_assert(Alignment >= alignof(T) && (Alignment & (Alignment - 1)) == 0,
                  "alignment must be a power of two at least alignof(T)");
    using value_type = T;
    template <typename U>
    struct rebind {
        using other = AlignedAllocator<U, Alignment>;
    };

    AlignedAllocator() = default;
    template <typename U>
    AlignedAllocator(const AlignedAllocator<U, Alignment>&) {}

    T* allocate(std::size_t n) {
        if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
        return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Alignment)));
    }
    void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(Alignment)); }

    template <typename U>
    bool operator==(const AlignedAllocator<U, Alignment>&) const { return true; }
    template <typename U>
    bool operator!=(const AlignedAllocator<U, Alignment>&) const { return false; }
};

}  // namespace glint
