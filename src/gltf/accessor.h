// Bounds-checked accessor decoding (glTF 2.0, 3.6 "Binary Data Storage"): every
// componentType, normalized integers with the spec's dequantization rule (3.11), byte
// offsets on accessor and bufferView, strides, matrix column padding, accessors without
// a bufferView (zeros) and sparse substitution. Nothing here reads outside a buffer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "glint/status.h"

namespace glint::gltf {

enum ComponentType : int {
    kByte = 5120,
    kUnsignedByte = 5121,
    kShort = 5122,
    kUnsignedShort = 5123,
    kUnsignedInt = 5125,
    kFloat = 5126,
};

int component_size(int component_type);  // 0 for an invalid type
const char* component_type_name(int component_type);

// A resolved bufferView: bytes that stay alive for the whole import.
struct BufferViewData {
    const uint8_t* data = nullptr;
    uint64_t size = 0;
    uint32_t stride = 0;  // byteStride; 0 when undefined (tightly packed)
    bool valid = false;
    std::string problem;  // why the view is unusable, when !valid
};

struct SparseInfo {
    uint64_t count = 0;
    int indices_view = -1;
    uint64_t indices_offset = 0;
    int indices_component_type = 0;
    int values_view = -1;
    uint64_t values_offset = 0;
};

struct AccessorInfo {
    int component_type = 0;
    int components = 0;  // total scalars per element (MAT4 = 16)
    int columns = 1;     // matrix columns (1 for scalars and vectors)
    uint64_t count = 0;
    bool normalized = false;
    int buffer_view = -1;  // -1: all zeros (before sparse)
    uint64_t byte_offset = 0;
    bool sparse = false;
    SparseInfo sparse_info;
    std::string type_name;  // "VEC3", ...
    std::string problem;    // non-empty: the accessor definition itself is invalid
};

// Number of scalars for a glTF accessor type name, and matrix columns; 0 if unknown.
int type_components(const std::string& type, int* columns);

class AccessorReader {
public:
    // `max_implicit_bytes` bounds accessors without a bufferView (all zeros): their
    // count * element size may not exceed it. The default equals
    // ImportLimits::max_total_buffer_bytes' default (2 GiB).
    AccessorReader(const std::vector<AccessorInfo>& accessors,
                   const std::vector<BufferViewData>& views,
                   uint64_t max_implicit_bytes = 2ull << 30)
        : accessors_(accessors), views_(views), max_implicit_bytes_(max_implicit_bytes) {}

    // Decodes accessor `index` to floats, count * components values, normalized
    // integers dequantized (glTF 2.0 3.11: c / (2^(n-1) - 1) clamped to -1 for signed,
    // c / (2^n - 1) for unsigned); non-normalized integers are converted as values.
    Result<std::vector<float>> read_floats(int index) const;

    // Decodes an accessor of unsigned integer components (indices, joints).
    Result<std::vector<uint32_t>> read_uints(int index) const;

    const AccessorInfo* info(int index) const {
        if (index < 0 || index >= static_cast<int>(accessors_.size())) return nullptr;
        return &accessors_[static_cast<size_t>(index)];
    }
    int size() const { return static_cast<int>(accessors_.size()); }

private:
    template <typename Out>
    Result<std::vector<Out>> read(int index, bool want_uint) const;

    const std::vector<AccessorInfo>& accessors_;
    const std::vector<BufferViewData>& views_;
    uint64_t max_implicit_bytes_;
};

}  // namespace glint::gltf
