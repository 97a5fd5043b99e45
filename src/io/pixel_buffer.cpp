// Transparent-huge-page advice for decoded pixel buffers (see pixel_buffer.h). The advice
// is best effort: where madvise or THP is unavailable the buffers behave as plain
// vectors. Contents and sizes never depend on it.
#include "io/pixel_buffer.h"

#include <algorithm>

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

Rgba8BoxReducer::Rgba8BoxReducer(size_t width, size_t height, int factor,
                                 std::vector<uint8_t>* out)
    : width_(width),
      height_(height),
      factor_(static_cast<size_t>(factor < 1 ? 1 : factor)),
      out_width_((width + factor_ - 1) / factor_),
      sums_(out_width_ * 4, 0),
      row_(out_width_ * 4, 0),
      out_(out) {
    out_->clear();
    reserve_pixel_buffer(*out_, out_width_ * out_height() * 4);
}

bool Rgba8BoxReducer::add_rows(const uint8_t* rows, size_t count) noexcept {
    for (size_t r = 0; r < count; ++r) {
        if (rows_seen_ == height_) return false;
        const uint8_t* row = rows + r * width_ * 4;
        for (size_t x = 0; x < width_; ++x) {
            uint32_t* sum = sums_.data() + (x / factor_) * 4;
            for (size_t c = 0; c < 4; ++c) sum[c] += row[x * 4 + c];
        }
        ++rows_seen_;
        ++rows_in_block_;
        if (rows_in_block_ < factor_ && rows_seen_ < height_) continue;
        // The block's pixel count: its width (the last column of blocks may be
        // narrower) times the rows it got.
        for (size_t ox = 0; ox < out_width_; ++ox) {
            const size_t columns = std::min(factor_, width_ - ox * factor_);
            const uint32_t n = static_cast<uint32_t>(columns * rows_in_block_);
            for (size_t c = 0; c < 4; ++c) {
                uint32_t& sum = sums_[ox * 4 + c];
                row_[ox * 4 + c] = static_cast<uint8_t>((sum + n / 2) / n);
                sum = 0;
            }
        }
        rows_in_block_ = 0;
        if (!append_within_capacity(*out_, row_.data(), row_.size())) return false;
    }
    return true;
}

}  // namespace glint
