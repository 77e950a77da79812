#pragma once
// The daemon's own cgroup cpuset, where systemd delegated it
// (Delegate=cpuset): cgroup v2 <root>/<path>/cpuset.cpus, else the v1
// hierarchy <root>/cpuset/<path>/cpuset.cpus. The cgroup path comes from
// /proc/self/cgroup unless configured. Not delegated (no such file) is not an
// error: threads are still pinned individually. Thread-compatible.

#include <string>
#include <vector>

#include "kpn/result.h"
#include "sysfs_writer.h"

namespace slamd {

class CpusetControl {
public:
    // `cgroupPath` "auto" reads /proc/self/cgroup (`procSelfCgroup`).
    CpusetControl(std::string cgroupRoot, std::string cgroupPath,
                  std::string procSelfCgroup = "/proc/self/cgroup");

    // The cpuset.cpus file in use, empty when not delegated.
    const std::string& file() const { return file_; }
    const std::string& version() const { return version_; }  // "v2", "v1" or "none"
    kpn::Status setCpus(const std::vector<int>& cpus, SysfsWriter& writer);

private:
    std::string file_;
    std::string version_ = "none";
};

}  // namespace slamd
