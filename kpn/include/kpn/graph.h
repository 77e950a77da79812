#pragma once
// Graph: owns processes and the channels between them, runs each process on
// a std::thread of its own pinned to the cores its mapping names, and
// collects the outcome.
//
//   kpn::Graph g;
//   auto* src = g.add("src", std::make_unique<Source>()).value();
//   g.addReplicated("T", 3, [](int) { return std::make_unique<Tracking>(); },
//                   {.ringOut = "ring_out", .ringIn = "ring_in"});
//   g.connect("src.out", "T.in", {.capacity = 8});
//   ...
//   g.start(mapping, kpn::CorePolicy::Strict);
//   kpn::Status s = g.wait();   // first error, naming the process that threw
//
// Lifecycle: build (add, connect) -> start() -> wait(); one run per Graph.
// An exception leaving any run() cancels every channel, so every thread
// ends; wait() joins them all and returns "process 'X' threw: <what>".
// cancel() by the owner makes wait() return an error saying so (unless every
// process had already finished). The destructor cancels and joins a graph
// still running.
//
// Thread-safety: build, start() and wait() from one owner thread. cancel(),
// snapshot() and setMapping() may be called from any thread once start()
// has returned; they are safe against each other and against the running
// processes.

#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "kpn/channel_options.h"
#include "kpn/graph_snapshot.h"
#include "kpn/mapping.h"
#include "kpn/port.h"
#include "kpn/process.h"
#include "kpn/result.h"

namespace kpn {

struct ReplicationOptions {
    // Names of the replica's ring ports ("" = no ring). Replica i's ringOut
    // feeds replica (i+1) mod n's ringIn, so sequential state travels in
    // token order: the replica handling token k reads the ring token its
    // predecessor wrote after token k-1 (token 0 has no predecessor; see
    // docs/kpn.md for the pattern).
    std::string ringOut{};
    std::string ringIn{};
    std::size_t ringCapacity = 1;
    // Channels between distributor/collector and the replicas.
    ChannelOptions fan{.capacity = 2, .strategy = WaitStrategy::Blocking};
    // Where work a replica wraps in a Process::SerialScope runs (topology
    // key `serial_on`). For work that is serial across the replicas anyway
    // (a ring's ordered part), so that on a big.LITTLE board it runs on the
    // first replica's big core whatever replica's turn it is; see
    // docs/kpn.md.
    SerialPlacement serialOn = SerialPlacement::Own;
};

class Graph {
public:
    using Factory = std::function<std::unique_ptr<Process>(int replica)>;

    Graph();
    ~Graph();
    Graph(const Graph&) = delete;
    Graph& operator=(const Graph&) = delete;

    // Takes ownership and names the process. Names are unique, non-empty and
    // use neither '.' nor '#' (reserved for ports and replicas).
    Result<Process*> add(std::string name, std::unique_ptr<Process> process);
    template <typename P>
    Result<P*> add(std::string name, std::unique_ptr<P> process) {
        P* raw = process.get();
        Result<Process*> r = add(std::move(name), std::unique_ptr<Process>(std::move(process)));
        if (!r) return r.error();
        return raw;
    }

    // The replication transform: `replicas` copies made by factory(i), named
    // "<name>#<i>", each input port fed by a distributor "<name>#split.<port>"
    // and each output port merged by a collector "<name>#merge.<port>", so
    // the group reads and writes exactly the streams one process would.
    // With replicas == 1 the process is added as plain "<name>" (its ring, if
    // any, loops back to itself). Connect the group by its name: "T.in".
    // Each replica must emit exactly one token per output per input token.
    Status addReplicated(std::string name, int replicas, const Factory& factory,
                         const ReplicationOptions& options = {});

    // Typed connection; a token type mismatch does not compile.
    template <typename T>
    Status connect(OutPort<T>& out, InPort<T>& in, const ChannelOptions& options = {}) {
        return connect(static_cast<OutPortBase&>(out), static_cast<InPortBase&>(in), options);
    }
    Status connect(OutPortBase& out, InPortBase& in, const ChannelOptions& options = {});
    // By name, "<process>.<port>" (a replicated group by its group name).
    Status connect(std::string_view from, std::string_view to, const ChannelOptions& options = {});

    // Checks the mapping against this machine (see mapping.h), checks every
    // port is connected, then starts one thread per process. Nothing runs
    // if any check fails.
    Status start(const Mapping& mapping = {}, CorePolicy policy = CorePolicy::Strict);
    // Joins every thread. Success, the first process error, or "cancelled".
    Status wait();
    void cancel();

    // Re-pins the live threads (power profile switches). Checked like
    // start(); on error nothing is changed.
    Status setMapping(const Mapping& mapping, CorePolicy policy = CorePolicy::Strict);

    // How fast each core is, indexed by core number, as coreSpeeds()
    // reports them (0: unknown), for SerialPlacement::Faster. start()
    // reads them from sysfs unless given here first (a board whose kernel
    // reports none; tests).
    void setCoreSpeeds(std::vector<long> speeds) { coreSpeed_ = std::move(speeds); }

    GraphSnapshot snapshot() const;

    Process* find(std::string_view name) const;
    std::vector<std::string> processNames() const;  // in the order added

private:
    struct Node;
    struct Group;

    Status checkName(const std::string& name) const;
    Node* addNode(std::string name, std::unique_ptr<Process> process);
    Result<InPortBase*> findInPort(std::string_view ref) const;
    Result<OutPortBase*> findOutPort(std::string_view ref) const;
    Result<std::vector<std::vector<int>>> resolve(const Mapping& mapping, CorePolicy policy,
                                                  const CpuInfo& cpus) const;
    void runNode(Node& node);
    void fail(const std::string& message);
    // Process::SerialScope's move of `self`'s thread onto `lead`'s cores
    // (enter) and back onto its own (leave); true when it moved.
    bool moveSerial(Node& self, const Node& lead, SerialPlacement placement, bool enter);
    // Process::Worker's thread for `node`, on its cores (Graph::setMapping()
    // re-pins it) and counted in its snapshot.
    std::thread startWorker(Node& node, std::function<void()> body);
    // The slowest of `cores` by coreSpeed_ (0: unknown).
    long slowest(const std::vector<int>& cores) const;

    std::vector<std::unique_ptr<Node>> nodes_;
    std::map<std::string, std::unique_ptr<Group>, std::less<>> groups_;
    std::vector<std::shared_ptr<ChannelBase>> channels_;

    std::atomic<bool> started_{false};
    bool waited_ = false;
    std::atomic<bool> cancelled_{false};
    std::atomic<std::uint64_t> startNs_{0};
    // setCoreSpeeds(), or coreSpeeds() at start(): for SerialPlacement::Faster.
    std::vector<long> coreSpeed_;

    // Threads wait at this gate until every thread is created and pinned.
    std::mutex gateMutex_;
    std::condition_variable gateCv_;
    bool gateOpen_ = false;
    bool abortStart_ = false;

    mutable std::mutex errorMutex_;
    std::optional<Error> firstError_;
};

}  // namespace kpn
