// SHA-256 against the FIPS 180-4 example vectors (NIST "SHA256.pdf" examples and the
// one-million-'a' long message), incremental updates, and hashing a file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/sha256.h"

namespace glint {
namespace {

TEST(Sha256, EmptyMessage) {
    EXPECT_EQ(sha256_hex(std::string()),
              "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, OneBlockMessageAbc) {
    EXPECT_EQ(sha256_hex(std::string("abc")),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, TwoBlockMessage) {
    // 56 bytes: the padding no longer fits in the first block.
    EXPECT_EQ(sha256_hex(std::string(
                  "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, OneMillionA) {
    EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, IncrementalUpdatesMatchOneShot) {
    const std::string message(1000, 'x');
    for (size_t split : {size_t(0), size_t(1), size_t(63), size_t(64), size_t(65),
                         size_t(500)}) {
        Sha256 hasher;
        hasher.update(message.data(), split);
        hasher.update(message.data() + split, message.size() - split);
        EXPECT_EQ(to_hex(hasher.finish()), sha256_hex(message)) << "split " << split;
    }
}

// The known vectors through both compressions explicitly (the tests above take the
// hardware one where the CPU has it), then the two against each other on data of every
// length around the block and padding boundaries, fed in uneven pieces.
TEST(Sha256, HardwareAndPortableCompressionAgree) {
    auto digest = [](bool hardware, const std::string& message, size_t piece) {
        Sha256 hasher(hardware);
        for (size_t at = 0; at < message.size(); at += piece)
            hasher.update(message.data() + at, std::min(piece, message.size() - at));
        return to_hex(hasher.finish());
    };
    for (const bool hardware : {false, true}) {
        EXPECT_EQ(digest(hardware, "abc", 1),
                  "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
        EXPECT_EQ(digest(hardware, std::string(1000000, 'a'), 4096),
                  "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    }
    if (!Sha256::hardware_available()) GTEST_SKIP() << "this CPU has no SHA extensions";
    std::string message;
    uint32_t state = 12345;
    for (size_t length = 0; length <= 300; ++length) {
        for (const size_t piece : {size_t(1), size_t(7), size_t(64), size_t(1000)})
            ASSERT_EQ(digest(true, message, piece), digest(false, message, piece))
                << "length " << length << ", pieces of " << piece;
        state = state * 1664525u + 1013904223u;  // Numerical Recipes LCG
        message.push_back(static_cast<char>(state >> 24));
    }
}

TEST(Sha256, FileMatchesBuffer) {
    const std::filesystem::path dir(GLINT_TEST_OUTPUT_DIR);
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "sha256_abc.txt").string();
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("abc", f);
    std::fclose(f);
    const Result<std::string> digest = sha256_file_hex(path);
    ASSERT_TRUE(digest.ok()) << digest.error().message;
    EXPECT_EQ(*digest, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    std::filesystem::remove(path);

    const Result<std::string> missing = sha256_file_hex((dir / "no_such_file").string());
    EXPECT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("no_such_file"), std::string::npos);
}

}  // namespace
}  // namespace glint
