#include "stop_keepalive.h"

#include <chrono>

namespace slamd {

StopKeepalive::StopKeepalive(Progress progress, Extend extend, double checkS, double extendS)
    : progress_(std::move(progress)), extend_(std::move(extend)) {
    thread_ = std::thread([this, checkS, extendS] { run(checkS, extendS); });
}

StopKeepalive::~StopKeepalive() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        done_ = true;
    }
    cv_.notify_all();
    thread_.join();
}

int StopKeepalive::extensions() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return extensions_;
}

void StopKeepalive::run(double checkS, double extendS) {
    const auto period = std::chrono::duration<double>(checkS);
    uint64_t last = progress_();
    std::unique_lock<std::mutex> lock(mutex_);
    while (!cv_.wait_for(lock, period, [&] { return done_; })) {
        lock.unlock();
        const uint64_t now = progress_();
        const bool moved = now != last;
        last = now;
        if (moved) extend_(extendS);
        lock.lock();
        extensions_ += moved;
    }
}

}  // namespace slamd
