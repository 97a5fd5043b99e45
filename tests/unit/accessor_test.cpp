// Accessor decoding and import safety on glTF files generated at run time
// (gltf_fixture.h): every componentType, normalized integers, offsets, strides, matrix
// padding, accessors without a bufferView, sparse substitution, strip/fan conversion,
// and one diagnostic per bounds violation (JSON path and consequence asserted).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geom/render_mesh.h"
#include "glint/geometry.h"
#include "glint/gltf_import.h"
#include "glint/hash.h"
#include "glint/pose.h"
#include "gltf/accessor.h"
#include "gltf_fixture.h"

namespace glint {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::GltfFixture;
using testing::kGlByte;
using testing::kGlFloat;
using testing::kGlShort;
using testing::kGlUnsignedByte;
using testing::kGlUnsignedInt;
using testing::kGlUnsignedShort;

fs::path test_dir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return testing::scratch_dir("accessor_test",
                                std::string(info->test_suite_name()) + "." + info->name());
}

struct Imported {
    Result<Scene> scene = Error{"not run"};
    Diagnostics diag;
};

Imported import(const std::string& path, const ImportOptions& options = ImportOptions{}) {
    Imported out;
    out.scene = import_gltf(path, options, out.diag);
    return out;
}

std::string all_warnings(const Diagnostics& d) {
    std::string s;
    for (const std::string& w : d.warnings) s += "  " + w + "\n";
    return s.empty() ? "  (no warnings)\n" : s;
}

// True when one warning contains every piece, in order.
bool has_warning(const Diagnostics& d, std::initializer_list<std::string> pieces) {
    for (const std::string& w : d.warnings) {
        size_t at = 0;
        bool ok = true;
        for (const std::string& p : pieces) {
            const size_t f = w.find(p, at);
            if (f == std::string::npos) {
                ok = false;
                break;
            }
            at = f + p.size();
        }
        if (ok) return true;
    }
    return false;
}

#define EXPECT_WARNING(diag, ...) \
    EXPECT_TRUE(has_warning(diag, {__VA_ARGS__})) << "warnings:\n" << all_warnings(diag)

const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

// A fixture holding one float triangle; returns its POSITION accessor.
int add_triangle_positions(GltfFixture& f) {
    return f.add_accessor(f.add_view_of(kTriangle), kGlFloat, 3, "VEC3");
}

// A glTF with one triangle mesh of three positions and nothing else.
GltfFixture triangle_fixture() {
    GltfFixture f;
    f.add_mesh({{"POSITION", add_triangle_positions(f)}});
    return f;
}

const Primitive& only_primitive(const Scene& s) {
    static const Primitive kEmpty;
    if (s.meshes.size() != 1 || s.meshes[0].primitives.size() != 1) {
        ADD_FAILURE() << "expected one mesh with one primitive";
        return kEmpty;
    }
    return s.meshes[0].primitives[0];
}

// ---------------------------------------------------------------------------------------
// Container forms

TEST(AccessorImport, SameDataAsExternalBinDataUriAndGlb) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const std::vector<float> pos = {0.5f, -1.25f, 3.0f, 1e-3f, 2.0f, -7.5f, 100.0f, 0.0f, -0.0f};
    const int a = f.add_accessor(f.add_view_of(pos), kGlFloat, 3, "VEC3");
    const std::vector<uint16_t> idx = {2, 1, 0};
    const int i = f.add_accessor(f.add_view_of(idx), kGlUnsignedShort, 3, "SCALAR");
    f.add_mesh({{"POSITION", a}}, i);
    for (const std::string& path :
         {f.write_gltf(dir, "external"), f.write_embedded(dir, "embedded"),
          f.write_glb(dir, "binary")}) {
        SCOPED_TRACE(path);
        Imported r = import(path);
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
        const Primitive& p = only_primitive(*r.scene);
        ASSERT_EQ(p.positions.size(), 3u);
        for (size_t k = 0; k < 9; ++k) EXPECT_EQ(p.positions[k / 3][int(k % 3)], pos[k]);
        EXPECT_EQ(p.indices, (std::vector<uint32_t>{2, 1, 0}));
    }
}

// With hash_external_files the import lists every file it read through a uri, once, with
// the SHA-256 of its bytes; a file it could not read is listed with an empty digest, and
// neither data: URIs nor the GLB's own BIN chunk are listed (the asset's digest covers
// them). external_file_sha256 reads a uri the same way, so a later check agrees.
TEST(AccessorImport, ExternalFilesAreListedWithTheirDigests) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    f.add_mesh({{"POSITION", a}});
    const std::string tex = "not really a png";
    testing::write_file(dir / "tex.png", std::vector<uint8_t>(tex.begin(), tex.end()));
    f.doc["images"] = json::array({{{"uri", "tex.png"}},
                                   {{"uri", "tex.png"}},  // the same file twice
                                   {{"uri", "missing.png"}},
                                   {{"uri", "data:image/png;base64,AAAA"}}});
    const std::string path = f.write_gltf(dir, "ext", "geometry.bin");
    ImportOptions options;
    options.hash_external_files = true;
    Imported r = import(path, options);
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const std::vector<ExternalFile>& files = r.scene->external_files;
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[0].uri, "geometry.bin");
    EXPECT_EQ(files[0].sha256, *sha256_file_hex((dir / "geometry.bin").string()));
    EXPECT_EQ(files[1].uri, "tex.png");
    EXPECT_EQ(files[1].sha256, sha256_hex(tex));
    EXPECT_EQ(files[2].uri, "missing.png");
    EXPECT_EQ(files[2].sha256, "");
    for (const ExternalFile& file : files) {
        uint64_t size = 0;
        Result<std::string> again = external_file_sha256(path, file.uri, 1 << 20, &size);
        if (file.sha256.empty()) {
            EXPECT_FALSE(again) << file.uri;
        } else {
            ASSERT_TRUE(again) << again.error().message;
            EXPECT_EQ(*again, file.sha256);
            EXPECT_EQ(size, fs::file_size(dir / file.uri));
        }
    }
    // Contained like the importer: a uri that leaves the asset's folder is not read.
    EXPECT_FALSE(external_file_sha256(path, "../ext.gltf", 1 << 20));
    EXPECT_FALSE(external_file_sha256(path, "tex.png", 4));  // over max_bytes

    // Off by default; a GLB with its own BIN chunk depends on no other file.
    EXPECT_TRUE(import(path).scene->external_files.empty());
    f.doc.erase("images");
    Imported glb = import(f.write_glb(dir, "self_contained"), options);
    ASSERT_TRUE(glb.scene) << glb.scene.error().message;
    EXPECT_TRUE(glb.scene->external_files.empty());
}

// KHR_materials_ior and KHR_materials_specular are read into the material, with their
// defaults where absent; out-of-range values get a warning naming the JSON path.
TEST(AccessorImport, MaterialIorAndSpecularAreRead) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    f.add_mesh({{"POSITION", a}});
    f.doc["textures"] = json::array({json::object(), json::object()});
    f.doc["materials"] = json::array({
        {{"extensions",
          {{"KHR_materials_ior", {{"ior", 1.33}}},
           {"KHR_materials_specular",
            {{"specularFactor", 0.25},
             {"specularTexture", {{"index", 0}}},
             {"specularColorFactor", {2.0, 0.5, 0.0}},
             {"specularColorTexture", {{"index", 1}, {"texCoord", 1}}}}}}}},
        {{"extensions", {{"KHR_materials_ior", {{"ior", 0}}}, {"KHR_materials_specular", json::object()}}}},
        {{"extensions",
          {{"KHR_materials_ior", {{"ior", 0.5}}},
           {"KHR_materials_specular",
            {{"specularFactor", 1.5}, {"specularColorFactor", {-1.0, 1.0, 1.0}}}}}}},
        json::object()});
    f.doc["extensionsUsed"] = {"KHR_materials_ior", "KHR_materials_specular"};
    Imported r = import(f.write_gltf(dir, "specular"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const std::vector<Material>& m = r.scene->materials;
    ASSERT_EQ(m.size(), 4u);
    EXPECT_FLOAT_EQ(m[0].ior, 1.33f);
    EXPECT_FLOAT_EQ(m[0].specular_factor, 0.25f);
    EXPECT_EQ(m[0].specular_texture.texture, 0);
    EXPECT_EQ(m[0].specular_color_factor, vec3(2.0f, 0.5f, 0.0f));
    EXPECT_EQ(m[0].specular_color_texture.texture, 1);
    EXPECT_EQ(m[0].specular_color_texture.tex_coord, 1);
    EXPECT_TRUE(m[0].unsupported_extensions.empty());
    EXPECT_EQ(m[1].ior, 0.0f);  // allowed: f0 = 1
    EXPECT_EQ(m[1].specular_factor, 1.0f);
    EXPECT_EQ(m[1].specular_color_factor, vec3(1.0f));
    EXPECT_FALSE(m[1].specular_texture.valid());
    EXPECT_EQ(m[2].ior, 1.5f);
    EXPECT_WARNING(r.diag, "materials[2].extensions.KHR_materials_ior.ior", "neither 0 nor at least 1",
                   "1.5 used");
    EXPECT_EQ(m[2].specular_factor, 1.0f);
    EXPECT_WARNING(r.diag, "materials[2].extensions.KHR_materials_specular.specularFactor",
                   "outside [0, 1]", "1 used");
    EXPECT_EQ(m[2].specular_color_factor, vec3(0.0f, 1.0f, 1.0f));
    EXPECT_WARNING(r.diag, "materials[2].extensions.KHR_materials_specular.specularColorFactor",
                   "negative", "read as 0");
    EXPECT_EQ(m[3].ior, 1.5f);
    EXPECT_EQ(m[3].specular_factor, 1.0f);
}

// KHR_materials_clearcoat is read with its defaults (no layer) and range warnings.
TEST(AccessorImport, MaterialClearcoatIsRead) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    f.add_mesh({{"POSITION", a}});
    f.doc["textures"] = json::array({json::object(), json::object(), json::object()});
    f.doc["materials"] = json::array({
        {{"extensions",
          {{"KHR_materials_clearcoat",
            {{"clearcoatFactor", 0.75},
             {"clearcoatTexture", {{"index", 0}}},
             {"clearcoatRoughnessFactor", 0.2},
             {"clearcoatRoughnessTexture", {{"index", 1}}},
             {"clearcoatNormalTexture", {{"index", 2}, {"scale", 0.5}}}}}}}},
        {{"extensions", {{"KHR_materials_clearcoat", {{"clearcoatFactor", 2.0}}}}}},
        json::object()});
    Imported r = import(f.write_gltf(dir, "clearcoat"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const std::vector<Material>& m = r.scene->materials;
    ASSERT_EQ(m.size(), 3u);
    EXPECT_FLOAT_EQ(m[0].clearcoat_factor, 0.75f);
    EXPECT_EQ(m[0].clearcoat_texture.texture, 0);
    EXPECT_FLOAT_EQ(m[0].clearcoat_roughness_factor, 0.2f);
    EXPECT_EQ(m[0].clearcoat_roughness_texture.texture, 1);
    EXPECT_EQ(m[0].clearcoat_normal_texture.texture, 2);
    EXPECT_FLOAT_EQ(m[0].clearcoat_normal_texture.scale, 0.5f);
    EXPECT_TRUE(m[0].unsupported_extensions.empty());
    EXPECT_EQ(m[1].clearcoat_factor, 1.0f);
    EXPECT_WARNING(r.diag, "materials[1].extensions.KHR_materials_clearcoat.clearcoatFactor",
                   "outside [0, 1]", "1 used");
    EXPECT_EQ(m[2].clearcoat_factor, 0.0f);
    EXPECT_EQ(m[2].clearcoat_roughness_factor, 0.0f);
}

// KHR_materials_diffuse_transmission is read with its defaults (factor 0: none, colour
// white) and range warnings; the colour is clamped to 1 as well as to 0.
TEST(AccessorImport, MaterialDiffuseTransmissionIsRead) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["textures"] = json::array({json::object(), json::object()});
    f.doc["materials"] = json::array({
        {{"extensions",
          {{"KHR_materials_diffuse_transmission",
            {{"diffuseTransmissionFactor", 0.25},
             {"diffuseTransmissionTexture", {{"index", 0}}},
             {"diffuseTransmissionColorFactor", {1.0, 0.9, 0.85}},
             {"diffuseTransmissionColorTexture", {{"index", 1}, {"texCoord", 1}}}}}}}},
        {{"extensions",
          {{"KHR_materials_diffuse_transmission",
            {{"diffuseTransmissionFactor", 1.5},
             {"diffuseTransmissionColorFactor", {2.0, -1.0, 0.5}}}}}}},
        {{"extensions", {{"KHR_materials_diffuse_transmission", json::object()}}}}});
    Imported r = import(f.write_gltf(dir, "diffuse_transmission"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const std::vector<Material>& m = r.scene->materials;
    ASSERT_EQ(m.size(), 3u);
    EXPECT_FLOAT_EQ(m[0].diffuse_transmission_factor, 0.25f);
    EXPECT_EQ(m[0].diffuse_transmission_texture.texture, 0);
    EXPECT_EQ(m[0].diffuse_transmission_color_factor, vec3(1.0f, 0.9f, 0.85f));
    EXPECT_EQ(m[0].diffuse_transmission_color_texture.texture, 1);
    EXPECT_EQ(m[0].diffuse_transmission_color_texture.tex_coord, 1);
    EXPECT_TRUE(m[0].unsupported_extensions.empty());
    EXPECT_EQ(m[1].diffuse_transmission_factor, 1.0f);
    EXPECT_WARNING(r.diag,
                   "materials[1].extensions.KHR_materials_diffuse_transmission."
                   "diffuseTransmissionFactor",
                   "outside [0, 1]", "1 used");
    EXPECT_EQ(m[1].diffuse_transmission_color_factor, vec3(1.0f, 0.0f, 0.5f));
    EXPECT_WARNING(r.diag,
                   "materials[1].extensions.KHR_materials_diffuse_transmission."
                   "diffuseTransmissionColorFactor",
                   "outside [0, 1]", "used");
    EXPECT_EQ(m[2].diffuse_transmission_factor, 0.0f);
    EXPECT_EQ(m[2].diffuse_transmission_color_factor, vec3(1.0f));
    EXPECT_FALSE(m[2].diffuse_transmission_texture.valid());
    EXPECT_FALSE(m[2].diffuse_transmission_color_texture.valid());
}

// KHR_materials_sheen is read with its defaults (black: no layer) and range warnings.
TEST(AccessorImport, MaterialSheenIsRead) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["textures"] = json::array({json::object(), json::object()});
    f.doc["materials"] = json::array({
        {{"extensions",
          {{"KHR_materials_sheen",
            {{"sheenColorFactor", {0.9, 0.5, 0.25}},
             {"sheenColorTexture", {{"index", 0}}},
             {"sheenRoughnessFactor", 0.3},
             {"sheenRoughnessTexture", {{"index", 1}, {"texCoord", 1}}}}}}}},
        {{"extensions",
          {{"KHR_materials_sheen", {{"sheenColorFactor", {1.5, -0.5, 0.5}},
                                    {"sheenRoughnessFactor", 2.0}}}}}},
        {{"extensions", {{"KHR_materials_sheen", json::object()}}}}});
    Imported r = import(f.write_gltf(dir, "sheen"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const std::vector<Material>& m = r.scene->materials;
    ASSERT_EQ(m.size(), 3u);
    EXPECT_EQ(m[0].sheen_color_factor, vec3(0.9f, 0.5f, 0.25f));
    EXPECT_EQ(m[0].sheen_color_texture.texture, 0);
    EXPECT_FLOAT_EQ(m[0].sheen_roughness_factor, 0.3f);
    EXPECT_EQ(m[0].sheen_roughness_texture.texture, 1);
    EXPECT_EQ(m[0].sheen_roughness_texture.tex_coord, 1);
    EXPECT_TRUE(m[0].unsupported_extensions.empty());
    EXPECT_EQ(m[1].sheen_color_factor, vec3(1.0f, 0.0f, 0.5f));
    EXPECT_WARNING(r.diag, "materials[1].extensions.KHR_materials_sheen.sheenColorFactor",
                   "outside [0, 1]", "used");
    EXPECT_EQ(m[1].sheen_roughness_factor, 1.0f);
    EXPECT_WARNING(r.diag, "materials[1].extensions.KHR_materials_sheen.sheenRoughnessFactor",
                   "outside [0, 1]", "1 used");
    EXPECT_EQ(m[2].sheen_color_factor, vec3(0.0f));
    EXPECT_EQ(m[2].sheen_roughness_factor, 0.0f);
    EXPECT_FALSE(m[2].sheen_color_texture.valid());
}

// KHR_materials_anisotropy is read with its defaults (strength 0: isotropic), any finite
// rotation, and warnings for a strength outside [0, 1] or a rotation that is no number.
TEST(AccessorImport, MaterialAnisotropyIsRead) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["textures"] = json::array({json::object()});
    f.doc["materials"] = json::array({
        {{"extensions",
          {{"KHR_materials_anisotropy",
            {{"anisotropyStrength", 0.6},
             {"anisotropyRotation", -4.0},
             {"anisotropyTexture", {{"index", 0}, {"texCoord", 1}}}}}}}},
        {{"extensions",
          {{"KHR_materials_anisotropy",
            {{"anisotropyStrength", 1.5}, {"anisotropyRotation", "north"}}}}}},
        {{"extensions", {{"KHR_materials_anisotropy", json::object()}}}}});
    Imported r = import(f.write_gltf(dir, "anisotropy"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const std::vector<Material>& m = r.scene->materials;
    ASSERT_EQ(m.size(), 3u);
    EXPECT_FLOAT_EQ(m[0].anisotropy_strength, 0.6f);
    EXPECT_FLOAT_EQ(m[0].anisotropy_rotation, -4.0f);
    EXPECT_EQ(m[0].anisotropy_texture.texture, 0);
    EXPECT_EQ(m[0].anisotropy_texture.tex_coord, 1);
    EXPECT_TRUE(m[0].unsupported_extensions.empty());
    EXPECT_EQ(m[1].anisotropy_strength, 1.0f);
    EXPECT_WARNING(r.diag, "materials[1].extensions.KHR_materials_anisotropy.anisotropyStrength",
                   "outside [0, 1]", "1 used");
    EXPECT_EQ(m[1].anisotropy_rotation, 0.0f);
    EXPECT_WARNING(r.diag, "materials[1].extensions.KHR_materials_anisotropy.anisotropyRotation",
                   "is not a finite number", "default used");
    EXPECT_EQ(m[2].anisotropy_strength, 0.0f);
    EXPECT_EQ(m[2].anisotropy_rotation, 0.0f);
    EXPECT_FALSE(m[2].anisotropy_texture.valid());
}

// KHR_materials_iridescence is read with its defaults (factor 0: no film, IOR 1.3,
// 100-400 nm) and warnings for out-of-range values.
TEST(AccessorImport, MaterialIridescenceIsRead) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["textures"] = json::array({json::object(), json::object()});
    f.doc["materials"] = json::array({
        {{"extensions",
          {{"KHR_materials_iridescence",
            {{"iridescenceFactor", 0.7},
             {"iridescenceTexture", {{"index", 0}}},
             {"iridescenceIor", 1.8},
             {"iridescenceThicknessMinimum", 50.0},
             {"iridescenceThicknessMaximum", 900.0},
             {"iridescenceThicknessTexture", {{"index", 1}, {"texCoord", 1}}}}}}}},
        {{"extensions",
          {{"KHR_materials_iridescence",
            {{"iridescenceFactor", 3.0},
             {"iridescenceIor", 0.5},
             {"iridescenceThicknessMinimum", -10.0}}}}}},
        {{"extensions", {{"KHR_materials_iridescence", json::object()}}}}});
    Imported r = import(f.write_gltf(dir, "iridescence"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const std::vector<Material>& m = r.scene->materials;
    ASSERT_EQ(m.size(), 3u);
    EXPECT_FLOAT_EQ(m[0].iridescence_factor, 0.7f);
    EXPECT_EQ(m[0].iridescence_texture.texture, 0);
    EXPECT_FLOAT_EQ(m[0].iridescence_ior, 1.8f);
    EXPECT_FLOAT_EQ(m[0].iridescence_thickness_min, 50.0f);
    EXPECT_FLOAT_EQ(m[0].iridescence_thickness_max, 900.0f);
    EXPECT_EQ(m[0].iridescence_thickness_texture.texture, 1);
    EXPECT_EQ(m[0].iridescence_thickness_texture.tex_coord, 1);
    EXPECT_TRUE(m[0].unsupported_extensions.empty());
    const std::string where = "materials[1].extensions.KHR_materials_iridescence.";
    EXPECT_EQ(m[1].iridescence_factor, 1.0f);
    EXPECT_WARNING(r.diag, where + "iridescenceFactor", "outside [0, 1]", "1 used");
    EXPECT_EQ(m[1].iridescence_ior, 1.3f);
    EXPECT_WARNING(r.diag, where + "iridescenceIor", "below 1", "1.3 used");
    EXPECT_EQ(m[1].iridescence_thickness_min, 100.0f);
    EXPECT_WARNING(r.diag, where + "iridescenceThicknessMinimum", "negative", "100 used");
    EXPECT_EQ(m[2].iridescence_factor, 0.0f);
    EXPECT_EQ(m[2].iridescence_ior, 1.3f);
    EXPECT_EQ(m[2].iridescence_thickness_min, 100.0f);
    EXPECT_EQ(m[2].iridescence_thickness_max, 400.0f);
    EXPECT_FALSE(m[2].iridescence_texture.valid());
}

// KHR_materials_transmission is read with its default (none) and a range warning, and
// is no longer listed among the unrendered extensions.
TEST(AccessorImport, MaterialTransmissionIsRead) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    f.add_mesh({{"POSITION", a}});
    f.doc["textures"] = json::array({json::object()});
    f.doc["materials"] = json::array({
        {{"extensions",
          {{"KHR_materials_transmission",
            {{"transmissionFactor", 0.8}, {"transmissionTexture", {{"index", 0}}}}}}}},
        {{"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", -0.5}}}}}},
        {{"extensions", {{"KHR_materials_transmission", json::object()}}}},
        json::object()});
    Imported r = import(f.write_gltf(dir, "transmission"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const std::vector<Material>& m = r.scene->materials;
    ASSERT_EQ(m.size(), 4u);
    EXPECT_FLOAT_EQ(m[0].transmission_factor, 0.8f);
    EXPECT_EQ(m[0].transmission_texture.texture, 0);
    EXPECT_TRUE(m[0].unsupported_extensions.empty());
    EXPECT_EQ(m[1].transmission_factor, 0.0f);
    EXPECT_WARNING(r.diag,
                   "materials[1].extensions.KHR_materials_transmission.transmissionFactor",
                   "outside [0, 1]", "0 used");
    EXPECT_EQ(m[2].transmission_factor, 0.0f);  // the extension's default
    EXPECT_EQ(m[3].transmission_factor, 0.0f);
    EXPECT_FALSE(m[3].transmission_texture.valid());
}

// KHR_materials_volume: thickness, attenuation distance and colour with the
// extension's defaults (thin-walled, +inf, white) and range warnings; a volume boundary
// needs a thickness and transmission.
TEST(AccessorImport, MaterialVolumeIsRead) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    f.add_mesh({{"POSITION", a}});
    const json transmission = {{"transmissionFactor", 1.0}};
    f.doc["materials"] = json::array({
        {{"extensions",
          {{"KHR_materials_transmission", transmission},
           {"KHR_materials_volume",
            {{"thicknessFactor", 0.5},
             {"attenuationDistance", 2.0},
             {"attenuationColor", {0.5, 0.25, 1.0}}}}}}},
        {{"extensions",
          {{"KHR_materials_transmission", transmission},
           {"KHR_materials_volume",
            {{"thicknessFactor", -1.0},
             {"attenuationDistance", 0.0},
             {"attenuationColor", {1.5, -0.5, 0.5}}}}}}},
        {{"extensions", {{"KHR_materials_transmission", transmission},
                         {"KHR_materials_volume", json::object()}}}},
        // Without transmission the volume has no effect (light cannot enter it).
        {{"extensions", {{"KHR_materials_volume", {{"thicknessFactor", 1.0}}}}}},
        {{"extensions", {{"KHR_materials_volume", {{"attenuationDistance", "far"}}}}}},
        // Beyond float range: only the thickness's sign matters, and so far a medium
        // absorbs nothing.
        {{"extensions", {{"KHR_materials_transmission", transmission},
                         {"KHR_materials_volume",
                          {{"thicknessFactor", 1e300}, {"attenuationDistance", 1e300}}}}}},
        {{"extensions", {{"KHR_materials_volume", 7}, {"KHR_materials_dispersion", {{"dispersion", -1}}}}}},
        {{"extensions", {{"KHR_materials_ior", {{"ior", 1.6}}},
                         {"KHR_materials_dispersion", {{"dispersion", 0.5}}}}}}});
    Imported r = import(f.write_gltf(dir, "volume"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const std::vector<Material>& m = r.scene->materials;
    ASSERT_EQ(m.size(), 8u);
    EXPECT_FLOAT_EQ(m[0].thickness_factor, 0.5f);
    EXPECT_FLOAT_EQ(m[0].attenuation_distance, 2.0f);
    EXPECT_EQ(m[0].attenuation_color, vec3(0.5f, 0.25f, 1.0f));
    EXPECT_TRUE(m[0].unsupported_extensions.empty());
    EXPECT_TRUE(m[0].is_volume_boundary());

    EXPECT_EQ(m[1].thickness_factor, 0.0f);
    EXPECT_WARNING(r.diag, "materials[1].extensions.KHR_materials_volume.thicknessFactor",
                   "is negative", "thin-walled");
    EXPECT_TRUE(std::isinf(m[1].attenuation_distance));
    EXPECT_WARNING(r.diag, "materials[1].extensions.KHR_materials_volume.attenuationDistance",
                   "not above 0", "+inf used");
    EXPECT_EQ(m[1].attenuation_color, vec3(1.0f, 0.0f, 0.5f));
    EXPECT_WARNING(r.diag, "materials[1].extensions.KHR_materials_volume.attenuationColor",
                   "outside [0, 1]", "[1, 0, 0.5] used");
    EXPECT_FALSE(m[1].is_volume_boundary());

    EXPECT_EQ(m[2].thickness_factor, 0.0f);  // the extension's defaults
    EXPECT_TRUE(std::isinf(m[2].attenuation_distance));
    EXPECT_EQ(m[2].attenuation_color, vec3(1.0f));
    EXPECT_FALSE(m[2].is_volume_boundary());
    EXPECT_FALSE(m[3].is_volume_boundary());
    EXPECT_TRUE(std::isinf(m[4].attenuation_distance));
    EXPECT_WARNING(r.diag, "materials[4].extensions.KHR_materials_volume.attenuationDistance",
                   "is not a finite number", "default used");
    EXPECT_EQ(m[5].thickness_factor, std::numeric_limits<float>::max());
    EXPECT_TRUE(m[5].is_volume_boundary());
    EXPECT_TRUE(std::isinf(m[5].attenuation_distance));
    EXPECT_FALSE(all_warnings(r.diag).find("materials[5]") != std::string::npos) << all_warnings(r.diag);
    EXPECT_WARNING(r.diag, "materials[6].extensions.KHR_materials_volume: is not an object");
    EXPECT_EQ(m[6].dispersion, 0.0f);
    EXPECT_WARNING(r.diag, "materials[6].extensions.KHR_materials_dispersion.dispersion",
                   "-1 is negative", "no dispersion");
    // KHR_materials_dispersion: Abbe number V_d = 20 / 0.5 = 40, so n_F - n_C =
    // (ior - 1) / 40 = 0.015 between the F and C lines; the d line keeps the IOR.
    EXPECT_EQ(m[7].dispersion, 0.5f);
    EXPECT_TRUE(m[7].unsupported_extensions.empty());
    Material probe = m[7];
    EXPECT_GT(probe.dispersed_ior(2), probe.dispersed_ior(1));  // blue bends most
    EXPECT_GT(probe.dispersed_ior(1), probe.dispersed_ior(0));
    // Cauchy's equation through the channel wavelengths, checked at its own terms:
    // n(lambda) = A + B / lambda^2 with n(587.56) = 1.6 and n(486.13) - n(656.27) = 0.015.
    const double cauchy_b = 0.015 / (1.0 / (486.13 * 486.13) - 1.0 / (656.27 * 656.27));
    const double cauchy_a = 1.6 - cauchy_b / (587.56 * 587.56);
    const double lambdas[3] = {611.3, 549.1, 464.3};
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(probe.dispersed_ior(c), cauchy_a + cauchy_b / (lambdas[c] * lambdas[c]), 2e-5)
            << c;
    probe.dispersion = 0.0f;
    for (int c = 0; c < 3; ++c) EXPECT_EQ(probe.dispersed_ior(c), 1.6f);
}

// ---------------------------------------------------------------------------------------
// Component types and normalization (glTF 2.0, 3.11 "Animations" dequantization table,
// also KHR_mesh_quantization): signed f = max(c / (2^(n-1) - 1), -1), unsigned
// f = c / (2^n - 1). Non-normalized integers keep their value.

// Six raw components per type: two per vertex of a VEC2 TEXCOORD on three vertices.
const std::vector<int8_t> kBytes = {-128, 127, -1, 0, 64, -127};
const std::vector<uint8_t> kUBytes = {0, 255, 1, 128, 254, 7};
const std::vector<int16_t> kShorts = {-32768, 32767, -1, 0, 16384, -32767};
const std::vector<uint16_t> kUShorts = {0, 65535, 1, 32768, 65534, 300};
const std::vector<float> kFloats = {0.5f, -2.25f, 1e-3f, 3.0e38f, -0.0f, 7.0f};

// VEC2 of 1-byte components is 2 bytes, but vertex attributes must start on 4-byte
// boundaries (glTF 2.0, 3.6.2.4), so byte texcoords get byteStride 4 with padding.
template <typename T>
int add_vec2_texcoord(GltfFixture& f, const std::vector<T>& v, int type, bool normalized) {
    if (sizeof(T) == 1) {
        std::vector<T> padded;
        for (size_t k = 0; k < v.size(); k += 2) {
            padded.push_back(v[k]);
            padded.push_back(v[k + 1]);
            padded.push_back(T(0x5A));  // padding that must not be read
            padded.push_back(T(0x5A));
        }
        return f.add_accessor(f.add_view_of(padded, 4), type, 3, "VEC2", 0, normalized);
    }
    return f.add_accessor(f.add_view_of(v), type, 3, "VEC2", 0, normalized);
}

TEST(AccessorImport, EveryComponentTypeRawAndNormalized) {
    const fs::path dir = test_dir();
    GltfFixture f;
    json attrs = {{"POSITION", add_triangle_positions(f)}};
    attrs["TEXCOORD_0"] = add_vec2_texcoord(f, kBytes, kGlByte, false);
    attrs["TEXCOORD_1"] = add_vec2_texcoord(f, kUBytes, kGlUnsignedByte, false);
    attrs["TEXCOORD_2"] = add_vec2_texcoord(f, kShorts, kGlShort, false);
    attrs["TEXCOORD_3"] = add_vec2_texcoord(f, kUShorts, kGlUnsignedShort, false);
    attrs["TEXCOORD_4"] = add_vec2_texcoord(f, kFloats, kGlFloat, false);
    attrs["TEXCOORD_5"] = add_vec2_texcoord(f, kBytes, kGlByte, true);
    attrs["TEXCOORD_6"] = add_vec2_texcoord(f, kUBytes, kGlUnsignedByte, true);
    attrs["TEXCOORD_7"] = add_vec2_texcoord(f, kShorts, kGlShort, true);
    attrs["TEXCOORD_8"] = add_vec2_texcoord(f, kUShorts, kGlUnsignedShort, true);
    f.add_mesh(attrs);
    f.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
    f.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
    Imported r = import(f.write_gltf(dir, "types"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
    const Primitive& p = only_primitive(*r.scene);
    ASSERT_EQ(p.texcoords.size(), 9u);
    auto expect_set = [&](size_t set, const std::vector<float>& want) {
        SCOPED_TRACE("TEXCOORD_" + std::to_string(set));
        ASSERT_EQ(p.texcoords[set].size(), 3u);
        for (size_t k = 0; k < 6; ++k)
            EXPECT_FLOAT_EQ(p.texcoords[set][k / 2][int(k % 2)], want[k]) << "component " << k;
    };
    // Raw integers keep their values.
    expect_set(0, {-128, 127, -1, 0, 64, -127});
    expect_set(1, {0, 255, 1, 128, 254, 7});
    expect_set(2, {-32768, 32767, -1, 0, 16384, -32767});
    expect_set(3, {0, 65535, 1, 32768, 65534, 300});
    expect_set(4, kFloats);
    // Normalized: the ends of each range map to exactly -1, 1 and 0; -128 and -32768
    // clamp to -1 rather than going below it.
    expect_set(5, {-1.0f, 1.0f, -1.0f / 127, 0.0f, 64.0f / 127, -1.0f});
    expect_set(6, {0.0f, 1.0f, 1.0f / 255, 128.0f / 255, 254.0f / 255, 7.0f / 255});
    expect_set(7, {-1.0f, 1.0f, -1.0f / 32767, 0.0f, 16384.0f / 32767, -1.0f});
    expect_set(8, {0.0f, 1.0f, 1.0f / 65535, 32768.0f / 65535, 65534.0f / 65535,
                   300.0f / 65535});
}

TEST(AccessorImport, IndicesOfEveryUnsignedType) {
    const fs::path dir = test_dir();
    // Four vertices, two triangles; the same index list stored as u8, u16 and u32.
    const std::vector<uint32_t> want = {0, 1, 2, 2, 1, 3};
    for (int type : {kGlUnsignedByte, kGlUnsignedShort, kGlUnsignedInt}) {
        SCOPED_TRACE(type);
        GltfFixture f;
        const std::vector<float> quad = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
        const int a = f.add_accessor(f.add_view_of(quad), kGlFloat, 4, "VEC3");
        int view = -1;
        if (type == kGlUnsignedByte) view = f.add_view_of(std::vector<uint8_t>(want.begin(), want.end()));
        if (type == kGlUnsignedShort) view = f.add_view_of(std::vector<uint16_t>(want.begin(), want.end()));
        if (type == kGlUnsignedInt) view = f.add_view_of(want);
        f.add_mesh({{"POSITION", a}}, f.add_accessor(view, type, 6, "SCALAR"));
        Imported r = import(f.write_glb(dir, "indices" + std::to_string(type)));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_EQ(only_primitive(*r.scene).indices, want);
    }
}

TEST(AccessorImport, SignedIndicesAreRejected) {
    // glTF 2.0, 5.24.1: indices are UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT.
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int i = f.add_accessor(f.add_view_of(std::vector<int16_t>{0, 1, 2}), kGlShort, 3, "SCALAR");
    f.add_mesh({{"POSITION", a}}, i);
    Imported r = import(f.write_gltf(dir, "signed"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
    EXPECT_WARNING(r.diag, "signed.gltf: meshes[0].primitives[0].indices: ",
                   "componentType SHORT, but unsigned integers are required", "; primitive skipped");
}

TEST(AccessorImport, JointsAndNormalizedWeights) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    // JOINTS_0 as u8, JOINTS_1 as u16; WEIGHTS_0 as normalized u8, WEIGHTS_1 normalized u16.
    const int j0 = f.add_accessor(f.add_view_of(std::vector<uint8_t>{0, 1, 2, 3, 255, 0, 0, 0, 9, 8, 7, 6}),
                                  kGlUnsignedByte, 3, "VEC4");
    const int j1 = f.add_accessor(
        f.add_view_of(std::vector<uint16_t>{65535, 300, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9}),
        kGlUnsignedShort, 3, "VEC4");
    const int w0 = f.add_accessor(
        f.add_view_of(std::vector<uint8_t>{255, 0, 0, 0, 51, 204, 0, 0, 0, 0, 0, 255}),
        kGlUnsignedByte, 3, "VEC4", 0, true);
    const int w1 = f.add_accessor(
        f.add_view_of(std::vector<uint16_t>{0, 0, 0, 0, 65535, 0, 0, 0, 0, 0, 0, 0}),
        kGlUnsignedShort, 3, "VEC4", 0, true);
    f.add_mesh({{"POSITION", a}, {"JOINTS_0", j0}, {"JOINTS_1", j1}, {"WEIGHTS_0", w0},
                {"WEIGHTS_1", w1}});
    Imported r = import(f.write_embedded(dir, "skinattrs"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Primitive& p = only_primitive(*r.scene);
    ASSERT_EQ(p.joints.size(), 2u);
    ASSERT_EQ(p.weights.size(), 2u);
    EXPECT_EQ(p.joints[0][1], uvec4(255, 0, 0, 0));
    EXPECT_EQ(p.joints[0][2], uvec4(9, 8, 7, 6));
    EXPECT_EQ(p.joints[1][0], uvec4(65535, 300, 0, 1));
    EXPECT_EQ(p.weights[0][0], vec4(1, 0, 0, 0));
    EXPECT_FLOAT_EQ(p.weights[0][1].x, 0.2f);  // 51 / 255
    EXPECT_FLOAT_EQ(p.weights[0][1].y, 0.8f);  // 204 / 255
    EXPECT_EQ(p.weights[1][1], vec4(1, 0, 0, 0));
}

TEST(AccessorImport, ColorVec3GetsOpaqueAlphaAndNormalizedVec4) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int c0 = f.add_accessor(f.add_view_of(std::vector<float>{1, 0, 0, 0, 1, 0, 0, 0, 1}),
                                  kGlFloat, 3, "VEC3");
    const int c1 = f.add_accessor(
        f.add_view_of(std::vector<uint16_t>{65535, 0, 65535, 0, 0, 65535, 0, 65535, 0, 0, 0, 0}),
        kGlUnsignedShort, 3, "VEC4", 0, true);
    f.add_mesh({{"POSITION", a}, {"COLOR_0", c0}, {"COLOR_1", c1}});
    Imported r = import(f.write_gltf(dir, "colors"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Primitive& p = only_primitive(*r.scene);
    ASSERT_EQ(p.colors.size(), 2u);
    EXPECT_EQ(p.colors[0][2], vec4(0, 0, 1, 1));  // glTF 2.0, 3.7.2.1: VEC3 colour, alpha 1
    EXPECT_EQ(p.colors[1][0], vec4(1, 0, 1, 0));
    EXPECT_EQ(p.colors[1][1], vec4(0, 1, 0, 1));
    EXPECT_EQ(p.colors[1][2], vec4(0, 0, 0, 0));
}

// ---------------------------------------------------------------------------------------
// Offsets and strides (glTF 2.0, 3.6.2)

TEST(AccessorImport, ByteOffsetOnBothBufferViewAndAccessor) {
    const fs::path dir = test_dir();
    GltfFixture f;
    f.pad(20);                                   // bytes 0..19 belong to nobody
    const size_t view_start = f.pad(12, 0x11);   // the view starts at 20 with 12 junk bytes
    f.append(kTriangle);                         // then the positions at 32
    const int view = f.add_view(view_start);
    ASSERT_EQ(view_start, 20u);
    const int a = f.add_accessor(view, kGlFloat, 3, "VEC3", 12);
    f.add_mesh({{"POSITION", a}});
    for (const std::string& path : {f.write_gltf(dir, "offsets"), f.write_glb(dir, "offsets")}) {
        Imported r = import(path);
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        const Primitive& p = only_primitive(*r.scene);
        ASSERT_EQ(p.positions.size(), 3u);
        EXPECT_EQ(p.positions[0], vec3(0, 0, 0));
        EXPECT_EQ(p.positions[1], vec3(1, 0, 0));
        EXPECT_EQ(p.positions[2], vec3(0, 1, 0));
    }
}

TEST(AccessorImport, InterleavedStride) {
    // One view, stride 36: position (12 bytes), normal (12), uv (8), 4 bytes of padding.
    const fs::path dir = test_dir();
    GltfFixture f;
    std::vector<float> inter;
    for (int v = 0; v < 3; ++v) {
        const float x = float(v);
        for (float c : {x, x + 0.5f, -x, 0.0f, 0.0f, 1.0f, x * 0.25f, 1.0f - x * 0.25f, -99.0f})
            inter.push_back(c);
    }
    const int view = f.add_view_of(inter, 36);
    const int pos = f.add_accessor(view, kGlFloat, 3, "VEC3", 0);
    const int nrm = f.add_accessor(view, kGlFloat, 3, "VEC3", 12);
    const int uv = f.add_accessor(view, kGlFloat, 3, "VEC2", 24);
    f.add_mesh({{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}});
    Imported r = import(f.write_gltf(dir, "interleaved"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
    const Primitive& p = only_primitive(*r.scene);
    ASSERT_EQ(p.normals.size(), 3u);
    ASSERT_EQ(p.texcoords.size(), 1u);
    for (int v = 0; v < 3; ++v) {
        const float x = float(v);
        EXPECT_EQ(p.positions[size_t(v)], vec3(x, x + 0.5f, -x));
        EXPECT_EQ(p.normals[size_t(v)], vec3(0, 0, 1));
        EXPECT_EQ(p.texcoords[0][size_t(v)], vec2(x * 0.25f, 1.0f - x * 0.25f));
    }
}

TEST(AccessorImport, LastElementMayEndBeforeTheStride) {
    // The view needs offset + stride * (count - 1) + element size bytes, not
    // stride * count: 2 * 16 + 12 = 44 bytes for three VEC3 floats at stride 16.
    const fs::path dir = test_dir();
    GltfFixture f;
    const std::vector<float> data = {0, 0, 0, -1, 1, 0, 0, -1, 0, 1, 0};
    const int view = f.add_view_of(data, 16);
    ASSERT_EQ(data.size() * 4, 44u);
    f.add_mesh({{"POSITION", f.add_accessor(view, kGlFloat, 3, "VEC3")}});
    Imported r = import(f.write_gltf(dir, "tight"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Primitive& p = only_primitive(*r.scene);
    EXPECT_EQ(p.positions[1], vec3(1, 0, 0));
    EXPECT_EQ(p.positions[2], vec3(0, 1, 0));
}

// ---------------------------------------------------------------------------------------
// Matrix column padding (glTF 2.0, 3.6.2.4 "Data Alignment": each column starts on a
// 4-byte boundary). No core attribute is a MAT2/MAT3 of small components, so the
// reader is tested directly.

struct ReaderSetup {
    std::vector<uint8_t> bytes;
    std::vector<gltf::AccessorInfo> accessors;
    std::vector<gltf::BufferViewData> views;
    gltf::AccessorReader reader{accessors, views};

    void add(int component_type, const std::string& type, uint64_t count, bool normalized,
             uint32_t stride = 0) {
        gltf::AccessorInfo a;
        a.component_type = component_type;
        a.type_name = type;
        a.components = gltf::type_components(type, &a.columns);
        a.count = count;
        a.normalized = normalized;
        a.buffer_view = 0;
        accessors.push_back(a);
        gltf::BufferViewData v;
        v.data = bytes.data();
        v.size = bytes.size();
        v.stride = stride;
        v.valid = true;
        views = {v};
    }
};

TEST(AccessorReader, Mat2OfBytesHasTwoPaddingBytesPerColumn) {
    // MAT2 UNSIGNED_BYTE: column = 2 bytes + 2 padding; element = 8 bytes.
    ReaderSetup s;
    s.bytes = {1, 2, 0xFF, 0xFF, 3, 4, 0xFF, 0xFF,  //
               5, 6, 0xFF, 0xFF, 7, 8, 0xFF, 0xFF};
    s.add(kGlUnsignedByte, "MAT2", 2, false);
    Result<std::vector<float>> v = s.reader.read_floats(0);
    ASSERT_TRUE(v) << v.error().message;
    EXPECT_EQ(*v, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(AccessorReader, Mat3OfBytesHasOnePaddingBytePerColumn) {
    // MAT3 BYTE normalized: column = 3 bytes + 1 padding; element = 12 bytes.
    ReaderSetup s;
    s.bytes = {127, 0, 0, 0x55, 0, 127, 0, 0x55, 0, 0, 0x81 /* -127 */, 0x55};
    s.add(kGlByte, "MAT3", 1, true);
    Result<std::vector<float>> v = s.reader.read_floats(0);
    ASSERT_TRUE(v) << v.error().message;
    EXPECT_EQ(*v, (std::vector<float>{1, 0, 0, 0, 1, 0, 0, 0, -1}));
}

TEST(AccessorReader, Mat3OfShortsHasTwoPaddingBytesPerColumn) {
    // MAT3 SHORT: column = 6 bytes + 2 padding; element = 24 bytes; two elements.
    ReaderSetup s;
    std::vector<int16_t> words;
    for (int e = 0; e < 2; ++e)
        for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r) words.push_back(int16_t(100 * e + 10 * c + r));
            words.push_back(int16_t(-999));  // padding
        }
    s.bytes.resize(words.size() * 2);
    std::memcpy(s.bytes.data(), words.data(), s.bytes.size());
    ASSERT_EQ(s.bytes.size(), 48u);
    s.add(kGlShort, "MAT3", 2, false);
    Result<std::vector<float>> v = s.reader.read_floats(0);
    ASSERT_TRUE(v) << v.error().message;
    ASSERT_EQ(v->size(), 18u);
    for (int e = 0; e < 2; ++e)
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r)
                EXPECT_EQ((*v)[size_t(9 * e + 3 * c + r)], float(100 * e + 10 * c + r));
}

TEST(AccessorReader, Mat2OfShortsAndMat4OfBytesNeedNoPadding) {
    // 2 rows x 2 bytes and 4 rows x 1 byte already fill 4 bytes per column.
    ReaderSetup s;
    std::vector<int16_t> words = {1, 2, 3, 4};
    s.bytes.resize(8);
    std::memcpy(s.bytes.data(), words.data(), 8);
    for (uint8_t b = 0; b < 16; ++b) s.bytes.push_back(b);
    s.add(kGlShort, "MAT2", 1, false);
    s.add(kGlUnsignedByte, "MAT4", 1, false);
    s.accessors[1].byte_offset = 8;
    Result<std::vector<float>> m2 = s.reader.read_floats(0);
    Result<std::vector<float>> m4 = s.reader.read_floats(1);
    ASSERT_TRUE(m2) << m2.error().message;
    ASSERT_TRUE(m4) << m4.error().message;
    EXPECT_EQ(*m2, (std::vector<float>{1, 2, 3, 4}));
    for (size_t k = 0; k < 16; ++k) EXPECT_EQ((*m4)[k], float(k));
}

TEST(AccessorReader, Mat2PastTheViewEndCountsThePadding) {
    // Two MAT2 u8 elements need 16 bytes with padding; 14 bytes (the unpadded size
    // plus a little) must be refused.
    ReaderSetup s;
    s.bytes.assign(14, 1);
    s.add(kGlUnsignedByte, "MAT2", 2, false);
    Result<std::vector<float>> v = s.reader.read_floats(0);
    ASSERT_FALSE(v);
    EXPECT_NE(v.error().message.find("reads past the end of bufferView 0 (needs 16 bytes, has 14)"),
              std::string::npos)
        << v.error().message;
}

TEST(AccessorReader, UnsignedIntAsFloatAndNonFloatRejectedAsUint) {
    ReaderSetup s;
    const std::vector<uint32_t> words = {0, 1, 16777216, 4294967295u};
    s.bytes.resize(16);
    std::memcpy(s.bytes.data(), words.data(), 16);
    s.add(kGlUnsignedInt, "SCALAR", 4, false);
    Result<std::vector<float>> f = s.reader.read_floats(0);
    Result<std::vector<uint32_t>> u = s.reader.read_uints(0);
    ASSERT_TRUE(f) << f.error().message;
    ASSERT_TRUE(u) << u.error().message;
    EXPECT_EQ(*f, (std::vector<float>{0.0f, 1.0f, 16777216.0f, 4294967296.0f}));
    EXPECT_EQ(*u, words);
    s.accessors[0].component_type = kGlFloat;
    EXPECT_FALSE(s.reader.read_uints(0));
}

TEST(AccessorReader, HugeCountIsRefusedWithoutOverflow) {
    // count * stride overflows 64 bits; the reader must refuse before allocating.
    ReaderSetup s;
    s.bytes.assign(64, 0);
    s.add(kGlFloat, "VEC3", 1ull << 62, false, 16);
    Result<std::vector<float>> v = s.reader.read_floats(0);
    ASSERT_FALSE(v);
    EXPECT_NE(v.error().message.find("accessor 0 count 4611686018427387904 is too large"),
              std::string::npos)
        << v.error().message;
    // Large enough to be allocated (3 * (2^32 + 1) floats, 48 GiB) if the bounds check
    // came after the allocation.
    s.accessors[0].count = (1ull << 32) + 1;
    v = s.reader.read_floats(0);
    ASSERT_FALSE(v);
    EXPECT_NE(v.error().message.find("reads past the end of bufferView 0"), std::string::npos)
        << v.error().message;
}

TEST(AccessorReader, AccessorWithoutViewIsBoundedLikeStoredData) {
    // Zeros without a bufferView may not exceed the reader's limit: here 1200 bytes,
    // i.e. 100 VEC3 floats.
    ReaderSetup s;
    s.add(kGlFloat, "VEC3", 100, false);
    s.accessors[0].buffer_view = -1;
    gltf::AccessorReader reader(s.accessors, s.views, 1200);
    Result<std::vector<float>> ok = reader.read_floats(0);
    ASSERT_TRUE(ok) << ok.error().message;
    EXPECT_EQ(*ok, std::vector<float>(300, 0.0f));
    s.accessors[0].count = 101;
    Result<std::vector<float>> bad = reader.read_floats(0);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("has no bufferView and count 101"), std::string::npos)
        << bad.error().message;
}

// ---------------------------------------------------------------------------------------
// Accessors without a bufferView and sparse accessors (glTF 2.0, 3.6.2.3)

TEST(ImportBounds, HugeAccessorWithoutBufferViewIsRefused) {
    // 2^32 VEC3 positions of implicit zeros: 48 GiB, over the 2 GiB buffer limit.
    const fs::path dir = test_dir();
    GltfFixture f;
    f.add_mesh({{"POSITION", f.add_accessor(-1, kGlFloat, 1ull << 32, "VEC3")}});
    // Lift the triangle limit (checked first, from the declared count) so that this
    // test reaches the accessor's own bound.
    ImportOptions options;
    options.limits.max_triangles = std::numeric_limits<uint64_t>::max();
    Imported r = import(f.write_gltf(dir, "huge_zeros"), options);
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
    EXPECT_WARNING(r.diag, "huge_zeros.gltf: meshes[0].primitives[0].attributes.POSITION: ",
                   "accessor 0 has no bufferView and count 4294967296", "; primitive skipped");
}

TEST(AccessorImport, AccessorWithoutBufferViewIsZeros) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int uv = f.add_accessor(-1, kGlFloat, 3, "VEC2");
    const int delta = f.add_accessor(-1, kGlFloat, 3, "VEC3");
    f.add_mesh({{"POSITION", a}, {"TEXCOORD_0", uv}});
    f.doc["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", delta}}};
    Imported r = import(f.write_gltf(dir, "zeros"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Primitive& p = only_primitive(*r.scene);
    ASSERT_EQ(p.texcoords.size(), 1u);
    EXPECT_EQ(p.texcoords[0], std::vector<vec2>(3, vec2(0.0f)));
    ASSERT_EQ(p.targets.size(), 1u);
    EXPECT_EQ(p.targets[0].positions, std::vector<vec3>(3, vec3(0.0f)));
}

// Adds a sparse block to accessor `a`: indices of `index_type`, VEC3 float values.
void add_sparse(GltfFixture& f, int a, const std::vector<uint32_t>& indices, int index_type,
                const std::vector<float>& values) {
    int iview = -1;
    if (index_type == kGlUnsignedByte)
        iview = f.add_view_of(std::vector<uint8_t>(indices.begin(), indices.end()));
    else if (index_type == kGlUnsignedShort)
        iview = f.add_view_of(std::vector<uint16_t>(indices.begin(), indices.end()));
    else
        iview = f.add_view_of(indices);
    const int vview = f.add_view_of(values);
    f.doc["accessors"][size_t(a)]["sparse"] = {
        {"count", indices.size()},
        {"indices", {{"bufferView", iview}, {"componentType", index_type}}},
        {"values", {{"bufferView", vview}}}};
}

TEST(AccessorImport, SparseOverridesABufferView) {
    const fs::path dir = test_dir();
    for (int type : {kGlUnsignedByte, kGlUnsignedShort, kGlUnsignedInt}) {
        SCOPED_TRACE(type);
        GltfFixture f;
        const std::vector<float> base = {0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0};
        const int a = f.add_accessor(f.add_view_of(base), kGlFloat, 4, "VEC3");
        add_sparse(f, a, {1, 3}, type, {1, 5, 0, 3, 7, 0});
        f.add_mesh({{"POSITION", a}}, f.add_accessor(f.add_view_of(std::vector<uint8_t>{0, 1, 2, 1, 3, 2}),
                                                     kGlUnsignedByte, 6, "SCALAR"));
        Imported r = import(f.write_glb(dir, "sparse" + std::to_string(type)));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
        const Primitive& p = only_primitive(*r.scene);
        EXPECT_EQ(p.positions, (std::vector<vec3>{{0, 0, 0}, {1, 5, 0}, {2, 0, 0}, {3, 7, 0}}));
    }
}

TEST(AccessorImport, SparseWithoutBufferViewStartsFromZeros) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int delta = f.add_accessor(-1, kGlFloat, 3, "VEC3");
    add_sparse(f, delta, {2}, kGlUnsignedShort, {0.5f, -0.5f, 2.0f});
    f.add_mesh({{"POSITION", a}});
    f.doc["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", delta}}};
    // A sparse POSITION with no bufferView too: the asset places three points itself.
    const int pos2 = f.add_accessor(-1, kGlFloat, 3, "VEC3");
    add_sparse(f, pos2, {0, 1, 2}, kGlUnsignedByte, {0, 0, 0, 2, 0, 0, 0, 2, 0});
    f.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", pos2}}}});
    Imported r = import(f.write_embedded(dir, "sparsezero"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
    ASSERT_EQ(r.scene->meshes[0].primitives.size(), 2u);
    const Primitive& p = r.scene->meshes[0].primitives[0];
    ASSERT_EQ(p.targets.size(), 1u);
    EXPECT_EQ(p.targets[0].positions,
              (std::vector<vec3>{{0, 0, 0}, {0, 0, 0}, {0.5f, -0.5f, 2.0f}}));
    EXPECT_EQ(r.scene->meshes[0].primitives[1].positions,
              (std::vector<vec3>{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}));
}

TEST(AccessorImport, SparseHonoursItsByteOffsets) {
    // sparse.indices.byteOffset and sparse.values.byteOffset skip leading bytes of
    // their views (glTF 2.0, 5.3.2 / 5.3.3).
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int iview = f.add_view_of(std::vector<uint16_t>{0xFFFF, 0xFFFF, 2});
    const int vview = f.add_view_of(std::vector<float>{-9, -9, -9, -9, 4, 5, 6});
    f.doc["accessors"][size_t(a)]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", iview}, {"byteOffset", 4}, {"componentType", kGlUnsignedShort}}},
        {"values", {{"bufferView", vview}, {"byteOffset", 16}}}};
    f.add_mesh({{"POSITION", a}});
    Imported r = import(f.write_gltf(dir, "sparse_offsets"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_EQ(only_primitive(*r.scene).positions,
              (std::vector<vec3>{{0, 0, 0}, {1, 0, 0}, {4, 5, 6}}));
}

TEST(AccessorImport, SparseNormalizedValuesAreDequantizedLikeTheBase) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int uv = add_vec2_texcoord(f, std::vector<uint16_t>{0, 0, 0, 0, 0, 0},
                                     kGlUnsignedShort, true);
    const int iview = f.add_view_of(std::vector<uint8_t>{1});
    const int vview = f.add_view_of(std::vector<uint16_t>{65535, 32768});
    f.doc["accessors"][size_t(uv)]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", iview}, {"componentType", kGlUnsignedByte}}},
        {"values", {{"bufferView", vview}}}};
    f.add_mesh({{"POSITION", a}, {"TEXCOORD_0", uv}});
    Imported r = import(f.write_gltf(dir, "sparsenorm"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Primitive& p = only_primitive(*r.scene);
    ASSERT_EQ(p.texcoords.size(), 1u);
    EXPECT_EQ(p.texcoords[0][0], vec2(0.0f));
    EXPECT_EQ(p.texcoords[0][1], vec2(1.0f, 32768.0f / 65535));
}

// ---------------------------------------------------------------------------------------
// Topology (glTF 2.0, 3.7.2.1 "Topology Types")

// Signed area (z of the cross product) of triangle t in the xy plane.
float winding(const Primitive& p, size_t t) {
    const vec3 a = p.positions[p.indices[3 * t]];
    const vec3 b = p.positions[p.indices[3 * t + 1]];
    const vec3 c = p.positions[p.indices[3 * t + 2]];
    return glm::cross(b - a, c - a).z;
}

TEST(AccessorImport, TriangleStripKeepsOneWinding) {
    // A zig-zag strip in the xy plane whose first triangle is counter-clockwise.
    // Spec: triangle i = {v_i, v_(i+(1+i%2)), v_(i+(2-i%2))}.
    const fs::path dir = test_dir();
    const std::vector<float> strip = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0};
    for (bool indexed : {false, true}) {
        SCOPED_TRACE(indexed ? "indexed" : "non-indexed");
        GltfFixture f;
        const int a = f.add_accessor(f.add_view_of(strip), kGlFloat, 5, "VEC3");
        const int i = indexed ? f.add_accessor(f.add_view_of(std::vector<uint16_t>{0, 1, 2, 3, 4}),
                                               kGlUnsignedShort, 5, "SCALAR")
                              : -1;
        f.add_mesh({{"POSITION", a}}, i, 5);
        Imported r = import(f.write_gltf(dir, indexed ? "strip_i" : "strip"));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        const Primitive& p = only_primitive(*r.scene);
        EXPECT_EQ(p.source_mode, PrimitiveMode::TriangleStrip);
        EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
        for (size_t t = 0; t < p.triangle_count(); ++t) EXPECT_GT(winding(p, t), 0.0f) << t;
    }
}

TEST(AccessorImport, TriangleFanKeepsOneWinding) {
    // Spec: triangle i = {v_(i+1), v_(i+2), v_0}; a counter-clockwise fan about v0.
    const fs::path dir = test_dir();
    const std::vector<float> fan = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0};
    GltfFixture f;
    const int a = f.add_accessor(f.add_view_of(fan), kGlFloat, 5, "VEC3");
    f.add_mesh({{"POSITION", a}}, -1, 6);
    Imported r = import(f.write_gltf(dir, "fan"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Primitive& p = only_primitive(*r.scene);
    EXPECT_EQ(p.source_mode, PrimitiveMode::TriangleFan);
    EXPECT_EQ(p.indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
    for (size_t t = 0; t < p.triangle_count(); ++t) EXPECT_GT(winding(p, t), 0.0f) << t;
}

TEST(AccessorImport, StripOfTwoVerticesHasNoTriangles) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = f.add_accessor(f.add_view_of(std::vector<float>{0, 0, 0, 1, 0, 0}), kGlFloat, 2,
                                 "VEC3");
    f.add_mesh({{"POSITION", a}}, -1, 5);
    Imported r = import(f.write_gltf(dir, "short_strip"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_EQ(count_scene_triangles(*r.scene, 0), 0u);
}

TEST(AccessorImport, TrianglesIndexCountNotMultipleOfThree) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int i = f.add_accessor(f.add_view_of(std::vector<uint16_t>{0, 1, 2, 0}),
                                 kGlUnsignedShort, 4, "SCALAR");
    f.add_mesh({{"POSITION", a}}, i);
    Imported r = import(f.write_gltf(dir, "trailing"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_EQ(only_primitive(*r.scene).indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_WARNING(r.diag, "trailing.gltf: meshes[0].primitives[0]: 4 indices is not a multiple of 3",
                   "; the trailing indices are ignored");
}

TEST(AccessorImport, PointsAndLinesAreSkippedWithAWarning) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    f.add_mesh({{"POSITION", a}}, -1, 0);
    json& prims = f.doc["meshes"][0]["primitives"];
    for (int mode : {1, 2, 3, 4}) prims.push_back({{"attributes", {{"POSITION", a}}}, {"mode", mode}});
    Imported r = import(f.write_gltf(dir, "lines"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Mesh& m = r.scene->meshes[0];
    EXPECT_EQ(m.primitives.size(), 1u);  // only the TRIANGLES primitive
    EXPECT_EQ(m.skipped_primitives, 4u);
    const char* names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    for (int mode = 0; mode < 4; ++mode)
        EXPECT_WARNING(r.diag,
                       "lines.gltf: meshes[0].primitives[" + std::to_string(mode) + "].mode: " +
                           names[mode] + " primitives are not rendered; primitive skipped");
    EXPECT_EQ(r.diag.warnings.size(), 4u) << all_warnings(r.diag);
}

// ---------------------------------------------------------------------------------------
// Bounds violations: each gives "<file>: <json path>: <problem>; <consequence>" and
// never reads outside a buffer (glTF 2.0, 3.6.2.4 and 5.11 ranges).

TEST(ImportBounds, AccessorPastBufferViewEnd) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int view = f.add_view_of(kTriangle);
    f.add_mesh({{"POSITION", f.add_accessor(view, kGlFloat, 4, "VEC3")}});
    // Same view, count fits but the byteOffset pushes the last element out.
    f.doc["meshes"][0]["primitives"].push_back(
        {{"attributes", {{"POSITION", f.add_accessor(view, kGlFloat, 3, "VEC3", 4)}}}});
    // An absurd count whose byte size overflows 64 bits.
    f.doc["meshes"][0]["primitives"].push_back(
        {{"attributes", {{"POSITION", f.add_accessor(view, kGlFloat, 1ull << 62, "VEC3")}}}});
    // The absurd count would trip the triangle limit (checked first, from declared
    // counts); lift it so that the accessor bounds check is what answers.
    ImportOptions options;
    options.limits.max_triangles = std::numeric_limits<uint64_t>::max();
    Imported r = import(f.write_gltf(dir, "past_view"), options);
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
    EXPECT_EQ(r.scene->meshes[0].skipped_primitives, 3u);
    EXPECT_WARNING(r.diag, "past_view.gltf: meshes[0].primitives[0].attributes.POSITION: ",
                   "accessor 0 reads past the end of bufferView 0 (needs 48 bytes, has 36)",
                   "; primitive skipped");
    EXPECT_WARNING(r.diag, "past_view.gltf: meshes[0].primitives[1].attributes.POSITION: ",
                   "accessor 1 reads past the end of bufferView 0 (needs 40 bytes, has 36)",
                   "; primitive skipped");
    EXPECT_WARNING(r.diag, "past_view.gltf: meshes[0].primitives[2].attributes.POSITION: ",
                   "accessor 2", "; primitive skipped");
}

TEST(ImportBounds, AccessorByteOffsetPastViewEnd) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int view = f.add_view_of(kTriangle);
    f.add_mesh({{"POSITION", f.add_accessor(view, kGlFloat, 1, "VEC3", 1000)}});
    Imported r = import(f.write_gltf(dir, "offset_past"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_WARNING(r.diag, "offset_past.gltf: meshes[0].primitives[0].attributes.POSITION: ",
                   "accessor 0 reads past the end of bufferView 0", "; primitive skipped");
}

TEST(ImportBounds, BufferViewPastBufferEnd) {
    const fs::path dir = test_dir();
    GltfFixture f;
    f.append(kTriangle);
    const int view = f.add_view(4, 36);  // bytes 4..40 of a 36-byte buffer
    f.add_mesh({{"POSITION", f.add_accessor(view, kGlFloat, 3, "VEC3")}});
    for (const std::string& path : {f.write_gltf(dir, "view_past"), f.write_glb(dir, "view_past")}) {
        SCOPED_TRACE(path);
        const std::string asset = fs::path(path).filename().string();
        Imported r = import(path);
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
        EXPECT_WARNING(r.diag, asset + ": bufferViews[0]: ",
                       "byteOffset 4 + byteLength 36 exceeds buffer 0 (36 bytes)",
                       "; accessors using it are skipped");
        EXPECT_WARNING(r.diag, asset + ": meshes[0].primitives[0].attributes.POSITION: ",
                       "bufferView 0 lies outside buffer 0", "; primitive skipped");
    }
}

TEST(ImportBounds, BufferShorterThanItsByteLength) {
    const fs::path dir = test_dir();
    GltfFixture f;
    f.add_mesh({{"POSITION", add_triangle_positions(f)}});
    const std::string path = f.write_gltf(dir, "short_bin");
    testing::write_file(dir / "short_bin.bin", std::vector<uint8_t>(20, 0));  // cut to 20 bytes
    Imported r = import(path);
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_WARNING(r.diag, "short_bin.gltf: buffers[0]: byteLength is 36 but the data has only 20 bytes",
                   "; data using it is skipped");
    EXPECT_WARNING(r.diag, "short_bin.gltf: meshes[0].primitives[0].attributes.POSITION: ",
                   "; primitive skipped");
}

TEST(ImportBounds, StrideSmallerThanElement) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int view = f.add_view_of(kTriangle, 8);
    f.add_mesh({{"POSITION", f.add_accessor(view, kGlFloat, 3, "VEC3")}});
    Imported r = import(f.write_gltf(dir, "stride"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
    EXPECT_WARNING(r.diag, "stride.gltf: meshes[0].primitives[0].attributes.POSITION: ",
                   "bufferView 0 byteStride 8 is smaller than the element size 12",
                   "; primitive skipped");
}

TEST(ImportBounds, StrideOutsideTheAllowedRange) {
    // glTF 2.0, 5.11: byteStride is a multiple of 4 in [4, 252].
    const fs::path dir = test_dir();
    for (int stride : {13, 256, 2}) {
        SCOPED_TRACE(stride);
        GltfFixture f;
        const int view = f.add_view_of(kTriangle, stride);
        f.add_mesh({{"POSITION", f.add_accessor(view, kGlFloat, 1, "VEC3")}});
        Imported r = import(f.write_gltf(dir, "badstride"));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
        EXPECT_WARNING(r.diag, "badstride.gltf: bufferViews[0].byteStride: ",
                       std::to_string(stride) + " is not a multiple of 4 in [4, 252]",
                       "; accessors using it are skipped");
    }
}

TEST(ImportBounds, IndexValueNotBelowVertexCount) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int i = f.add_accessor(f.add_view_of(std::vector<uint32_t>{0, 1, 3}), kGlUnsignedInt, 3,
                                 "SCALAR");
    f.add_mesh({{"POSITION", a}}, i);
    Imported r = import(f.write_glb(dir, "bad_index"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
    EXPECT_WARNING(r.diag, "bad_index.glb: meshes[0].primitives[0].indices: ",
                   "index value 3 at position 2 is not below the vertex count 3",
                   "; primitive skipped");
}

TEST(ImportBounds, IndexAccessorPastItsView) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int i = f.add_accessor(f.add_view_of(std::vector<uint16_t>{0, 1}), kGlUnsignedShort, 3,
                                 "SCALAR");
    f.add_mesh({{"POSITION", a}}, i);
    Imported r = import(f.write_gltf(dir, "short_indices"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_WARNING(r.diag, "short_indices.gltf: meshes[0].primitives[0].indices: ",
                   "accessor 1 reads past the end of bufferView 1 (needs 6 bytes, has 4)",
                   "; primitive skipped");
}

TEST(ImportBounds, SparseIndexOutOfRange) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    add_sparse(f, a, {0, 3}, kGlUnsignedByte, {9, 9, 9, 8, 8, 8});
    f.add_mesh({{"POSITION", a}});
    Imported r = import(f.write_gltf(dir, "sparse_range"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
    EXPECT_WARNING(r.diag, "sparse_range.gltf: meshes[0].primitives[0].attributes.POSITION: ",
                   "accessor 0 sparse index 3 is not below count 3", "; primitive skipped");
}

TEST(ImportBounds, SparseIndicesNotIncreasing) {
    // glTF 2.0, 5.3.1: sparse indices strictly increase (so repeats are errors too).
    const fs::path dir = test_dir();
    for (const std::vector<uint32_t>& order : {std::vector<uint32_t>{2, 1},
                                               std::vector<uint32_t>{1, 1}}) {
        GltfFixture f;
        const int a = add_triangle_positions(f);
        add_sparse(f, a, order, kGlUnsignedShort, {9, 9, 9, 8, 8, 8});
        f.add_mesh({{"POSITION", a}});
        Imported r = import(f.write_gltf(dir, "sparse_order"));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
        EXPECT_WARNING(r.diag, "sparse_order.gltf: meshes[0].primitives[0].attributes.POSITION: ",
                       "accessor 0 sparse indices do not strictly increase", "; primitive skipped");
    }
}

TEST(ImportBounds, SparseCountAndViewsChecked) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    // Four substitutions into a three-element accessor.
    add_sparse(f, a, {0, 1, 2, 3}, kGlUnsignedByte, std::vector<float>(12, 1.0f));
    f.add_mesh({{"POSITION", a}});
    // Values view too short for the sparse count: two indices, one value.
    const int b = add_triangle_positions(f);
    add_sparse(f, b, {0, 1}, kGlUnsignedByte, {5, 5, 5});
    f.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", b}}}});
    // Signed sparse indices.
    const int c = add_triangle_positions(f);
    add_sparse(f, c, {0}, kGlUnsignedByte, {5, 5, 5});
    f.doc["accessors"][size_t(c)]["sparse"]["indices"]["componentType"] = kGlByte;
    f.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", c}}}});
    Imported r = import(f.write_gltf(dir, "sparse_checks"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
    EXPECT_WARNING(r.diag, "sparse_checks.gltf: meshes[0].primitives[0].attributes.POSITION: ",
                   "sparse count 4 exceeds count 3", "; primitive skipped");
    EXPECT_WARNING(r.diag, "sparse_checks.gltf: meshes[0].primitives[1].attributes.POSITION: ",
                   "sparse.values reads past the end of bufferView", "; primitive skipped");
    EXPECT_WARNING(r.diag, "sparse_checks.gltf: meshes[0].primitives[2].attributes.POSITION: ",
                   "sparse.indices componentType must be an unsigned integer",
                   "; primitive skipped");
}

TEST(ImportBounds, AttributeCountDiffersFromPosition) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int n = f.add_accessor(f.add_view_of(std::vector<float>{0, 0, 1, 0, 0, 1}), kGlFloat, 2,
                                 "VEC3");
    f.add_mesh({{"POSITION", a}, {"NORMAL", n}});
    Imported r = import(f.write_gltf(dir, "count_mismatch"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(only_primitive(*r.scene).normals.empty());
    EXPECT_WARNING(r.diag, "count_mismatch.gltf: meshes[0].primitives[0].attributes.NORMAL: ",
                   "has 2 elements but POSITION has 3", "; attribute ignored");
}

// ---------------------------------------------------------------------------------------
// URIs (glTF 2.0, 2.8 "URIs"): relative paths inside the asset's folder or data: URIs.

// Writes the fixture as <dir>/asset/<name>.gltf whose buffer uri is `uri` (verbatim).
std::string write_with_uri(const GltfFixture& f, const fs::path& dir, const std::string& uri) {
    const fs::path asset_dir = dir / "asset";
    fs::create_directories(asset_dir);
    const fs::path path = asset_dir / "t.gltf";
    testing::write_file(path, f.with_buffer(&uri).dump(1));
    return path.string();
}

TEST(ImportUris, MissingBufferFile) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    Imported r = import(write_with_uri(f, dir, "missing.bin"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
    EXPECT_WARNING(r.diag, "t.gltf: buffers[0].uri: file 'missing.bin' not found",
                   "; data using it is skipped");
    EXPECT_WARNING(r.diag, "t.gltf: meshes[0].primitives[0].attributes.POSITION: ",
                   "unusable buffer 0", "; primitive skipped");
}

TEST(ImportUris, DotDotEscapeIsRefused) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    // The target exists (so the refusal is about containment, not a missing file).
    testing::write_file(dir / "outside.bin", f.bin);
    for (const std::string uri : {"../outside.bin", "sub/../../outside.bin", "..%2Foutside.bin"}) {
        SCOPED_TRACE(uri);
        fs::create_directories(dir / "asset" / "sub");
        Imported r = import(write_with_uri(f, dir, uri));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
        EXPECT_WARNING(r.diag, "t.gltf: buffers[0].uri: uri '" + uri +
                                   "' resolves outside the asset's folder; refused",
                       "; data using it is skipped");
    }
}

TEST(ImportUris, DotDotThatStaysInsideIsAllowed) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    testing::write_file(dir / "asset" / "inside.bin", f.bin);
    fs::create_directories(dir / "asset" / "sub");
    Imported r = import(write_with_uri(f, dir, "sub/../inside.bin"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
    EXPECT_EQ(only_primitive(*r.scene).positions.size(), 3u);
}

TEST(ImportUris, AbsolutePathIsRefused) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    // Even an absolute path that names a file inside the asset's folder is refused.
    const fs::path inside = fs::absolute(dir / "asset" / "inside.bin");
    testing::write_file(inside, f.bin);
    const std::string encoded = "%2F" + inside.string().substr(1);
    for (const std::string& uri : {inside.string(), encoded}) {
        SCOPED_TRACE(uri);
        Imported r = import(write_with_uri(f, dir, uri));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
        EXPECT_WARNING(r.diag, "t.gltf: buffers[0].uri: uri '" + uri + "' is an absolute path",
                       "; data using it is skipped");
    }
}

TEST(ImportUris, SymlinkEscapingTheFolderIsRefused) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    testing::write_file(dir / "outside.bin", f.bin);
    testing::write_file(dir / "asset" / "inside.bin", f.bin);
    std::error_code ec;
    fs::create_symlink(fs::absolute(dir / "outside.bin"), dir / "asset" / "escape.bin", ec);
    if (ec) GTEST_SKIP() << "cannot create symlinks here: " << ec.message();
    fs::create_symlink("inside.bin", dir / "asset" / "alias.bin");
    {
        Imported r = import(write_with_uri(f, dir, "escape.bin"));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
        EXPECT_WARNING(r.diag, "t.gltf: buffers[0].uri: uri 'escape.bin' resolves outside the "
                               "asset's folder; refused");
    }
    {
        // A symlink whose target stays inside the folder is fine.
        Imported r = import(write_with_uri(f, dir, "alias.bin"));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
    }
}

TEST(ImportUris, SchemesOtherThanDataAreRefused) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    testing::write_file(dir / "asset" / "t.bin", f.bin);
    const std::string file_uri = "file://" + fs::absolute(dir / "asset" / "t.bin").string();
    for (const std::string& uri : {file_uri, std::string("file:t.bin"),
                                   std::string("http://example.com/t.bin"),
                                   std::string("https://example.com/t.bin")}) {
        SCOPED_TRACE(uri);
        Imported r = import(write_with_uri(f, dir, uri));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
        EXPECT_WARNING(r.diag, "t.gltf: buffers[0].uri: uri '" + uri + "' has a scheme",
                       "; data using it is skipped");
    }
}

TEST(ImportUris, DirectoryAndDeviceAreRefused) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    fs::create_directories(dir / "asset" / "folder.bin");
    Imported r = import(write_with_uri(f, dir, "folder.bin"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_WARNING(r.diag, "t.gltf: buffers[0].uri: file 'folder.bin' is a directory",
                   "; data using it is skipped");
}

TEST(ImportUris, BadBase64InDataUri) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    const std::string good = testing::base64_encode(f.bin);
    std::string star = good;
    star[5] = '*';
    struct Case {
        std::string uri, problem;
    };
    for (const Case& c : {Case{"data:application/octet-stream;base64," + star,
                               "data: URI: invalid base64 character at offset 5"},
                          Case{"data:application/octet-stream;base64," + good.substr(1),
                               "is not a multiple of 4"},
                          Case{"data:application/octet-stream;base64,AAAAAA=A",
                               "base64 data continues after '=' padding"},
                          Case{"data:application/octet-stream," + good,
                               "data: URI is not base64-encoded"},
                          Case{"data:application/octet-stream;base64", "malformed data: URI"}}) {
        SCOPED_TRACE(c.problem);
        Imported r = import(write_with_uri(f, dir, c.uri));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
        EXPECT_WARNING(r.diag, "t.gltf: buffers[0].uri: ", c.problem, "; data using it is skipped");
    }
}

TEST(ImportUris, PercentEncodedSpacesAndUnicodeNames) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    struct Case {
        std::string file, uri;
    };
    // "é" is U+00E9 = C3 A9 in UTF-8; "日本" is E6 97 A5 E6 9C AC.
    for (const Case& c : {Case{"my buffer.bin", "my%20buffer.bin"},
                          Case{"sub dir/données 日本.bin",
                               "sub%20dir/donn%C3%A9es%20%E6%97%A5%E6%9C%AC.bin"},
                          Case{"données 日本.bin", "données%20日本.bin"},  // raw UTF-8 in the uri
                          Case{"100%.bin", "100%25.bin"}}) {
        SCOPED_TRACE(c.uri);
        testing::write_file(dir / "asset" / fs::u8path(c.file), f.bin);
        Imported r = import(write_with_uri(f, dir, c.uri));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
        EXPECT_EQ(only_primitive(*r.scene).positions.size(), 3u);
    }
}

TEST(ImportUris, UnicodeAssetFileName) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    const std::string path = f.write_gltf(dir / fs::u8path("模型 ü"), "ñandú 模型",
                                          "ñandú 模型.bin", "%C3%B1and%C3%BA%20模型.bin");
    Imported r = import(path);
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
    EXPECT_EQ(only_primitive(*r.scene).positions.size(), 3u);
    // Messages name the asset by its (Unicode) file name.
    GltfFixture g = triangle_fixture();
    g.doc["meshes"][0]["primitives"][0]["mode"] = 1;
    Imported r2 = import(g.write_glb(dir / fs::u8path("模型 ü"), "线 ü"));
    EXPECT_WARNING(r2.diag, "线 ü.glb: meshes[0].primitives[0].mode: LINES");
}

TEST(ImportUris, MissingOrEscapingImageFallsBackToFactors) {
    // Image problems never fail the load (STYLE.md policy: missing image -> factor).
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    testing::write_file(dir / "outside.png", std::string("not really a png"));
    f.doc["images"] = {{{"uri", "missing.png"}}, {{"uri", "../outside.png"}}};
    f.doc["textures"] = {{{"source", 0}}, {{"source", 1}}};
    f.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                           {"emissiveTexture", {{"index", 1}}}}};
    f.doc["meshes"][0]["primitives"][0]["material"] = 0;
    testing::write_file(dir / "asset" / "t.bin", f.bin);
    Imported r = import(write_with_uri(f, dir, "t.bin"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_EQ(only_primitive(*r.scene).positions.size(), 3u);
    EXPECT_WARNING(r.diag, "t.gltf: images[0]: file 'missing.png' not found",
                   "; materials using it fall back to their factors");
    EXPECT_WARNING(r.diag, "t.gltf: images[1]: uri '../outside.png' resolves outside the asset's "
                           "folder; refused",
                   "; materials using it fall back to their factors");
    EXPECT_TRUE(r.scene->images[0].decode_failed);
    EXPECT_TRUE(r.scene->images[1].decode_failed);
    EXPECT_TRUE(r.scene->images[1].encoded.empty());  // nothing read from outside
}

TEST(ImportUris, MalformedPercentEscapes) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    for (const std::string uri : {"bad%zz.bin", "bad%2.bin", "nul%00.bin"}) {
        SCOPED_TRACE(uri);
        Imported r = import(write_with_uri(f, dir, uri));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->meshes[0].primitives.empty());
        EXPECT_WARNING(r.diag, "t.gltf: buffers[0].uri: uri '" + uri + "': ",
                       "; data using it is skipped");
    }
}

// ---------------------------------------------------------------------------------------
// GLB container (glTF 2.0, 4.4): each malformation is an error naming the problem.

void put_u32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + size_t(k)] = static_cast<uint8_t>(v >> (8 * k));
}
uint32_t get_u32(const std::vector<uint8_t>& b, size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 |
           uint32_t(b[at + 3]) << 24;
}

std::string import_error(const fs::path& path) {
    Imported r = import(path.string());
    if (r.scene) return "(loaded)";
    return r.scene.error().message;
}

#define EXPECT_CONTAINS(text, piece) \
    EXPECT_NE(std::string(text).find(piece), std::string::npos) << "text: " << (text)

TEST(ImportGlb, MalformedContainers) {
    const fs::path dir = test_dir();
    const std::vector<uint8_t> good = triangle_fixture().glb_bytes();
    const size_t json_len = get_u32(good, 12);
    const size_t bin_header = 20 + json_len;
    auto variant = [&](const std::string& name, std::vector<uint8_t> bytes) {
        const fs::path p = dir / (name + ".glb");
        testing::write_file(p, bytes);
        return import_error(p);
    };
    EXPECT_EQ(variant("good", good), "(loaded)");
    {
        std::vector<uint8_t> b = good;
        b[0] = 'x';
        EXPECT_CONTAINS(variant("wrong_magic", b), "wrong_magic.glb: not a GLB file (wrong magic)");
        // JSON text under a .glb name is still read as JSON.
        GltfFixture f = triangle_fixture();
        const std::string uri = "data:application/octet-stream;base64," + testing::base64_encode(f.bin);
        const std::string text = f.with_buffer(&uri).dump();
        EXPECT_EQ(variant("json_named_glb", std::vector<uint8_t>(text.begin(), text.end())),
                  "(loaded)");
    }
    {
        std::vector<uint8_t> b = good;
        put_u32(b, 4, 1);
        EXPECT_CONTAINS(variant("version1", b), "version1.glb: GLB version 1 is not supported");
    }
    {
        std::vector<uint8_t> b = good;
        put_u32(b, 8, uint32_t(good.size() + 100));
        EXPECT_CONTAINS(variant("length_long", b), "length_long.glb: GLB file is truncated: header says");
    }
    {
        std::vector<uint8_t> b(good.begin(), good.begin() + long(good.size() - 10));
        EXPECT_CONTAINS(variant("truncated", b), "truncated.glb: GLB file is truncated");
    }
    {
        std::vector<uint8_t> b(good.begin(), good.begin() + 7);
        EXPECT_CONTAINS(variant("tiny", b), "tiny.glb: ");
    }
    {
        // Header length consistent with the file, but the JSON chunk claims more.
        std::vector<uint8_t> b = good;
        put_u32(b, 12, uint32_t(good.size()));
        EXPECT_CONTAINS(variant("chunk_long", b), "chunk_long.glb: GLB chunk 0 length");
        EXPECT_CONTAINS(variant("chunk_long", b), "runs past the end of the file");
    }
    {
        // BIN chunk first, then JSON.
        std::vector<uint8_t> b(good.begin(), good.begin() + 12);
        b.insert(b.end(), good.begin() + long(bin_header), good.end());
        b.insert(b.end(), good.begin() + 12, good.begin() + long(bin_header));
        ASSERT_EQ(b.size(), good.size());
        EXPECT_CONTAINS(variant("bin_first", b), "bin_first.glb: GLB first chunk is not JSON");
    }
    {
        // Header only: no chunk at all.
        std::vector<uint8_t> b(good.begin(), good.begin() + 12);
        put_u32(b, 8, 12);
        EXPECT_CONTAINS(variant("no_chunks", b), "no_chunks.glb: GLB has no JSON chunk");
    }
    {
        // Chunk header cut in the middle.
        std::vector<uint8_t> b(good.begin(), good.begin() + 16);
        put_u32(b, 8, 16);
        EXPECT_CONTAINS(variant("half_chunk", b), "half_chunk.glb: GLB chunk 0 header is truncated");
    }
    {
        // Invalid JSON inside a valid container.
        std::vector<uint8_t> b = good;
        b[20] = '#';
        EXPECT_CONTAINS(variant("bad_json", b), "bad_json.glb: not valid glTF JSON");
    }
}

TEST(ImportGlb, TrailingBytesWarnAndBinShorterThanBuffer) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    std::vector<uint8_t> b = f.glb_bytes();
    b.insert(b.end(), 8, 0);  // the header length no longer covers the file
    testing::write_file(dir / "trailing.glb", b);
    Imported r = import((dir / "trailing.glb").string());
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_WARNING(r.diag, "trailing.glb: GLB header length ", "trailing bytes ignored");

    f.doc["buffers"] = {{{"byteLength", f.bin.size() + 8}}};
    Imported r2 = import(f.write_glb(dir, "bin_short"));
    ASSERT_TRUE(r2.scene) << r2.scene.error().message;
    EXPECT_WARNING(r2.diag, "bin_short.glb: buffers[0]: byteLength 44 exceeds the BIN chunk (36 bytes)",
                   "; data using it is skipped");
}

// ---------------------------------------------------------------------------------------
// JSON and extension policy

TEST(ImportJson, NestingDeeperThanTheLimitIsAnError) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    json deep = 1;
    for (int k = 0; k < 100; ++k) deep = json::array({deep});
    f.doc["extras"] = deep;
    EXPECT_CONTAINS(import_error(f.write_gltf(dir, "deep")),
                    "deep.gltf: JSON nesting is deeper than the limit of 64; the asset cannot be "
                    "loaded");
    // The limit is an option; a shallow asset passes a small one.
    ImportOptions tight;
    tight.limits.max_json_depth = 8;
    GltfFixture g = triangle_fixture();
    Imported ok = import(g.write_gltf(dir, "shallow"), tight);
    EXPECT_TRUE(ok.scene) << ok.scene.error().message;
    json six = 1;
    for (int k = 0; k < 8; ++k) six = json::array({six});
    g.doc["extras"] = six;  // top object + extras arrays = 9 levels
    Imported bad = import(g.write_gltf(dir, "nine"), tight);
    ASSERT_FALSE(bad.scene);
    EXPECT_CONTAINS(bad.scene.error().message, "deeper than the limit of 8");
}

TEST(ImportJson, NotGltf) {
    const fs::path dir = test_dir();
    testing::write_file(dir / "text.gltf", std::string("hello, world\n"));
    EXPECT_CONTAINS(import_error(dir / "text.gltf"), "text.gltf: not valid glTF JSON");
    testing::write_file(dir / "array.gltf", std::string("[1, 2]"));
    EXPECT_CONTAINS(import_error(dir / "array.gltf"), "array.gltf: JSON top level is not an object");
    testing::write_file(dir / "noasset.gltf", std::string("{\"meshes\": []}"));
    EXPECT_CONTAINS(import_error(dir / "noasset.gltf"), "noasset.gltf: asset: missing");
    testing::write_file(dir / "v1.gltf", std::string("{\"asset\": {\"version\": \"1.0\"}}"));
    EXPECT_CONTAINS(import_error(dir / "v1.gltf"), "v1.gltf: asset.version: is '1.0'");
    testing::write_file(dir / "empty.gltf", std::string());
    EXPECT_CONTAINS(import_error(dir / "empty.gltf"), "empty.gltf: file is empty");
    EXPECT_CONTAINS(import_error(dir / "absent.gltf"), "absent.gltf: cannot open");
    EXPECT_CONTAINS(import_error(dir), "is a directory");
}

TEST(ImportExtensions, UnsupportedRequiredIsAnError) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["extensionsUsed"] = {"EXT_glint_unknown_b", "KHR_mesh_quantization", "EXT_glint_unknown_a",
                               "KHR_texture_basisu"};
    f.doc["extensionsRequired"] = {"EXT_glint_unknown_b", "EXT_glint_unknown_a",
                                   "KHR_mesh_quantization"};
    const std::string e = import_error(f.write_gltf(dir, "required"));
    EXPECT_CONTAINS(e, "required.gltf: extensionsRequired: requires unsupported extension(s) "
                       "EXT_glint_unknown_a, EXT_glint_unknown_b; the asset cannot be loaded");
    EXPECT_EQ(e.find("KHR_mesh_quantization"), std::string::npos) << e;
    // KHR_texture_basisu cannot be decoded: requiring it is an error as well.
    f.doc["extensionsRequired"] = {"KHR_texture_basisu"};
    EXPECT_CONTAINS(import_error(f.write_gltf(dir, "basisu")),
                    "requires unsupported extension(s) KHR_texture_basisu");
    // Supported required extensions load.
    f.doc["extensionsUsed"] = {"KHR_mesh_quantization", "KHR_texture_transform"};
    f.doc["extensionsRequired"] = {"KHR_mesh_quantization", "KHR_texture_transform"};
    Imported r = import(f.write_gltf(dir, "supported"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
}

TEST(ImportExtensions, UnsupportedUsedGivesOneWarningListingAll) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["extensionsUsed"] = {"EXT_glint_unknown_b", "KHR_materials_unlit", "EXT_glint_unknown_a",
                               "MSFT_lod"};
    Imported r = import(f.write_gltf(dir, "used"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    ASSERT_EQ(r.diag.warnings.size(), 1u) << all_warnings(r.diag);
    const std::string& w = r.diag.warnings[0];
    EXPECT_CONTAINS(w, "used.gltf: extensionsUsed: ");
    for (const char* name : {"EXT_glint_unknown_a", "EXT_glint_unknown_b", "MSFT_lod"})
        EXPECT_CONTAINS(w, name);
    EXPECT_EQ(w.find("KHR_materials_unlit"), std::string::npos) << w;
    ASSERT_EQ(r.scene->extensions.size(), 4u);
    for (const ExtensionUse& e : r.scene->extensions)
        EXPECT_EQ(e.supported, e.name == "KHR_materials_unlit") << e.name;
}

// ---------------------------------------------------------------------------------------
// References between accessors and the objects that use them

// A skinned triangle: node 0 (mesh 0, skin 0), joints nodes 1 and 2.
GltfFixture skinned_triangle(const std::vector<uint8_t>& joints, const std::vector<float>& ibm) {
    GltfFixture f;
    const int a = add_triangle_positions(f);
    const int j = f.add_accessor(f.add_view_of(joints), kGlUnsignedByte, 3, "VEC4");
    std::vector<uint8_t> w(12, 0);
    for (size_t v = 0; v < 3; ++v) w[4 * v] = 255;
    const int wt = f.add_accessor(f.add_view_of(w), kGlUnsignedByte, 3, "VEC4", 0, true);
    f.add_mesh({{"POSITION", a}, {"JOINTS_0", j}, {"WEIGHTS_0", wt}});
    f.doc["nodes"][0]["skin"] = 0;
    f.push("nodes", {{"translation", {1, 0, 0}}});
    f.push("nodes", {{"translation", {0, 1, 0}}});
    f.doc["scenes"][0]["nodes"] = {0, 1, 2};
    json skin = {{"joints", {1, 2}}};
    if (!ibm.empty())
        skin["inverseBindMatrices"] =
            f.add_accessor(f.add_view_of(ibm), kGlFloat, ibm.size() / 16, "MAT4");
    f.push("skins", skin);
    return f;
}

std::vector<float> identity16(size_t count) {
    std::vector<float> m;
    for (size_t k = 0; k < count; ++k)
        for (int i = 0; i < 16; ++i) m.push_back(i % 5 == 0 ? 1.0f : 0.0f);
    return m;
}

TEST(ImportReferences, SkinWithValidJointsAndDefaultBindMatrices) {
    const fs::path dir = test_dir();
    GltfFixture f = skinned_triangle({0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0}, {});
    Imported r = import(f.write_gltf(dir, "skin_ok"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
    ASSERT_EQ(r.scene->skins.size(), 1u);
    EXPECT_EQ(r.scene->skins[0].joints, (std::vector<int32_t>{1, 2}));
    // glTF 2.0, 5.28.1: absent inverseBindMatrices are identity matrices.
    EXPECT_EQ(r.scene->skins[0].inverse_bind_matrices, std::vector<mat4>(2, mat4(1.0f)));
    EXPECT_EQ(r.scene->nodes[0].skin, 0);
}

TEST(ImportReferences, JointIndexBeyondTheSkinDropsTheSkin) {
    // glTF 2.0, 3.7.3.3: JOINTS_n values index skin.joints; vertex 1 names joint 5.
    const fs::path dir = test_dir();
    GltfFixture f = skinned_triangle({0, 0, 0, 0, 5, 0, 0, 0, 1, 0, 0, 0}, identity16(2));
    Imported r = import(f.write_gltf(dir, "skin_joint"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_EQ(r.scene->nodes[0].skin, kInvalidIndex);
    EXPECT_WARNING(r.diag, "skin_joint.gltf: meshes[0].primitives[0].attributes.JOINTS_0: ",
                   "vertex 1 uses joint 5 but skin 0 has 2 joints", "; skin ignored for node 0");
}

TEST(ImportReferences, TooFewInverseBindMatricesDropTheSkin) {
    const fs::path dir = test_dir();
    GltfFixture f = skinned_triangle({0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, identity16(1));
    Imported r = import(f.write_gltf(dir, "skin_ibm"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_EQ(r.scene->nodes[0].skin, kInvalidIndex);
    EXPECT_WARNING(r.diag, "skin_ibm.gltf: skins[0].inverseBindMatrices: has 1 matrices for 2 joints",
                   "; the skin is ignored (meshes render unskinned)");
}

// A translation animation of node 0 with the given key times and VEC3 values.
GltfFixture animated(const std::vector<float>& times, const std::vector<float>& values) {
    GltfFixture f = triangle_fixture();
    const int in = f.add_accessor(f.add_view_of(times), kGlFloat, times.size(), "SCALAR");
    const int out = f.add_accessor(f.add_view_of(values), kGlFloat, values.size() / 3, "VEC3");
    f.push("animations", {{"name", "move"},
                          {"samplers", {{{"input", in}, {"output", out}}}},
                          {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}});
    return f;
}

TEST(ImportReferences, AnimationKeysMustIncreaseAndMatchTheOutput) {
    const fs::path dir = test_dir();
    {
        Imported r = import(animated({0, 1, 2}, {0, 0, 0, 1, 0, 0, 2, 0, 0}).write_gltf(dir, "anim_ok"));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.diag.empty()) << all_warnings(r.diag);
        ASSERT_EQ(r.scene->animations.size(), 1u);
        EXPECT_EQ(r.scene->animations[0].channels.size(), 1u);
        EXPECT_EQ(r.scene->animations[0].duration_s, 2.0f);
    }
    {
        Imported r = import(animated({0, 2, 1}, {0, 0, 0, 1, 0, 0, 2, 0, 0}).write_gltf(dir, "anim_order"));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->animations[0].channels.empty());
        EXPECT_WARNING(r.diag, "anim_order.gltf: animations[0].samplers[0]: keyframe times do not "
                               "strictly increase at key 2; channel 0 ignored");
    }
    {
        Imported r = import(animated({0, 1, 2}, {0, 0, 0, 1, 0, 0}).write_gltf(dir, "anim_count"));
        ASSERT_TRUE(r.scene) << r.scene.error().message;
        EXPECT_TRUE(r.scene->animations[0].channels.empty());
        EXPECT_WARNING(r.diag, "anim_count.gltf: animations[0].samplers[0]: output has 6 values, "
                               "expected 9 (3 keys x 3); channel 0 ignored");
    }
}

// A KHR_animation_pointer channel target, and a channel of sampler `sampler` onto it.
json pointer_target(const std::string& pointer) {
    return json{{"path", "pointer"},
                {"extensions", {{"KHR_animation_pointer", {{"pointer", pointer}}}}}};
}
json pointer_channel(int sampler, const std::string& pointer) {
    return json{{"sampler", sampler}, {"target", pointer_target(pointer)}};
}

// Material 0 of `scene` with its animated properties (animation 0) posed at time t.
Material posed_material(const Scene& scene, float t, Diagnostics& diagnostics) {
    PoseOptions options;
    options.time_s = t;
    Scene posed = scene;
    apply_animated_properties(evaluate_pose(scene, options, diagnostics), posed);
    return posed.materials.at(0);
}

// KHR_animation_pointer: a node TRS pointer is that node's core channel, and a mesh
// weights pointer drives every node that instantiates the mesh without weights of its
// own (node.weights replace the mesh's, glTF 2.0 5.25). Posing then applies it.
TEST(ImportReferences, AnimationPointersToNodesAndMeshWeights) {
    const fs::path dir = test_dir();
    GltfFixture f;
    const int pos = add_triangle_positions(f);
    const int delta = f.add_accessor(f.add_view_of(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1}),
                                     kGlFloat, 3, "VEC3");
    f.doc["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", pos}}},
                                                                  {"targets", json::array({{{"POSITION", delta}}})}}})},
                                    {"weights", {0.0}}}});
    f.doc["nodes"] = json::array({{{"mesh", 0}},
                                  {{"mesh", 0}, {"weights", {0.25}}},
                                  {{"mesh", 0}, {"translation", {5, 0, 0}}}});
    f.doc["scenes"] = json::array({{{"nodes", {0, 1, 2}}}});
    f.doc["scene"] = 0;
    const int in = f.add_accessor(f.add_view_of(std::vector<float>{0, 1}), kGlFloat, 2, "SCALAR");
    const int w = f.add_accessor(f.add_view_of(std::vector<float>{0, 0.75f}), kGlFloat, 2, "SCALAR");
    const int t = f.add_accessor(f.add_view_of(std::vector<float>{0, 0, 0, 2, 0, 0}), kGlFloat, 2, "VEC3");
    f.push("animations",
           {{"samplers", {{{"input", in}, {"output", w}}, {{"input", in}, {"output", t}}}},
            {"channels", {{{"sampler", 0}, {"target", pointer_target("/meshes/0/weights")}},
                          {{"sampler", 1}, {"target", pointer_target("/nodes/0/translation")}},
                          {{"sampler", 0}, {"target", pointer_target("/meshes/7/weights")}},
                          {{"sampler", 0}, {"target", pointer_target("/skins/0/skeleton")}},
                          {{"sampler", 0}, {"target", pointer_target("/meshes/0/weights")}}}}});
    // Animation 1: a node's own weights channel beats the mesh pointer for that node,
    // and a mesh pointer dropped for its bad sampler does not count as the mesh's one.
    const int bad_in = f.add_accessor(f.add_view_of(std::vector<float>{1, 0}), kGlFloat, 2, "SCALAR");
    f.push("animations",
           {{"samplers", {{{"input", bad_in}, {"output", w}}, {{"input", in}, {"output", w}}}},
            {"channels", {{{"sampler", 0}, {"target", pointer_target("/meshes/0/weights")}},
                          {{"sampler", 1}, {"target", pointer_target("/meshes/0/weights")}},
                          {{"sampler", 1}, {"target", pointer_target("/nodes/2/weights")}}}}});
    f.doc["extensionsUsed"] = {"KHR_animation_pointer"};
    Imported r = import(f.write_gltf(dir, "pointer"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Animation& a = r.scene->animations.at(0);
    ASSERT_EQ(a.channels.size(), 3u) << all_warnings(r.diag);
    EXPECT_EQ(a.channels[0].node, 0);  // mesh weights: nodes 0 and 2, not node 1
    EXPECT_EQ(a.channels[0].path, AnimationPath::Weights);
    EXPECT_EQ(a.channels[1].node, 2);
    EXPECT_EQ(a.channels[1].path, AnimationPath::Weights);
    EXPECT_EQ(a.channels[2].node, 0);
    EXPECT_EQ(a.channels[2].path, AnimationPath::Translation);
    EXPECT_WARNING(r.diag, "pointer.gltf: animations[0].channels[2].target.extensions."
                           "KHR_animation_pointer.pointer: '/meshes/7/weights' is not a node");
    EXPECT_WARNING(r.diag, "animations[0].channels[3].target.extensions.KHR_animation_pointer."
                           "pointer: '/skins/0/skeleton' is not a node", "channel ignored");
    EXPECT_WARNING(r.diag, "animations[0].channels[4].target.extensions.KHR_animation_pointer."
                           "pointer: mesh 0's weights are animated twice", "channel ignored");

    const Animation& b = r.scene->animations.at(1);
    ASSERT_EQ(b.channels.size(), 2u) << all_warnings(r.diag);
    EXPECT_EQ(b.channels[0].node, 0);  // the mesh pointer: node 2 drives its own
    EXPECT_EQ(b.channels[1].node, 2);
    EXPECT_EQ(b.channels[1].path, AnimationPath::Weights);
    EXPECT_WARNING(r.diag, "animations[1].samplers[0]: keyframe times do not strictly increase");

    PoseOptions options;
    options.time_s = 1.0f;
    Diagnostics pd;
    const Pose pose = evaluate_pose(*r.scene, options, pd);
    ASSERT_EQ(pose.morph_weights.size(), 3u);
    EXPECT_EQ(pose.morph_weights[0], std::vector<float>{0.75f});
    EXPECT_EQ(pose.morph_weights[1], std::vector<float>{0.25f});  // its own weights
    EXPECT_EQ(pose.morph_weights[2], std::vector<float>{0.75f});
    EXPECT_EQ(pose.world_from_node[0][3].x, 2.0f);
}

// KHR_animation_pointer: material, light and camera properties. Posing samples them
// and apply_animated_properties() writes them into the scene, held to the importer's
// ranges; pointers to missing objects, unknown properties, the other camera type and a
// second channel on one property are dropped with a warning naming the pointer.
TEST(ImportReferences, AnimationPointersToMaterialsLightsAndCameras) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"roughnessFactor", 0.5}}}}});
    f.doc["meshes"][0]["primitives"][0]["material"] = 0;
    f.doc["extensions"]["KHR_lights_punctual"]["lights"] =
        json::array({{{"type", "point"}, {"intensity", 2.0}},
                     {{"type", "spot"}, {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.5}}}}});
    f.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}},
                                    {{"type", "orthographic"},
                                     {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0}, {"zfar", 10}}}}});
    const int in = f.add_accessor(f.add_view_of(std::vector<float>{0, 1}), kGlFloat, 2, "SCALAR");
    auto output = [&](const std::vector<float>& v, const char* type, size_t count) {
        return f.add_accessor(f.add_view_of(v), kGlFloat, count, type);
    };
    const int colour = output({1, 0, 0, 1, 0, 0, 1, 1}, "VEC4", 2);
    const int emissive = output({0, 0, 0, 2, 4, 6}, "VEC3", 2);
    const int scalar = output({0.2f, 1.8f}, "SCALAR", 2);
    const int offset = output({0, 0, 0.5f, -1}, "VEC2", 2);
    const auto channel = pointer_channel;
    f.push("animations",
           {{"samplers", {{{"input", in}, {"output", colour}},
                          {{"input", in}, {"output", emissive}},
                          {{"input", in}, {"output", scalar}},
                          {{"input", in}, {"output", offset}}}},
            {"channels",
             {channel(0, "/materials/0/pbrMetallicRoughness/baseColorFactor"),
              channel(1, "/materials/0/emissiveFactor"),
              channel(2, "/materials/0/pbrMetallicRoughness/roughnessFactor"),
              channel(2, "/materials/0/extensions/KHR_materials_emissive_strength/emissiveStrength"),
              channel(3, "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/"
                         "KHR_texture_transform/offset"),
              channel(2, "/extensions/KHR_lights_punctual/lights/0/intensity"),
              channel(2, "/extensions/KHR_lights_punctual/lights/1/spot/outerConeAngle"),
              channel(2, "/cameras/0/perspective/yfov"),
              channel(2, "/cameras/1/perspective/yfov"),
              channel(1, "/materials/3/emissiveFactor"),
              channel(2, "/materials/0/doubleSided"),
              channel(1, "/materials/0/emissiveFactor"),
              channel(2, "/materials/0/extensions/KHR_materials_specular/specularColorFactor"),
              channel(2, "/materials/00/alphaCutoff"),
              channel(2, "/materials/0/extensions/KHR_materials_ior/ior"),
              channel(2, "/extensions/KHR_lights_punctual/lights/1/spot/innerConeAngle"),
              channel(2, "/extensions/KHR_lights_punctual/lights/0/spot/innerConeAngle")}}});
    f.doc["extensionsUsed"] = {"KHR_animation_pointer", "KHR_lights_punctual"};
    Imported r = import(f.write_gltf(dir, "property_pointer"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Animation& a = r.scene->animations.at(0);
    ASSERT_EQ(a.channels.size(), 10u) << all_warnings(r.diag);
    EXPECT_EQ(a.channels[0].path, AnimationPath::Property);
    EXPECT_EQ(a.channels[0].property, AnimatedProperty::BaseColorFactor);
    EXPECT_EQ(a.channels[0].node, 0);
    EXPECT_EQ(a.channels[4].property, AnimatedProperty::TextureOffset);
    EXPECT_EQ(a.channels[4].slot, TextureSlot::BaseColor);
    EXPECT_EQ(a.channels[7].property, AnimatedProperty::CameraYfov);
    const std::string ptr = "property_pointer.gltf: animations[0].channels[";
    const std::string at = "].target.extensions.KHR_animation_pointer.pointer: ";
    EXPECT_WARNING(r.diag, ptr + "8" + at + "'/cameras/1/perspective/yfov': camera 1 is orthographic",
                   "; channel ignored");
    EXPECT_WARNING(r.diag, ptr + "9" + at + "'/materials/3/emissiveFactor': material 3 does not exist");
    EXPECT_WARNING(r.diag, ptr + "10" + at + "'/materials/0/doubleSided': 'doubleSided' is not a "
                                             "property glint animates");
    EXPECT_WARNING(r.diag, ptr + "11" + at + "'/materials/0/emissiveFactor' is animated twice");
    // A SCALAR output for a VEC3 property has too few values for its keys.
    EXPECT_WARNING(r.diag, "animations[0].samplers[2]: output has 2 values, expected 6 (2 keys x 3)",
                   "; channel 12 ignored");
    EXPECT_WARNING(r.diag, ptr + "13" + at + "'/materials/00/alphaCutoff' is not a node");
    EXPECT_WARNING(r.diag, ptr + "16" + at + "'/extensions/KHR_lights_punctual/lights/0/spot/"
                                             "innerConeAngle': light 0 is not a spot light");

    PoseOptions options;
    options.time_s = 0.25f;
    Diagnostics pd;
    Pose pose = evaluate_pose(*r.scene, options, pd);
    EXPECT_TRUE(pd.empty()) << all_warnings(pd);
    ASSERT_EQ(pose.properties.size(), 10u);
    Scene posed = *r.scene;
    apply_animated_properties(pose, posed);
    const Material& m = posed.materials.at(0);
    EXPECT_EQ(m.base_color_factor, vec4(0.75f, 0.0f, 0.25f, 1.0f));
    EXPECT_EQ(m.emissive_factor, vec3(0.5f, 1.0f, 1.5f));
    EXPECT_FLOAT_EQ(m.roughness_factor, 0.6f);
    EXPECT_FLOAT_EQ(m.emissive_strength, 0.6f);
    EXPECT_TRUE(m.base_color_texture.transform.present);
    EXPECT_EQ(m.base_color_texture.transform.offset, vec2(0.125f, -0.25f));
    EXPECT_FLOAT_EQ(posed.lights.at(0).intensity, 0.6f);
    EXPECT_FLOAT_EQ(posed.lights.at(1).outer_cone_angle, 0.6f);
    EXPECT_FLOAT_EQ(posed.lights.at(1).inner_cone_angle, 0.6f);  // held inside by the light
    EXPECT_EQ(m.ior, 1.5f);  // 0.6 is no IOR: the importer's default
    EXPECT_FLOAT_EQ(posed.cameras.at(0).yfov_rad, 0.6f);
    EXPECT_EQ(posed.cameras.at(1).xmag, 1.0f);  // untouched

    // At t = 1 the sampled 1.8 is out of range for the factor and the cones: clamped as
    // the importer clamps static values.
    options.time_s = 1.0f;
    pose = evaluate_pose(*r.scene, options, pd);
    apply_animated_properties(pose, posed);
    EXPECT_EQ(posed.materials[0].roughness_factor, 1.0f);
    EXPECT_FLOAT_EQ(posed.lights[1].outer_cone_angle, kPi / 2.0f);
    EXPECT_FLOAT_EQ(posed.lights[1].inner_cone_angle, kPi / 2.0f);
    EXPECT_FLOAT_EQ(posed.cameras[0].yfov_rad, 1.8f);
    EXPECT_EQ(posed.materials[0].ior, 1.8f);
    EXPECT_EQ(posed.materials[0].base_color_factor, vec4(0.0f, 0.0f, 1.0f, 1.0f));
    // What a frame gets does not depend on the frames applied before it (a turntable
    // applies every frame's pose to one scene): t = 1 alone gives the same scene.
    Scene alone = *r.scene;
    apply_animated_properties(pose, alone);
    for (size_t i = 0; i < alone.materials.size(); ++i) {
        EXPECT_EQ(alone.materials[i].base_color_factor, posed.materials[i].base_color_factor);
        EXPECT_EQ(alone.materials[i].roughness_factor, posed.materials[i].roughness_factor);
        EXPECT_EQ(alone.materials[i].ior, posed.materials[i].ior);
        EXPECT_EQ(alone.materials[i].emissive_strength, posed.materials[i].emissive_strength);
    }
    for (size_t i = 0; i < alone.lights.size(); ++i) {
        EXPECT_EQ(alone.lights[i].inner_cone_angle, posed.lights[i].inner_cone_angle);
        EXPECT_EQ(alone.lights[i].outer_cone_angle, posed.lights[i].outer_cone_angle);
        EXPECT_EQ(alone.lights[i].intensity, posed.lights[i].intensity);
    }
    EXPECT_EQ(alone.cameras[0].yfov_rad, posed.cameras[0].yfov_rad);
    // The rest pose animates nothing: the scene keeps the values it was given.
    Scene rest = *r.scene;
    options.animation = kRestPose;
    apply_animated_properties(evaluate_pose(*r.scene, options, pd), rest);
    EXPECT_EQ(rest.materials[0].roughness_factor, 0.5f);
    EXPECT_EQ(rest.lights[0].intensity, 2.0f);
}

// KHR_animation_pointer on KHR_materials_volume: the thickness (which makes the surface
// a volume boundary or a thin wall), the attenuation distance and colour, and on
// KHR_materials_dispersion, held to the importer's ranges.
TEST(ImportReferences, AnimationPointersToVolumeProperties) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["materials"] = json::array({{{"extensions",
                                        {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                                         {"KHR_materials_volume", {{"thicknessFactor", 1.0}}}}}}});
    f.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const int in = f.add_accessor(f.add_view_of(std::vector<float>{0, 1}), kGlFloat, 2, "SCALAR");
    const int scalar = f.add_accessor(f.add_view_of(std::vector<float>{-1.0f, 2.0f}), kGlFloat, 2, "SCALAR");
    const int colour = f.add_accessor(f.add_view_of(std::vector<float>{1, 1, 1, 0, 0.5f, 2}), kGlFloat, 2, "VEC3");
    const auto channel = pointer_channel;
    f.push("animations",
           {{"samplers", {{{"input", in}, {"output", scalar}}, {{"input", in}, {"output", colour}}}},
            {"channels",
             {channel(0, "/materials/0/extensions/KHR_materials_volume/thicknessFactor"),
              channel(0, "/materials/0/extensions/KHR_materials_volume/attenuationDistance"),
              channel(1, "/materials/0/extensions/KHR_materials_volume/attenuationColor"),
              channel(0, "/materials/0/extensions/KHR_materials_dispersion/dispersion")}}});
    f.doc["extensionsUsed"] = {"KHR_animation_pointer", "KHR_materials_volume"};
    Imported r = import(f.write_gltf(dir, "volume_pointer"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    ASSERT_EQ(r.scene->animations.at(0).channels.size(), 4u) << all_warnings(r.diag);
    Diagnostics pd;
    auto posed_at = [&](float t) { return posed_material(*r.scene, t, pd); };
    // t = 0: a negative thickness and distance are no values: thin-walled, no absorption.
    const Material m0 = posed_at(0.0f);
    EXPECT_EQ(m0.thickness_factor, 0.0f);
    EXPECT_FALSE(m0.is_volume_boundary());
    EXPECT_TRUE(std::isinf(m0.attenuation_distance));
    EXPECT_EQ(m0.attenuation_color, vec3(1.0f));
    EXPECT_EQ(m0.dispersion, 0.0f);  // -1 is no dispersion
    // t = 1: a volume boundary again, the colour clamped to [0, 1].
    const Material m1 = posed_at(1.0f);
    EXPECT_EQ(m1.thickness_factor, 2.0f);
    EXPECT_TRUE(m1.is_volume_boundary());
    EXPECT_EQ(m1.attenuation_distance, 2.0f);
    EXPECT_EQ(m1.attenuation_color, vec3(0.0f, 0.5f, 1.0f));
    EXPECT_EQ(m1.dispersion, 2.0f);
    EXPECT_TRUE(pd.empty()) << all_warnings(pd);
}

// KHR_animation_pointer on the KHR_materials_* extensions' texture slots: their
// KHR_texture_transform (offset, rotation, scale) and the clearcoat normal map's scale.
// The volume's thickness texture, which glint does not use, is not animated (warning).
TEST(ImportReferences, AnimationPointersToExtensionTextureTransforms) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["textures"] = json::array({json::object()});
    f.doc["materials"] = json::array(
        {{{"extensions",
           {{"KHR_materials_clearcoat",
             {{"clearcoatFactor", 1.0},
              {"clearcoatNormalTexture", {{"index", 0}, {"scale", 0.5}}}}},
            {"KHR_materials_sheen", {{"sheenColorTexture", {{"index", 0}}}}},
            {"KHR_materials_transmission",
             {{"transmissionTexture",
               {{"index", 0},
                {"extensions", {{"KHR_texture_transform", {{"rotation", 0.3}}}}}}}}},
            {"KHR_materials_volume", {{"thicknessTexture", {{"index", 0}}}}}}}}});
    f.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const int in = f.add_accessor(f.add_view_of(std::vector<float>{0, 1}), kGlFloat, 2, "SCALAR");
    const int scalar = f.add_accessor(f.add_view_of(std::vector<float>{0.0f, 2.0f}), kGlFloat, 2, "SCALAR");
    const int vec2s = f.add_accessor(f.add_view_of(std::vector<float>{0, 0, 1, -2}), kGlFloat, 2, "VEC2");
    const auto channel = pointer_channel;
    const std::string ext = "/materials/0/extensions/";
    f.push("animations",
           {{"samplers", {{{"input", in}, {"output", scalar}}, {{"input", in}, {"output", vec2s}}}},
            {"channels",
             {channel(1, ext + "KHR_materials_clearcoat/clearcoatNormalTexture/extensions/"
                               "KHR_texture_transform/offset"),
              channel(0, ext + "KHR_materials_clearcoat/clearcoatNormalTexture/scale"),
              channel(1, ext + "KHR_materials_sheen/sheenColorTexture/extensions/"
                               "KHR_texture_transform/scale"),
              channel(0, ext + "KHR_materials_transmission/transmissionTexture/extensions/"
                               "KHR_texture_transform/rotation"),
              channel(0, ext + "KHR_materials_volume/thicknessTexture/extensions/"
                               "KHR_texture_transform/rotation")}}});
    f.doc["extensionsUsed"] = {"KHR_animation_pointer", "KHR_materials_clearcoat",
                               "KHR_materials_sheen", "KHR_materials_transmission",
                               "KHR_materials_volume"};
    Imported r = import(f.write_gltf(dir, "extension_texture_pointer"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Animation& a = r.scene->animations.at(0);
    ASSERT_EQ(a.channels.size(), 4u) << all_warnings(r.diag);
    EXPECT_EQ(a.channels[0].slot, TextureSlot::ClearcoatNormal);
    EXPECT_EQ(a.channels[1].property, AnimatedProperty::ClearcoatNormalScale);
    EXPECT_EQ(a.channels[2].slot, TextureSlot::SheenColor);
    EXPECT_EQ(a.channels[3].slot, TextureSlot::Transmission);
    EXPECT_WARNING(r.diag, "extension_texture_pointer.gltf: animations[0].channels[4].target."
                           "extensions.KHR_animation_pointer.pointer: '" + ext +
                               "KHR_materials_volume/thicknessTexture/extensions/"
                               "KHR_texture_transform/rotation': 'extensions/KHR_materials_volume/"
                               "thicknessTexture/extensions/KHR_texture_transform/rotation' is "
                               "not a property glint animates");
    Diagnostics pd;
    const Material rest = r.scene->materials.at(0);
    EXPECT_FALSE(rest.clearcoat_normal_texture.transform.present);
    EXPECT_EQ(rest.clearcoat_normal_texture.scale, 0.5f);
    const Material m = posed_material(*r.scene, 0.5f, pd);
    EXPECT_TRUE(pd.empty()) << all_warnings(pd);
    EXPECT_TRUE(m.clearcoat_normal_texture.transform.present);
    EXPECT_EQ(m.clearcoat_normal_texture.transform.offset, vec2(0.5f, -1.0f));
    EXPECT_EQ(m.clearcoat_normal_texture.scale, 1.0f);
    EXPECT_TRUE(m.sheen_color_texture.transform.present);
    EXPECT_EQ(m.sheen_color_texture.transform.scale, vec2(0.5f, -1.0f));
    EXPECT_EQ(m.sheen_color_texture.transform.offset, vec2(0.0f));
    EXPECT_FLOAT_EQ(m.transmission_texture.transform.rotation, 1.0f);
    // Untouched slots keep what the asset gave them.
    EXPECT_FALSE(m.base_color_texture.transform.present);
    EXPECT_FALSE(m.iridescence_texture.transform.present);
}

// KHR_animation_pointer: the texture transform of every texture slot glint renders, by
// its pointer, lands on that slot's TextureRef.
TEST(ImportReferences, AnimationPointersReachEveryTextureSlot) {
    struct Slot {
        const char* pointer;  // the textureInfo's path inside the material
        TextureRef Material::*ref;
    };
    const Slot slots[] = {
        {"pbrMetallicRoughness/baseColorTexture", &Material::base_color_texture},
        {"pbrMetallicRoughness/metallicRoughnessTexture", &Material::metallic_roughness_texture},
        {"normalTexture", &Material::normal_texture},
        {"occlusionTexture", &Material::occlusion_texture},
        {"emissiveTexture", &Material::emissive_texture},
        {"extensions/KHR_materials_specular/specularTexture", &Material::specular_texture},
        {"extensions/KHR_materials_specular/specularColorTexture", &Material::specular_color_texture},
        {"extensions/KHR_materials_clearcoat/clearcoatTexture", &Material::clearcoat_texture},
        {"extensions/KHR_materials_clearcoat/clearcoatRoughnessTexture",
         &Material::clearcoat_roughness_texture},
        {"extensions/KHR_materials_clearcoat/clearcoatNormalTexture",
         &Material::clearcoat_normal_texture},
        {"extensions/KHR_materials_sheen/sheenColorTexture", &Material::sheen_color_texture},
        {"extensions/KHR_materials_sheen/sheenRoughnessTexture", &Material::sheen_roughness_texture},
        {"extensions/KHR_materials_anisotropy/anisotropyTexture", &Material::anisotropy_texture},
        {"extensions/KHR_materials_iridescence/iridescenceTexture", &Material::iridescence_texture},
        {"extensions/KHR_materials_iridescence/iridescenceThicknessTexture",
         &Material::iridescence_thickness_texture},
        {"extensions/KHR_materials_transmission/transmissionTexture",
         &Material::transmission_texture},
        {"extensions/KHR_materials_diffuse_transmission/diffuseTransmissionTexture",
         &Material::diffuse_transmission_texture},
        {"extensions/KHR_materials_diffuse_transmission/diffuseTransmissionColorTexture",
         &Material::diffuse_transmission_color_texture},
    };
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["materials"] = json::array({json::object()});
    f.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const int in = f.add_accessor(f.add_view_of(std::vector<float>{0, 1}), kGlFloat, 2, "SCALAR");
    const int scalar = f.add_accessor(f.add_view_of(std::vector<float>{0.0f, 2.0f}), kGlFloat, 2, "SCALAR");
    json channels = json::array();
    for (const Slot& slot : slots)
        channels.push_back(pointer_channel(
            0, std::string("/materials/0/") + slot.pointer + "/extensions/KHR_texture_transform/rotation"));
    f.push("animations", {{"samplers", {{{"input", in}, {"output", scalar}}}}, {"channels", channels}});
    f.doc["extensionsUsed"] = {"KHR_animation_pointer"};
    Imported r = import(f.write_gltf(dir, "every_slot_pointer"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    ASSERT_EQ(r.scene->animations.at(0).channels.size(), std::size(slots)) << all_warnings(r.diag);
    Diagnostics pd;
    const Material m = posed_material(*r.scene, 0.5f, pd);
    for (const Slot& slot : slots) {
        EXPECT_TRUE((m.*slot.ref).transform.present) << slot.pointer;
        EXPECT_FLOAT_EQ((m.*slot.ref).transform.rotation, 1.0f) << slot.pointer;
    }
}

// KHR_node_visibility: a hidden node hides its meshes and lights and those of all its
// descendants, whatever theirs say, but keeps its camera. `visible` can be animated
// through KHR_animation_pointer (a bool: unsigned bytes, 0 false, STEP only).
TEST(ImportReferences, NodeVisibilityStaticAndAnimated) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();  // node 0 draws mesh 0
    f.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array({{{"type", "point"}}});
    f.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}});
    // Node 1 (hidden) holds node 2 (visible, with the light) and node 3 (the camera);
    // node 4 says "visible": "no" (not a boolean: visible); node 5's visibility and
    // node 6's are animated, node 6's with LINEAR (not allowed for a bool).
    f.doc["nodes"].push_back({{"mesh", 0}, {"children", {2, 3}},
                              {"extensions", {{"KHR_node_visibility", {{"visible", false}}}}}});
    f.doc["nodes"].push_back({{"mesh", 0},
                              {"extensions", {{"KHR_lights_punctual", {{"light", 0}}},
                                              {"KHR_node_visibility", {{"visible", true}}}}}});
    f.doc["nodes"].push_back({{"camera", 0}});
    f.doc["nodes"].push_back({{"mesh", 0}, {"extensions", {{"KHR_node_visibility", {{"visible", "no"}}}}}});
    f.doc["nodes"].push_back({{"mesh", 0}});
    f.doc["nodes"].push_back({{"mesh", 0}});
    for (int n : {1, 4, 5, 6}) f.doc["scenes"][0]["nodes"].push_back(n);
    const int in = f.add_accessor(f.add_view_of(std::vector<float>{0, 1}), kGlFloat, 2, "SCALAR");
    const int flags = f.add_accessor(f.add_view_of(std::vector<uint8_t>{1, 0}), kGlUnsignedByte, 2, "SCALAR");
    f.push("animations",
           {{"samplers", {{{"input", in}, {"output", flags}, {"interpolation", "STEP"}},
                          {{"input", in}, {"output", flags}}}},
            {"channels",
             {pointer_channel(0, "/nodes/5/extensions/KHR_node_visibility/visible"),
              pointer_channel(1, "/nodes/6/extensions/KHR_node_visibility/visible"),
              pointer_channel(0, "/nodes/5/extensions/KHR_node_visibility/visible"),
              pointer_channel(0, "/nodes/05/extensions/KHR_node_visibility/visible"),
              pointer_channel(0, "/nodes/ 4/extensions/KHR_node_visibility/visible")}}});
    f.doc["extensionsUsed"] = {"KHR_animation_pointer", "KHR_lights_punctual", "KHR_node_visibility"};
    Imported r = import(f.write_gltf(dir, "visibility"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    const Scene& scene = *r.scene;
    EXPECT_FALSE(scene.nodes[1].visible);
    EXPECT_TRUE(scene.nodes[2].visible);
    EXPECT_TRUE(scene.nodes[4].visible);
    EXPECT_WARNING(r.diag, "visibility.gltf: nodes[4].extensions.KHR_node_visibility.visible: "
                           "is not a boolean; default used");
    EXPECT_WARNING(r.diag, "visibility.gltf: animations[0].samplers[1]: animates "
                           "KHR_node_visibility's bool 'visible' but does not use STEP");
    EXPECT_WARNING(r.diag, "visibility.gltf: animations[0].channels[2].target.extensions."
                           "KHR_animation_pointer.pointer: node 5's visibility is animated twice");
    // JSON pointers write array indices without leading zeros or blanks.
    for (const char* c : {"3", "4"})
        EXPECT_WARNING(r.diag, std::string("visibility.gltf: animations[0].channels[") + c +
                                   "].target.extensions.KHR_animation_pointer.pointer: '/nodes/");
    ASSERT_EQ(scene.animations.at(0).channels.size(), 1u) << all_warnings(r.diag);
    EXPECT_EQ(scene.animations[0].channels[0].path, AnimationPath::Visibility);
    EXPECT_EQ(scene.animations[0].channels[0].node, 5);
    // At rest: nodes 0, 4, 5 and 6 draw; the hidden subtree draws nothing.
    EXPECT_EQ(count_scene_triangles(scene, 0), 6u);
    EXPECT_EQ(count_scene_triangles(scene, 0, true), 4u);

    auto flat_at = [&](float t) {
        PoseOptions options;
        options.time_s = t;
        Diagnostics pd;
        const Pose pose = evaluate_pose(scene, options, pd);
        EXPECT_TRUE(pd.empty()) << all_warnings(pd);
        EXPECT_FALSE(pose.visible.at(1));
        EXPECT_FALSE(pose.visible.at(2));  // its own true does not matter
        EXPECT_FALSE(pose.visible.at(3));
        return std::make_pair(pose, flatten_scene(scene, pose, FlattenOptions{}, pd));
    };
    auto drawn_at = [](const FlatScene& flat) {
        size_t triangles = 0;
        for (const RenderInstance& inst : flat.instances)
            for (const RenderMesh& m : flat.prototypes.at(static_cast<size_t>(inst.prototype)).primitives)
                triangles += m.triangle_count();
        for (const RenderMesh& m : flat.baked) triangles += m.triangle_count();
        return triangles;
    };
    const auto [p0, flat0] = flat_at(0.0f);
    EXPECT_TRUE(p0.visible.at(5));  // STEP key 0: 1
    Diagnostics sd;
    EXPECT_EQ(summarize_geometry(scene, p0, sd).hidden_nodes, 3u);  // what inspect reports
    EXPECT_EQ(drawn_at(flat0), 4u);
    EXPECT_TRUE(flat0.lights.empty());       // the light's node is under the hidden one
    ASSERT_EQ(flat0.cameras.size(), 1u);     // cameras are unaffected
    const auto [p1, flat1] = flat_at(1.0f);
    EXPECT_FALSE(p1.visible.at(5));  // key 1: 0
    EXPECT_EQ(drawn_at(flat1), 3u);
}

// KHR_animation_pointer on KHR_materials_diffuse_transmission: the factor and the colour,
// held to the importer's [0, 1].
TEST(ImportReferences, AnimationPointersToDiffuseTransmission) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["materials"] = json::array(
        {{{"extensions", {{"KHR_materials_diffuse_transmission", {{"diffuseTransmissionFactor", 0.5}}}}}}});
    f.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const int in = f.add_accessor(f.add_view_of(std::vector<float>{0, 1}), kGlFloat, 2, "SCALAR");
    const int scalar = f.add_accessor(f.add_view_of(std::vector<float>{-1.0f, 0.75f}), kGlFloat, 2, "SCALAR");
    const int colour = f.add_accessor(f.add_view_of(std::vector<float>{1, 1, 1, 0, 0.5f, 2}), kGlFloat, 2, "VEC3");
    const auto channel = pointer_channel;
    const std::string ext = "/materials/0/extensions/KHR_materials_diffuse_transmission/";
    f.push("animations",
           {{"samplers", {{{"input", in}, {"output", scalar}}, {{"input", in}, {"output", colour}}}},
            {"channels",
             {channel(0, ext + "diffuseTransmissionFactor"),
              channel(1, ext + "diffuseTransmissionColorFactor")}}});
    f.doc["extensionsUsed"] = {"KHR_animation_pointer", "KHR_materials_diffuse_transmission"};
    Imported r = import(f.write_gltf(dir, "diffuse_transmission_pointer"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    ASSERT_EQ(r.scene->animations.at(0).channels.size(), 2u) << all_warnings(r.diag);
    Diagnostics pd;
    auto posed_at = [&](float t) { return posed_material(*r.scene, t, pd); };
    const Material m0 = posed_at(0.0f), m1 = posed_at(1.0f);
    EXPECT_EQ(m0.diffuse_transmission_factor, 0.0f);  // -1 clamped
    EXPECT_EQ(m0.diffuse_transmission_color_factor, vec3(1.0f));
    EXPECT_EQ(m1.diffuse_transmission_factor, 0.75f);
    EXPECT_EQ(m1.diffuse_transmission_color_factor, vec3(0.0f, 0.5f, 1.0f));
    EXPECT_TRUE(pd.empty()) << all_warnings(pd);
}

// KHR_materials_variants: the root's variant names and each primitive's mappings; bad
// material or variant indices and a variant mapped twice are skipped with a warning.
// Selecting a variant gives the mapped primitives its material, the others keep theirs.
TEST(ImportReferences, MaterialVariantsMapAndSelect) {
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    f.doc["materials"] = json::array({{{"name", "default"}}, {{"name", "red"}}, {{"name", "blue"}}});
    json& prim = f.doc["meshes"][0]["primitives"][0];
    prim["material"] = 0;
    prim["extensions"]["KHR_materials_variants"]["mappings"] =
        json::array({{{"material", 1}, {"variants", {0}}},
                     {{"material", 2}, {"variants", {0, 1, 7}}},
                     {{"material", 9}, {"variants", {1}}}});
    f.doc["extensions"]["KHR_materials_variants"]["variants"] =
        json::array({{{"name", "Crimson"}}, json::object()});
    f.doc["extensionsUsed"] = {"KHR_materials_variants"};
    Imported r = import(f.write_gltf(dir, "variants"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    EXPECT_EQ(r.scene->variants, (std::vector<std::string>{"Crimson", ""}));
    const Primitive& p = r.scene->meshes.at(0).primitives.at(0);
    ASSERT_EQ(p.variant_materials.size(), 2u) << all_warnings(r.diag);
    EXPECT_EQ(p.variant_materials[0].variant, 0);
    EXPECT_EQ(p.variant_materials[0].material, 1);
    EXPECT_EQ(p.variant_materials[1].variant, 1);
    EXPECT_EQ(p.variant_materials[1].material, 2);
    const std::string m = "variants.gltf: meshes[0].primitives[0].extensions.KHR_materials_variants.";
    EXPECT_WARNING(r.diag, m + "mappings[1].variants[0]: variant 0 is mapped twice",
                   "; the first mapping's material is used");
    EXPECT_WARNING(r.diag, m + "mappings[1].variants[2]: is not a variant index below 2", "; ignored");
    EXPECT_WARNING(r.diag, m + "mappings[2].material: material 9 does not exist", "; mapping ignored");
    EXPECT_WARNING(r.diag, "extensions.KHR_materials_variants.variants[1]: has no name",
                   "; it can be selected as --variant 1");

    EXPECT_EQ(*find_material_variant(*r.scene, ""), kInvalidIndex);
    EXPECT_EQ(*find_material_variant(*r.scene, "Crimson"), 0);
    EXPECT_EQ(*find_material_variant(*r.scene, "1"), 1);
    const Result<int32_t> missing = find_material_variant(*r.scene, "Teal");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("no variant 'Teal'; the asset has 2 (0 'Crimson', 1)"),
              std::string::npos) << missing.error().message;
    Scene chosen = *r.scene;
    select_material_variant(chosen, kInvalidIndex);
    EXPECT_EQ(chosen.meshes[0].primitives[0].material, 0);
    select_material_variant(chosen, 1);
    EXPECT_EQ(chosen.meshes[0].primitives[0].material, 2);
}

TEST(ImportReferences, NormalizedShortRotationOutputIsDequantized) {
    // KHR_mesh_quantization / glTF 2.0, 3.11: rotation outputs may be normalized
    // SHORT; 32767 is 1.0.
    const fs::path dir = test_dir();
    GltfFixture f = triangle_fixture();
    const int in = f.add_accessor(f.add_view_of(std::vector<float>{0, 1}), kGlFloat, 2, "SCALAR");
    const int out = f.add_accessor(
        f.add_view_of(std::vector<int16_t>{0, 0, 0, 32767, 0, 0, 23170, 23170}), kGlShort, 2,
        "VEC4", 0, true);
    f.push("animations", {{"samplers", {{{"input", in}, {"output", out}}}},
                          {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}}}}});
    Imported r = import(f.write_gltf(dir, "anim_short"));
    ASSERT_TRUE(r.scene) << r.scene.error().message;
    ASSERT_EQ(r.scene->animations[0].samplers.size(), 1u);
    const std::vector<float>& v = r.scene->animations[0].samplers[0].values;
    ASSERT_EQ(v.size(), 8u);
    EXPECT_EQ(v[3], 1.0f);
    EXPECT_FLOAT_EQ(v[6], 23170.0f / 32767);
}

}  // namespace
}  // namespace glint
