// End-to-end tests of `glint thumb`: a batch over real assets mixed with broken files
// (PNG size, transparent corners, non-empty object, one error line per broken file,
// exit 4), the JSONL report, resumability, --force, settings changes, sharding (disjoint
// slices whose union is the whole list), --shard auto, --timeout and usage errors.
#include <set>

#include "glint/hash.h"
#include "jobs_fixture.h"

namespace glint::jobs_test {
namespace {

// Small and fast: the tests check behaviour, not image quality.
const std::string kFast = " --size 40 --spp 2 ";

// Whether this test (and so the glint it runs, built alike) uses AddressSanitizer.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// A folder of generated two-cube assets (no shared assets needed).
fs::path make_generated_library(const fs::path& dir, int count) {
    const fs::path lib = dir / "lib";
    fs::create_directories(lib / "sub");
    for (int i = 0; i < count; ++i) {
        const fs::path p = (i % 2 ? lib / "sub" : lib) / ("cubes_" + std::to_string(i) + ".gltf");
        write_json(p, two_cubes_gltf(1.0f + 0.25f * static_cast<float>(i)));
    }
    return lib;
}

TEST(ThumbCli, RealAssetsMixedWithBrokenFiles) {
    if (!have_assets()) GTEST_SKIP() << "shared assets not found";
    const fs::path dir = scratch("thumb_real");
    const fs::path in = dir / "in";
    fs::create_directories(in);
    const fs::path assets = GLINT_SHARED_ASSETS;
    fs::copy(assets / "Duck/glTF-Binary/Duck.glb", in / "Duck.glb");
    fs::copy(assets / "BoxTextured/glTF", in / "BoxTextured", fs::copy_options::recursive);
    fs::copy(assets / "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
             in / "AnimatedMorphCube.glb");
    // Broken: not JSON, a truncated GLB, a .gltf whose buffer file is missing.
    std::ofstream(in / "not_json.gltf") << "this is not json";
    {
        const std::string glb = read_text(assets / "Duck/glTF-Binary/Duck.glb");
        std::ofstream(in / "truncated.glb", std::ios::binary) << glb.substr(0, 100);
    }
    // A GLB whose magic is wrong (glTF 2.0, 4.4.2 "magic MUST be 0x46546C67").
    std::ofstream(in / "bad_magic.glb", std::ios::binary) << std::string(64, 'x');
    // Not broken: a buffer file is missing, so every primitive is skipped with a
    // warning; the thumbnail is empty (transparent) and the batch says so.
    {
        json g = two_cubes_gltf();
        g["buffers"][0]["uri"] = "missing.bin";
        write_json(in / "missing_buffer.gltf", g);
    }
    const std::vector<std::string> good = {"Duck.glb", "BoxTextured/BoxTextured.gltf",
                                           "AnimatedMorphCube.glb"};
    const std::vector<std::string> broken = {"not_json.gltf", "truncated.glb", "bad_magic.glb"};

    const CliRun r = run_glint(dir, "thumb in -o out --report report.jsonl -j 2" + kFast);
    EXPECT_EQ(r.exit_code, 4) << r.err;  // some failed, others succeeded
    EXPECT_NE(r.out.find("4 rendered, 0 skipped, 3 failed"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("in/missing_buffer.gltf: the thumbnail is empty"), std::string::npos)
        << r.err;
    EXPECT_EQ(count_substr(r.err, "error:"), broken.size()) << r.err;
    for (const std::string& b : broken)
        EXPECT_NE(r.err.find("error: " + (fs::path("in") / b).string() + ": "), std::string::npos)
            << b << "\n" << r.err;

    for (const std::string& g : good) {
        const fs::path png = dir / "out" / fs::path(g).replace_extension(".png");
        ImageFileInfo info;
        Result<FloatImage> img = read_image(png.string(), &info);
        ASSERT_TRUE(img) << png;
        const Coverage c = alpha_coverage(*img);
        EXPECT_EQ(c.width, 40);
        EXPECT_EQ(c.height, 40);
        EXPECT_EQ(c.corner_alpha_max, 0.0f) << g;  // transparent background
        // Auto-framing fills 90% of the side: the object covers far more than 5%.
        EXPECT_GT(c.covered, 40 * 40 / 20) << g;
        Result<std::string> sha = sha256_file_hex((dir / "in" / g).string());
        ASSERT_TRUE(sha);
        ASSERT_NE(info.metadata.find("glint:source_sha256"), nullptr);
        EXPECT_EQ(*info.metadata.find("glint:source_sha256"), *sha);
    }

    // Report: one parseable line per input with the documented fields.
    const std::vector<json> lines = read_jsonl(dir / "report.jsonl");
    ASSERT_EQ(lines.size(), good.size() + broken.size() + 1);
    std::set<std::string> inputs;
    for (const json& l : lines) {
        for (const char* key : {"status", "output", "seconds", "triangles", "warnings", "sha256"})
            EXPECT_TRUE(l.contains(key)) << key << " in " << l.dump();
        inputs.insert(l["input"].get<std::string>());
        const std::string name = fs::path(l["input"].get<std::string>()).lexically_relative("in").string();
        if (name == "missing_buffer.gltf") {
            EXPECT_EQ(l["status"], "rendered");
            EXPECT_EQ(l["triangles"], 0);
            EXPECT_FALSE(l["warnings"].empty());
            continue;
        }
        const bool is_good = std::find(good.begin(), good.end(), name) != good.end();
        EXPECT_EQ(l["status"], is_good ? "rendered" : "failed") << l.dump();
        if (is_good) {
            EXPECT_EQ(l["sha256"], *sha256_file_hex((dir / l["input"].get<std::string>()).string()));
            EXPECT_GT(l["triangles"].get<uint64_t>(), 0u);
        } else {
            EXPECT_FALSE(l.value("error", std::string()).empty()) << l.dump();
        }
    }
    EXPECT_EQ(inputs.size(), lines.size());
    // Duck: 4212 triangles, the count of its one index accessor (12636 indices / 3).
    for (const json& l : lines) {
        if (l["input"] == "in/Duck.glb") {
            EXPECT_EQ(l["triangles"].get<uint64_t>(), 4212u);
        }
    }
}

TEST(ThumbCli, ResumableForceAndSettingsHash) {
    const fs::path dir = scratch("thumb_resume");
    make_generated_library(dir, 3);
    CliRun r = run_glint(dir, "thumb lib -o out" + kFast);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("3 rendered, 0 skipped, 0 failed"), std::string::npos) << r.out;
    // Sub-folders are mirrored, names follow the inputs.
    EXPECT_TRUE(fs::exists(dir / "out/cubes_0.png"));
    EXPECT_TRUE(fs::exists(dir / "out/sub/cubes_1.png"));
    const auto mtime = fs::last_write_time(dir / "out/cubes_0.png");

    r = run_glint(dir, "thumb lib -o out --report again.jsonl" + kFast);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("0 rendered, 3 skipped, 0 failed"), std::string::npos) << r.out;
    for (const json& l : read_jsonl(dir / "again.jsonl")) EXPECT_EQ(l["status"], "skipped");
    EXPECT_EQ(fs::last_write_time(dir / "out/cubes_0.png"), mtime);

    r = run_glint(dir, "thumb lib -o out --force" + kFast);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("3 rendered, 0 skipped"), std::string::npos) << r.out;

    // Other settings: the recorded settings hash no longer matches.
    r = run_glint(dir, "thumb lib -o out --size 40 --spp 3");
    EXPECT_NE(r.out.find("3 rendered, 0 skipped"), std::string::npos) << r.out;
    // --texture-size is part of the settings by its effective value: 4 x --size is the
    // default, so asking for it explicitly changes nothing, while full-size textures do.
    r = run_glint(dir, "thumb lib -o out --size 40 --spp 3 --texture-size 160");
    EXPECT_NE(r.out.find("0 rendered, 3 skipped"), std::string::npos) << r.out;
    r = run_glint(dir, "thumb lib -o out --size 40 --spp 3 --texture-size 0");
    EXPECT_NE(r.out.find("3 rendered, 0 skipped"), std::string::npos) << r.out;
    r = run_glint(dir, "thumb lib -o out --size 40 --spp 3");
    EXPECT_NE(r.out.find("3 rendered, 0 skipped"), std::string::npos) << r.out;
    // --max-memory bounds what the import accepts (textures, triangles), so it is part
    // of the settings too: a thumbnail made under a tight budget is not kept under
    // another. Not under AddressSanitizer: its workers' address-space limit leaves no
    // room for the sanitizer's shadow memory, so every worker fails.
    if (!kAddressSanitizer) {
        r = run_glint(dir, "thumb lib -o out --size 40 --spp 3 --max-memory 512");
        EXPECT_NE(r.out.find("3 rendered, 0 skipped"), std::string::npos) << r.out;
        r = run_glint(dir, "thumb lib -o out --size 40 --spp 3 --max-memory 512");
        EXPECT_NE(r.out.find("0 rendered, 3 skipped"), std::string::npos) << r.out;
        r = run_glint(dir, "thumb lib -o out --size 40 --spp 3");
        EXPECT_NE(r.out.find("3 rendered, 0 skipped"), std::string::npos) << r.out;
    }
    // A changed input: only that one is rendered again.
    write_json(dir / "lib/cubes_0.gltf", two_cubes_gltf(3.0f));
    r = run_glint(dir, "thumb lib -o out --size 40 --spp 3");
    EXPECT_NE(r.out.find("1 rendered, 2 skipped"), std::string::npos) << r.out;
    // No temporary files remain beside the outputs (atomic writes).
    for (const auto& e : fs::recursive_directory_iterator(dir / "out"))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// A .gltf's digest covers its JSON only. The thumbnail also records the files the import
// read (glint:external_files), so a changed, removed or restored .bin or image makes it
// stale, while an untouched asset stays up to date.
TEST(ThumbCli, ChangedExternalFilesMakeTheThumbnailStale) {
    const fs::path dir = scratch("thumb_external");
    const auto write_texture = [&](uint8_t red) {
        const std::vector<uint8_t> rgba = {red, 0, 0, 255};
        ASSERT_TRUE(write_png((dir / "tex.png").string(), rgba, 1, 1, ImageMetadata{}));
    };
    json g = two_cubes_gltf();
    externalize_buffer(g, dir, "cubes.bin");
    g["images"] = json::array({{{"uri", "tex.png"}}});  // read at import, used by nothing
    write_json(dir / "cubes.gltf", g);
    write_texture(10);
    const std::string args = "thumb cubes.gltf -o out" + kFast;
    CliRun r = run_glint(dir, args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("1 rendered, 0 skipped"), std::string::npos) << r.out;
    ImageFileInfo info;
    ASSERT_TRUE(read_image((dir / "out/cubes.png").string(), &info));
    const std::string* recorded = info.metadata.find("glint:external_files");
    ASSERT_NE(recorded, nullptr);
    EXPECT_EQ(json::parse(*recorded),
              json::array({{*sha256_file_hex((dir / "cubes.bin").string()), "cubes.bin"},
                           {*sha256_file_hex((dir / "tex.png").string()), "tex.png"}}));
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("0 rendered, 1 skipped"), std::string::npos) << r.out;

    // Other geometry in the .bin; the JSON is unchanged.
    scale_cube_positions(dir / "cubes.bin", 0.8f);
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("1 rendered, 0 skipped"), std::string::npos) << r.out;
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("0 rendered, 1 skipped"), std::string::npos) << r.out;
    // Another image.
    write_texture(200);
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("1 rendered, 0 skipped"), std::string::npos) << r.out;
    // A removed image is rendered without it (a warning), and stays so until it returns.
    fs::remove(dir / "tex.png");
    r = run_glint(dir, args + " --report removed.jsonl");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("1 rendered, 0 skipped"), std::string::npos) << r.out;
    const std::vector<json> removed = read_jsonl(dir / "removed.jsonl");
    ASSERT_EQ(removed.size(), 1u);
    EXPECT_NE(removed[0]["warnings"].dump().find("'tex.png' not found"), std::string::npos)
        << removed[0].dump();
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("0 rendered, 1 skipped"), std::string::npos) << r.out;
    write_texture(200);
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("1 rendered, 0 skipped"), std::string::npos) << r.out;

    // The record is read back from a file that anyone may have edited: rewrite it (or
    // drop it, as an older glint's output lacks it) and the output must be rendered
    // again unless the record is true.
    const auto rewrite_record = [&](const std::string* record) {
        ImageFileInfo old;
        Result<FloatImage> img = read_image((dir / "out/cubes.png").string(), &old);
        ASSERT_TRUE(img);
        ImageMetadata meta;
        for (const auto& [key, value] : old.metadata.entries)
            if (key.rfind("glint:", 0) == 0 && key != "glint:external_files") meta.set(key, value);
        if (record) meta.set("glint:external_files", *record);
        std::vector<uint8_t> rgba(img->data.size());
        for (size_t k = 0; k < rgba.size(); ++k)
            rgba[k] = static_cast<uint8_t>(std::lround(img->data[k] * 255.0f));
        ASSERT_TRUE(write_png((dir / "out/cubes.png").string(), rgba, img->width, img->height,
                              meta));
    };
    const json truth = json::array({{*sha256_file_hex((dir / "cubes.bin").string()), "cubes.bin"},
                                    {*sha256_file_hex((dir / "tex.png").string()), "tex.png"}});
    const std::string true_record = truth.dump();
    rewrite_record(&true_record);
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("0 rendered, 1 skipped"), std::string::npos) << r.out;
    rewrite_record(nullptr);
    r = run_glint(dir, args);
    EXPECT_NE(r.out.find("1 rendered, 0 skipped"), std::string::npos) << r.out;
    // A file outside the asset's folder, with its true digest: the check reads under the
    // importer's containment rules, so it cannot vouch for it.
    write_json(dir.parent_path() / "outside.json", json::array({1, 2, 3}));
    json escaping = truth;
    escaping.push_back({*sha256_file_hex((dir.parent_path() / "outside.json").string()),
                        "../outside.json"});
    for (const std::string& record :
         {escaping.dump(), std::string("not json"), std::string("{\"a\": 1}"),
          std::string(100000, '[')}) {
        rewrite_record(&record);
        r = run_glint(dir, args);
        EXPECT_NE(r.out.find("1 rendered, 0 skipped"), std::string::npos)
            << record.substr(0, 40) << ": " << r.out;
    }
}

TEST(ThumbCli, ShardsAreDisjointAndCoverTheList) {
    const fs::path dir = scratch("thumb_shards");
    make_generated_library(dir, 7);
    std::set<std::string> all;
    size_t total = 0;
    for (int i = 0; i < 3; ++i) {
        const std::string report = "shard" + std::to_string(i) + ".jsonl";
        const CliRun r = run_glint(dir, "thumb lib -o out --shard " + std::to_string(i) + "/3 --report " +
                                         report + kFast);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        for (const json& l : read_jsonl(dir / report)) {
            ++total;
            all.insert(l["input"].get<std::string>());
        }
    }
    EXPECT_EQ(total, 7u);      // disjoint: no input twice
    EXPECT_EQ(all.size(), 7u); // union = the whole list
    // The same slices from the environment (Kubernetes Indexed Job style).
    const CliRun r = run_glint(dir, "thumb lib -o out2 --shard auto --report k.jsonl" + kFast,
                            "env -u SLURM_ARRAY_TASK_ID JOB_COMPLETION_INDEX=2 GLINT_SHARD_COUNT=3");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::set<std::string> k, s2;
    for (const json& l : read_jsonl(dir / "k.jsonl")) k.insert(l["input"].get<std::string>());
    for (const json& l : read_jsonl(dir / "shard2.jsonl")) s2.insert(l["input"].get<std::string>());
    EXPECT_EQ(k, s2);
    // Slurm arrays may start at 1: the index is relative to SLURM_ARRAY_TASK_MIN.
    const CliRun s = run_glint(dir, "thumb lib -o out3 --shard auto --report s.jsonl" + kFast,
                            "SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3");
    EXPECT_EQ(s.exit_code, 0) << s.err;
    std::set<std::string> sl;
    for (const json& l : read_jsonl(dir / "s.jsonl")) sl.insert(l["input"].get<std::string>());
    EXPECT_EQ(sl, s2);
    // More shards than inputs: an empty shard is success.
    const CliRun e = run_glint(dir, "thumb lib -o out4 --shard 9/10" + kFast);
    EXPECT_EQ(e.exit_code, 0) << e.err;
}

TEST(ThumbCli, TimeoutUsageAndAllFailed) {
    const fs::path dir = scratch("thumb_errors");
    write_json(dir / "cubes.gltf", two_cubes_gltf());
    // A 1 ms budget cannot cover a worker's start-up: the watchdog kills it.
    CliRun r = run_glint(dir, "thumb cubes.gltf -o t --timeout 0.001 --spp 64");
    EXPECT_EQ(r.exit_code, 2) << r.err;  // every input failed
    EXPECT_NE(r.err.find("cubes.gltf: timed out"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "t/cubes.png"));

    r = run_glint(dir, "thumb cubes.gltf -o x --shard 3/3");
    EXPECT_EQ(r.exit_code, 3) << r.err;
    r = run_glint(dir, "thumb cubes.gltf -o x --shard auto", "env -u SLURM_ARRAY_TASK_ID -u JOB_COMPLETION_INDEX -u GLINT_SHARD_INDEX");
    EXPECT_EQ(r.exit_code, 3) << r.err;
    r = run_glint(dir, "thumb missing.glb -o x");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("missing.glb: no such file"), std::string::npos) << r.err;

    // Single-file output with the freedesktop text chunks.
    r = run_glint(dir, "thumb --freedesktop --size 32 --spp 1 cubes.gltf -o fdo_thumb");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ImageFileInfo info;
    ASSERT_TRUE(read_image((dir / "fdo_thumb").string(), &info));
    ASSERT_NE(info.metadata.find("Thumb::URI"), nullptr);
    EXPECT_EQ(*info.metadata.find("Thumb::URI"),
              "file://" + fs::absolute(dir / "cubes.gltf").lexically_normal().string());
    ASSERT_NE(info.metadata.find("Thumb::MTime"), nullptr);
}

TEST(ThumbCli, ManifestEntries) {
    const fs::path dir = scratch("thumb_manifest");
    fs::create_directories(dir / "m");
    write_json(dir / "m/cubes.gltf", two_cubes_gltf());
    std::ofstream(dir / "m/list.jsonl")
        << "{\"input\": \"cubes.gltf\", \"output\": \"a.png\"}\n"
        << "# comment\n"
        << "{\"input\": \"cubes.gltf\", \"output\": \"top.png\", \"camera\": {\"elevation\": 89}}\n"
        << "not json\n";
    const CliRun r = run_glint(dir, "thumb --manifest m/list.jsonl -o out" + kFast);
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_NE(r.err.find("list.jsonl:4"), std::string::npos) << r.err;
    Result<FloatImage> a = read_image((dir / "out/a.png").string());
    Result<FloatImage> top = read_image((dir / "out/top.png").string());
    ASSERT_TRUE(a && top);
    // Seen from above, the two cubes' footprint is wider than tall; from the default
    // three-quarter view (20 degrees up) both silhouettes differ from it.
    EXPECT_NE(alpha_coverage(*a).covered, alpha_coverage(*top).covered);
}

// --texture-size: DamagedHelmet's four rendered textures are 2048 x 2048 JPEGs (its
// occlusion map is not decoded). A 64-pixel thumbnail keeps them at least 4 x 64 = 256
// on a side, so libjpeg decodes them at 1/8: 256 x 256 each. The report counts them.
TEST(ThumbCli, TextureSizeDecodesLargeJpegsSmaller) {
    if (!have_assets()) GTEST_SKIP() << "shared assets not found";
    const fs::path dir = scratch("thumb_texture_size");
    const std::string helmet =
        "'" + (fs::path(GLINT_SHARED_ASSETS) / "DamagedHelmet/glTF-Binary/DamagedHelmet.glb")
                  .string() + "'";
    auto texture_pixels = [&](const std::string& options, const char* report) {
        const CliRun r = run_glint(dir, "thumb " + helmet + " -o " + report + ".png --size 64 "
                                        "--spp 1 --report " + report + ".jsonl" + options);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        const std::vector<json> lines = read_jsonl(dir / (std::string(report) + ".jsonl"));
        EXPECT_EQ(lines.size(), 1u);
        return lines.empty() ? uint64_t(0) : lines[0]["texture_pixels"].get<uint64_t>();
    };
    EXPECT_EQ(texture_pixels("", "default"), 4u * 256u * 256u);
    EXPECT_EQ(texture_pixels(" --texture-size 1024", "at_1024"), 4u * 1024u * 1024u);
    EXPECT_EQ(texture_pixels(" --texture-size 0", "full"), 4u * 2048u * 2048u);
    const CliRun bad = run_glint(dir, "thumb " + helmet + " -o bad.png --texture-size -2");
    EXPECT_EQ(bad.exit_code, 3) << bad.out;
    EXPECT_NE(bad.err.find("--texture-size"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace glint::jobs_test
