#include "slam/data/durable_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace slam {
namespace {

std::string errnoText() { return std::strerror(errno); }

}  // namespace

kpn::Status writeFileDurably(const std::string& path, std::string_view data) {
    const std::string tmp = path + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return kpn::Error(tmp + ": cannot create: " + errnoText());
    size_t off = 0;
    while (off < data.size()) {
        const ssize_t n = ::write(fd, data.data() + off, data.size() - off);
        if (n < 0) {
            if (errno == EINTR) continue;
            const std::string e = errnoText();
            ::close(fd);
            ::unlink(tmp.c_str());
            return kpn::Error(tmp + ": write failed: " + e);
        }
        off += static_cast<size_t>(n);
    }
    if (::fsync(fd) != 0) {
        const std::string e = errnoText();
        ::close(fd);
        ::unlink(tmp.c_str());
        return kpn::Error(tmp + ": fsync failed: " + e);
    }
    ::close(fd);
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
