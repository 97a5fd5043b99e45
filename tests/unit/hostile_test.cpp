// Runs the built glint over the hostile corpus (tests/data/hostile/, see generate.py):
// every case under every subcommand (inspect, pose, render at 16x16 1 spp, thumb) with a
// time limit, checking the exit status, the message, the absence of a crash signal and,
// under strace, that no file outside the case's folder or the system allowlist was opened.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glint/image_io.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const fs::path kCorpus = fs::path(GLINT_SOURCE_DIR) / "tests" / "data" / "hostile";
const fs::path kWork = fs::path(GLINT_TEST_OUTPUT_DIR) / "hostile";

// Seconds one subcommand may take on one case. 30 s covers a loaded 2-core CI machine
// running strace and the sanitizers (a normal run takes well under a second);
// GLINT_HOSTILE_TIMEOUT overrides it.
int timeout_seconds() {
    const char* env = std::getenv("GLINT_HOSTILE_TIMEOUT");
    return env && std::atoi(env) > 0 ? std::atoi(env) : 30;
}

struct RunResult {
    bool timed_out = false;
    int exit_code = -1;   // when the process exited
    int signal = 0;       // when a signal ended it
    std::string output;   // stdout + stderr
};

std::string read_text(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// The child's environment: ours, plus detect_leaks=0 for ASan when traced, because
// LeakSanitizer refuses to run under ptrace (strace) and would fail every run; leaks are
// still checked by every other test of the sanitizer pass.
std::vector<std::string> child_environment(bool traced) {
    std::vector<std::string> env;
    std::string asan;
    for (char** e = environ; *e; ++e) {
        const std::string v = *e;
        if (v.rfind("ASAN_OPTIONS=", 0) == 0) asan = v.substr(13);
        else env.push_back(v);
    }
    if (traced) asan += std::string(asan.empty() ? "" : ":") + "detect_leaks=0";
    if (!asan.empty()) env.push_back("ASAN_OPTIONS=" + asan);
    return env;
}

// fork + exec with `cwd` as working directory, stdout and stderr into one file, killed
// (SIGKILL to its process group) after the time limit.
RunResult run(const std::vector<std::string>& args, const fs::path& cwd, int timeout_s,
              bool traced = false) {
    RunResult r;
    const fs::path log = cwd / "output.txt";
    const std::vector<std::string> env = child_environment(traced);
    std::vector<char*> envp;
    for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
        setpgid(0, 0);
        if (chdir(cwd.c_str()) != 0) _exit(126);
        const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) _exit(126);
        dup2(fd, 1);
        dup2(fd, 2);
        execve(argv[0], argv.data(), envp.data());
        _exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
    int status = 0;
    for (;;) {
        const pid_t w = waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        if (std::chrono::steady_clock::now() > deadline) {
            kill(-pid, SIGKILL);
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            r.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!r.timed_out) {
        if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    }
    r.output = read_text(log);
    return r;
}

// strace following forks, reporting only the open family. --seccomp-bpf stops the
// tracee only at those calls, so render's worker threads run at full speed.
std::vector<std::string> strace_prefix(const fs::path& log) {
    return {"/usr/bin/strace", "--seccomp-bpf", "-f", "-qq",
            "-e", "trace=open,openat,openat2", "-o", log.string()};
}

bool strace_usable() {
    static const int usable = [] {
        if (access("/usr/bin/strace", X_OK) != 0) return 0;
        const fs::path dir = kWork / "strace_probe";
        fs::create_directories(dir);
        std::vector<std::string> args = strace_prefix(dir / "log");
        args.push_back("/bin/true");
        const RunResult r = run(args, dir, 30, true);
        return r.exit_code == 0 ? 1 : 0;
    }();
    return usable != 0;
}

// --- the open() allowlist ------------------------------------------------------------
// A run may open, besides the case folder and its own scratch folder (the output file):
//  - the dynamic loader's and the libraries' files: /usr, /lib, /lib64, /lib32,
//    /etc/ld.so.cache, /etc/ld.so.preload (locale data lives under /usr);
//  - what the C/C++ runtime, TBB, Embree, OpenImageIO and the sanitizer runtimes read
//    about this machine and process: /proc/self, /proc/thread-self, /proc/<pid>,
//    /proc/cpuinfo, /proc/meminfo, /proc/stat, /proc/filesystems, /proc/sys/vm/,
//    /sys/devices/system/ (cpu, node), /sys/fs/cgroup/ (TBB's CPU quota),
//    /sys/kernel/mm/transparent_hugepage/, /etc/localtime, /etc/nsswitch.conf;
//  - /dev/null, /dev/urandom, /dev/tty (none of them asset data);
//  - the glint executable itself.
// Nothing else: not /etc/passwd, not /dev/zero, not $HOME, not a sibling folder.
bool allowed_system_path(const std::string& p) {
    static const char* kPrefixes[] = {"/usr/", "/lib/", "/lib64/", "/lib32/",
                                      "/sys/devices/system/", "/sys/fs/cgroup/",
                                      "/sys/kernel/mm/transparent_hugepage/",
                                      "/proc/sys/vm/"};
    static const char* kExact[] = {"/etc/ld.so.cache", "/etc/ld.so.preload", "/etc/localtime",
                                   "/etc/nsswitch.conf", "/dev/null", "/dev/urandom",
                                   "/dev/tty", "/proc/cpuinfo", "/proc/meminfo",
                                   "/proc/stat", "/proc/filesystems", "/sys/devices/system",
                                   "/sys/fs/cgroup"};
    for (const char* e : kExact)
        if (p == e) return true;
    for (const char* pre : kPrefixes)
        if (p.rfind(pre, 0) == 0) return true;
    // /proc/self, /proc/thread-self or /proc/<digits>, alone or followed by '/'.
    if (p.rfind("/proc/", 0) != 0) return false;
    const std::string rest = p.substr(6);
    const std::string head = rest.substr(0, rest.find('/'));
    if (head == "self" || head == "thread-self") return true;
    return !head.empty() && std::all_of(head.begin(), head.end(), [](char ch) {
        return std::isdigit(static_cast<unsigned char>(ch)) != 0;
    });
}

bool is_inside(const fs::path& root, const fs::path& p) {
    auto r = root.begin();
    auto q = p.begin();
    for (; r != root.end(); ++r, ++q)
        if (q == p.end() || *r != *q) return false;
    return true;
}

// Paths the traced process opened successfully, from an strace -f log whose lines read
//   1234  openat(AT_FDCWD, "/path", O_RDONLY|O_CLOEXEC) = 3
// (a negative result is a failed open and is not counted).
std::vector<std::string> opened_paths(const fs::path& log, const fs::path& cwd) {
    std::vector<std::string> out;
    std::ifstream f(log);
    std::string line;
    while (std::getline(f, line)) {
        const size_t call = line.find("open");
        if (call == std::string::npos) continue;
        const size_t q0 = line.find('"', call);
        if (q0 == std::string::npos) continue;
        std::string path;
        size_t i = q0 + 1;
        for (; i < line.size() && line[i] != '"'; ++i) {
            if (line[i] == '\\' && i + 1 < line.size()) ++i;
            path.push_back(line[i]);
        }
        const size_t eq = line.rfind(" = ");
        if (eq == std::string::npos || eq < i) continue;
        if (std::atol(line.c_str() + eq + 3) < 0) continue;
        fs::path p = path;
        if (p.is_relative()) p = cwd / p;
        std::error_code ec;
        const fs::path real = fs::weakly_canonical(p, ec);
        out.push_back(ec ? p.lexically_normal().string() : real.string());
    }
    return out;
}

struct Subcommand {
    std::string name;
    std::vector<std::string> args;  // after the executable; {FILE}/{OUT} substituted
};

bool thumb_available() {
    static const int available = [] {
        const fs::path dir = kWork / "thumb_probe";
        fs::create_directories(dir);
        return run({GLINT_EXE, "thumb", "--help"}, dir, 30).exit_code == 0 ? 1 : 0;
    }();
    return available != 0;
}

std::vector<Subcommand> subcommands() {
    std::vector<Subcommand> s = {
        {"inspect", {"inspect", "{FILE}"}},
        {"pose", {"pose", "{FILE}", "--out", "{OUT}/posed.obj"}},
        {"render",
         {"render", "{FILE}", "-o", "{OUT}/image.png", "--width", "16", "--height", "16",
          "--spp", "1", "--threads", "1"}},
    };
    if (thumb_available())
        s.push_back({"thumb", {"thumb", "{FILE}", "-o", "{OUT}/thumb.png", "--size", "16", "-v"}});
    return s;
}

json load_cases() {
    std::ifstream f(kCorpus / "cases.json");
    if (!f) return json::array();
    return json::parse(f)["cases"];
}

std::vector<std::string> case_names() {
    std::vector<std::string> names;
    for (const json& c : load_cases()) names.push_back(c["name"].get<std::string>());
    return names;
}

json find_case(const std::string& name) {
    for (const json& c : load_cases())
        if (c["name"] == name) return c;
    return json();
}

// Copies the case folder (symlinks kept as links) to the build tree, with cases.json one
// level up so that the "../cases.json" escapes have a real target, and applies the
// run-time setup git cannot store (FIFOs, sparse oversize files).
fs::path prepare_case(const json& c) {
    const std::string name = c["name"].get<std::string>();
    fs::create_directories(kWork);
    fs::copy_file(kCorpus / "cases.json", kWork / "cases.json",
                  fs::copy_options::overwrite_existing);
    const fs::path dst = kWork / "cases" / name;
    fs::remove_all(dst);
    fs::create_directories(dst.parent_path());
    fs::copy(kCorpus / name, dst, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
    // "../cases.json" from a case folder must exist (escape targets).
    fs::copy_file(kCorpus / "cases.json", dst.parent_path() / "cases.json",
                  fs::copy_options::overwrite_existing);
    if (c.contains("setup")) {
        const json& s = c["setup"];
        if (s.contains("fifo")) {
            const fs::path fifo = dst / s["fifo"].get<std::string>();
            EXPECT_EQ(mkfifo(fifo.c_str(), 0644), 0) << fifo;
        }
        if (s.contains("sparse")) {
            const fs::path file = dst / s["sparse"][0].get<std::string>();
            EXPECT_EQ(truncate(file.c_str(), s["sparse"][1].get<off_t>()), 0) << file;
        }
    }
    return fs::canonical(dst);
}

class Hostile : public ::testing::TestWithParam<std::string> {};

TEST_P(Hostile, EverySubcommand) {
    const json c = find_case(GetParam());
    ASSERT_TRUE(c.is_object());
    const fs::path dir = prepare_case(c);
    const fs::path asset = dir / c["file"].get<std::string>();
    const bool trace = strace_usable();
    if (!trace)
        std::fprintf(stderr, "hostile: strace is unavailable; file-access checks skipped\n");
    const int limit = timeout_seconds();

    for (const Subcommand& sub : subcommands()) {
        SCOPED_TRACE(GetParam() + " / glint " + sub.name);
        const fs::path scratch = fs::canonical(dir.parent_path()) / ".." / "runs" /
                                 (GetParam() + "." + sub.name);
        fs::remove_all(scratch);
        fs::create_directories(scratch);
        const fs::path out = fs::canonical(scratch);
        std::vector<std::string> args;
        if (trace)
            args = strace_prefix(out / "strace.log");
        args.push_back(GLINT_EXE);
        for (std::string a : sub.args) {
            if (a == "{FILE}") a = asset.string();
            const size_t o = a.find("{OUT}");
            if (o != std::string::npos) a.replace(o, 5, out.string());
            args.push_back(a);
        }
        const RunResult r = run(args, out, limit, trace);

        // Outcome: exit status, never a signal or a hang.
        ASSERT_FALSE(r.timed_out) << "no result within " << limit << " s";
        ASSERT_EQ(r.signal, 0) << "killed by signal " << r.signal << "\n" << r.output;
        const std::string outcome = c.value("outcome_" + sub.name, c["outcome"].get<std::string>());
        if (outcome == "render") {
            EXPECT_EQ(r.exit_code, 0) << r.output;
            if (sub.name == "render" && r.exit_code == 0) {
                const glint::Result<glint::FloatImage> img =
                    glint::read_image((out / "image.png").string());
                EXPECT_TRUE(img) << "no image written";
                if (img && c.value("transparent", false)) {
                    const int a = img->find_channel("A");
                    ASSERT_GE(a, 0);
                    for (int y = 0; y < img->height; ++y)
                        for (int x = 0; x < img->width; ++x)
                            ASSERT_EQ(img->data[img->index(x, y, a)], 0.0f)
                                << "empty scene must render fully transparent";
                }
            }
        } else {
            // thumb reports a failed asset in a batch with its own status.
            EXPECT_TRUE(r.exit_code == 2 || (sub.name == "thumb" && r.exit_code == 4))
                << "exit " << r.exit_code << "\n" << r.output;
        }
        // Message.
        bool check_message = true;
        if (c.contains("only")) {
            check_message = false;
            for (const json& o : c["only"]) check_message |= o == sub.name;
        }
        const std::string message = c.value("message_" + sub.name, c["message"].get<std::string>());
        if (check_message && !message.empty()) {
            EXPECT_NE(r.output.find(message), std::string::npos)
                << "missing message '" << message << "' in:\n" << r.output;
        }
        EXPECT_EQ(r.output.find("AddressSanitizer"), std::string::npos) << r.output;
        EXPECT_EQ(r.output.find("runtime error:"), std::string::npos) << r.output;

        // CVE-2022-3008: no shell expansion of URIs anywhere.
        EXPECT_FALSE(fs::exists(dir / "PWNED"));
        EXPECT_FALSE(fs::exists(out / "PWNED"));

        // File access.
        if (trace) {
            const fs::path exe = fs::canonical(GLINT_EXE);
            for (const std::string& p : opened_paths(out / "strace.log", out)) {
                const fs::path path(p);
                const bool ok = is_inside(dir, path) || is_inside(out, path) ||
                                path == exe || allowed_system_path(p);
                EXPECT_TRUE(ok) << "opened a file outside the case folder: " << p;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Corpus, Hostile, ::testing::ValuesIn(case_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                             return p.param;
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Hostile);

// --- every real asset under the same checks ---------------------------------------------
// Under the sanitizer pass this is the "every real asset still loads and renders" test:
// render at 16x16 with 1 spp and pose, exit 0, no sanitizer report, no file opened
// outside the asset's own folder.

std::vector<std::string> shared_assets() {
    std::vector<std::string> out;
    std::error_code ec;
    const fs::path root(GLINT_SHARED_ASSETS);
    if (!fs::is_directory(root, ec)) return {"(none)"};
    for (auto it = fs::recursive_directory_iterator(root, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const std::string ext = it->path().extension().string();
        if (ext == ".gltf" || ext == ".glb")
            out.push_back(fs::relative(it->path(), root).string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

class SharedAsset : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedAsset, RendersAndPosesContained) {
    if (GetParam() == "(none)") GTEST_SKIP() << "shared assets absent: " << GLINT_SHARED_ASSETS;
    const fs::path asset = fs::canonical(fs::path(GLINT_SHARED_ASSETS) / GetParam());
    const fs::path dir = asset.parent_path();
    std::string id = GetParam();
    for (char& ch : id)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    const bool trace = strace_usable();
    for (const Subcommand& sub : subcommands()) {
        if (sub.name == "thumb") continue;  // covered by the thumb tests
        SCOPED_TRACE(GetParam() + " / glint " + sub.name);
        const fs::path scratch = kWork / "assets" / (id + "." + sub.name);
        fs::remove_all(scratch);
        fs::create_directories(scratch);
        const fs::path out = fs::canonical(scratch);
        std::vector<std::string> args;
        if (trace)
            args = strace_prefix(out / "strace.log");
        args.push_back(GLINT_EXE);
        for (std::string a : sub.args) {
            if (a == "{FILE}") a = asset.string();
            const size_t o = a.find("{OUT}");
            if (o != std::string::npos) a.replace(o, 5, out.string());
            args.push_back(a);
        }
        const RunResult r = run(args, out, 4 * timeout_seconds(), trace);
        ASSERT_FALSE(r.timed_out);
        ASSERT_EQ(r.signal, 0) << r.output;
        EXPECT_EQ(r.exit_code, 0) << r.output;
        EXPECT_EQ(r.output.find("AddressSanitizer"), std::string::npos) << r.output;
        EXPECT_EQ(r.output.find("runtime error:"), std::string::npos) << r.output;
        if (trace) {
            const fs::path exe = fs::canonical(GLINT_EXE);
            for (const std::string& p : opened_paths(out / "strace.log", out)) {
                const fs::path path(p);
                EXPECT_TRUE(is_inside(dir, path) || is_inside(out, path) || path == exe ||
                            allowed_system_path(p))
                    << "opened a file outside the asset's folder: " << p;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Assets, SharedAsset, ::testing::ValuesIn(shared_assets()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                             std::string n = p.param;
                             for (char& ch : n)
                                 if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                             return n;
                         });

TEST(HostileCorpus, HasEnoughCasesAndEveryFolder) {
    const json cases = load_cases();
    EXPECT_GE(cases.size(), 60u);
    for (const json& c : cases) {
        const fs::path dir = kCorpus / c["name"].get<std::string>();
        EXPECT_TRUE(fs::is_directory(dir)) << dir;
        EXPECT_TRUE(c["outcome"] == "render" || c["outcome"] == "error") << c.dump();
        EXPECT_TRUE(fs::exists(fs::symlink_status(dir / c["file"].get<std::string>())) ||
                    c.contains("setup"))
            << c.dump();
    }
}

}  // namespace
