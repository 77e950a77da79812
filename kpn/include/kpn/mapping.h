#pragma once
// Mapping: which CPU cores each process's thread may run on.
//
// A Mapping names processes (replicas by their graph names, "T#0"; a
// replicated group's name "T" stands for all its threads) and lists cores.
// A process the mapping does not name is left unpinned: it keeps the
// starting thread's allowed CPU set.
//
// Core numbers are checked against this machine. CorePolicy::Strict (the
// default): a core that does not exist or is not in the process's
// sched_getaffinity() set is an error naming the process and the core.
// CorePolicy::Fold, an explicit opt-in for machines with fewer cores than the
// mapping was written for (an 8-core XU4 mapping on a 2-core build host):
// core c runs on the (c mod n)-th allowed core, n = number of allowed cores,
// allowed cores in ascending order.
//
// Pure functions over plain values; thread-compatible.

#include <map>
#include <string>
#include <vector>

#include "kpn/result.h"

namespace kpn {

using Mapping = std::map<std::string, std::vector<int>, std::less<>>;

enum class CorePolicy { Strict, Fold };

const char* toString(CorePolicy policy);

struct CpuInfo {
    int configured = 0;        // cores 0..configured-1 exist on this machine
    std::vector<int> allowed;  // ascending, from sched_getaffinity()

    // This machine, as seen by the calling thread.
    static Result<CpuInfo> current();
};

// Checks `cores` for `process` and applies the policy; returns the physical
// cores (ascending, no duplicates). An empty list is an error: a mapping
// entry must name at least one core.
Result<std::vector<int>> resolveCores(const std::string& process, const std::vector<int>& cores,
                                      const CpuInfo& cpus, CorePolicy policy);

// How fast each core 0..configured-1 is, for comparing cores of one machine
// (0: unknown). From Linux's cpu_capacity (<root>/cpu<N>/cpu_capacity, set
// from the device tree on big.LITTLE ARM boards) when every core has one
// and they differ; else from cpufreq's hardware maximum (<root>/cpu<N>/
// cpufreq/cpuinfo_max_freq) when every core has that; else the (equal)
// capacities; else all 0. One source for all cores, so the numbers compare.
std::vector<long> coreSpeeds(int configured, const std::string& root = "/sys/devices/system/cpu");

// Where a replica runs the work it wraps in a Process::SerialScope
// (ReplicationOptions::serialOn, topology key `serial_on`).
enum class SerialPlacement {
    Own,     // on the replica's own cores
    First,   // on the first replica's cores
    Faster,  // on the first replica's cores when they are faster (coreSpeeds())
};
const char* toString(SerialPlacement placement);

// "0-3,5" style, for messages and reports.
std::string formatCpuList(const std::vector<int>& cores);

}  // namespace kpn
