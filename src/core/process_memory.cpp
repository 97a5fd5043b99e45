// glint::configure_process_memory(): glibc malloc settings and a huge-page-advised heap,
// see include/glint/process_memory.h.
#include "glint/process_memory.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

// GLINT_SANITIZED: CMake defines it for every sanitizer build; the compilers' own
// macros cover builds made without glint's CMake options.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(thread_sanitizer)
#define GLINT_NO_HEAP_RESERVE 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(GLINT_SANITIZED)
#define GLINT_NO_HEAP_RESERVE 1
#endif

namespace glint {

#if defined(__GLIBC__)
namespace {

// Grows the malloc heap by `bytes` of address space advised for transparent huge pages
// and leaves it free (the trim threshold keeps it), so that large blocks allocated later
// by code glint does not control fault in 2 MiB pages instead of 4 KiB ones. Only
// address space is reserved; memory becomes resident when used. Best effort. Not under
// sanitizers: their allocators ignore the heap layout, and would poison or shadow the
// whole block at every start of a sanitized glint.
void reserve_huge_page_heap(size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE) && !defined(GLINT_NO_HEAP_RESERVE)
    void* block = std::malloc(bytes);
    if (!block) return;
    constexpr uintptr_t kHugePage = uintptr_t(2) << 20;
    const auto start = reinterpret_cast<uintptr_t>(block);
    const uintptr_t begin = (start + kHugePage - 1) & ~(kHugePage - 1);
    const uintptr_t end = (start + bytes) & ~(kHugePage - 1);
    if (end > begin)
        (void)madvise(reinterpret_cast<void*>(begin), size_t(end - begin), MADV_HUGEPAGE);
    std::free(block);
#else
    (void)bytes;
#endif
}

}  // namespace
#endif

void configure_process_memory() {
#if defined(__GLIBC__)
    // glibc returns freed blocks above 128 KiB straight to the kernel (mmap threshold)
    // and trims the heap top, so every frame of a turntable or batch re-faults the
    // mesh arrays it just freed: at 1M triangles, flatten took 84 ns per triangle with
    // ~6,000 page faults instead of 14 ns (bench/scaling_bench). Keeping freed memory
    // for reuse raises resident memory only to the largest frame's, which is the peak
    // anyway.
    const bool kept = mallopt(M_MMAP_THRESHOLD, 256 << 20) == 1;
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    // Page faults on fresh 4 KiB pages are expensive on this kind of (virtualised)
    // machine: libjpeg's zeroed coefficient buffers made one progressive 2048^2 JPEG of
    // DamagedHelmet take 154 ms, half of it faults, and Embree's BVH and the mesh arrays
    // of a 1M-triangle scene spent as long faulting as building. So the heap gets
    // address space advised for 2 MiB pages up front, and all threads share one arena
    // (glint's hot loops do not allocate, so its lock is uncontended; per-thread arenas
    // would fault their own 4 KiB pages). Measured with glint --stats: DamagedHelmet's
    // texture decode 0.19-0.27 s -> 0.09-0.11 s; MetalRoughSpheresNoTextures' flatten
    // 0.12 -> 0.02 s and BVH 0.33 -> 0.19 s.
    mallopt(M_ARENA_MAX, 1);
    // 240 MiB: below the mmap threshold, so the block comes from (and returns to) the
    // heap. Without that threshold (a glibc that refuses it) the block would be mapped
    // and unmapped for nothing.
    if (kept) reserve_huge_page_heap(size_t(240) << 20);
#endif
}

}  // namespace glint
