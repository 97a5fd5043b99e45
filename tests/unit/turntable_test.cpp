// End-to-end tests of `glint turntable`: frame count and names, contact sheet size, the
// GIF's frame count, constant framing (the object's projected height stays put while the
// orbit turns), printf-style patterns, --animate times over a real animated asset, and
// resuming an interrupted run.
#include <cmath>
#include <map>
#include <string>

#include "jobs_fixture.h"

namespace glint::jobs_test {
namespace {

// One unit cube: its projected height at elevation 0 does not depend on the azimuth
// except through perspective, so a constant orbit distance keeps it nearly constant.
json one_cube() {
    json g = two_cubes_gltf();
    g["scenes"][0]["nodes"] = {0};
    g["nodes"][0]["translation"] = {0, 0, 0};
    return g;
}

TEST(TurntableCli, FramesSheetGifAndConstantFraming) {
    const fs::path dir = scratch("turntable_frames");
    write_json(dir / "cube.gltf", one_cube());
    const int frames = 8, size = 96;
    const CliRun r = run_glint(dir, "turntable cube.gltf -o tt --frames 8 --size 96 --spp 2 "
                                 "--elevation 0 --fov 15 --report tt.jsonl");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::vector<int> heights, widths;
    for (int i = 0; i < frames; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04d.png", i);
        Result<FloatImage> img = read_image((dir / "tt" / name).string());
        ASSERT_TRUE(img) << name;
        ASSERT_EQ(img->width, size);
        const Coverage c = alpha_coverage(*img);
        ASSERT_GT(c.covered, 0);
        heights.push_back(c.y1 - c.y0 + 1);
        widths.push_back(c.x1 - c.x0 + 1);
    }
    // Constant distance: the height varies only by perspective. The near face is 0.5
    // from the centre at azimuth 0 and the near edge 0.707 at 45 degrees; with the
    // distance d ~ 0.707 / (0.9 tan 7.5 deg) ~ 6 of a 15 degree fov that is
    // (d - 0.5) / (d - 0.707) ~ 1.04, i.e. ~2 px of ~60, plus 1 px of rasterisation.
    // Re-framing each view instead would shrink the cube by the silhouette's width
    // ratio sqrt(2) at 45 degrees: ~17 px.
    const auto [hmin, hmax] = std::minmax_element(heights.begin(), heights.end());
    EXPECT_LE(*hmax - *hmin, 3) << "heights vary: " << *hmin << ".." << *hmax;
    // The silhouette itself does turn: wider at 45 degrees (the diagonal) than at 0.
    EXPECT_GT(widths[1], widths[0] + 5);

    // Contact sheet: ceil(sqrt(8)) = 3 columns, 3 rows.
    ImageFileInfo sheet_info;
    Result<FloatImage> sheet = read_image((dir / "tt/contact_sheet.png").string(), &sheet_info);
    ASSERT_TRUE(sheet);
    EXPECT_EQ(sheet->width, 3 * size);
    EXPECT_EQ(sheet->height, 3 * size);
    ImageFileInfo gif_info;
    ASSERT_TRUE(read_image((dir / "tt/turntable.gif").string(), &gif_info));
    EXPECT_EQ(gif_info.subimages, frames);

    const std::vector<json> lines = read_jsonl(dir / "tt.jsonl");
    ASSERT_EQ(lines.size(), static_cast<size_t>(frames));
    for (int i = 0; i < frames; ++i) {
        EXPECT_EQ(lines[size_t(i)]["status"], "rendered");
        EXPECT_FLOAT_EQ(lines[size_t(i)]["azimuth"].get<float>(), 360.0f * float(i) / frames);
        EXPECT_EQ(lines[size_t(i)]["triangles"].get<int>(), 12);
    }
}

TEST(TurntableCli, PatternAndUsage) {
    const fs::path dir = scratch("turntable_pattern");
    write_json(dir / "cube.gltf", one_cube());
    CliRun r = run_glint(dir, "turntable cube.gltf -o p/v%03d.png --frames 5 --size 16 --spp 1 "
                           "--no-gif");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* f : {"v000.png", "v004.png", "contact_sheet.png"})
        EXPECT_TRUE(fs::exists(dir / "p" / f)) << f;
    EXPECT_FALSE(fs::exists(dir / "p/v005.png"));
    EXPECT_FALSE(fs::exists(dir / "p/turntable.gif"));
    Result<FloatImage> sheet = read_image((dir / "p/contact_sheet.png").string());
    ASSERT_TRUE(sheet);
    EXPECT_EQ(sheet->width, 3 * 16);   // ceil(sqrt(5)) = 3 columns
    EXPECT_EQ(sheet->height, 2 * 16);  // 2 rows
    r = run_glint(dir, "turntable cube.gltf -o p/%s.png");
    EXPECT_EQ(r.exit_code, 3);
    r = run_glint(dir, "turntable missing.gltf -o q");
    EXPECT_EQ(r.exit_code, 2);
}

TEST(TurntableCli, AnimateCoversOneLoop) {
    if (!have_assets()) GTEST_SKIP() << "shared assets not found";
    const fs::path asset = fs::path(GLINT_SHARED_ASSETS) / "BoxAnimated/glTF/BoxAnimated.gltf";
    // The loop length, independently: the largest "max" of an animation sampler input.
    const json g = json::parse(read_text(asset));
    double duration = 0;
    for (const json& anim : g["animations"].front()["samplers"])
        duration = std::max(duration, g["accessors"][anim["input"].get<size_t>()]["max"][0].get<double>());
    ASSERT_GT(duration, 0);
    const fs::path dir = scratch("turntable_animate");
    const CliRun r = run_glint(dir, "turntable '" + asset.string() +
                                     "' -o a --frames 4 --size 24 --spp 1 --animate --report a.jsonl");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<json> lines = read_jsonl(dir / "a.jsonl");
    ASSERT_EQ(lines.size(), 4u);
    for (size_t i = 0; i < 4; ++i)
        EXPECT_NEAR(lines[i]["time"].get<double>(), duration * double(i) / 4.0, 1e-5);
}

// The cube with a KHR_animation_pointer animation of its material's base colour: red
// at t = 0 to blue at t = 1 (LINEAR), in a second data: buffer.
json colour_animated_cube() {
    json g = one_cube();
    const std::vector<float> keys = {0, 1, 0.8f, 0.05f, 0.05f, 1, 0.05f, 0.05f, 0.8f, 1};
    const std::string bin(reinterpret_cast<const char*>(keys.data()), keys.size() * 4);
    g["buffers"].push_back({{"byteLength", bin.size()},
                            {"uri", "data:application/octet-stream;base64," + base64(bin)}});
    const size_t buffer = g["buffers"].size() - 1, view = g["bufferViews"].size();
    g["bufferViews"].push_back({{"buffer", buffer}, {"byteOffset", 0}, {"byteLength", 8}});
    g["bufferViews"].push_back({{"buffer", buffer}, {"byteOffset", 8}, {"byteLength", 32}});
    const size_t accessor = g["accessors"].size();
    g["accessors"].push_back({{"bufferView", view}, {"componentType", 5126}, {"count", 2},
                              {"type", "SCALAR"}, {"min", {0}}, {"max", {1}}});
    g["accessors"].push_back({{"bufferView", view + 1}, {"componentType", 5126}, {"count", 2},
                              {"type", "VEC4"}});
    g["animations"] = json::array(
        {{{"samplers", {{{"input", accessor}, {"output", accessor + 1}}}},
          {"channels",
           {{{"sampler", 0},
             {"target", {{"path", "pointer"},
                         {"extensions", {{"KHR_animation_pointer",
                                          {{"pointer", "/materials/0/pbrMetallicRoughness/"
                                                       "baseColorFactor"}}}}}}}}}}}});
    g["extensionsUsed"] = {"KHR_animation_pointer"};
    return g;
}

// Mean red and blue over the covered pixels of a PNG.
std::pair<double, double> mean_red_blue(const fs::path& png) {
    Result<FloatImage> img = read_image(png.string());
    if (!img) return {0.0, 0.0};
    double r = 0, b = 0;
    int n = 0;
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x)
            if (img->at(x, y, 3) > 0.5f) {
                r += img->at(x, y, 0);
                b += img->at(x, y, 2);
                ++n;
            }
    return n > 0 ? std::make_pair(r / n, b / n) : std::make_pair(0.0, 0.0);
}

// KHR_animation_pointer material values follow the animation time: a turntable with
// --animate shows the colour of each frame's time, and `render --time` that of its time.
TEST(TurntableCli, AnimatedMaterialColourFollowsTheFrameTime) {
    const fs::path dir = scratch("turntable_material_pointer");
    write_json(dir / "cube.gltf", colour_animated_cube());
    CliRun r = run_glint(dir, "turntable cube.gltf -o tt --frames 4 --size 32 --spp 4 --animate");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Frames at t = 0, 0.25, 0.5, 0.75: base colours from (0.8, 0.05, 0.05) toward
    // (0.05, 0.05, 0.8). Each frame sees another face under the studio lights, so the
    // frames are compared by their share of blue, not by brightness.
    std::vector<std::pair<double, double>> rb;
    for (int i = 0; i < 4; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04d.png", i);
        rb.push_back(mean_red_blue(dir / "tt" / name));
    }
    EXPECT_GT(rb[0].first, 3.0 * rb[0].second);   // red
    EXPECT_GT(rb[3].second, 1.5 * rb[3].first);   // mostly blue
    auto blue_share = [](const std::pair<double, double>& c) {
        return c.second / (c.first + c.second);
    };
    for (size_t i = 1; i < 4; ++i) EXPECT_GT(blue_share(rb[i]), blue_share(rb[i - 1]) + 0.05) << i;
    r = run_glint(dir, "render cube.gltf -o blue.png --width 32 --height 32 --spp 4 --time 1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto blue = mean_red_blue(dir / "blue.png");
    EXPECT_GT(blue.second, 3.0 * blue.first);
    r = run_glint(dir, "render cube.gltf -o red.png --width 32 --height 32 --spp 4 --time 0");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto red = mean_red_blue(dir / "red.png");
    EXPECT_GT(red.first, 3.0 * red.second);
}

// KHR_materials_variants: --variant gives render, thumb and turntable the variant's
// materials, and inspect shows them; thumb's up-to-date check tells variants apart; an
// unknown variant is a usage error naming the asset's variants.
TEST(VariantsCli, RenderThumbAndTurntableUseTheChosenVariant) {
    const fs::path dir = scratch("variants_cli");
    json g = one_cube();  // material 0 red (0.8, 0.1, 0.1), material 1 grey
    g["materials"].push_back({{"name", "Blue"},
                              {"pbrMetallicRoughness",
                               {{"baseColorFactor", {0.1, 0.1, 0.8, 1.0}}, {"metallicFactor", 0.0}}}});
    g["meshes"][0]["primitives"][0]["extensions"]["KHR_materials_variants"]["mappings"] =
        json::array({{{"material", 2}, {"variants", {1}}}});
    g["extensions"]["KHR_materials_variants"]["variants"] =
        json::array({{{"name", "Red"}}, {{"name", "Blue"}}});
    g["extensionsUsed"] = {"KHR_materials_variants"};
    write_json(dir / "cube.gltf", g);
    const std::string small = " --width 32 --height 32 --spp 4";
    CliRun r = run_glint(dir, "render cube.gltf -o default.png" + small);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto def = mean_red_blue(dir / "default.png");
    EXPECT_GT(def.first, 3.0 * def.second);
    r = run_glint(dir, "render cube.gltf -o blue.png --variant Blue" + small);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto blue = mean_red_blue(dir / "blue.png");
    EXPECT_GT(blue.second, 3.0 * blue.first);
    r = run_glint(dir, "render cube.gltf -o red.png --variant 0" + small);  // maps nothing
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GT(mean_red_blue(dir / "red.png").first, 3.0 * mean_red_blue(dir / "red.png").second);
    r = run_glint(dir, "render cube.gltf -o x.png --variant Teal" + small);
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_NE(r.err.find("no variant 'Teal'; the asset has 2 (0 'Red', 1 'Blue')"),
              std::string::npos) << r.err;

    r = run_glint(dir, "thumb cube.gltf -o thumb.png --size 32 --spp 4");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GT(mean_red_blue(dir / "thumb.png").first, 3.0 * mean_red_blue(dir / "thumb.png").second);
    r = run_glint(dir, "thumb cube.gltf -o thumb.png --size 32 --spp 4 --variant Blue");
    ASSERT_EQ(r.exit_code, 0) << r.err;  // not "up to date": another variant
    EXPECT_GT(mean_red_blue(dir / "thumb.png").second, 3.0 * mean_red_blue(dir / "thumb.png").first);

    r = run_glint(dir, "turntable cube.gltf -o tt --frames 2 --size 32 --spp 4 --variant Blue");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto frame = mean_red_blue(dir / "tt" / "frame_0001.png");
    EXPECT_GT(frame.second, 3.0 * frame.first);

    r = run_glint(dir, "inspect cube.gltf");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("variants    2"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("[1] \"Blue\""), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("primitives show variant"), std::string::npos) << r.out;
    // inspect --variant shows the primitives' materials under that variant.
    r = run_glint(dir, "inspect cube.gltf --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json inspected = json::parse(r.out);
    EXPECT_TRUE(inspected["variant"].is_null());
    EXPECT_EQ(inspected["mesh_list"][0]["primitives"][0]["material"], 0);
    r = run_glint(dir, "inspect cube.gltf --json --variant Blue");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    inspected = json::parse(r.out);
    EXPECT_EQ(inspected["variant"]["index"], 1);
    EXPECT_EQ(inspected["variant"]["name"], "Blue");
    EXPECT_EQ(inspected["mesh_list"][0]["primitives"][0]["material"], 2);
    r = run_glint(dir, "inspect cube.gltf --variant 1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("primitives show variant [1] \"Blue\"'s materials"),
              std::string::npos) << r.out;
    r = run_glint(dir, "inspect cube.gltf --variant Teal");
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_NE(r.err.find("glint inspect: cube.gltf: --variant: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no variant 'Teal'; the asset has 2 (0 'Red', 1 'Blue')"),
              std::string::npos) << r.err;

    // A thumb manifest line picks its own variant.
    {
        std::ofstream(dir / "jobs.jsonl") << R"({"input": "cube.gltf", "output": "m.png", "variant": "Blue"})"
                                          << "\n";
    }
    r = run_glint(dir, "thumb --manifest jobs.jsonl --size 32 --spp 4");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GT(mean_red_blue(dir / "m.png").second, 3.0 * mean_red_blue(dir / "m.png").first);

    // diff reports a remapped variant even where the default materials render the same.
    json remapped = g;
    remapped["meshes"][0]["primitives"][0]["extensions"]["KHR_materials_variants"]["mappings"][0]
            ["material"] = 0;
    remapped["extensions"]["KHR_materials_variants"]["variants"][1]["name"] = "Navy";
    write_json(dir / "remapped.gltf", remapped);
    r = run_glint(dir, "diff cube.gltf remapped.gltf --views front --size 16 --spp 2");
    EXPECT_NE(r.out.find("primitive 0: variant mappings changed"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("variants [Red, Blue] -> [Red, Navy]"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace glint::jobs_test

namespace glint::jobs_test {
namespace {

// A re-run keeps the frames whose PNG records the same asset and settings and renders
// only the others; the kept frames go into the sheet and GIF as read back, so the PNGs
// come out byte-identical to an uninterrupted run and the GIF shows the same pixels (its
// bytes may differ: OpenImageIO leaves unused palette slots uninitialised, see
// image_io_test). Other settings, a changed asset or --force render every frame again.
TEST(TurntableCli, ResumesFramesThatAreUpToDate) {
    const fs::path dir = scratch("turntable_resume");
    write_json(dir / "cube.gltf", one_cube());
    const std::string args = "turntable cube.gltf -o tt --frames 4 --size 32 --spp 2";
    CliRun r = run_glint(dir, args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const char* const files[] = {"frame_0000.png", "frame_0001.png", "frame_0002.png",
                                 "frame_0003.png", "contact_sheet.png"};
    std::map<std::string, std::string> first;
    for (const char* f : files) first[f] = read_text(dir / "tt" / f);
    fs::copy_file(dir / "tt/turntable.gif", dir / "first.gif");

    // An interrupted run: frame 2 and the sheet are missing.
    fs::remove(dir / "tt/frame_0002.png");
    fs::remove(dir / "tt/contact_sheet.png");
    r = run_glint(dir, args + " --report again.jsonl");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("1 frame(s) rendered, 3 up to date, 0 failed"), std::string::npos)
        << r.out;
    for (const char* f : files)
        EXPECT_TRUE(read_text(dir / "tt" / f) == first[f]) << f << " differs after resuming";
    ImageFileInfo gif_first, gif_again;
    Result<FloatImage> a = read_image((dir / "first.gif").string(), &gif_first);
    Result<FloatImage> b = read_image((dir / "tt/turntable.gif").string(), &gif_again);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(gif_again.subimages, 4);
    EXPECT_TRUE(a->data == b->data) << "the GIF's first frame differs after resuming";
    const std::vector<json> lines = read_jsonl(dir / "again.jsonl");
    ASSERT_EQ(lines.size(), 4u);
    for (int i = 0; i < 4; ++i)
        EXPECT_EQ(lines[size_t(i)]["status"], i == 2 ? "rendered" : "skipped") << i;

    // Another option changes every frame's settings digest.
    r = run_glint(dir, args + " --elevation 30");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("4 frame(s) rendered, 0 failed"), std::string::npos) << r.out;
    r = run_glint(dir, args + " --elevation 30 --force");
    EXPECT_NE(r.out.find("4 frame(s) rendered, 0 failed"), std::string::npos) << r.out;
    // So does another asset under the same name.
    json moved = one_cube();
    moved["nodes"][0]["translation"] = {0.25, 0, 0};
    write_json(dir / "cube.gltf", moved);
    r = run_glint(dir, args + " --elevation 30");
    EXPECT_NE(r.out.find("4 frame(s) rendered, 0 failed"), std::string::npos) << r.out;
    r = run_glint(dir, args + " --elevation 30");
    EXPECT_NE(r.out.find("0 frame(s) rendered, 4 up to date, 0 failed"), std::string::npos)
        << r.out;
}

// The frames record the files the import read besides the .gltf: another .bin (same
// JSON) renders every frame again.
TEST(TurntableCli, ChangedExternalBufferRendersEveryFrame) {
    const fs::path dir = scratch("turntable_external");
    json g = one_cube();
    externalize_buffer(g, dir, "cube.bin");
    write_json(dir / "cube.gltf", g);
    const std::string args = "turntable cube.gltf -o tt --frames 2 --size 24 --spp 1";
    CliRun r = run_glint(dir, args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("0 frame(s) rendered, 2 up to date, 0 failed"), std::string::npos)
        << r.out;
    scale_cube_positions(dir / "cube.bin", 0.8f);
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("2 frame(s) rendered, 0 failed"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace glint::jobs_test
