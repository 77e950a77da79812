#pragma once
// Where LocalMapping replicas leave solved bundle adjustments for the
// tracking sequence to pick up at their due frame. A shared-memory
// rendezvous next to the map (the paper keeps the map in shared memory too);
// close() wakes every waiter so a failing network never hangs. Thread-safe.

#include <condition_variable>
#include <map>
#include <mutex>
#include <string>

#include "slam/pipeline/slam_system.h"

namespace slam {

class BaMailbox final : public BaResultSource {
public:
    void put(BaSolution solution) {
        {
            std::lock_guard lock(mutex_);
            solutions_[baJobKey(solution.keyFrameId, solution.global)] = std::move(solution);
        }
        cv_.notify_all();
    }

    kpn::Result<BaSolution> await(const BaJob& job) override {
        std::unique_lock lock(mutex_);
        const uint64_t key = baJobKey(job.keyFrameId, job.global);
        cv_.wait(lock, [&] { return closed_ || solutions_.count(key); });
        auto it = solutions_.find(key);
        if (it == solutions_.end())
            return kpn::Error(std::string("local mapping stopped before the ") +
                              (job.global ? "global" : "local") + " adjustment of keyframe " +
                              std::to_string(job.keyFrameId) + " was solved");
        BaSolution s = std::move(it->second);
        solutions_.erase(it);
        return s;
    }

    void close() {
        {
            std::lock_guard lock(mutex_);
            closed_ = true;
        }
        cv_.notify_all();
    }

private:
    std::mutex mutex_;
    std::condition_variable cv_;
    std::map<uint64_t, BaSolution> solutions_;
    bool closed_ = false;
};

}  // namespace slam
