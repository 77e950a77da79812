#pragma once
// Replays a recorded sequence. Paced (rate > 0): frame i is released at
// start + (t_i - t_0) / rate of wall time, so it behaves like a camera and
// is live() (the daemon drops what SLAM cannot keep up with). rate == 0: as
// fast as the consumer takes them, not live, nothing is dropped.
// Bound to the capture thread.

#include <chrono>

#include "frame_source.h"
#include "sequence_adapter.h"

namespace slamd {

struct ReplayConfig {
    double rate = 1.0;  // 1 = the camera's own rate, 0 = as fast as possible
};

class ReplaySource : public FrameSource {
public:
    ReplaySource(SequenceAdapter sequence, const ReplayConfig& config);

    std::string describe() const override;
    bool live() const override { return config_.rate > 0.0; }
    kpn::Status start() override;
    ReadResult read(int timeoutMs) override;
    void stop() override { started_ = false; }

    std::size_t position() const { return next_; }

private:
    SequenceAdapter seq_;
    ReplayConfig config_;
    std::size_t next_ = 0;
    bool started_ = false;
    std::chrono::steady_clock::time_point wallStart_;
    double t0_ = 0.0;
};

}  // namespace slamd
