// EXT_meshopt_compression decoding (extension spec: "Decoding" and "Filters").
#include "gltf/meshopt_decode.h"

#include <meshoptimizer.h>

namespace glint::gltf {

Result<std::vector<uint8_t>> decode_meshopt(const uint8_t* data, uint64_t size,
                                            const MeshoptView& v) {
    if (v.count == 0 || v.stride == 0) return Error{"count or byteStride is zero"};
    std::vector<uint8_t> out(static_cast<size_t>(v.count * v.stride));
    int rc = -1;
    if (v.mode == "ATTRIBUTES") {
        // The vertex codec works on 4-byte multiples up to 256 bytes.
        if (v.stride % 4 != 0 || v.stride > 256) return Error{"ATTRIBUTES byteStride is invalid"};
        rc = meshopt_decodeVertexBuffer(out.data(), v.count, v.stride, data, size);
    } else if (v.mode == "TRIANGLES") {
        if ((v.stride != 2 && v.stride != 4) || v.count % 3 != 0)
            return Error{"TRIANGLES needs byteStride 2 or 4 and a count divisible by 3"};
        rc = meshopt_decodeIndexBuffer(out.data(), v.count, v.stride, data, size);
    } else if (v.mode == "INDICES") {
        if (v.stride != 2 && v.stride != 4) return Error{"INDICES needs byteStride 2 or 4"};
        rc = meshopt_decodeIndexSequence(out.data(), v.count, v.stride, data, size);
    } else {
        return Error{"mode '" + v.mode + "' is unknown"};
    }
    if (rc != 0) return Error{"compressed data is malformed (meshoptimizer error " +
                              std::to_string(rc) + ")"};
    if (v.filter.empty() || v.filter == "NONE") return out;
    if (v.mode != "ATTRIBUTES") return Error{"filters apply to ATTRIBUTES only"};
    if (v.filter == "OCTAHEDRAL") {
        if (v.stride != 4 && v.stride != 8) return Error{"OCTAHEDRAL needs byteStride 4 or 8"};
        meshopt_decodeFilterOct(out.data(), v.count, v.stride);
    } else if (v.filter == "QUATERNION") {
        if (v.stride != 8) return Error{"QUATERNION needs byteStride 8"};
        meshopt_decodeFilterQuat(out.data(), v.count, v.stride);
    } else if (v.filter == "EXPONENTIAL") {
        meshopt_decodeFilterExp(out.data(), v.count, v.stride);
    } else {
        return Error{"filter '" + v.filter + "' is unknown"};
    }
    return out;
}

}  // namespace glint::gltf
