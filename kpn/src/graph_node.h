#pragma once
// Graph's private bookkeeping, shared by graph.cpp and graph_replicate.cpp.

#include <pthread.h>

#include <atomic>
#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "kpn/graph.h"

namespace kpn {

// A node's Process::Worker threads. Shared with each worker's thread,
// which may end after the node (it only must not outlive its Worker).
// Lock order: the node's pinMutex, then this mutex.
struct WorkerSet {
    struct Entry {
        pthread_t handle;
        std::uint64_t startNs;
    };
    std::mutex mutex;
    std::list<Entry> running;
    std::uint64_t finishedNs = 0;  // total running time of the ended ones
};

struct Graph::Node {
    std::unique_ptr<Process> process;
    std::thread thread;
    // The replicated group this node belongs to ("" = none) and whether it is
    // the group's distributor/collector rather than a replica.
    std::string group;
    bool helper = false;
    // A replica's ring input is not abandoned when it ends: its predecessor
    // still writes the ring token for the stream's last token, which nobody
    // reads and which always fits (the channel is empty by then).
    std::string ringIn;

    // alive: the thread exists and has not finished run(); while it holds,
    // thread.native_handle() is valid for pthread_setaffinity_np.
    mutable std::mutex pinMutex;
    bool alive = false;
    std::vector<int> cores;
    // Where its threads run: `cores`, or every allowed core when unpinned,
    // as of start() or the last setMapping() (which may follow a cpuset
    // change); a SerialScope's way back and a Worker's start use it.
    std::vector<int> runOn;
    // Inside a Process::SerialScope, on the first replica's cores:
    // setMapping() records this node's new cores and leaves the thread
    // where it is; the scope's end pins it to them.
    bool onLeadCores = false;
    // Process::SerialScope counts (ProcessStats::serialScopes, serialMoved).
    std::atomic<std::uint64_t> serialScopes{0};
    std::atomic<std::uint64_t> serialMoved{0};

    std::shared_ptr<WorkerSet> workers = std::make_shared<WorkerSet>();

    std::atomic<ProcessState> state{ProcessState::Idle};
    std::atomic<std::uint64_t> startNs{0};
    std::atomic<std::uint64_t> endNs{0};
};

struct Graph::Group {
    std::vector<Node*> members;                           // replicas, distributors and collectors
    std::map<std::string, Process*, std::less<>> splits;  // input port -> distributor
    std::map<std::string, Process*, std::less<>> merges;  // output port -> collector
};

std::uint64_t monotonicNs();

}  // namespace kpn
