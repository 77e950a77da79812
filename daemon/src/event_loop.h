#pragma once
// One epoll loop for the whole daemon: signals (signalfd), timers (timerfd),
// the control socket and its clients, the capture thread's eventfd. Handlers
// run on the loop's thread and may add or remove descriptors, including
// their own. Bound to one thread; quit() may be called from a handler, and
// post() from any thread.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "kpn/result.h"

namespace slamd {

class EventLoop {
public:
    using Handler = std::function<void(uint32_t events)>;

    EventLoop();
    ~EventLoop();
    EventLoop(const EventLoop&) = delete;
    EventLoop& operator=(const EventLoop&) = delete;

    kpn::Status add(int fd, uint32_t events, Handler handler);
    kpn::Status modify(int fd, uint32_t events);
    void remove(int fd);

    // Runs until quit(); one iteration waits at most `timeoutMs` (-1: forever).
    kpn::Status run();
    // Dispatches what is ready within `timeoutMs`, then returns (tests).
    kpn::Status runOnce(int timeoutMs);
    void quit() { quit_ = true; }
    // Runs `fn` on the loop's thread, in the order posted, at its next
    // iteration (work finished on another thread: a reply to send). What
    // the loop does not run before it is destroyed is dropped, not run.
    void post(std::function<void()> fn);

private:
    void runPosted();

    int epfd_;
    int postFd_ = -1;        // eventfd: readable while posted_ holds something
    std::string postError_;  // why posting cannot work (run() returns it)
    bool quit_ = false;
    std::map<int, std::shared_ptr<Handler>> handlers_;
    std::mutex postMutex_;
    std::vector<std::function<void()>> posted_;
};

// A periodic timerfd; the handler is called once per expiry batch.
class PeriodicTimer {
public:
    PeriodicTimer() = default;
    ~PeriodicTimer();
    PeriodicTimer(const PeriodicTimer&) = delete;
    PeriodicTimer& operator=(const PeriodicTimer&) = delete;

    kpn::Status start(EventLoop& loop, double periodS, std::function<void()> onTick);
    void stop();

private:
    EventLoop* loop_ = nullptr;
    int fd_ = -1;
};

}  // namespace slamd
