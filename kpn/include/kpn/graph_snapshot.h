#pragma once
// Plain snapshot of a running (or finished) graph's counters, as
// Graph::snapshot() returns it. Value types: thread-compatible.

#include <cstdint>
#include <string>
#include <vector>

#include "kpn/channel_stats.h"

namespace kpn {

enum class ProcessState { Idle, Running, Finished, Failed };

const char* toString(ProcessState state);

// A declared wait outside the channels (Process::declareWait()).
struct WaitStats {
    std::string what;
    std::string producer;         // process or replicated group waited for
    std::uint64_t blockedNs = 0;  // part of the process's blockedNs
};

struct ProcessStats {
    std::string name;
    std::string group;       // replicated group ("T" for "T#1"); "" if none
    bool helper = false;     // a group's distributor or collector
    std::vector<int> cores;  // pinned cores; empty = unpinned
    ProcessState state = ProcessState::Idle;
    std::uint64_t elapsedNs = 0;  // since its thread started, until it ended
    std::uint64_t blockedNs = 0;  // inside channel reads/writes that had to wait
    std::uint64_t busyNs = 0;     // elapsed - blocked
    // The thread's affinity as the kernel reports it (pthread_getaffinity_np)
    // while it runs: `cores` narrowed by a cgroup cpuset, say, or every
    // allowed core when unpinned. Empty before start and after the end.
    std::vector<int> affinity;
    std::vector<WaitStats> waits;
    // Process::SerialScope: how many it ran, and how many of them on the
    // first replica's cores (ReplicationOptions::serialOn), so a board can
    // be seen to move the work (or not).
    std::uint64_t serialScopes = 0;
    std::uint64_t serialMoved = 0;
    // Process::Worker threads: how many run now, and their running time
    // so far, ended ones included (not part of elapsed, blocked or busy).
    int workers = 0;
    std::uint64_t workerNs = 0;
};

struct GraphSnapshot {
    std::uint64_t elapsedNs = 0;  // since start()
    std::vector<ProcessStats> processes;
    std::vector<ChannelStats> channels;
};

// What a graph did between two of its snapshots, as a snapshot of that
// window (for a report over the last seconds rather than the whole run):
// every counter (elapsed, blocked, busy, declared waits; tokens, written,
// blocked on full/empty, serial scopes, worker time) is `later`'s minus
// `earlier`'s, matched by name; a process or channel `earlier` lacks counts
// from zero. State, cores, affinity, workers running, fill, high-water and
// closed are `later`'s. A `later` that is not later (another graph's
// snapshot) is returned as it is.
GraphSnapshot snapshotDifference(const GraphSnapshot& later, const GraphSnapshot& earlier);

// The last stretch of a graph's run, for a live report: fed the snapshots a
// caller takes anyway, update() returns the window since an anchor that is
// between half a window and a window (plus the caller's interval) old, in the
// graph's own elapsed time, so the window of a stopped graph is the end of
// its run. During the first half window it is the run so far. A snapshot
// with less elapsed time than the last anchor (another graph) starts over,
// as does reset(). Not thread-safe.
class SnapshotWindow {
public:
    explicit SnapshotWindow(std::uint64_t windowNs) : windowNs_(windowNs) {}
    GraphSnapshot update(const GraphSnapshot& now);
    void reset() { started_ = false; }

private:
    std::uint64_t windowNs_;
    bool started_ = false;
    GraphSnapshot older_, newer_;
};

}  // namespace kpn
