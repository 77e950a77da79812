#pragma once
// Applies a profile to the machine, in an order the kernel accepts: the
// cgroup cpuset first (threads cannot be pinned outside it), then every KPN
// thread through the backend's pinning callback, then one frequency per
// cluster. Stops at the first error and returns it; the caller restores the
// last good profile. Roots are settings, so tests run on a fake tree.
// Thread-compatible: owned by the event loop.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cpufreq_control.h"
#include "cpuset_control.h"
#include "kpn/result.h"
#include "mapping.h"
#include "profile_set.h"
#include "sysfs_writer.h"

namespace slamd {

struct PolicyConfig {
    std::string sysfsRoot = "/sys";
    std::string cgroupRoot = "/sys/fs/cgroup";
    std::string cgroupPath = "auto";
    std::string procSelfCgroup = "/proc/self/cgroup";
    bool dryRun = false;
    bool cpufreq = true;
    bool cpuset = true;
};

struct ClusterReading {
    std::string cluster;
    std::string policyDir;
    std::string method;
    long curKhz = -1;  // -1: unreadable
};

class PolicyApplier {
public:
    using PinFn = std::function<kpn::Status(const Mapping&)>;

    PolicyApplier(const PolicyConfig& config, std::vector<Cluster> clusters);

    // Which step the last apply() stopped at (None: it succeeded).
    enum class Step { None, Cpuset, Pinning, Cpufreq };

    kpn::Status apply(const Profile& profile, const Mapping& mapping, const PinFn& pin);
    Step failedStep() const { return failedStep_; }

    // Stops writing the cgroup cpuset for the rest of the run (a write the
    // kernel refused at start): threads are still pinned one by one.
    // `why` is reported by cpusetError().
    void disableCpuset(std::string why);
    bool cpusetActive() const { return config_.cpuset && cpusetError_.empty(); }
    const std::string& cpusetError() const { return cpusetError_; }

    // The same for the frequencies (a cpufreq policy absent or refused at
    // start): the kernel's own governor keeps the clocks, profiles still
    // switch mappings. `why` is reported by cpufreqError().
    void disableCpufreq(std::string why);
    bool cpufreqActive() const { return config_.cpufreq && cpufreqError_.empty(); }
    const std::string& cpufreqError() const { return cpufreqError_; }

    std::vector<ClusterReading> readClusters() const;
    const CpusetControl& cpuset() const { return cpuset_; }
    const SysfsWriter& writer() const { return writer_; }
    bool dryRun() const { return writer_.dryRun(); }

private:
    PolicyConfig config_;
    std::vector<Cluster> clusters_;
    std::vector<CpufreqControl> cpufreq_;
    CpusetControl cpuset_;
    SysfsWriter writer_;
    Step failedStep_ = Step::None;
    std::string cpusetError_;
    std::string cpufreqError_;
};

}  // namespace slamd
