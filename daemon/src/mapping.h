#pragma once
// A mapping as the daemon sees it: which CPUs each KPN process replica runs
// on. Read from the `processes` list of a KPN topology file
// (config/kpn/<mapping>.yaml, schema owned by kpn/: processes: [{name, type,
// replicas, cores}], cores either [4] or one list per replica [[5],[0],[2]]).
// The daemon reads only the placement; building the network is the backend's
// job. Plain value types.

#include <string>
#include <vector>

#include "kpn/result.h"

namespace slamd {

struct ProcessPin {
    std::string process;
    int replica = 0;
    std::vector<int> cpus;
};

struct Mapping {
    std::string name;    // e.g. "map3"
    std::string source;  // file it was read from (empty when built in code)
    std::vector<ProcessPin> pins;

    // Number of replicas of `process` (0 when absent).
    int replicas(const std::string& process) const;
    // True when both mappings have the same processes and replica counts,
    // i.e. switching between them needs only re-pinning.
    bool sameTopology(const Mapping& other) const;
    // Every CPU any pin names, sorted, unique.
    std::vector<int> allCpus() const;
};

// Loads <dir>/<name>.yaml. Errors name the file and the key.
kpn::Result<Mapping> loadMapping(const std::string& dir, const std::string& name);

// Folds CPU numbers onto the `allowed` set (cpu c -> allowed[c mod n]) so a
// mapping written for the 8-core XU4 runs on a smaller machine; the same rule
// as kpn's opt-in fold policy.
Mapping foldMapping(const Mapping& mapping, const std::vector<int>& allowed);

}  // namespace slamd
