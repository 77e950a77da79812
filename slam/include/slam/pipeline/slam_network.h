#pragma once
// ORB-SLAM2 as a Kahn Process Network (the paper's re-modelling):
//
//   LI -> T#0..T#n-1 (ring) -> LM#0..LM#m-1 -> LC
//
// LoadImages (LI) reads frames from a FrameSource. Tracking replicas, dealt
// frames round-robin, run the order-independent part (ORB extraction,
// undistortion) in parallel and then the sequential part (tracking, and the
// structural mapping of new keyframes) in frame order, handing a baton around
// a ring. Local bundle adjustments are solved by the LocalMapping replicas
// and applied by the sequential part a fixed number of frames later (the lag
// of SlamConfig), so the result never depends on timing or on the mapping:
// it equals SlamSystem run alone, bit for bit. LoopClosing (LC) is the sink.
// See docs/determinism.md.

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "kpn/graph.h"
#include "kpn/mapping.h"
#include "kpn/report.h"
#include "kpn/topology.h"
#include "slam/pipeline/frame_source.h"
#include "slam/pipeline/slam_system.h"

namespace slam {

// The network is a kpn topology (config/kpn/map*.yaml) whose processes have
// the types load_images (one), tracking (replicable, ring), local_mapping
// (replicable) and loop_closing (one), wired LI.out -> T.in, T.out -> LM.in,
// LM.out -> LC.in (any names, any cores, any capacities).
// Checks that shape; errors name the file.
kpn::Status checkSlamTopology(const kpn::Topology& topology);
kpn::Result<kpn::Topology> loadSlamTopology(const std::string& path);

class SlamNetwork {
public:
    using FrameCallback = std::function<void(const FrameOutcome&)>;

    // `system` must outlive the network; it is driven only by the network's
    // threads while run() executes.
    SlamNetwork(SlamSystem& system, kpn::Topology topology);
    ~SlamNetwork();
    SlamNetwork(const SlamNetwork&) = delete;
    SlamNetwork& operator=(const SlamNetwork&) = delete;

    // Runs the whole stream through the network and applies the last
    // adjustments. onFrame is called by LC, in frame order. On an error
    // (an unreadable frame, an exception in a process) every process stops,
    // and the error names the process; what was tracked so far stays in
    // `system` (its trajectory can still be written).
    kpn::Status run(FrameSource& source, FrameCallback onFrame = {});

    // Live statistics, callable from any thread while run() executes.
    kpn::GraphSnapshot snapshot() const;
    // Re-pins the running threads (power-profile switch); before run(), sets
    // the mapping run() will start with.
    kpn::Status setMapping(const kpn::Mapping& mapping, kpn::CorePolicy policy);
    void cancel();

    const kpn::Topology& topology() const { return topology_; }

private:
    struct Shared;
    SlamSystem& system_;
    kpn::Topology topology_;
    std::unique_ptr<Shared> shared_;
    mutable std::mutex graphMutex_;
    kpn::Graph* graph_ = nullptr;
    kpn::GraphSnapshot lastSnapshot_;
    std::optional<kpn::Mapping> pendingMapping_;
    kpn::CorePolicy pendingPolicy_ = kpn::CorePolicy::Strict;
};

}  // namespace slam
