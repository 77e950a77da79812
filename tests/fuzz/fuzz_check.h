#pragma once
// The fuzz targets' oracle: a property that must hold for every input. A
// violation prints what was wrong and aborts, which libFuzzer reports as a
// crash with the input saved, and the corpus replay as a failed test. Also
// what the targets of file readers share: the input as a file, and the
// check that a refusal names it.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#define FUZZ_CHECK(cond, what)                                                          \
    do {                                                                                \
        if (!(cond)) {                                                                  \
            std::fprintf(stderr, "%s:%d: fuzz check failed: %s: %s\n", __FILE__, __LINE__, \
                         #cond, what);                                                  \
            std::abort();                                                               \
        }                                                                               \
    } while (0)

// An error naming `path` (true), or a value to check (false).
template <typename R>
bool refusedNaming(const R& r, const std::string& path) {
    if (r) return false;
    FUZZ_CHECK(r.error().message.find(path) != std::string::npos, "an error that does not name the file");
    return true;
}

// The input written to a file of this process under /dev/shm, for readers
// that take a path; removed again when it goes out of scope.
class InputFile {
public:
    InputFile(const std::uint8_t* data, std::size_t size, const std::string& extension)
        : path_("/dev/shm/kpnslam-fuzz-" + std::to_string(::getpid()) + extension) {
        std::ofstream out(path_, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    ~InputFile() { ::unlink(path_.c_str()); }
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;
    const std::string& path() const { return path_; }

private:
    std::string path_;
};
