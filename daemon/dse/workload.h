#pragma once
// What `measure` runs on each configuration. The SLAM pipeline plugs in here
// later; until then BurnWorkload burns each process's CPU cost.
// start() returns once the workload runs; stop() stops it and joins.

#include <functional>

#include "dse/mapping_set.h"
#include "kpn/result.h"

namespace dse {

class Workload {
public:
    // Called once per finished frame, from the workload's own threads.
    using FrameCallback = std::function<void()>;

    virtual ~Workload() = default;
    virtual kpn::Status start(const Mapping& mapping, FrameCallback onFrame) = 0;
    virtual void stop() = 0;
};

}  // namespace dse
