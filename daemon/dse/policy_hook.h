#pragma once
// How `measure` applies a configuration: the mapping's CPUs (cgroup cpuset
// when delegated) and one frequency per cluster. The implementation is an
// adapter over slamd's PolicyApplier (daemon/src/policy_applier.h), the same
// code slamd uses to switch profiles, so a configuration is measured exactly
// as it will later be applied. Thread pinning is the workload's job (its
// threads are the ones to pin). Not thread-safe.

#include <map>
#include <memory>
#include <string>

#include "dse/mapping_set.h"
#include "dse/platform_model.h"
#include "kpn/result.h"

namespace dse {

class ConfigurationApplier {
public:
    virtual ~ConfigurationApplier() = default;
    // cluster name -> kHz; every cluster of the platform must be given.
    virtual kpn::Status apply(const Mapping& mapping, const std::map<std::string, long long>& khz) = 0;
};

// cpufreq under <sysfsRoot>/devices/system/cpu/cpufreq/<policy>, the cpuset
// under <sysfsRoot>/fs/cgroup.
std::unique_ptr<ConfigurationApplier> makeConfigurationApplier(const std::string& sysfsRoot,
                                                               const PlatformModel& platform);

}  // namespace dse
