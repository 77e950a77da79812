#include "replay_source.h"

#include <cstdio>
#include <thread>

#include "kpn/log.h"

namespace slamd {

ReplaySource::ReplaySource(SequenceAdapter sequence, const ReplayConfig& config)
    : seq_(std::move(sequence)), config_(config) {}

std::string ReplaySource::describe() const {
    // One formatted pacing string: "x" + std::string&& trips GCC 12's
    // -Wrestrict false positive (its bug 105329) on armhf.
    char pacing[48];
    if (config_.rate > 0.0)
        std::snprintf(pacing, sizeof pacing, "x%.2f camera rate", config_.rate);
    else
        std::snprintf(pacing, sizeof pacing, "as fast as possible");
    return "replay " + seq_.name + " (" + std::to_string(seq_.size) + " frames, " + pacing + ")";
}

kpn::Status ReplaySource::start() {
    if (seq_.size == 0 || !seq_.timestamp || !seq_.image) return kpn::Error("replay: " + seq_.name + ": empty sequence");
    if (config_.rate < 0.0) return kpn::Error("replay: rate must be >= 0");
    next_ = 0;
    t0_ = seq_.timestamp(0);
    wallStart_ = std::chrono::steady_clock::now();
    started_ = true;
    return {};
}

ReadResult ReplaySource::read(int timeoutMs) {
    if (!started_ || next_ >= seq_.size) return {ReadStatus::EndOfStream, {}, "end of " + seq_.name};
    const double t = seq_.timestamp(next_);
    if (config_.rate > 0.0) {
        const auto due = wallStart_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double>((t - t0_) / config_.rate));
        const auto now = std::chrono::steady_clock::now();
        if (due > now) {
            if (due - now > std::chrono::milliseconds(timeoutMs)) {
                std::this_thread::sleep_for(std::chrono::milliseconds(timeoutMs));
                return {ReadStatus::Timeout, {}, {}};
            }
            std::this_thread::sleep_until(due);
        }
    }
    auto img = seq_.image(next_);
    const std::size_t i = next_++;
    if (!img) {
        // A broken file in a recording is a skipped frame, as a camera glitch would be.
        KPN_LOG_WARN("replay") << img.error().message << "; frame " << i << " skipped";
        return {ReadStatus::Timeout, {}, img.error().message};
    }
    ReadResult r;
    r.status = ReadStatus::Frame;
    r.frame.gray = std::move(*img);
    r.frame.timestamp = t;
    r.frame.sequence = i;
    return r;
}

}  // namespace slamd
