#pragma once
// A KPN process: typed ports (port.h) and one run() loop.
//
// A Process is a passive object: its constructor starts nothing and it is
// wired from outside. A Graph names it, runs run() on a thread of its own,
// and when run() returns closes every output (end of stream downstream) and
// abandons every input (writers upstream stop blocking). An exception leaving
// run() cancels the whole graph; Graph::wait() reports it with the process's
// name.
//
// run() should return when a read gives end of stream or cancellation, or a
// write returns false.
//
// Thread-safety: construct and wire on one thread; run() then executes on
// the graph's thread for this process only.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "kpn/graph_snapshot.h"

namespace kpn {

class Graph;
class PortBase;
class InPortBase;
class OutPortBase;

class Process {
public:
    Process();
    virtual ~Process();
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    virtual void run() = 0;

    // Set by the Graph when the process is added.
    const std::string& name() const { return name_; }
    // Position within a replicated group (0 and 1 when not replicated). A
    // replica handles the tokens k with k mod replicas() == replica().
    int replica() const { return replica_; }
    int replicas() const { return replicas_; }

    const std::vector<InPortBase*>& inputs() const { return inputs_; }
    const std::vector<OutPortBase*>& outputs() const { return outputs_; }
    InPortBase* input(std::string_view name) const;
    OutPortBase* output(std::string_view name) const;

    // Nanoseconds this process spent inside channel waits so far (and the
    // other waits given to addBlockedNs()); any thread.
    std::uint64_t blockedNs() const { return blockedNs_.load(std::memory_order_relaxed); }
    // Accounts a wait outside the channels (for a result another process
    // leaves in shared memory, say) as blocked, so that monitoring does not
    // count it as work and names the process waited for as the bottleneck.
    void addBlockedNs(std::uint64_t ns) { blockedNs_.fetch_add(ns, std::memory_order_relaxed); }

    // Declares a wait outside the channels: for `what` (a short noun, e.g.
    // "adjustments"), which `producer` (a process or replicated group name)
    // leaves in shared memory. Such a feedback path is invisible in the
    // channel statistics; declared, its share is reported and counts as the
    // producer's evidence of being the bottleneck (report.h). Call before the
    // graph starts; returns the id to give to BlockedScope.
    int declareWait(std::string what, std::string producer);
    // Every declared wait with the time spent in it so far; any thread.
    std::vector<WaitStats> externalWaits() const;

    // Counts the time from its construction to its end as `process`'s
    // blocked time (addBlockedNs()), and as time in the declared wait `wait`
    // (declareWait(); -1: none): wrap such a wait in one.
    class BlockedScope {
    public:
        explicit BlockedScope(Process& process, int wait = -1);
        ~BlockedScope();
        BlockedScope(const BlockedScope&) = delete;
        BlockedScope& operator=(const BlockedScope&) = delete;

    private:
        Process& process_;
        int wait_;
        std::chrono::steady_clock::time_point start_;
    };

    // Runs the code from its construction to its end on the cores of the
    // replicated group's first replica when the group was added with
    // ReplicationOptions::serialOn First (`serial_on: first`), or Faster
    // and those cores are faster than this replica's (coreSpeeds()); on
    // this process's own cores otherwise (then it does nothing). Meant for work
    // that is serial across the replicas (the part between reading and
    // writing the ring token): it then never runs twice at once, so on the
    // first replica's cores it takes no parallelism away. Placement only:
    // what the work computes cannot change. Construct on the process's own
    // thread, inside run().
    class SerialScope {
    public:
        explicit SerialScope(Process& process);
        ~SerialScope();
        SerialScope(const SerialScope&) = delete;
        SerialScope& operator=(const SerialScope&) = delete;

    private:
        Process& process_;
        bool moved_;
    };

    // A thread of this process's own, for work that must not hold up run()
    // (a long solve whose result another process awaits in shared memory,
    // say). In a graph it starts on this process's cores (its own, not those
    // of a SerialScope it may be in), Graph::setMapping() re-pins it with
    // the process, and the snapshot counts it (ProcessStats::workers,
    // workerNs); outside one it is a plain thread. join(), or the
    // destructor, waits for it: join every worker before run() returns
    // (a Worker local to run(), or held by it, does). An exception leaving
    // `work` is kept and rethrown by join(); the destructor drops it.
    // Construct on the process's own thread, inside run().
    class Worker {
    public:
        Worker(Process& process, std::function<void()> work);
        ~Worker();
        Worker(const Worker&) = delete;
        Worker& operator=(const Worker&) = delete;
        void join();

    private:
        std::thread thread_;
        std::exception_ptr error_;
    };

private:
    friend class Graph;
    friend class PortBase;
    friend class InPortBase;
    friend class OutPortBase;

    std::string name_;
    int replica_ = 0;
    int replicas_ = 1;
    std::vector<InPortBase*> inputs_;
    std::vector<OutPortBase*> outputs_;
    std::atomic<std::uint64_t> blockedNs_{0};
    struct WaitCounter {
        std::string what, producer;
        std::atomic<std::uint64_t> ns{0};
    };
    // Fixed before the graph starts; only the counters change afterwards.
    std::vector<std::unique_ptr<WaitCounter>> waits_;
    // Set by the Graph for a replica (not the first) of a group whose serial
    // work may move: moves the calling thread to the first replica's cores (true)
    // or back (false); returns whether it moved.
    std::function<bool(bool enter)> serialMove_;
    // Set by the Graph when the process is added: starts a Worker's thread
    // on this process's cores and keeps it re-pinned and counted.
    std::function<std::thread(std::function<void()>)> startWorker_;
};

}  // namespace kpn
