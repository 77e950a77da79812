#include "ctl_client.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace slamd {

CtlClient::~CtlClient() {
    if (fd_ >= 0) ::close(fd_);
}

kpn::Status CtlClient::connect(const std::string& path) {
    path_ = path;
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (path.size() >= sizeof addr.sun_path) return kpn::Error(path + ": socket path too long");
    std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return kpn::Error(std::string("socket: ") + std::strerror(errno));
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0)
        return kpn::Error(path + ": cannot connect to slamd: " + std::strerror(errno));
    return {};
}

kpn::Status CtlClient::sendRaw(const std::string& bytes) {
    std::size_t off = 0;
    while (off < bytes.size()) {
        const ssize_t n = ::send(fd_, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
        if (n < 0) {
            if (errno == EINTR) continue;
            return kpn::Error(path_ + ": send: " + std::strerror(errno));
        }
        off += static_cast<std::size_t>(n);
    }
    return {};
}

kpn::Status CtlClient::send(const nlohmann::json& request) { return sendRaw(request.dump() + "\n"); }

kpn::Result<nlohmann::json> CtlClient::readReply(int timeoutMs) {
    for (;;) {
        const auto nl = buf_.find('\n');
        if (nl != std::string::npos) {
            const std::string line = buf_.substr(0, nl);
            buf_.erase(0, nl + 1);
            try {
                return nlohmann::json::parse(line);
            } catch (const nlohmann::json::parse_error& e) {
                return kpn::Error(path_ + ": reply is not JSON: " + e.what());
            }
        }
        pollfd pfd{fd_, POLLIN, 0};
        const int r = ::poll(&pfd, 1, timeoutMs);
        if (r == 0) return kpn::Error(path_ + ": no reply within " + std::to_string(timeoutMs) + " ms");
        if (r < 0) {
            if (errno == EINTR) continue;
            return kpn::Error(path_ + ": poll: " + std::strerror(errno));
        }
        char chunk[65536];
        const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
        if (n == 0) return kpn::Error(path_ + ": slamd closed the connection");
        if (n < 0) {
            if (errno == EINTR) continue;
            return kpn::Error(path_ + ": recv: " + std::strerror(errno));
        }
        buf_.append(chunk, static_cast<std::size_t>(n));
    }
}

}  // namespace slamd
