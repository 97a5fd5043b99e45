// glint: entry point. Dispatches to one subcommand per file (src/apps/<name>_main.cpp).
#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "common/exit_codes.h"
#include "common/subcommands.h"

namespace {

using glint::apps::Subcommand;

const Subcommand kSubcommands[] = {
    {"inspect", "print what a glTF/GLB asset holds (--json for machines)",
     glint::apps::inspect_main},
    {"pose", "write the posed world-space geometry at an animation time as OBJ",
     glint::apps::pose_main},
    {"render", "path-trace an asset to EXR (with AOVs) or PNG",
     glint::apps::render_main},
    {"thumb", "batch thumbnails of files/directories (resumable, shardable)",
     glint::apps::thumb_main},
    {"turntable", "orbit frames, a contact sheet and a GIF with one constant framing",
     glint::apps::turntable_main},
    {"diff", "compare two asset versions or images: heatmaps, metrics, structure",
     glint::apps::diff_main},
};

void print_help(std::FILE* out) {
    std::fprintf(out,
                 "glint %s: a path tracer for glTF 2.0 assets\n\n"
                 "usage: glint <command> [options]   (glint <command> --help for more)\n\n"
                 "commands:\n",
                 GLINT_VERSION);
    for (const Subcommand& s : kSubcommands) std::fprintf(out, "  %-10s %s\n", s.name, s.summary);
    std::fprintf(out,
                 "\nexit status:\n"
                 "  0  success (diff: no visible change)\n"
                 "  1  diff: changed beyond --threshold\n"
                 "  2  error: bad input, unreadable file, failed render or write\n"
                 "  3  bad command line\n"
                 "  4  thumb/turntable: some inputs failed\n"
                 "  5  diff: changed beyond --warn only\n");
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GLINT_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define GLINT_ASAN 1
#endif

// Grows the malloc heap by `bytes` of address space advised for transparent huge pages
// and leaves it free (the trim threshold keeps it), so that large blocks allocated later
// by code glint does not control fault in 2 MiB pages instead of 4 KiB ones. Only
// address space is reserved; memory becomes resident when used. Best effort.
void reserve_huge_page_heap(size_t bytes) {
// Not under AddressSanitizer: its allocator ignores the heap layout, and it would poison
// the shadow of the whole block on free, at every start of a sanitized glint.
#if defined(__linux__) && defined(MADV_HUGEPAGE) && !defined(GLINT_ASAN)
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

int main(int argc, char** argv) {
    // glibc returns freed blocks above 128 KiB straight to the kernel (mmap threshold)
    // and trims the heap top, so every frame of a turntable or batch re-faults the
    // mesh arrays it just freed: at 1M triangles, flatten took 84 ns per triangle with
    // ~6,000 page faults instead of 14 ns (bench/scaling_bench). Keeping freed memory
    // for reuse raises resident memory only to the largest frame's, which is the peak
    // anyway. Texture pixels are allocated separately (huge pages) and are not affected.
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    // Page faults on fresh 4 KiB pages are expensive on this kind of (virtualised)
    // machine: libjpeg's zeroed coefficient buffers made one progressive 2048^2 JPEG of
    // DamagedHelmet take 154 ms, half of it faults, and Embree's BVH and the mesh arrays
    // of a 1M-triangle scene spend as long faulting as building. So the heap gets 240 MiB
    // of address space advised for 2 MiB pages up front, and all threads share that one
    // arena (glint's hot loops do not allocate, so the arena lock is uncontended; per-
    // thread arenas would each fault their own 4 KiB pages). Measured: DamagedHelmet's
    // texture decode 0.19-0.27 s -> 0.09-0.11 s; MetalRoughSpheresNoTextures' flatten
    // 0.12 -> 0.02 s and BVH 0.33 -> 0.19 s.
    mallopt(M_ARENA_MAX, 1);
    // 240 MiB: below the mmap threshold, so the block comes from (and returns to) the heap.
    reserve_huge_page_heap(size_t(240) << 20);
    if (argc < 2) {
        print_help(stderr);
        return glint::exit_code::kUsage;
    }
    const std::string command = argv[1];
    if (command == "--help" || command == "-h" || command == "help") {
        print_help(stdout);
        return glint::exit_code::kOk;
    }
    if (command == "--version") {
        std::printf("glint %s\n", GLINT_VERSION);
        return glint::exit_code::kOk;
    }
    for (const Subcommand& s : kSubcommands) {
        if (command == s.name) {
            std::string name = std::string("glint ") + s.name;
            argv[1] = name.data();
            return s.main(argc - 1, argv + 1);
        }
    }
    std::fprintf(stderr, "glint: unknown command '%s'\n\n", command.c_str());
    print_help(stderr);
    return glint::exit_code::kUsage;
}
