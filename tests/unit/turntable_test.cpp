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
