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

// Averages `factor` x `factor` blocks of RGBA8 rows (factor 1 to 8) into an image of
// ceil(width / factor) x ceil(height / factor): each output byte the rounded mean of its
// block's (fewer pixels at the right and bottom edges), appended to `out`, whose
// capacity the constructor reserves. Rows arrive in order, any number at a time;
// add_rows never allocates or throws, so a decoder may call it between its setjmp and
// longjmp.
class Rgba8BoxReducer {
public:
    Rgba8BoxReducer(size_t width, size_t height, int factor, std::vector<uint8_t>* out);
    // `count` rows of width * 4 bytes each. False when more rows arrive than the image
    // has.
    bool add_rows(const uint8_t* rows, size_t count) noexcept;
    // Every row has arrived and every output row is written.
    bool complete() const { return rows_seen_ == height_; }
    size_t out_width() const { return out_width_; }
    size_t out_height() const { return (height_ + factor_ - 1) / factor_; }

private:
    size_t width_, height_, factor_, out_width_;
    size_t rows_seen_ = 0, rows_in_block_ = 0;
    std::vector<uint32_t> sums_;  // out_width * 4
    std::vector<uint8_t> row_;    // one output row
    std::vector<uint8_t>* out_;
};

}  // namespace glint
