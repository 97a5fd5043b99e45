// glint's two x86-64 builds (CMake GLINT_X86_64_V3): the portable glint starts the
// x86-64-v3 (AVX2) executable on CPUs that have it, GLINT_CODE=x86-64 keeps the portable
// code, and both write byte-identical images (no fused multiply-adds in either), so the
// choice changes speed only. Runs the built executable end to end.
#include "jobs_fixture.h"

namespace glint::jobs_test {
namespace {

bool cpu_has_x86_64_v3() {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
    __builtin_cpu_init();
    return __builtin_cpu_supports("x86-64-v3") != 0;
#else
    return false;
#endif
}

// Both builds exist and this CPU runs the fast one: otherwise there is nothing to compare.
bool both_builds_run_here() { return GLINT_X86_64_V3_BUILT && cpu_has_x86_64_v3(); }

const char* const kPortable = "GLINT_CODE=x86-64";

TEST(CodeTarget, VersionNamesTheCodeThatRuns) {
#if !defined(__x86_64__)
    GTEST_SKIP() << "not an x86-64 build";
#endif
    const fs::path dir = scratch("code_target_version");
    const CliRun portable = run_glint(dir, "--version", kPortable);
    ASSERT_EQ(portable.exit_code, 0) << portable.err;
    EXPECT_NE(portable.out.find("(x86-64 code)"), std::string::npos) << portable.out;

    const CliRun chosen = run_glint(dir, "--version");
    ASSERT_EQ(chosen.exit_code, 0) << chosen.err;
    const char* expected = both_builds_run_here() ? "(x86-64-v3 code)" : "(x86-64 code)";
    EXPECT_NE(chosen.out.find(expected), std::string::npos) << chosen.out;
}

TEST(CodeTarget, StatsNameTheCodeThatRendered) {
    if (!both_builds_run_here()) GTEST_SKIP() << "no x86-64-v3 build, or this CPU lacks it";
    const fs::path dir = scratch("code_target_stats");
    const std::string args =
        "render '" + std::string(GLINT_SOURCE_DIR) + "/scenes/mr_spheres.gltf' -o out.png "
        "--width 16 --height 16 --spp 1 --stats";
    const CliRun fast = run_glint(dir, args);
    ASSERT_EQ(fast.exit_code, 0) << fast.err;
    EXPECT_NE(fast.out.find("code: x86-64-v3\n"), std::string::npos) << fast.out;
    const CliRun portable = run_glint(dir, args, kPortable);
    ASSERT_EQ(portable.exit_code, 0) << portable.err;
    EXPECT_NE(portable.out.find("code: x86-64\n"), std::string::npos) << portable.out;
}

// Renders `args` (writing a.exr and a.png) with each build and compares the files byte
// for byte: beauty, alpha and the AOV layers, and the tone-mapped PNG.
void expect_identical_renders(const std::string& name, const std::string& args) {
    const fs::path dir = scratch(name);
    const CliRun fast = run_glint(dir, args + " -o fast.exr -o fast.png --stats");
    ASSERT_EQ(fast.exit_code, 0) << fast.err;
    ASSERT_NE(fast.out.find("code: x86-64-v3\n"), std::string::npos) << fast.out;
    const CliRun portable =
        run_glint(dir, args + " -o portable.exr -o portable.png --stats", kPortable);
    ASSERT_EQ(portable.exit_code, 0) << portable.err;
    ASSERT_NE(portable.out.find("code: x86-64\n"), std::string::npos) << portable.out;
    for (const char* ext : {".exr", ".png"}) {
        const std::string a = read_text(dir / (std::string("fast") + ext));
        const std::string b = read_text(dir / (std::string("portable") + ext));
        ASSERT_FALSE(a.empty()) << ext;
        EXPECT_TRUE(a == b) << name << ": the two builds wrote different " << ext << " files";
    }
}

TEST(CodeTarget, BothBuildsWriteIdenticalImagesOfBundledScenes) {
    if (!both_builds_run_here()) GTEST_SKIP() << "no x86-64-v3 build, or this CPU lacks it";
    const std::string scenes = std::string(GLINT_SOURCE_DIR) + "/scenes/";
    // The built-in studio map lights both (environment sampling, MIS, escapes).
    expect_identical_renders("code_target_spheres",
                             "render '" + scenes + "mr_spheres.gltf' --width 48 --height 48 "
                             "--spp 8 --threads 2");
    expect_identical_renders("code_target_alpha",
                             "render '" + scenes + "alpha_modes.gltf' --width 48 --height 48 "
                             "--spp 8 --threads 2 --env-color 1,1,1");
}

TEST(CodeTarget, BothBuildsWriteIdenticalImagesOfATexturedAssetUnderAnHdr) {
    if (!both_builds_run_here()) GTEST_SKIP() << "no x86-64-v3 build, or this CPU lacks it";
    if (!have_assets()) GTEST_SKIP() << "shared assets not found";
    const std::string assets = GLINT_SHARED_ASSETS;
    // Five 2048^2 textures, normal mapping, emission, a 1k HDR environment.
    expect_identical_renders(
        "code_target_helmet",
        "render '" + assets + "/DamagedHelmet/glTF-Binary/DamagedHelmet.glb' --env '" +
            assets + "/environments/venice_sunset_1k.hdr' --width 64 --height 64 --spp 16 "
            "--threads 2");
}

}  // namespace
}  // namespace glint::jobs_test
