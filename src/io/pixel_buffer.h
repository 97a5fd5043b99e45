// Sizing of large decoded-pixel buffers. On Linux the kernel backs fresh anonymous memory
// with 4 KiB pages faulted in one at a time, which dominated texture decoding in
// profiles (a 2048^2 RGBA8 texture is 4096 faults). These helpers reserve the buffer,
// mark it for transparent huge pages (2 MiB, 512x fewer faults) and only then size it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint {

// v.resize(count) (values zero), with the storage advised for huge pages before the
// first touch when it is large enough to benefit. Never fails differently from resize.
void resize_pixel_buffer(std::vector<uint8_t>& v, size_t count);
void resize_pixel_buffer(std::vector<float>& v, size_t count);
// v.reserve(count) with the same advice, contents untouched: for buffers filled by
// appending decoded rows, so the memory is written once instead of zeroed and then
// overwritten.
void reserve_pixel_buffer(std::vector<float>& v, size_t count);
void reserve_pixel_buffer(std::vector<uint8_t>& v, size_t count);

// Appends `count` bytes if they fit in the reserved capacity (so it never allocates and
// never throws); returns false and appends nothing otherwise.
bool append_within_capacity(std::vector<uint8_t>& v, const uint8_t* data,
                            size_t count) noexcept;

}  // namespace glint
