#pragma once
// NOT SLAM. A stand-in for the SLAM backend, used by the tests and by
// `slamd --backend=null` until the KPN SLAM pipeline is plugged in. It
// accepts frames through a one-slot input like a bounded KPN channel, hands
// them to one worker thread that only counts them (optionally spending
// `workMs` per frame so that tests can make it fall behind), reports the
// tracking state "no-slam" and never a pose. The worker is pinned to the CPUs
// of the mapping's first process, so affinity switches are real and visible.
// The "map" and "trajectory" it writes say plainly that no SLAM ran.
// Thread-safe.

#include <condition_variable>
#include <deque>
#include <mutex>
#include <pthread.h>
#include <optional>
#include <thread>
#include <vector>

#include "slam_backend.h"

namespace slamd {

class PassthroughBackend : public SlamBackend {
public:
    explicit PassthroughBackend(double workMs = 0.0);
    ~PassthroughBackend() override;
    PassthroughBackend(const PassthroughBackend&) = delete;
    PassthroughBackend& operator=(const PassthroughBackend&) = delete;

    std::string name() const override { return "passthrough"; }
    kpn::Status start(const Mapping& mapping) override;
    bool trySubmit(const Frame& frame) override;
    BackendStats stats() const override;
    kpn::Status setAffinity(const Mapping& mapping) override;
    kpn::Status reconfigure(const Mapping& mapping) override;
    kpn::Status saveMap(const std::string& path) override;
    kpn::Status writeTrajectory(const std::string& path) override;
    kpn::Status drainAndStop() override;

    // Timestamps of every processed frame, in order (tests compare them).
    std::vector<double> processedTimestamps() const;

private:
    void run();
    kpn::Status pin(const Mapping& mapping);

    double workMs_;
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::optional<Frame> slot_;
    std::optional<std::chrono::steady_clock::time_point> slotSince_;
    bool busy_ = false;
    bool stopping_ = false;
    bool started_ = false;
    std::thread worker_;  // started and joined by the owner's thread only
    pthread_t handle_{};
    bool alive_ = false;
    std::string mapping_;
    uint64_t submitted_ = 0;
    uint64_t processed_ = 0;
    std::deque<double> recentLatency_;
    std::deque<std::chrono::steady_clock::time_point> recentDone_;
    std::vector<double> timestamps_;
};

}  // namespace slamd
