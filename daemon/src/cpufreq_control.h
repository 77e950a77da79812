#pragma once
// Sets one cpufreq policy (<sysfs>/devices/system/cpu/cpufreq/policyN/) to a
// fixed frequency: with the userspace governor through scaling_setspeed when
// the policy offers it, else by pinning scaling_min_freq and scaling_max_freq
// to the same value. Every write is read back and compared; a kernel that
// clamps or refuses is an error naming the file. Thread-compatible.

#include <string>

#include "kpn/result.h"
#include "sysfs_writer.h"

namespace slamd {

class CpufreqControl {
public:
    CpufreqControl(std::string sysfsRoot, std::string policy);

    const std::string& dir() const { return dir_; }
    // "userspace" or "minmax", as it would be used now.
    std::string method() const;
    kpn::Status setFrequency(long khz, SysfsWriter& writer);
    // scaling_cur_freq, for status.
    kpn::Result<long> currentKhz() const;

private:
    kpn::Status writeVerified(const std::string& file, long khz, SysfsWriter& writer);

    std::string dir_;
};

}  // namespace slamd
