#pragma once
// Helpers for the io tests: a scratch folder removed at scope exit, file
// writing, and where the shared data lives.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace slam::test {

class TempDir {
public:
    TempDir() {
        std::string tmpl = (std::filesystem::temp_directory_path() / "kpnslam_io_XXXXXX").string();
        path_ = mkdtemp(tmpl.data());
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::string operator/(const std::string& rel) const { return (path_ / rel).string(); }

private:
    std::filesystem::path path_;
};

inline void writeFile(const std::string& path, const std::string& text) {
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    std::ofstream(path) << text;
}

inline std::string dataDir() {
    if (const char* d = std::getenv("KPNSLAM_DATA")) return d;
    return std::string(KPNSLAM_SOURCE_DIR) + "/../shared/data";
}

inline std::string sourceDir() {
    return KPNSLAM_SOURCE_DIR;
}

inline bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

}  // namespace slam::test

// Skips the test when a shared-data folder is absent.
#define KPNSLAM_REQUIRE_DATA(dir)                                                           \
    do {                                                                                    \
        if (!std::filesystem::exists(dir))                                                  \
            GTEST_SKIP() << "shared data not found at " << (dir)                            \
                         << " (set KPNSLAM_DATA to the folder holding the real sequences)"; \
    } while (0)
