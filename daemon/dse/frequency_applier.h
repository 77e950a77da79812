#pragma once
// Applying a configuration's per-cluster frequencies. `measure` talks to this
// interface only; policy_hook.cpp decides which implementation it gets, so
// hooking up the daemon's cpufreq policy code is a change to that one file.

#include <map>
#include <memory>
#include <string>

#include "dse/platform_model.h"
#include "kpn/result.h"

namespace dse {

class FrequencyApplier {
public:
    virtual ~FrequencyApplier() = default;
    // cluster name -> kHz; every cluster of the platform must be given.
    virtual kpn::Status apply(const std::map<std::string, long long>& khz) = 0;
};

// Writes <root>/devices/system/cpu/cpufreq/<policy>/scaling_{min,max}_freq so
// that both bounds equal the target (in the order that keeps min <= max),
// after checking scaling_available_frequencies when the kernel provides it.
// Not thread-safe.
class SysfsCpufreqApplier : public FrequencyApplier {
public:
    SysfsCpufreqApplier(std::string sysfsRoot, PlatformModel platform);
    kpn::Status apply(const std::map<std::string, long long>& khz) override;

private:
    kpn::Status applyCluster(const Cluster& cluster, long long khz);

    std::string root_;
    PlatformModel platform_;
};

// The applier `slam-dse measure` uses (see policy_hook.cpp).
std::unique_ptr<FrequencyApplier> makeFrequencyApplier(const std::string& sysfsRoot,
                                                       const PlatformModel& platform);

// Small sysfs helpers shared by the applier and the monitor.
kpn::Result<std::string> readSysfsText(const std::string& path);
kpn::Result<long long> readSysfsInt(const std::string& path);
kpn::Status writeSysfsText(const std::string& path, const std::string& value);

}  // namespace dse
