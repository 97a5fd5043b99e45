// Transparent-huge-page advice for decoded pixel buffers (see pixel_buffer.h). The advice
// is best effort: where madvise or THP is unavailable the buffers behave as plain
// vectors. Contents and sizes never depend on it.
#include "io/pixel_buffer.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace glint {
namespace {

// The x86-64 / arm64 transparent huge page size. Buffers under two of them gain little
// (at most one aligned huge page fits) and skip the system call.
constexpr uintptr_t kHugePage = uintptr_t(2) << 20;

void advise_huge(const void* data, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes < 2 * kHugePage) return;
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kHugePage - 1);
    if (end > begin)
        (void)madvise(reinterpret_cast<void*>(begin), size_t(end - begin), MADV_HUGEPAGE);
#else
    (void)data;
    (void)bytes;
#endif
}

template <typename T>
void reserve_advised(std::vector<T>& v, size_t count) {
    if (count <= v.capacity()) return;
    // Only fresh storage is advised: reserve on an empty vector allocates untouched
    // memory (large blocks come straight from mmap), so the advice precedes every fault.
    const bool fresh = v.empty();
    v.reserve(count);
    if (fresh) advise_huge(v.data(), v.capacity() * sizeof(T));
}

}  // namespace

void resize_pixel_buffer(std::vector<uint8_t>& v, size_t count) {
    reserve_advised(v, count);
    v.resize(count);
}

void resize_pixel_buffer(std::vector<float>& v, size_t count) {
    reserve_advised(v, count);
    v.resize(count);
}

void reserve_pixel_buffer(std::vector<float>& v, size_t count) { reserve_advised(v, count); }

void reserve_pixel_buffer(std::vector<uint8_t>& v, size_t count) { reserve_advised(v, count); }

bool append_within_capacity(std::vector<uint8_t>& v, const uint8_t* data,
                            size_t count) noexcept {
    if (count > v.capacity() - v.size()) return false;
    v.insert(v.end(), data, data + count);  // within capacity: no allocation
    return true;
}

}  // namespace glint
