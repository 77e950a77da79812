#include "control_server.h"

#include <fcntl.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "kpn/log.h"

namespace slamd {

ControlServer::ControlServer(EventLoop& loop, CommandDispatcher& dispatcher, const ControlServerConfig& config)
    : loop_(loop), dispatcher_(dispatcher), config_(config) {}

ControlServer::~ControlServer() { stop(); }

kpn::Status ControlServer::start(int listenFd) {
    if (listenFd >= 0) {
        // systemd passes a socket unit's listener blocking (unless the unit
        // says NonBlocking=yes), and onAccept() accepts until EAGAIN: on a
        // blocking listener its second accept4() would hold the event loop
        // until the next client connects, so no request, timer or signal
        // would be served (found by the qemu system test: slamctl got no
        // reply, systemctl stop timed out).
        const int flags = ::fcntl(listenFd, F_GETFL);
        if (flags < 0 || ::fcntl(listenFd, F_SETFL, flags | O_NONBLOCK) < 0)
            return kpn::Error(std::string("inherited control socket: cannot make it non-blocking: ") +
                              std::strerror(errno));
        listenFd_ = listenFd;
        activated_ = true;
    } else {
        sockaddr_un addr{};
        addr.sun_family = AF_UNIX;
        if (config_.path.size() >= sizeof addr.sun_path)
            return kpn::Error(config_.path + ": socket path too long");
        std::strncpy(addr.sun_path, config_.path.c_str(), sizeof addr.sun_path - 1);
        listenFd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
        if (listenFd_ < 0) return kpn::Error(std::string("socket(AF_UNIX): ") + std::strerror(errno));
        // A stale socket file from a crashed run would make bind() fail.
        struct stat st {};
        if (::lstat(config_.path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) ::unlink(config_.path.c_str());
        if (::bind(listenFd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0 ||
            ::chmod(config_.path.c_str(), static_cast<mode_t>(config_.socketMode)) < 0 || ::listen(listenFd_, 64) < 0) {
            const int e = errno;
            ::close(listenFd_);
            listenFd_ = -1;
            return kpn::Error(config_.path + ": cannot listen: " + std::strerror(e));
        }
        ownsPath_ = true;
    }
    return loop_.add(listenFd_, EPOLLIN, [this](uint32_t) { onAccept(); });
}

void ControlServer::stop() {
    while (!clients_.empty()) drop(clients_.begin()->first);
    if (listenFd_ >= 0) {
        loop_.remove(listenFd_);
        if (!activated_) ::close(listenFd_);  // systemd keeps an activated socket
        listenFd_ = -1;
    }
    if (ownsPath_) ::unlink(config_.path.c_str());
    ownsPath_ = false;
}

void ControlServer::onAccept() {
    for (;;) {
        const int fd = ::accept4(listenFd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
            if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
                KPN_LOG_WARN("control") << "accept: " << std::strerror(errno);
            return;
        }
        auto c = std::make_unique<Client>();
        c->fd = fd;
        c->in = LineBuffer(config_.maxLine);
        auto cred = peerCredentials(fd);
        if (!cred || static_cast<int>(clients_.size()) >= config_.maxClients) {
            const std::string msg = !cred ? cred.error().message : "too many clients";
            const std::string line =
                CommandDispatcher::error(!cred ? "no_credentials" : "busy", msg).dump() + "\n";
            (void)!::send(fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
            ::close(fd);
            continue;
        }
        c->peer = *cred;
        c->serial = nextSerial_++;
        if (auto st = loop_.add(fd, EPOLLIN | EPOLLRDHUP, [this, fd](uint32_t ev) { onClient(fd, ev); }); !st) {
            KPN_LOG_WARN("control") << st.error().message;
            ::close(fd);
            continue;
        }
        clients_[fd] = std::move(c);
    }
}

void ControlServer::onClient(int fd, uint32_t events) {
    auto it = clients_.find(fd);
    if (it == clients_.end()) return;
    Client& c = *it->second;
    if (events & EPOLLOUT) flush(c);
    if (!clients_.count(fd)) return;
    if (events & (EPOLLIN | EPOLLRDHUP | EPOLLHUP | EPOLLERR)) {
        char buf[16384];
        for (;;) {
            const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
            if (n > 0) {
                for (const auto& item : c.in.feed(buf, static_cast<std::size_t>(n))) {
                    handleLine(c, item);
                    if (!clients_.count(fd)) return;
                }
                continue;
            }
            if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
            if (n < 0 && errno == EINTR) continue;
            // EOF or error: answer what was sent, then go. A reply still to
            // come is waited for, unless the client is gone both ways.
            c.closing = true;
            if (!c.out.empty())
                (void)loop_.modify(fd, EPOLLOUT);
            else if (c.pending == 0 || (events & (EPOLLHUP | EPOLLERR)))
                drop(fd);
            else
                (void)loop_.modify(fd, 0);
            return;
        }
    }
}

void ControlServer::handleLine(Client& c, const LineBuffer::Item& item) {
    if (item.oversized) {
        send(c, CommandDispatcher::error("line_too_long", "request line exceeds " + std::to_string(config_.maxLine) +
                                                              " bytes; discarded up to the next newline"));
        return;
    }
    if (item.line.empty()) return;
    const int fd = c.fd;
    DispatchResult r = dispatcher_.dispatch(item.line, c.peer);
    if (r.later) {
        ++c.pending;
        r.later([this, serial = c.serial](nlohmann::json reply) {
            loop_.post([this, serial, reply = std::move(reply)] { sendLater(serial, reply); });
        });
        return;
    }
    send(c, r.reply);
    if (!clients_.count(fd)) return;  // dropped while sending: `c` is gone
    if (r.unwatch) c.watch.reset();
    if (r.poses) {
        if (*r.poses && !c.poses) c.posesSeq = 0;
        c.poses = *r.poses;
    }
    if (r.watchRateHz) {
        c.watch = std::make_unique<PeriodicTimer>();
        c.watchSeq = 0;
        auto st = c.watch->start(loop_, 1.0 / *r.watchRateHz, [this, fd]() {
            auto it = clients_.find(fd);
            if (it == clients_.end()) return;
            Client& cl = *it->second;
            DispatchResult s = dispatcher_.dispatch(R"({"cmd":"status"})", cl.peer);
            send(cl, {{"event", "status"}, {"seq", ++cl.watchSeq}, {"result", s.reply["result"]}});
        });
        if (!st) send(c, CommandDispatcher::error("failed", st.error().message));
    }
}

void ControlServer::publishPoses(const std::vector<nlohmann::json>& results) {
    if (results.empty()) return;
    std::vector<int> fds;
    for (const auto& [fd, c] : clients_)
        if (c->poses) fds.push_back(fd);
    for (int fd : fds)
        for (const auto& r : results) {
            auto it = clients_.find(fd);
            if (it == clients_.end()) break;  // dropped for not reading
            Client& c = *it->second;
            send(c, {{"event", "pose"}, {"seq", ++c.posesSeq}, {"result", r}});
        }
}

void ControlServer::sendLater(uint64_t serial, const nlohmann::json& msg) {
    for (auto& [fd, c] : clients_)
        if (c->serial == serial) {
            --c->pending;
            send(*c, msg);
            return;
        }
    // The client went away meanwhile: nobody to tell.
}

void ControlServer::send(Client& c, const nlohmann::json& msg) {
    c.out += msg.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    c.out += '\n';
    if (c.out.size() > config_.maxQueued) {
        KPN_LOG_WARN("control") << "client pid " << c.peer.pid << " does not read its replies; disconnecting";
        drop(c.fd);
        return;
    }
    flush(c);
}

void ControlServer::flush(Client& c) {
    while (!c.out.empty()) {
        const ssize_t n = ::send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) {
            c.out.erase(0, static_cast<std::size_t>(n));
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            (void)loop_.modify(c.fd, c.closing ? EPOLLOUT : EPOLLIN | EPOLLRDHUP | EPOLLOUT);
            return;
        }
        drop(c.fd);  // EPIPE and friends: the client is gone
        return;
    }
    if (c.closing) {
        if (c.pending == 0)
            drop(c.fd);
        else
            (void)loop_.modify(c.fd, 0);  // nothing to read any more; a reply to come
        return;
    }
    (void)loop_.modify(c.fd, EPOLLIN | EPOLLRDHUP);
}

void ControlServer::drop(int fd) {
    auto it = clients_.find(fd);
    if (it == clients_.end()) return;
    it->second->watch.reset();
    loop_.remove(fd);
    ::close(fd);
    clients_.erase(it);
}

}  // namespace slamd
