#pragma once
// Process-to-core assignments (mappings) explored by slam-dse. A mapping lists
// the KPN process instances with the CPU each is pinned to; replicas of a
// process (T, T2, T3) name the process they replicate and share its frames
// round-robin, each handling 1/N of them. Format (version 1):
//
//   version: 1
//   mappings:
//     map2:
//       - {name: T2, process: T, cpu: 0}   # process defaults to name
//
// Plain value type; thread-compatible.

#include <map>
#include <string>
#include <vector>

#include "dse/platform_model.h"
#include "kpn/result.h"

namespace dse {

struct ProcessInstance {
    std::string name;
    std::string process;
    int cpu = 0;
};

struct Mapping {
    std::string name;
    std::vector<ProcessInstance> instances;

    int replicas(const std::string& process) const;
};

struct MappingSet {
    std::map<std::string, Mapping> mappings;

    const Mapping* find(const std::string& name) const;
};

// Checks every CPU against the platform's clusters.
kpn::Result<MappingSet> loadMappings(const std::string& path, const PlatformModel& platform);

}  // namespace dse
