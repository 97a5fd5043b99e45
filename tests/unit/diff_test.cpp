// End-to-end tests of `glint diff`: an asset against itself (exit 0, nothing changed),
// a material colour change (exit 1, changed region on that material only, structural
// summary naming it), a moved node, --warn (exit 5), two images differing by a known box
// (that box, hand-computed metrics), size mismatch (exit 2) and the HTML report.
#include <cmath>

#include "jobs_fixture.h"

namespace glint::jobs_test {
namespace {

const std::string kFast = " --size 64 --spp 4 ";

const json& view(const json& report, const std::string& name) {
    for (const json& v : report["views"])
        if (v["name"] == name) return v;
    static const json none;
    return none;
}

TEST(DiffCli, SameAssetTwiceIsUnchanged) {
    const fs::path dir = scratch("diff_same");
    write_json(dir / "a.gltf", two_cubes_gltf());
    write_json(dir / "b.gltf", two_cubes_gltf());
    const CliRun r = run_glint(dir, "diff a.gltf b.gltf --report r.json -o out" + kFast);
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    const json rep = json::parse(read_text(dir / "r.json"));
    ASSERT_EQ(rep["views"].size(), 3u);  // front, three-quarter, top
    for (const json& v : rep["views"]) {
        EXPECT_EQ(v["changed_pixels"], 0);
        EXPECT_TRUE(v["changed_bbox"].is_null());
        EXPECT_EQ(v["max_abs_error"], 0.0);
        EXPECT_EQ(v["flip_mean"], 0.0);
        EXPECT_TRUE(v["psnr_db"].is_null());  // infinite: identical
    }
    EXPECT_TRUE(rep["structure"].empty());
    for (const char* f : {"front_a.png", "front_b.png", "front_heatmap.png", "top_triptych.png"})
        EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
    Result<FloatImage> trip = read_image((dir / "out/front_triptych.png").string());
    ASSERT_TRUE(trip);
    EXPECT_EQ(trip->width, 3 * 64);
    EXPECT_EQ(trip->height, 64);
}

TEST(DiffCli, MaterialColourChange) {
    const fs::path dir = scratch("diff_material");
    json a = two_cubes_gltf(3.0f);
    json b = a;
    b["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.1, 0.2, 0.8, 1.0};
    write_json(dir / "a.gltf", a);
    write_json(dir / "b.gltf", b);
    // 16 spp: the noise-aware bound shrinks as 1/sqrt(spp); at 4 spp the darker faces'
    // change hides within 5 standard errors of the studio lighting's noise.
    const CliRun r = run_glint(dir, "diff a.gltf b.gltf --views front --report r.json -o out "
                                    "--size 64 --spp 16");
    ASSERT_EQ(r.exit_code, 1) << r.err << r.out;
    EXPECT_NE(r.out.find("material 'Paint': baseColorFactor changed"), std::string::npos) << r.out;
    const json rep = json::parse(read_text(dir / "r.json"));
    ASSERT_EQ(rep["structure"].size(), 1u) << rep["structure"].dump();
    const json& v = view(rep, "front");
    ASSERT_FALSE(v["changed_bbox"].is_null());
    // Where "Paint" is: the front view looks down -Z at the two cubes, symmetric about
    // x = 0, so the left cube ("Paint") is the object in the left half of the picture.
    Result<FloatImage> img = read_image((dir / "out/front_a.png").string());
    ASSERT_TRUE(img);
    const Coverage paint = alpha_coverage(*img, 0, img->width / 2);
    ASSERT_GT(paint.covered, 0);
    const int x0 = v["changed_bbox"][0], y0 = v["changed_bbox"][1];
    const int x1 = v["changed_bbox"][2], y1 = v["changed_bbox"][3];
    // The change covers the Paint cube's silhouette (to within its antialiased 1-pixel
    // rim) and nothing elsewhere: the Body cube 3 m away stays within the noise.
    EXPECT_LE(x0, paint.x0 + 1);
    EXPECT_LE(y0, paint.y0 + 1);
    EXPECT_GE(x1, paint.x1 - 1);
    EXPECT_GE(y1, paint.y1 - 1);
    EXPECT_GE(x0, paint.x0 - 1);
    EXPECT_GE(y0, paint.y0 - 1);
    EXPECT_LE(x1, paint.x1 + 1);
    EXPECT_LE(y1, paint.y1 + 1);
    // And most of its pixels, not just its corners (80%: the silhouette rim is
    // partly covered and partly transparent, where the change is smaller).
    EXPECT_GE(v["changed_pixels"].get<double>(), 0.8 * paint.covered);

    // A generous --threshold with the default --warn 0: a warning, exit 5.
    const CliRun w = run_glint(dir, "diff a.gltf b.gltf --views front --threshold 0.9" + kFast);
    EXPECT_EQ(w.exit_code, 5) << w.out;
}

TEST(DiffCli, MovedNode) {
    const fs::path dir = scratch("diff_moved");
    json a = two_cubes_gltf(3.0f);
    json b = a;
    b["nodes"][1]["translation"][1] = 0.75;  // lift "Right"
    write_json(dir / "a.gltf", a);
    write_json(dir / "b.gltf", b);
    const CliRun r = run_glint(dir, "diff a.gltf b.gltf --views front --report r.json" + kFast);
    ASSERT_EQ(r.exit_code, 1) << r.err << r.out;
    const json rep = json::parse(read_text(dir / "r.json"));
    ASSERT_EQ(rep["structure"].size(), 1u) << rep["structure"].dump();
    EXPECT_NE(rep["structure"][0].get<std::string>().find("node 'Right': translation changed"),
              std::string::npos);
    // The framing holds the union of both versions, so the unmoved left cube renders
    // identically: every changed pixel lies in the right half.
    const json& v = view(rep, "front");
    ASSERT_FALSE(v["changed_bbox"].is_null());
    EXPECT_GE(v["changed_bbox"][0].get<int>(), 32);
}

// Writes a w x h opaque grey PNG, with `box` (x0, y0, x1, y1 inclusive) in another grey.
void write_box_png(const fs::path& path, int w, int h, const int* box, uint8_t inside) {
    std::vector<uint8_t> px(size_t(w) * size_t(h) * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool in = box && x >= box[0] && x <= box[2] && y >= box[1] && y <= box[3];
            uint8_t* p = &px[(size_t(y) * size_t(w) + size_t(x)) * 4];
            p[0] = p[1] = p[2] = in ? inside : 128;
            p[3] = 255;
        }
    ASSERT_TRUE(write_png(path.string(), px, w, h, {}));
}

TEST(DiffCli, ImagesDifferingByAKnownBox) {
    const fs::path dir = scratch("diff_images");
    const int box[4] = {5, 3, 12, 9};
    write_box_png(dir / "a.png", 32, 24, nullptr, 0);
    write_box_png(dir / "b.png", 32, 24, box, 192);
    const CliRun r = run_glint(dir, "diff a.png b.png --report r.json --html r.html");
    ASSERT_EQ(r.exit_code, 1) << r.err << r.out;
    const json rep = json::parse(read_text(dir / "r.json"));
    ASSERT_EQ(rep["views"].size(), 1u);
    const json& v = rep["views"][0];
    EXPECT_EQ(v["changed_bbox"], json::array({5, 3, 12, 9}));
    const int n = 8 * 7;  // pixels in the box
    EXPECT_EQ(v["changed_pixels"], n);
    EXPECT_DOUBLE_EQ(v["changed_fraction"].get<double>(), n / (32.0 * 24.0));
    // Hand-computed: each box pixel differs by d = 64/255 in R, G and B, others by 0.
    const double d = 64.0 / 255.0;
    EXPECT_NEAR(v["max_abs_error"].get<double>(), d, 1e-6);
    EXPECT_NEAR(v["mean_abs_error"].get<double>(), d * n / (32.0 * 24.0), 1e-6);
    const double mse = d * d * n / (32.0 * 24.0);
    EXPECT_NEAR(v["psnr_db"].get<double>(), 10.0 * std::log10(1.0 / mse), 1e-3);
    EXPECT_GT(v["flip_mean"].get<double>(), 0.0);

    // The HTML page is self-contained: A, B and heatmap inline, no external resource.
    const std::string html = read_text(dir / "r.html");
    EXPECT_EQ(count_substr(html, "data:image/png;base64,"), 3u);
    EXPECT_EQ(count_substr(html, "src=\"http"), 0u);
    EXPECT_NE(html.find("flicker"), std::string::npos);
    EXPECT_NE(html.find("type=\"range\""), std::string::npos);

    write_box_png(dir / "same.png", 32, 24, nullptr, 0);
    EXPECT_EQ(run_glint(dir, "diff a.png same.png").exit_code, 0);
    write_box_png(dir / "small.png", 16, 24, nullptr, 0);
    const CliRun m = run_glint(dir, "diff a.png small.png");
    EXPECT_EQ(m.exit_code, 2);
    EXPECT_NE(m.err.find("sizes differ"), std::string::npos) << m.err;
    EXPECT_EQ(run_glint(dir, "diff a.png missing.png").exit_code, 2);
    EXPECT_EQ(run_glint(dir, "diff a.png b.png --views nowhere").exit_code, 3);
}

}  // namespace
}  // namespace glint::jobs_test
