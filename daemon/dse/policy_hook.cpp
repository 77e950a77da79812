// The one place where slam-dse measure gets its frequency policy. The daemon's
// cpufreq policy code (daemon/src/, issue: daemon) is not in the tree yet;
// until it is, measure uses slam-dse's own sysfs applier with the same
// <root>/devices/system/cpu/cpufreq/<policy> layout. Replace the body of
// makeFrequencyApplier with an adapter over the daemon's class when it lands.

#include "dse/frequency_applier.h"

namespace dse {

std::unique_ptr<FrequencyApplier> makeFrequencyApplier(const std::string& sysfsRoot,
                                                       const PlatformModel& platform) {
    return std::make_unique<SysfsCpufreqApplier>(sysfsRoot, platform);
}

}  // namespace dse
