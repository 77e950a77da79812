#include "slam/data/durable_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace slam {
namespace {

std::string errnoText() { return std::strerror(errno); }

std::atomic<uint64_t> bytesWritten{0};

}  // namespace

uint64_t durableBytesWritten() { return bytesWritten.load(std::memory_order_relaxed); }

kpn::Status writeFileDurably(const std::string& path, std::string_view data) {
    const std::string tmp = path + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return kpn::Error(tmp + ": cannot create: " + errnoText());
    size_t off = 0;
    size_t synced = 0;  // [0, synced) is on storage
    while (off < data.size()) {
        const size_t end = std::min(data.size(), off + kDurableChunk - off % kDurableChunk);
        const ssize_t n = ::write(fd, data.data() + off, end - off);
        if (n < 0) {
            if (errno == EINTR) continue;
            const std::string e = errnoText();
            ::close(fd);
            ::unlink(tmp.c_str());
            return kpn::Error(tmp + ": write failed: " + e);
        }
        off += static_cast<size_t>(n);
        // A whole piece with more to come: wait for it to reach storage.
        // Failure here (a file system without the call) only hides progress:
        // the fsync below is what makes the file durable, and reports errors.
        if (off % kDurableChunk == 0 && off < data.size()) {
            if (::sync_file_range(fd, static_cast<off_t>(synced), static_cast<off_t>(off - synced),
                                  SYNC_FILE_RANGE_WAIT_BEFORE | SYNC_FILE_RANGE_WRITE | SYNC_FILE_RANGE_WAIT_AFTER) == 0) {
                bytesWritten.fetch_add(off - synced, std::memory_order_relaxed);
                synced = off;
            }
        }
    }
    if (::fsync(fd) != 0) {
        const std::string e = errnoText();
        ::close(fd);
        ::unlink(tmp.c_str());
        return kpn::Error(tmp + ": fsync failed: " + e);
    }
    ::close(fd);
    bytesWritten.fetch_add(data.size() - synced, std::memory_order_relaxed);
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string e = errnoText();
        ::unlink(tmp.c_str());
        return kpn::Error(path + ": cannot replace with " + tmp + ": " + e);
    }
    const std::string dir = std::filesystem::path(path).parent_path().empty()
                                ? std::string(".")
                                : std::filesystem::path(path).parent_path().string();
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
    return {};
}

}  // namespace slam
