// Compressed geometry: KHR_draco_mesh_compression and EXT_meshopt_compression primitives
// built by the tests with the libraries' own encoders (libdraco, libmeshoptimizer), then
// imported; the decoded triangles must equal the ones encoded.
#include <cstdint>
#include <string>
#include <vector>

#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include "glint/gltf_import.h"
#include "gltf_fixture.h"

namespace glint {
namespace {

using json = nlohmann::json;
using testing::GltfFixture;

// A small fan of triangles with distinct, exactly representable coordinates.
struct Soup {
    std::vector<vec3> positions;  // 3 per triangle
};

Soup make_soup() {
    Soup s;
    for (int t = 0; t < 6; ++t) {
        const float x = static_cast<float>(t);
        s.positions.push_back(vec3(x, 0.0f, 0.0f));
        s.positions.push_back(vec3(x + 1.0f, 0.0f, 0.5f));
        s.positions.push_back(vec3(x + 0.5f, 1.0f + 0.25f * x, -0.5f));
    }
    return s;
}

// The world-space triangle corners a primitive draws, in index order.
std::vector<vec3> corners(const Primitive& p) {
    std::vector<vec3> out;
    for (uint32_t i : p.indices) out.push_back(p.positions[i]);
    return out;
}

TEST(CompressionImport, DracoSequentialMeshDecodesExactly) {
    const Soup soup = make_soup();
    const int faces = static_cast<int>(soup.positions.size() / 3);
    draco::TriangleSoupMeshBuilder builder;
    builder.Start(faces);
    const int pos = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
    for (int f = 0; f < faces; ++f)
        builder.SetAttributeValuesForFace(pos, draco::FaceIndex(f), &soup.positions[3 * f],
                                          &soup.positions[3 * f + 1], &soup.positions[3 * f + 2]);
    std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
    ASSERT_TRUE(mesh);
    draco::Encoder encoder;
    // Sequential encoding keeps the face order and, without quantization, the exact
    // float values, so the expected result is the soup itself.
    encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
    draco::EncoderBuffer encoded;
    ASSERT_TRUE(encoder.EncodeMeshToBuffer(*mesh, &encoded).ok());

    GltfFixture f;
    const size_t offset = f.append_bytes(encoded.data(), encoded.size());
    const int view = f.add_view(offset, encoded.size());
    const int position = f.add_accessor(-1, testing::kGlFloat, mesh->num_points(), "VEC3");
    const int indices = f.add_accessor(-1, testing::kGlUnsignedInt,
                                       static_cast<uint64_t>(faces) * 3, "SCALAR");
    f.add_mesh({{"POSITION", position}}, indices);
    f.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {
        {"bufferView", view},
        {"attributes", {{"POSITION", mesh->attribute(pos)->unique_id()}}}};
    f.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    f.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    const auto dir = testing::scratch_dir("CompressionImport", "Draco");

    Diagnostics d;
    Result<Scene> scene = import_gltf(f.write_glb(dir, "draco"), ImportOptions{}, d);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_TRUE(d.empty()) << d.warnings.front();
    ASSERT_EQ(scene->meshes.size(), 1u);
    ASSERT_EQ(scene->meshes[0].primitives.size(), 1u);
    EXPECT_EQ(corners(scene->meshes[0].primitives[0]), soup.positions);
}

TEST(CompressionImport, DracoGarbageSkipsThePrimitiveWithItsPath) {
    GltfFixture f;
    const std::vector<uint8_t> garbage(64, 0x5A);
    const int view = f.add_view(f.append(garbage), garbage.size());
    const int position = f.add_accessor(-1, testing::kGlFloat, 3, "VEC3");
    f.add_mesh({{"POSITION", position}});
    f.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {
        {"bufferView", view}, {"attributes", {{"POSITION", 0}}}};
    f.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    Diagnostics d;
    Result<Scene> scene = import_gltf(
        f.write_glb(testing::scratch_dir("CompressionImport", "DracoGarbage"), "bad"),
        ImportOptions{}, d);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_TRUE(scene->meshes[0].primitives.empty());
    ASSERT_FALSE(d.empty());
    EXPECT_NE(d.warnings[0].find("meshes[0].primitives[0].extensions.KHR_draco_mesh_compression"),
              std::string::npos) << d.warnings[0];
    EXPECT_NE(d.warnings[0].find("primitive skipped"), std::string::npos) << d.warnings[0];
}

TEST(CompressionImport, MeshoptAttributesAndTrianglesDecodeExactly) {
    const Soup soup = make_soup();
    // Index the soup's corners so that both codecs are exercised.
    const std::vector<vec3>& vertices = soup.positions;
    std::vector<uint32_t> index(vertices.size());
    for (size_t i = 0; i < index.size(); ++i) index[i] = static_cast<uint32_t>(i);

    std::vector<uint8_t> vbuf(meshopt_encodeVertexBufferBound(vertices.size(), sizeof(vec3)));
    vbuf.resize(meshopt_encodeVertexBuffer(vbuf.data(), vbuf.size(), vertices.data(),
                                           vertices.size(), sizeof(vec3)));
    std::vector<uint8_t> ibuf(meshopt_encodeIndexBufferBound(index.size(), vertices.size()));
    ibuf.resize(meshopt_encodeIndexBuffer(ibuf.data(), ibuf.size(), index.data(), index.size()));
    ASSERT_GT(vbuf.size(), 0u);
    ASSERT_GT(ibuf.size(), 0u);

    GltfFixture f;
    const size_t voff = f.append(vbuf);
    const size_t ioff = f.append(ibuf);
    // buffers[0]: the compressed bytes; buffers[1]: the fallback, which has no data.
    f.doc["buffers"] = json::array(
        {json::object(),
         {{"byteLength", vertices.size() * sizeof(vec3) + index.size() * 4},
          {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
    auto compressed_view = [&](size_t offset, size_t size, size_t fallback_offset,
                               size_t stride, size_t count, const char* mode) {
        json v = {{"buffer", 1},
                  {"byteOffset", fallback_offset},
                  {"byteLength", stride * count},
                  {"extensions",
                   {{"EXT_meshopt_compression",
                     {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size},
                      {"byteStride", stride}, {"count", count}, {"mode", mode}}}}}};
        if (std::string(mode) == "ATTRIBUTES") v["byteStride"] = stride;
        return f.push("bufferViews", v);
    };
    const int vview = compressed_view(voff, vbuf.size(), 0, sizeof(vec3), vertices.size(),
                                      "ATTRIBUTES");
    const int iview = compressed_view(ioff, ibuf.size(), vertices.size() * sizeof(vec3), 4,
                                      index.size(), "TRIANGLES");
    const int position = f.add_accessor(vview, testing::kGlFloat, vertices.size(), "VEC3");
    const int indices = f.add_accessor(iview, testing::kGlUnsignedInt, index.size(), "SCALAR");
    f.add_mesh({{"POSITION", position}}, indices);
    f.doc["extensionsUsed"] = {"EXT_meshopt_compression"};
    f.doc["extensionsRequired"] = {"EXT_meshopt_compression"};

    Diagnostics d;
    Result<Scene> scene = import_gltf(
        f.write_gltf(testing::scratch_dir("CompressionImport", "Meshopt"), "meshopt"),
        ImportOptions{}, d);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_TRUE(d.empty()) << d.warnings.front();
    ASSERT_EQ(scene->meshes[0].primitives.size(), 1u);
    EXPECT_EQ(corners(scene->meshes[0].primitives[0]), soup.positions);
}

}  // namespace
}  // namespace glint
