#pragma once
// A real CPU load with the SLAM pipeline's shape, so `measure` works end to
// end before the pipeline exists. Every process instance of the mapping is a
// thread pinned to its CPU; frames flow LI -> T -> LM -> LC (stage order =
// first appearance in the mapping) through bounded queues; replicas take
// frames (or keyframes) round-robin; each stage burns its service time as a
// fixed number of integer-loop iterations, so it takes longer on a slower
// core or a lower frequency, as the real code would. A frame counts as done
// when the last per-frame stage finishes it. Keyframes are spread evenly at
// the service times' keyframe_ratio.
// start()/stop() from one controlling thread; the callback runs on workers.

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "dse/dse_config.h"
#include "dse/service_times.h"
#include "dse/workload.h"

namespace dse {

class BurnWorkload : public Workload {
public:
    BurnWorkload(ServiceTimes times, WorkloadConfig config);
    ~BurnWorkload() override;
    BurnWorkload(const BurnWorkload&) = delete;
    BurnWorkload& operator=(const BurnWorkload&) = delete;

    kpn::Status start(const Mapping& mapping, FrameCallback onFrame) override;
    void stop() override;

    // Frame k is a keyframe when floor((k + 1) * r) > floor(k * r).
    static bool isKeyframe(long long frame, double ratio);
    // Burns `iterations` of a dependent integer recurrence; returns its value
    // so the compiler cannot drop the loop. Checks `stop` every 64k steps.
    static unsigned burn(long long iterations, const std::atomic<bool>& stop);

private:
    struct Stage;
    struct Instance;
    void runInstance(Instance& inst);

    ServiceTimes times_;
    WorkloadConfig config_;
    FrameCallback onFrame_;
    std::atomic<bool> stop_{false};
    std::vector<std::unique_ptr<Stage>> stages_;
    std::vector<std::thread> threads_;
    std::atomic<unsigned> sink_{0};
};

}  // namespace dse
