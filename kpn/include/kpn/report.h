#pragma once
// The monitoring report: shares of time per process and channel, and the
// bottleneck named the way the paper found it. Candidates are the plain
// processes and the replicated groups (a group's busy share is its busiest
// replica's: replicas are dealt tokens round-robin, so the slowest one paces
// the group); the bottleneck is the candidate with the highest busy
// share, and the report says whether the FIFO evidence agrees: the writers
// of the channels into it are mostly blocked on full (upstream waits for it)
// and the readers of the channels out of it mostly blocked on empty
// (downstream waits for it). Channels inside a group (fan-out, ring) are not
// evidence. A declared wait outside the channels (Process::declareWait(): a
// process waiting for a result its producer leaves in shared memory, a
// feedback path) counts like blocking on a channel: a process waiting for
// the bottleneck that way is upstream waiting for it, as if blocked on full.
// Pure functions over plain structs; thread-compatible. report_json.h turns
// a Report into JSON.

#include <string>
#include <vector>

#include "kpn/graph_snapshot.h"

namespace kpn {

struct ProcessShare {
    std::string name;
    double busyShare = 0.0;     // busy / elapsed of that process, 0..1
    double blockedShare = 0.0;  // blocked / elapsed
};

struct ChannelShare {
    std::string name;
    double writerBlockedShare = 0.0;  // writer blocked on full / graph elapsed
    double readerBlockedShare = 0.0;  // reader blocked on empty / graph elapsed
};

struct WaitShare {
    std::string process;   // the waiting process
    std::string what;
    std::string producer;  // process or group waited for
    double blockedShare = 0.0;  // time in the wait / graph elapsed
};

struct Report {
    GraphSnapshot snapshot;
    std::vector<ProcessShare> processes;
    std::vector<ChannelShare> channels;
    std::vector<WaitShare> waits;      // per process
    std::vector<WaitShare> unitWaits;  // summed per waiting process or group (`process` names it)
    std::string bottleneck;  // a process or group name; "" when the graph has no process
    std::string bottleneckProcess;  // the bottleneck group's busiest replica (else the bottleneck)
    double bottleneckBusyShare = 0.0;
    bool fifoEvidence = false;  // the FIFO criterion holds for the bottleneck
    // A process spent at least half the run in a declared wait for a producer
    // outside the graph (a source waiting for its camera): the graph keeps up
    // with its input, and `bottleneck` is only its busiest part.
    bool inputBound = false;
    std::string reason;         // one sentence explaining the verdict
};

// A share at or above this counts as "mostly blocked" for the FIFO evidence.
inline constexpr double kBlockedEvidenceShare = 0.5;

Report makeReport(const GraphSnapshot& snapshot);

// Human-readable table plus the verdict, for logs and kpn-demo.
std::string formatReport(const Report& report);

}  // namespace kpn
