// Process-wide memory policy for programs that render: glint's main and the benchmarks
// (so that their figures are what `glint` pays). A library that embeds glint may call it
// too; it changes only how glibc's malloc obtains and keeps memory, never results.
#pragma once

namespace glint {

// Call once at the start of main, before other threads exist:
//  - freed blocks are kept for reuse (mmap threshold 256 MiB, trim threshold 1 GiB), so a
//    turntable or batch does not re-fault the arrays it just freed;
//  - one malloc arena for all threads, and 240 MiB of heap address space advised for
//    transparent huge pages, so that large blocks (libjpeg's coefficient buffers, the
//    Embree BVH, mesh arrays) fault in 2 MiB pages instead of 4 KiB ones.
// No effect where glibc's malloc or madvise is not in use (e.g. under AddressSanitizer).
void configure_process_memory();

}  // namespace glint
