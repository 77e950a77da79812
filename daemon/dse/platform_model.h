#pragma once
// The platform model of `slam-dse predict`: per core type a relative speed
// (capacity, on the kernel's capacity-dmips-mhz scale), a memory-bound
// fraction, a DVFS table (MHz -> volts) and a dynamic-power coefficient
// (uW/MHz/V^2 per busy core, times a wall-power scale), plus the static power
// of the board. Loaded once from config/platforms/<board>.yaml. Plain value
// type; thread-compatible.

#include <map>
#include <string>
#include <vector>

#include "kpn/result.h"

namespace dse {

struct CoreType {
    std::string name;
    double capacity = 1024.0;
    double memFraction = 0.0;
    double dynCoeffUwPerMhzV2 = 0.0;
    // Wall power over the kernel energy model's per-core figure; the energy
    // model is meant for relative comparisons, not absolute watts.
    double dynScale = 1.0;
    std::map<int, double> voltsByMhz;

    kpn::Result<double> voltage(int mhz) const;
    // Dynamic power in watts of one core 100 % busy at `mhz`.
    kpn::Result<double> busyPowerW(int mhz) const;
};

struct Cluster {
    std::string name;  // "big", "little": the keys of profile freq_khz
    std::string coreType;
    std::vector<int> cpus;
    std::string cpufreqPolicy;  // directory under <sysfs>/devices/system/cpu/cpufreq/
};

struct PlatformModel {
    std::string name;
    double staticPowerW = 0.0;
    std::map<std::string, CoreType> coreTypes;
    std::vector<Cluster> clusters;

    const Cluster* clusterOfCpu(int cpu) const;
    const Cluster* cluster(const std::string& name) const;
    const CoreType& coreTypeOf(const Cluster& cluster) const;
};

kpn::Result<PlatformModel> loadPlatformModel(const std::string& path);

}  // namespace dse
