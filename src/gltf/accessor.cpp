// Accessor decoding with overflow-safe bounds checks; see accessor.h.
#include "gltf/accessor.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <type_traits>

namespace glint::gltf {

int component_size(int component_type) {
    switch (component_type) {
        case kByte: case kUnsignedByte: return 1;
        case kShort: case kUnsignedShort: return 2;
        case kUnsignedInt: case kFloat: return 4;
        default: return 0;
    }
}

const char* component_type_name(int component_type) {
    switch (component_type) {
        case kByte: return "BYTE";
        case kUnsignedByte: return "UNSIGNED_BYTE";
        case kShort: return "SHORT";
        case kUnsignedShort: return "UNSIGNED_SHORT";
        case kUnsignedInt: return "UNSIGNED_INT";
        case kFloat: return "FLOAT";
        default: return "invalid";
    }
}

int type_components(const std::string& type, int* columns) {
    int cols = 1;
    int n = 0;
    if (type == "SCALAR") n = 1;
    else if (type == "VEC2") n = 2;
    else if (type == "VEC3") n = 3;
    else if (type == "VEC4") n = 4;
    else if (type == "MAT2") { n = 4; cols = 2; }
    else if (type == "MAT3") { n = 9; cols = 3; }
    else if (type == "MAT4") { n = 16; cols = 4; }
    if (columns) *columns = cols;
    return n;
}

namespace {

template <typename T>
T load(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));  // unaligned-safe
    return v;
}

// One component as float, with the glTF 2.0 (3.11) dequantization for normalized ints.
float load_float(const uint8_t* p, int component_type, bool normalized) {
    switch (component_type) {
        case kFloat: return load<float>(p);
        case kByte: {
            const float c = static_cast<float>(load<int8_t>(p));
            return normalized ? std::max(c / 127.0f, -1.0f) : c;
        }
        case kUnsignedByte: {
            const float c = static_cast<float>(load<uint8_t>(p));
            return normalized ? c / 255.0f : c;
        }
        case kShort: {
            const float c = static_cast<float>(load<int16_t>(p));
            return normalized ? std::max(c / 32767.0f, -1.0f) : c;
        }
        case kUnsignedShort: {
            const float c = static_cast<float>(load<uint16_t>(p));
            return normalized ? c / 65535.0f : c;
        }
        case kUnsignedInt: {
            const double c = static_cast<double>(load<uint32_t>(p));
            return static_cast<float>(normalized ? c / 4294967295.0 : c);
        }
        default: return 0.0f;
    }
}

uint32_t load_uint(const uint8_t* p, int component_type) {
    switch (component_type) {
        case kUnsignedByte: return load<uint8_t>(p);
        case kUnsignedShort: return load<uint16_t>(p);
        case kUnsignedInt: return load<uint32_t>(p);
        default: return 0;
    }
}

// Bytes per matrix column: columns start on 4-byte boundaries (glTF 2.0, 3.6.2.4
// "Data Alignment": MAT2/MAT3 with 1- or 2-byte components are padded).
uint64_t column_stride(const AccessorInfo& a) {
    const uint64_t rows = static_cast<uint64_t>(a.components / a.columns);
    const uint64_t bytes = rows * static_cast<uint64_t>(component_size(a.component_type));
    return a.columns > 1 ? (bytes + 3) / 4 * 4 : bytes;
}

}  // namespace

template <typename Out>
Result<std::vector<Out>> AccessorReader::read(int index, bool want_uint) const {
    const AccessorInfo* a = info(index);
    const std::string name = "accessor " + std::to_string(index);
    if (!a) return Error{name + " does not exist"};
    if (!a->problem.empty()) return Error{name + ": " + a->problem};
    if (want_uint && a->component_type != kUnsignedByte &&
        a->component_type != kUnsignedShort && a->component_type != kUnsignedInt)
        return Error{name + " has componentType " + component_type_name(a->component_type) +
                     ", but unsigned integers are required"};

    const uint64_t comps = static_cast<uint64_t>(a->components);
    const uint64_t csize = static_cast<uint64_t>(component_size(a->component_type));
    const uint64_t col_stride = column_stride(*a);
    const uint64_t elem_size = col_stride * static_cast<uint64_t>(a->columns);
    const uint64_t rows = comps / static_cast<uint64_t>(a->columns);
    // count * elem_size must not overflow (elem_size <= 64 bytes, MAT4 of floats).
    if (a->count > (std::numeric_limits<uint64_t>::max() / 64))
        return Error{name + " count " + std::to_string(a->count) + " is too large"};

    // Bounds before allocation, so that a huge count over a small view (or over no view
    // at all) fails without committing memory.
    const uint8_t* base = nullptr;
    uint64_t stride = elem_size;
    if (a->buffer_view >= 0) {
        if (a->buffer_view >= static_cast<int>(views_.size()))
            return Error{name + " names bufferView " + std::to_string(a->buffer_view) +
                         ", which does not exist"};
        const BufferViewData& v = views_[static_cast<size_t>(a->buffer_view)];
        if (!v.valid)
            return Error{name + " uses bufferView " + std::to_string(a->buffer_view) + ": " +
                         v.problem};
        stride = v.stride ? v.stride : elem_size;
        if (v.stride && v.stride < elem_size)
            return Error{name + ": bufferView " + std::to_string(a->buffer_view) +
                         " byteStride " + std::to_string(v.stride) +
                         " is smaller than the element size " + std::to_string(elem_size)};
        // Overflow-safe: offset + stride * (count - 1) + elem_size <= view size.
        if (a->count > 0) {
            const uint64_t last = a->count - 1;
            const bool overflow = stride != 0 && last > (v.size / stride + 1);
            const uint64_t end = overflow ? std::numeric_limits<uint64_t>::max()
                                          : a->byte_offset + last * stride + elem_size;
            if (overflow || a->byte_offset > v.size || end > v.size || end < a->byte_offset)
                return Error{name + " reads past the end of bufferView " +
                             std::to_string(a->buffer_view) + " (needs " +
                             (overflow ? std::string("more than 2^64") : std::to_string(end)) +
                             " bytes, has " + std::to_string(v.size) + ")"};
            base = v.data + a->byte_offset;
        }
    } else if (a->count > max_implicit_bytes_ / std::max<uint64_t>(elem_size, comps * sizeof(Out))) {
        // glTF 2.0, 3.6.2.3: without a bufferView the elements are zeros. They are
        // limited as if they were stored (or as decoded, when that is larger: one
        // UNSIGNED_BYTE becomes a 4-byte value), so that a few JSON bytes cannot demand
        // gigabytes.
        return Error{name + " has no bufferView and count " + std::to_string(a->count) +
                     ", more zeros than the buffer limit of " +
                     std::to_string(max_implicit_bytes_) + " bytes"};
    }
    std::vector<Out> out(static_cast<size_t>(a->count * comps), Out(0));

    auto decode_element = [&](const uint8_t* elem, Out* dst) {
        for (uint64_t c = 0; c < static_cast<uint64_t>(a->columns); ++c)
            for (uint64_t r = 0; r < rows; ++r) {
                const uint8_t* p = elem + c * col_stride + r * csize;
                if constexpr (std::is_same_v<Out, float>)
                    dst[c * rows + r] = load_float(p, a->component_type, a->normalized);
                else
                    dst[c * rows + r] = load_uint(p, a->component_type);
            }
    };
    if (base)
        for (uint64_t e = 0; e < a->count; ++e)
            decode_element(base + e * stride, out.data() + e * comps);

    if (a->sparse) {
        const SparseInfo& s = a->sparse_info;
        const std::string sname = name + " sparse";
        if (s.count > a->count)
            return Error{sname + " count " + std::to_string(s.count) + " exceeds count " +
                         std::to_string(a->count)};
        const uint64_t isize = static_cast<uint64_t>(component_size(s.indices_component_type));
        if (s.indices_component_type != kUnsignedByte &&
            s.indices_component_type != kUnsignedShort &&
            s.indices_component_type != kUnsignedInt)
            return Error{sname + ".indices componentType must be an unsigned integer"};
        auto view_for = [&](int vi, uint64_t offset, uint64_t bytes,
                            const char* what) -> Result<const uint8_t*> {
            if (vi < 0 || vi >= static_cast<int>(views_.size()))
                return Error{sname + "." + what + " names bufferView " + std::to_string(vi) +
                             ", which does not exist"};
            const BufferViewData& v = views_[static_cast<size_t>(vi)];
            if (!v.valid) return Error{sname + "." + what + ": " + v.problem};
            if (offset > v.size || bytes > v.size - offset)
                return Error{sname + "." + what + " reads past the end of bufferView " +
                             std::to_string(vi)};
            return v.data + offset;
        };
        Result<const uint8_t*> idx = view_for(s.indices_view, s.indices_offset,
                                              s.count * isize, "indices");
        if (!idx) return idx.error();
        Result<const uint8_t*> val = view_for(s.values_view, s.values_offset,
                                              s.count * elem_size, "values");
        if (!val) return val.error();
        uint64_t previous = 0;
        for (uint64_t i = 0; i < s.count; ++i) {
            const uint64_t target = load_uint(*idx + i * isize, s.indices_component_type);
            if (target >= a->count)
                return Error{sname + " index " + std::to_string(target) +
                             " is not below count " + std::to_string(a->count)};
            // glTF 2.0 5.1.3: sparse indices must strictly increase.
            if (i > 0 && target <= previous)
                return Error{sname + " indices do not strictly increase"};
            previous = target;
            decode_element(*val + i * elem_size, out.data() + target * comps);
        }
    }
    return out;
}

Result<std::vector<float>> AccessorReader::read_floats(int index) const {
    return read<float>(index, false);
}

Result<std::vector<uint32_t>> AccessorReader::read_uints(int index) const {
    return read<uint32_t>(index, true);
}

}  // namespace glint::gltf
