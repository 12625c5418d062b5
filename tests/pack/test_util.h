// Helpers shared by the packer tests: scratch directories, small light fields, comparisons.
#pragma once

#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <sstream>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cslf/analytic_scene.h"
#include "cslf/block_codec.h"
#include "cslf/error.h"
#include "cslf/capture_reader.h"
#include "cslf/image.h"
#include "cslf/light_field.h"
#include "cslf/light_field_file.h"
#include "cslf/metrics.h"

namespace cslf::test {

namespace fs = std::filesystem;

// A program's exit status and its stdout and stderr together.
struct CommandResult {
    int status;
    std::string output;
};

// Runs `exe args` through the shell (args as written on a command line).
inline CommandResult runCommand(const std::string& exe, const std::string& args) {
    const fs::path log =
        fs::temp_directory_path() / ("cslf_cli_" + std::to_string(::getpid()) + ".log");
    const std::string cmd = exe + " " + args + " > '" + log.string() + "' 2>&1";
    const int raw = std::system(cmd.c_str());
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    fs::remove(log);
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ss.str()};
}

// This process's scratch root, removed at exit unless CSLF_KEEP_TEST_FILES is set.
inline const fs::path& scratchRoot() {
    struct Root {
        fs::path path =
            fs::temp_directory_path() / ("cslf_pack_tests_" + std::to_string(::getpid()));
        ~Root() {
            std::error_code ignored;
            if (!std::getenv("CSLF_KEEP_TEST_FILES")) fs::remove_all(path, ignored);
        }
    };
    static const Root root;
    return root.path;
}

// A fresh empty directory for the running test.
inline fs::path scratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    fs::path d = scratchRoot() / (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// An N x N grid on every face, for view indices (they do not depend on W).
inline Resolution uniformGrid(int angular) { return {angular, 1}; }

inline const LightField& analyticLightField(Resolution res) {
    static std::vector<std::pair<std::pair<int, int>, LightField>> cache;
    for (const auto& [key, lf] : cache) {
        if (key.first == res.angular && key.second == res.spatial) return lf;
    }
    const auto scene = makeAnalyticScene("glossy");
    cache.emplace_back(std::make_pair(res.angular, res.spatial),
                       captureAnalytic(*scene, scene->box(), res));
    return cache.back().second;
}

// Synthetic depth: finite where something is hit, +inf elsewhere, distinct per view.
inline std::vector<float> syntheticDepth(const LightField& lf) {
    const int w = lf.spatial();
    const std::size_t w2 = std::size_t(w) * std::size_t(w);
    std::vector<float> d(std::size_t(viewCount(lf.resolution())) * w2);
    for (int g = 0; g < viewCount(lf.resolution()); ++g) {
        const auto v = lf.view(viewOfGlobalIndex(g, lf.resolution()));
        for (std::size_t p = 0; p < w2; ++p) {
            d[std::size_t(g) * w2 + p] =
                v[p].a > 0.0f ? 0.5f + 0.001f * float(g) + 0.01f * float(p % std::size_t(w))
                              : std::numeric_limits<float>::infinity();
        }
    }
    return d;
}

// All texels of a light field as one tall image, for psnr().
inline Image asImage(const LightField& lf) {
    const int w = lf.spatial();
    const int views = viewCount(lf.resolution());
    Image img(w, w * views);
    for (int g = 0; g < views; ++g) {
        const auto v = lf.view(viewOfGlobalIndex(g, lf.resolution()));
        std::copy(v.begin(), v.end(), img.pixels.begin() + std::ptrdiff_t(g) * w * w);
    }
    return img;
}

inline std::vector<std::byte> readBytes(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> b(c.size());
    std::memcpy(b.data(), c.data(), c.size());
    return b;
}

inline void writeBytes(const fs::path& f, const std::vector<std::byte>& b) {
    std::ofstream out(f, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

// Little-endian fields of a .cslf header in memory (docs/format.md), for the tests that
// corrupt files on purpose.
inline constexpr std::size_t kHeaderCrcOffset = 252;
inline void put32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + std::size_t(k)] = std::byte((v >> (8 * k)) & 0xffu);
}
inline void put64(std::vector<std::byte>& b, std::size_t at, std::uint64_t v) {
    put32(b, at, std::uint32_t(v));
    put32(b, at + 4, std::uint32_t(v >> 32));
}
inline std::uint32_t get32(const std::vector<std::byte>& b, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= std::uint32_t(b[at + std::size_t(k)]) << (8 * k);
    return v;
}
inline std::uint64_t get64(const std::vector<std::byte>& b, std::size_t at) {
    return std::uint64_t(get32(b, at)) | (std::uint64_t(get32(b, at + 4)) << 32);
}
// After editing header fields: the header checksum that makes the edit reach the checks.
inline void fixHeaderCrc(std::vector<std::byte>& b) {
    put32(b, kHeaderCrcOffset, crc32(std::span(b).first(kHeaderCrcOffset)));
}
// After editing the version-5 header extension (bytes 256..511): its own checksum.
inline void fixExtensionCrc(std::vector<std::byte>& b) {
    put32(b, 508, crc32(std::span(b).subspan(256, 252)));
}
// After editing the version-7 colour origin block (bytes 512..767): its own checksum.
inline void fixColourOriginCrc(std::vector<std::byte>& b) {
    put32(b, 764, crc32(std::span(b).subspan(512, 252)));
}
// A file's bytes as an older version writes them: the version, its header size (256 bytes
// before version 5, 512 before version 7), and the bytes past that header zero, as old
// writers leave them.
inline void asVersion(std::vector<std::byte>& b, std::uint32_t version) {
    const std::size_t size = version >= 7 ? 768 : version >= 5 ? 512 : 256;
    put32(b, 8, version);
    put32(b, 12, std::uint32_t(size));
    std::fill(b.begin() + std::ptrdiff_t(size), b.begin() + 768, std::byte{0});
    fixHeaderCrc(b);
}
// The reader's error for these bytes, named "scene.cslf" ("" if they parse).
inline std::string parseError(const std::vector<std::byte>& b) {
    try {
        parseLightFieldFile(b, "scene.cslf");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace cslf::test
