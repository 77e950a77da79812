#include "event_loop.h"

#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace slamd {

EventLoop::EventLoop() : epfd_(::epoll_create1(EPOLL_CLOEXEC)) {
    postFd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (postFd_ < 0)
        postError_ = std::string("eventfd for work posted to the event loop: ") + std::strerror(errno);
    else if (auto st = add(postFd_, EPOLLIN, [this](uint32_t) { runPosted(); }); !st)
        postError_ = st.error().message;
}

EventLoop::~EventLoop() {
    if (postFd_ >= 0) ::close(postFd_);
    if (epfd_ >= 0) ::close(epfd_);
}

void EventLoop::post(std::function<void()> fn) {
    {
        std::lock_guard<std::mutex> lock(postMutex_);
        posted_.push_back(std::move(fn));
    }
    const uint64_t one = 1;
    (void)!::write(postFd_, &one, sizeof one);
}

void EventLoop::runPosted() {
    uint64_t count = 0;
    (void)!::read(postFd_, &count, sizeof count);
    std::vector<std::function<void()>> now;
    {
        std::lock_guard<std::mutex> lock(postMutex_);
        now.swap(posted_);
    }
    for (auto& fn : now) fn();
}

kpn::Status EventLoop::add(int fd, uint32_t events, Handler handler) {
    if (epfd_ < 0) return kpn::Error(std::string("epoll_create1: ") + std::strerror(errno));
    epoll_event ev{};
    ev.events = events;
    ev.data.fd = fd;
    if (::epoll_ctl(epfd_, EPOLL_CTL_ADD, fd, &ev) < 0)
        return kpn::Error("epoll_ctl(ADD, fd " + std::to_string(fd) + "): " + std::strerror(errno));
    handlers_[fd] = std::make_shared<Handler>(std::move(handler));
    return {};
}

kpn::Status EventLoop::modify(int fd, uint32_t events) {
    epoll_event ev{};
    ev.events = events;
    ev.data.fd = fd;
    if (::epoll_ctl(epfd_, EPOLL_CTL_MOD, fd, &ev) < 0)
        return kpn::Error("epoll_ctl(MOD, fd " + std::to_string(fd) + "): " + std::strerror(errno));
    return {};
}

void EventLoop::remove(int fd) {
    if (handlers_.erase(fd)) ::epoll_ctl(epfd_, EPOLL_CTL_DEL, fd, nullptr);
}

kpn::Status EventLoop::runOnce(int timeoutMs) {
    // Posted work (replies from other threads) would never run: say so
    // rather than leave clients waiting.
    if (!postError_.empty()) return kpn::Error(postError_);
    epoll_event events[32];
    const int n = ::epoll_wait(epfd_, events, 32, timeoutMs);
    if (n < 0) {
        if (errno == EINTR) return {};
        return kpn::Error(std::string("epoll_wait: ") + std::strerror(errno));
    }
    for (int i = 0; i < n; ++i) {
        auto it = handlers_.find(events[i].data.fd);
        if (it == handlers_.end()) continue;  // removed by an earlier handler in this batch
        const std::shared_ptr<Handler> h = it->second;
        (*h)(events[i].events);
    }
    return {};
}

kpn::Status EventLoop::run() {
    quit_ = false;
    while (!quit_)
        if (auto st = runOnce(-1); !st) return st;
    return {};
}

PeriodicTimer::~PeriodicTimer() { stop(); }

kpn::Status PeriodicTimer::start(EventLoop& loop, double periodS, std::function<void()> onTick) {
    stop();
    fd_ = ::timerfd_create(CLOCK_MONOTONIC, TFD_CLOEXEC | TFD_NONBLOCK);
    if (fd_ < 0) return kpn::Error(std::string("timerfd_create: ") + std::strerror(errno));
    itimerspec its{};
    const double whole = std::floor(periodS);
    its.it_interval.tv_sec = static_cast<time_t>(whole);
    its.it_interval.tv_nsec = static_cast<long>((periodS - whole) * 1e9);
    if (its.it_interval.tv_sec == 0 && its.it_interval.tv_nsec == 0) its.it_interval.tv_nsec = 1000000;
    its.it_value = its.it_interval;
    if (::timerfd_settime(fd_, 0, &its, nullptr) < 0) {
        const int e = errno;
        stop();
        return kpn::Error(std::string("timerfd_settime: ") + std::strerror(e));
    }
    loop_ = &loop;
    const int fd = fd_;
    return loop.add(fd_, EPOLLIN, [fd, cb = std::move(onTick)](uint32_t) {
        uint64_t expiries = 0;
        if (::read(fd, &expiries, sizeof expiries) == sizeof expiries && expiries > 0) cb();
    });
}

void PeriodicTimer::stop() {
    if (fd_ < 0) return;
    if (loop_) loop_->remove(fd_);
    ::close(fd_);
    fd_ = -1;
    loop_ = nullptr;
}

}  // namespace slamd
