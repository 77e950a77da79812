#include "reacquiring_source.h"

#include <algorithm>
#include <thread>

#include "kpn/log.h"

namespace slamd {

ReacquiringSource::ReacquiringSource(std::unique_ptr<FrameSource> camera, int retryMs)
    : camera_(std::move(camera)), retry_(std::max(retryMs, 1)) {}

ReacquiringSource::~ReacquiringSource() { stop(); }

void ReacquiringSource::scheduleRetry() { nextTry_ = std::chrono::steady_clock::now() + retry_; }

kpn::Status ReacquiringSource::start() {
    auto st = camera_->start();
    if (st) {
        started_ = streaming_ = true;
        return st;
    }
    if (!camera_->absent()) return st;
    KPN_LOG_WARN("capture") << st.error().message << "; waiting for the camera, trying every " << retry_.count()
                            << " ms";
    problem_ = st.error().message;
    started_ = true;
    streaming_ = false;
    scheduleRetry();
    return {};
}

ReadResult ReacquiringSource::read(int timeoutMs) {
    if (!started_) return {ReadStatus::EndOfStream, {}, "not started"};
    if (!streaming_) return retry(timeoutMs);
    ReadResult r = camera_->read(timeoutMs);
    if (r.status != ReadStatus::Disconnected) return r;
    camera_->stop();
    streaming_ = false;
    problem_ = r.detail;
    ++disconnects_;
    KPN_LOG_WARN("capture") << camera_->describe() << ": " << r.detail << "; trying to get it back every "
                            << retry_.count() << " ms";
    scheduleRetry();
    return r;
}

ReadResult ReacquiringSource::retry(int timeoutMs) {
    const auto now = std::chrono::steady_clock::now();
    if (now < nextTry_) {
        std::this_thread::sleep_until(std::min(now + std::chrono::milliseconds(std::max(timeoutMs, 0)), nextTry_));
        if (std::chrono::steady_clock::now() < nextTry_) return {ReadStatus::Disconnected, {}, problem_};
    }
    if (auto st = camera_->start(); !st) {
        scheduleRetry();
        problem_ = st.error().message;
        return {ReadStatus::Disconnected, {}, problem_};
    }
    problem_.clear();
    streaming_ = true;
    KPN_LOG_INFO("capture") << camera_->describe() << ": the camera is back";
    return {ReadStatus::Timeout, {}, "reconnected"};
}

void ReacquiringSource::stop() {
    if (started_) camera_->stop();
    started_ = streaming_ = false;
}

}  // namespace slamd
