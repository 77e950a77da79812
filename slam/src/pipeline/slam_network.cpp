#include "slam/pipeline/slam_network.h"

#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "ba_mailbox.h"
#include "kpn/log.h"
#include "kpn/port.h"
#include "kpn/process.h"
#include "kpn/process_registry.h"

namespace slam {

using FrameToken = std::unique_ptr<SourceFrame>;
using TrackedToken = std::unique_ptr<FrameOutcome>;

struct SlamNetwork::Shared {
    BaMailbox mailbox;
    FrameCallback onFrame;
    // Set by LoadImages when the source fails: the stream ends there, the
    // frames already read drain through the network, and run() reports it.
    std::optional<kpn::Error> sourceError;
};

namespace {

class LoadImages final : public kpn::Process {
public:
    LoadImages(FrameSource& source, std::optional<kpn::Error>& error)
        : source_(source), error_(error), inputWait_(declareWait("frames", "input")) {}
    kpn::OutPort<FrameToken> out{*this, "out"};

    void run() override {
        for (;;) {
            {
                // The camera's pace (or the replay's) is not work.
                BlockedScope waiting(*this, inputWait_);
                source_.awaitNext();
            }
            auto next = source_.next();
            if (!next) return;
            if (!*next) {
                // Not a throw: cancelling would drop the frames still in
                // flight. Ending the stream lets them finish.
                error_ = kpn::Error("process '" + name() + "': " + next->error().message);
                return;
            }
            if (!out.write(std::make_unique<SourceFrame>(std::move(next->value())))) return;
        }
    }

private:
    FrameSource& source_;
    std::optional<kpn::Error>& error_;
    int inputWait_;
};

// Waiting for an adjustment a LocalMapping replica is still solving is
// blocked time of the waiting replica, not work, and a declared wait for
// LocalMapping (LoopClosing for a global one): the monitor must name
// LocalMapping, not Tracking, when tracking waits for it, and can show the
// feedback path from LocalMapping back to tracking that no channel carries.
class AccountedResults final : public BaResultSource {
public:
    AccountedResults(BaResultSource& inner, kpn::Process& waiter, const std::string& localMapping,
                     const std::string& loopClosing)
        : inner_(inner),
          waiter_(waiter),
          localWait_(waiter.declareWait("adjustments", localMapping)),
          globalWait_(waiter.declareWait("global adjustments", loopClosing)) {}
    kpn::Result<BaSolution> await(const BaJob& job) override {
        kpn::Process::BlockedScope waiting(waiter_, job.global ? globalWait_ : localWait_);
        return inner_.await(job);
    }

private:
    BaResultSource& inner_;
    kpn::Process& waiter_;
    int localWait_, globalWait_;
};

class TrackingReplica final : public kpn::Process {
public:
    // `localMapping` and `loopClosing`: the names of the processes that
    // solve the adjustments tracking waits for.
    TrackingReplica(SlamSystem& system, BaResultSource& results, const std::string& localMapping,
                    const std::string& loopClosing)
        : system_(system), results_(results, *this, localMapping, loopClosing) {}
    kpn::InPort<FrameToken> in{*this, "in"};
    kpn::OutPort<TrackedToken> out{*this, "out"};
    kpn::InPort<int64_t> ringIn{*this, "ring_in"};
    kpn::OutPort<int64_t> ringOut{*this, "ring_out"};

    void run() override {
        for (int64_t k = replica();; k += replicas()) {
            auto frame = in.read();
            if (!frame) return;
            // Order-independent part, overlapped across replicas.
            FrameFeatures features = system_.features((*frame)->gray);
            // Sequential part: wait for the predecessor's baton.
            if (k > 0 && !ringIn.read()) return;
            // On the first replica's cores with `serial_on: first` (or
            // `faster`, when they are faster).
            auto outcome = [&] {
                SerialScope serial(*this);
                return system_.processFrame((*frame)->index, (*frame)->timestamp, std::move(features), results_);
            }();
            if (!outcome) throw std::runtime_error(outcome.error().message);
            if (!ringOut.write(k)) return;
            if (!out.write(std::make_unique<FrameOutcome>(std::move(*outcome)))) return;
        }
    }

private:
    SlamSystem& system_;
    AccountedResults results_;
};

class LocalMappingReplica final : public kpn::Process {
public:
    explicit LocalMappingReplica(BaMailbox& mailbox) : mailbox_(mailbox) {}
    kpn::InPort<TrackedToken> in{*this, "in"};
    kpn::OutPort<TrackedToken> out{*this, "out"};

    void run() override {
        // Whatever ends this loop, nobody may keep waiting for a solution.
        struct CloseOnExit {
            BaMailbox& m;
            ~CloseOnExit() { m.close(); }
        } guard{mailbox_};
        while (auto t = in.read()) {
            // Global adjustments are LoopClosing's.
            for (const auto& job : (*t)->baJobs) {
                if (job->global) continue;
                // At the default lag one solve is in flight at a time, so
                // with `serial_on: first` / `faster` it runs on the first
                // replica's cores without waiting for another.
                SerialScope serial(*this);
                mailbox_.put(solveBaJob(*job));
            }
            if (!out.write(std::move(*t))) return;
        }
    }

private:
    BaMailbox& mailbox_;
};

// Delivers each frame's outcome, and solves the global bundle adjustments
// that follow loop closures. A global adjustment takes many frames' time, so
// it runs on a worker thread of this process (kpn::Process::Worker: on LC's
// cores, re-pinned with it by a profile switch, its time in the snapshot),
// as ORB-SLAM2 starts a thread from LoopClosing: reading outcomes never
// waits for it, so LocalMapping is never blocked on a full channel while
// tracking goes on to the frame where the result is due.
class LoopClosingProcess final : public kpn::Process {
public:
    LoopClosingProcess(const SlamNetwork::FrameCallback& onFrame, BaMailbox& mailbox)
        : onFrame_(onFrame), mailbox_(mailbox) {}
    kpn::InPort<TrackedToken> in{*this, "in"};

    void run() override {
        struct JoinOnExit {
            std::vector<std::unique_ptr<Worker>>& workers;
            BaMailbox& m;
            ~JoinOnExit() {
                workers.clear();  // joins
                // A worker that died leaves its waiter to the close.
                m.close();
            }
        } guard{workers_, mailbox_};
        while (auto t = in.read()) {
            for (const auto& job : (*t)->baJobs)
                if (job->global)
                    workers_.push_back(std::make_unique<Worker>(*this, [this, job] {
                        try {
                            mailbox_.put(solveBaJob(*job));
                        } catch (...) {
                            mailbox_.close();  // the waiter reports the missing solution
                        }
                    }));
            if (onFrame_) onFrame_(**t);
        }
    }

private:
    const SlamNetwork::FrameCallback& onFrame_;
    BaMailbox& mailbox_;
    std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace

kpn::Status checkSlamTopology(const kpn::Topology& t) {
    std::map<std::string, int> count;
    for (const auto& p : t.processes) {
        ++count[p.type];
        if ((p.type == "load_images" || p.type == "loop_closing") && p.replicas != 1)
            return p.mark.error("a " + p.type + " process cannot be replicated");
    }
    for (const char* type : {"load_images", "tracking", "local_mapping", "loop_closing"})
        if (count[type] != 1)
            return kpn::Error(t.file + ": the SLAM network needs exactly one process of type '" + type + "', found " +
                              std::to_string(count[type]));
    for (const auto& [type, n] : count)
        if (type != "load_images" && type != "tracking" && type != "local_mapping" && type != "loop_closing")
            return kpn::Error(t.file + ": unknown process type '" + type +
                              "' (expected load_images, tracking, local_mapping, loop_closing)");
    return {};
}

kpn::Result<kpn::Topology> loadSlamTopology(const std::string& path) {
    auto t = kpn::loadTopology(path);
    if (!t) return t.error();
    if (auto s = checkSlamTopology(*t); !s) return s.error();
    return t;
}

SlamNetwork::SlamNetwork(SlamSystem& system, kpn::Topology topology)
    : system_(system), topology_(std::move(topology)), shared_(std::make_unique<Shared>()) {}

SlamNetwork::~SlamNetwork() = default;

kpn::Status SlamNetwork::run(FrameSource& source, FrameCallback onFrame) {
    if (auto s = checkSlamTopology(topology_); !s) return s;
    shared_ = std::make_unique<Shared>();
    shared_->onFrame = std::move(onFrame);
    Shared& sh = *shared_;
    using Made = kpn::Result<std::unique_ptr<kpn::Process>>;
    std::string localMappingName, loopClosingName;
    const SlamConfig& config = system_.config();
    for (const auto& p : topology_.processes) {
        if (p.type == "local_mapping") localMappingName = p.name;
        if (p.type == "loop_closing") loopClosingName = p.name;
        // A lag longer than the keyframe gap puts several solves in flight,
        // which a move onto the first replica's cores would run on one core.
        if (p.type == "local_mapping" && p.replicas > 1 && p.serialOn != kpn::SerialPlacement::Own &&
            config.baLagFrames > config.tracking.minFramesBetweenKeyFrames)
            KPN_LOG_WARN("slam-network")
                << topology_.file << ": process '" << p.name << "' has serial_on: "
                << kpn::toString(p.serialOn) << ", but at a bundle-adjustment lag of "
                << config.baLagFrames << " frames (more than the keyframe gap of "
                << config.tracking.minFramesBetweenKeyFrames
                << ") several adjustments are solved at once, and it may put them on one core; "
                   "serial_on: own lets them run side by side";
    }
    kpn::ProcessRegistry registry;
    (void)registry.add("load_images", [&](const kpn::ProcessSpec&, int) -> Made {
        return std::unique_ptr<kpn::Process>(std::make_unique<LoadImages>(source, sh.sourceError));
    });
    (void)registry.add(
        "tracking",
        [&](const kpn::ProcessSpec&, int) -> Made {
            return std::unique_ptr<kpn::Process>(std::make_unique<TrackingReplica>(system_, sh.mailbox, localMappingName,
                                                                                    loopClosingName));
        },
        {.ringOut = "ring_out", .ringIn = "ring_in", .capacity = 1});
    (void)registry.add("local_mapping", [&](const kpn::ProcessSpec&, int) -> Made {
        return std::unique_ptr<kpn::Process>(std::make_unique<LocalMappingReplica>(sh.mailbox));
    });
    (void)registry.add("loop_closing", [&](const kpn::ProcessSpec&, int) -> Made {
        return std::unique_ptr<kpn::Process>(std::make_unique<LoopClosingProcess>(sh.onFrame, sh.mailbox));
    });

    kpn::Graph graph;
    if (auto s = kpn::buildGraph(topology_, registry, graph); !s) return s;
    {
        // Started under the lock so a concurrent setMapping() either lands
        // before (and is used here) or re-pins the running threads.
        std::lock_guard lock(graphMutex_);
        const kpn::Mapping mapping = pendingMapping_ ? *pendingMapping_ : topology_.mapping();
        const kpn::CorePolicy policy = pendingMapping_ ? pendingPolicy_ : topology_.policy;
        if (auto s = graph.start(mapping, policy); !s) return s;
        graph_ = &graph;
    }
    kpn::Status result = graph.wait();
    {
        std::lock_guard lock(graphMutex_);
        lastSnapshot_ = graph.snapshot();
        graph_ = nullptr;
    }
    if (!result) return result;
    // Adjustments due after the last frame: every replica has finished, so
    // they are all in the mailbox.
    kpn::Status finished = system_.finish(sh.mailbox);
    if (sh.sourceError) return *sh.sourceError;
    return finished;
}

kpn::GraphSnapshot SlamNetwork::snapshot() const {
    std::lock_guard lock(graphMutex_);
    return graph_ ? graph_->snapshot() : lastSnapshot_;
}

kpn::Status SlamNetwork::setMapping(const kpn::Mapping& mapping, kpn::CorePolicy policy) {
    std::lock_guard lock(graphMutex_);
    if (!graph_) {
        pendingMapping_ = mapping;
        pendingPolicy_ = policy;
        return {};
    }
    return graph_->setMapping(mapping, policy);
}

void SlamNetwork::cancel() {
    std::lock_guard lock(graphMutex_);
    if (graph_) graph_->cancel();
}

}  // namespace slam
