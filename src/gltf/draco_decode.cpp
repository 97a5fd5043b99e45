// KHR_draco_mesh_compression: the Draco bitstream replaces the accessors' data; the
// accessors still give count, type and normalization (extension spec, "Accessors").
#include "gltf/draco_decode.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

namespace glint::gltf {

Result<DracoPrimitive> decode_draco(const uint8_t* data, uint64_t size,
                                    const std::map<std::string, int>& ids,
                                    const std::map<std::string, const AccessorInfo*>& accessors) {
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(data), static_cast<size_t>(size));
    draco::Decoder decoder;
    auto status = decoder.DecodeMeshFromBuffer(&buffer);
    if (!status.ok()) return Error{std::string("Draco decode failed: ") + status.status().error_msg()};
    std::unique_ptr<draco::Mesh> mesh = std::move(status).value();
    if (!mesh) return Error{"Draco decode produced no mesh"};

    DracoPrimitive out;
    const uint32_t points = mesh->num_points();
    out.indices.reserve(static_cast<size_t>(mesh->num_faces()) * 3);
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
        const auto& face = mesh->face(f);
        for (int k = 0; k < 3; ++k) {
            const uint32_t idx = face[k].value();
            if (idx >= points) return Error{"Draco face index out of range"};
            out.indices.push_back(idx);
        }
    }
    for (const auto& [semantic, id] : ids) {
        const draco::PointAttribute* attr = mesh->GetAttributeByUniqueId(static_cast<uint32_t>(id));
        if (!attr) return Error{"Draco attribute id " + std::to_string(id) + " for " + semantic +
                                " is missing"};
        auto acc = accessors.find(semantic);
        const int comps = acc != accessors.end() && acc->second ? acc->second->components
                                                                : attr->num_components();
        if (comps < 1 || comps > 16) return Error{"bad component count for " + semantic};
        if (acc != accessors.end() && acc->second && acc->second->count != points)
            return Error{semantic + " accessor count differs from the Draco point count"};
        std::vector<float> values(static_cast<size_t>(points) * static_cast<size_t>(comps), 0.0f);
        float scale = 1.0f;
        // Normalized integer attributes stay integers in Draco; dequantize as glTF 2.0
        // 3.11 does for the accessor's component type.
        if (acc != accessors.end() && acc->second && acc->second->normalized &&
            !attr->normalized()) {
            switch (acc->second->component_type) {
                case kUnsignedByte: scale = 1.0f / 255.0f; break;
                case kByte: scale = 1.0f / 127.0f; break;
                case kUnsignedShort: scale = 1.0f / 65535.0f; break;
                case kShort: scale = 1.0f / 32767.0f; break;
                default: break;
            }
        }
        float tmp[16];
        for (uint32_t p = 0; p < points; ++p) {
            const draco::AttributeValueIndex vi = attr->mapped_index(draco::PointIndex(p));
            if (!attr->ConvertValue<float>(vi, static_cast<int8_t>(comps), tmp))
                return Error{"Draco attribute " + semantic + " could not be converted"};
            for (int c = 0; c < comps; ++c)
                values[static_cast<size_t>(p) * static_cast<size_t>(comps) + static_cast<size_t>(c)] =
                    std::max(tmp[c] * scale, scale != 1.0f ? -1.0f : tmp[c]);
        }
        out.attributes[semantic] = std::move(values);
    }
    return out;
}

}  // namespace glint::gltf
