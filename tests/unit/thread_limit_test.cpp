// --threads N caps the whole command, not only the render loop: texture decode, light
// setup, the BVH build and OpenEXR's reads and writes stay within it
// (apps/common/thread_limit.h), and the images do not depend on it. Runs the built
// executable end to end; --stats reports the process's threads after the outputs are
// written, when every pool the command used still exists.
#include <thread>

#include "jobs_fixture.h"

namespace glint::jobs_test {
namespace {

TEST(ThreadLimit, OneThreadMeansOneThreadInTheProcess) {
    const fs::path dir = scratch("thread_limit_one");
    const std::string scene = "'" + std::string(GLINT_SOURCE_DIR) + "/scenes/mr_spheres.gltf'";
    // An EXR environment, so that an OpenEXR read happens too: a first render's film.
    CliRun r = run_glint(dir, "render " + scene + " -o env.exr --width 32 --height 16 --spp 2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string args = "render " + scene +
                             " --env env.exr --width 48 --height 48 --spp 8 --stats";
    r = run_glint(dir, args + " --threads 1 -o one.exr -o one.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
#if !defined(GLINT_SANITIZED)
    // Not in sanitizer builds: they load OpenImageIO at start-up (CMakeLists.txt), and
    // with it log4cplus's idle pool (via OpenVDB), which release builds load only for a
    // format without a native codec.
    EXPECT_NE(r.out.find("threads: 1 in the process\n"), std::string::npos) << r.out;
#endif

    r = run_glint(dir, args + " --threads 2 -o two.exr -o two.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // The count is the process's own: two threads' worth of pools show more than one.
    if (std::thread::hardware_concurrency() >= 2) {
        EXPECT_EQ(r.out.find("threads: 1 in the process\n"), std::string::npos) << r.out;
    }
    for (const char* ext : {".exr", ".png"}) {
        const std::string one = read_text(dir / (std::string("one") + ext));
        ASSERT_FALSE(one.empty()) << ext;
        EXPECT_TRUE(one == read_text(dir / (std::string("two") + ext)))
            << "--threads 1 and 2 wrote different " << ext << " files";
    }
}

}  // namespace
}  // namespace glint::jobs_test
